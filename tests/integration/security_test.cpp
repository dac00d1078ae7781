// DDS Security end to end (issue #7): `deploy/launch --secure` makes credentials per launch
// (owner-only files), gives each process its identity, and then: a secure run's digests equal
// an open run's; a participant without credentials sees no topic and cannot inject a Trial;
// an authenticated one without permission for Trial (or Acceleration) cannot write one; and
// on the wire no endpoint, type or sample is readable. (By the DDS Security specification the
// participant announcements and the authentication handshake, which carries each
// participant's signed permissions document with its topic names, travel in the clear.)
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "process.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

class Security : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();
  int runs_ = 0;

  std::vector<std::string> launcher(const std::string& out, std::vector<std::string> args) {
    const std::string config = out + ".toml";
    write_launch_config(config, iso.domain, QUELL_DEPLOY_DIR, 0.8);
    std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config",  config,         "--out", out,
                                  "--deployment",   "processes", "--trajectory", "1"};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  struct Result {
    int exit_code;
    nlohmann::json summary;
    std::string log;
  };
  static Result finish(Child& launch, const std::string& out) {
    const auto code = launch.wait_for(300s);
    Result r{code.value_or(-1), nullptr, launch.log()};
    if (std::filesystem::exists(out + "/summary.json"))
      r.summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    return r;
  }
  Result launch(const std::vector<std::string>& args) {
    const std::string out = dir + "/out-" + std::to_string(++runs_);
    Child child(launcher(out, args), {}, out + ".log");
    return finish(child, out);
  }
  // The environment of a participant that joins a secure launch as `identity`.
  static std::map<std::string, std::string> as(const std::string& credentials, const std::string& identity) {
    return {{"CYCLONEDDS_URI", "file://" + std::string(QUELL_DEPLOY_DIR) + "/cyclonedds-loopback.xml,file://" +
                                   std::string(QUELL_DEPLOY_DIR) + "/cyclonedds-security.xml"},
            {"QUELL_SECURITY_DIR", credentials},
            {"QUELL_DDS_IDENTITY", identity}};
  }
  // topic_injector into this test's domain.
  std::vector<std::string> injector(const std::string& what) const {
    return {built_program("topic_injector"),
            "--domain",
            std::to_string(iso.domain),
            "--what",
            what,
            "--after-tick",
            "300",
            "--wait-s",
            "20"};
  }
};

std::vector<std::string> digests(const nlohmann::json& summary) {
  std::vector<std::string> d;
  if (!summary.is_null())
    for (const auto& run : summary["runs"]) d.push_back(run["accel_sha256"]);
  return d;
}

bool wait_for_file(const std::string& path, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!std::filesystem::exists(path)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

TEST_F(Security, ASecureRunGivesTheOpenDigestsWithOwnerOnlyCredentials) {
  const auto open = launch({"--mode", "none,ist"});
  const auto secure = launch({"--mode", "none,ist", "--secure"});
  ASSERT_EQ(open.exit_code, 0) << open.log;
  ASSERT_EQ(secure.exit_code, 0) << secure.log;
  EXPECT_EQ(digests(secure.summary), digests(open.summary));
  EXPECT_EQ(digests(secure.summary).size(), 2u);
  EXPECT_NE(secure.log.find("DDS Security on"), std::string::npos) << secure.log;
  const std::string credentials = dir + "/out-2/security";
  struct stat st {};
  ASSERT_EQ(::stat(credentials.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  int keys = 0;
  for (const auto& entry : std::filesystem::directory_iterator(credentials)) {
    ASSERT_EQ(::stat(entry.path().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u) << entry.path();
    keys += entry.path().string().ends_with(".key.pem");
  }
  EXPECT_GE(keys, 6) << "the CA and one key per component";
}

TEST_F(Security, NoCredentialsSeeNothingAndNoPermissionWritesNothing) {
  const std::string out = dir + "/secure";
  Child launch(launcher(out, {"--mode", "none,ist,tvist", "--secure"}), {}, out + ".log");
  ASSERT_TRUE(wait_for_file(out + "/security/intruder.permissions.p7s", 60s)) << launch.log();
  // Without credentials (the plain loopback configuration): no Acceleration is ever seen, so
  // no Trial is written.
  Child open_injector(injector("trial"), {}, dir + "/open-injector.log");
  // Authenticated, but allowed to publish Status only (intruder) or to read only (observer).
  Child intruder(injector("trial"), as(out + "/security", "intruder"), dir + "/intruder.log");
  Child observer(injector("acceleration"), as(out + "/security", "observer"), dir + "/observer.log");
  const auto r = finish(launch, out);
  EXPECT_EQ(open_injector.wait_for(60s), 1) << open_injector.log();
  EXPECT_NE(open_injector.log().find("saw no Acceleration"), std::string::npos) << open_injector.log();
  EXPECT_EQ(intruder.wait_for(60s), 1) << intruder.log();
  EXPECT_NE(intruder.log().find("dds_create_topic"), std::string::npos) << intruder.log();
  EXPECT_EQ(observer.wait_for(60s), 1) << observer.log();
  EXPECT_NE(observer.log().find("dds_create_writer"), std::string::npos) << observer.log();
  ASSERT_EQ(r.exit_code, 0) << r.log;
  EXPECT_EQ(r.summary["runs"].size(), 3u);
}

// Capture of a launch on lo: the topic names tshark dissects (discovery of endpoints), and
// whether what only endpoint discovery and samples carry appears in the raw bytes.
struct Capture {
  std::string topic_names;
  bool any_plaintext = false;
};

TEST_F(Security, OnTheWireNoTopicTypeOrSampleIsReadable) {
  auto capture = [&](const std::vector<std::string>& args, const std::string& name) {
    const std::string file = dir + "/" + name + ".pcapng";
    Child tshark({QUELL_TSHARK_BIN, "-i", "lo", "-f", "udp", "-w", file}, {}, dir + "/" + name + "-tshark.log");
    EXPECT_TRUE(tshark.wait_for_log("Capturing on", 30s)) << tshark.log();
    const auto r = launch(args);
    tshark.signal(SIGINT);
    EXPECT_TRUE(tshark.wait_for(20s).has_value());
    EXPECT_EQ(r.exit_code, 0) << r.log;
    Capture c;
    Child fields(
        {QUELL_TSHARK_BIN, "-r", file, "-Y", "rtps.param.topicName", "-T", "fields", "-e", "rtps.param.topicName"}, {},
        dir + "/" + name + "-topics.txt");
    EXPECT_EQ(fields.wait_for(60s), 0);
    std::ifstream names(dir + "/" + name + "-topics.txt");
    for (std::string line; std::getline(names, line);)
      if (line.find("Running as user") == std::string::npos) c.topic_names += line + "\n";
    std::stringstream bytes;
    bytes << std::ifstream(file, std::ios::binary).rdbuf();
    // Type names (endpoint discovery), an endpoint's identity tag, a Status sample's text.
    for (const char* needle : {"quell::PlantState", "quell::Acceleration", "robot=0", "plant,servo,shaper,accel"})
      c.any_plaintext = c.any_plaintext || bytes.str().find(needle) != std::string::npos;
    return c;
  };
  const auto open = capture({"--mode", "none"}, "open");
  const auto secure = capture({"--mode", "none", "--secure"}, "secure");
  // The probe can fail: the open run shows its topics, in the dissector and in the bytes.
  EXPECT_NE(open.topic_names.find("PlantState"), std::string::npos) << open.topic_names;
  EXPECT_TRUE(open.any_plaintext);
  EXPECT_EQ(secure.topic_names.find_first_not_of(" \t\r\n"), std::string::npos) << secure.topic_names;
  EXPECT_FALSE(secure.any_plaintext) << "a type name, an endpoint's tag or a sample travels in the clear";
}

}  // namespace
}  // namespace quell::test
