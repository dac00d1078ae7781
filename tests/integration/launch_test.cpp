// End to end: deploy's launcher with the real components, five processes on loopback (in the
// test's private network namespace) and one process; short residual windows to stay fast.
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

class Launch : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();
  int runs_ = 0;

  // A launch configuration of the test's own: its domain, a shorter residual window.
  std::string config() {
    const std::string path = dir + "/launch.toml";
    write_launch_config(path, iso.domain, QUELL_DEPLOY_DIR, 0.8);
    return path;
  }

  struct Result {
    int exit_code;
    nlohmann::json summary;
    std::string out, log;
  };

  Result launch(std::vector<std::string> args) {
    const std::string out = dir + "/out-" + std::to_string(++runs_);
    std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config(), "--out", out};
    argv.insert(argv.end(), args.begin(), args.end());
    Child child(argv, {}, out + ".log");
    const auto code = child.wait_for(300s);
    Result r{code.value_or(-1), nullptr, out, child.log()};
    if (std::filesystem::exists(out + "/summary.json"))
      r.summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    return r;
  }

  static std::map<std::string, std::string> digests(const nlohmann::json& summary) {
    std::map<std::string, std::string> d;
    for (const auto& run : summary["runs"]) d[run["mode"]] = run["accel_sha256"];
    return d;
  }
  static std::map<std::string, double> measures(const nlohmann::json& summary) {
    std::map<std::string, double> m;
    for (const auto& run : summary["runs"]) m[run["mode"]] = run["M"];
    return m;
  }
};

TEST_F(Launch, FiveProcessesAndOneProcessGiveEqualDigests) {
  for (const char* trajectory : {"1", "2"}) {
    const auto multi = launch({"--trajectory", trajectory, "--mode", "none,ist,tvist", "--deployment", "processes"});
    const auto single = launch({"--trajectory", trajectory, "--mode", "none,ist,tvist", "--deployment", "single"});
    ASSERT_EQ(multi.exit_code, 0) << multi.log;
    ASSERT_EQ(single.exit_code, 0) << single.log;
    EXPECT_EQ(digests(multi.summary), digests(single.summary)) << "trajectory " << trajectory;
    EXPECT_EQ(multi.summary["config"]["deployment"], "processes");
    EXPECT_EQ(digests(multi.summary).size(), 3u);
    for (const char* file : {"runs/000-none.csv", "runs/001-ist.csv", "runs/002-tvist.csv", "summary.json"}) {
      EXPECT_TRUE(std::filesystem::exists(multi.out + "/" + file)) << file;
    }
  }
}

TEST_F(Launch, TheSeedFixesTheDigests) {
  const auto a = launch({"--deployment", "single", "--mode", "none,zv", "--seed", "5"});
  const auto b = launch({"--deployment", "single", "--mode", "none,zv", "--seed", "5"});
  const auto c = launch({"--deployment", "single", "--mode", "none,zv", "--seed", "6"});
  ASSERT_EQ(a.exit_code, 0) << a.log;
  EXPECT_EQ(digests(a.summary), digests(b.summary));
  EXPECT_NE(digests(a.summary)["none"], digests(c.summary)["none"]);
  EXPECT_NE(digests(a.summary)["zv"], digests(c.summary)["zv"]);
}

TEST_F(Launch, EveryShaperLowersTheResidualVibration) {
  for (const auto& [trajectory, payload] : std::vector<std::pair<std::string, std::string>>{
           {"1", "0"}, {"1", "60"}, {"1", "120"}, {"2", "0"}, {"2", "60"}, {"2", "120"}}) {
    const auto r = launch({"--deployment", "single", "--trajectory", trajectory, "--payload", payload, "--mode",
                           "none,ist,tvist,zv,zvd,mzv,ei,2hump_ei,3hump_ei"});
    ASSERT_EQ(r.exit_code, 0) << r.log;
    const auto m = measures(r.summary);
    for (const auto& [mode, value] : m) {
      if (mode != "none") {
        EXPECT_LT(value, m.at("none")) << mode << " on trajectory " << trajectory << " at " << payload << " kg\n"
                                       << r.log;
      }
    }
    EXPECT_EQ(r.summary["result"]["M_none"], m.at("none"));
    EXPECT_EQ(r.summary["result"]["M_ist"], m.at("ist"));
    EXPECT_TRUE(r.summary["runs"][0]["phi"].is_null()) << "no phase for the baseline itself";
    EXPECT_EQ(r.summary["runs"][1]["phi"].size(), 3u);
  }
}

// TVIST, which follows the pose, does not do worse than conventional IST on the via-point
// trajectory. (At 120 kg it does: see the closing note of issue #4.)
TEST_F(Launch, TvistNoWorseThanIstOnTrajectoryTwo) {
  for (const char* payload : {"0", "60"}) {
    const auto r =
        launch({"--deployment", "single", "--trajectory", "2", "--payload", payload, "--mode", "none,ist,tvist"});
    ASSERT_EQ(r.exit_code, 0) << r.log;
    const auto m = measures(r.summary);
    EXPECT_LE(m.at("tvist"), m.at("ist")) << payload << " kg\n" << r.log;
  }
}

TEST_F(Launch, MEqualsAnIndependentComputationFromTheCsv) {
  const auto r = launch({"--deployment", "single", "--trajectory", "2", "--mode", "none,ist,tvist,ei"});
  ASSERT_EQ(r.exit_code, 0) << r.log;
  Child check({"/usr/bin/python3", QUELL_CHECK_M_PY, r.out}, {}, dir + "/check.log");
  EXPECT_EQ(check.wait_for(120s), 0) << check.log();
  std::cout << check.log();
}

// kill -9 of a component in the middle of a launch: the launcher names it, exits 1, and
// leaves none of its processes behind.
TEST_F(Launch, AKilledComponentIsNamedAndNothingIsLeftBehind) {
  const std::string out = dir + "/out-killed";
  Child launcher({QUELL_LAUNCH_BIN, "--config", config(), "--out", out, "--mode", "none,ist,tvist,zv,zvd,mzv,ei"}, {},
                 dir + "/killed.log");
  ASSERT_TRUE(launcher.wait_for_log("run   0 none", 120s)) << launcher.log();
  const auto children = children_of(launcher.pid());
  ASSERT_EQ(children.size(), 5u) << launcher.log();
  pid_t servo = -1;
  for (pid_t c : children) {
    if (name_of(c) == "quell-servo") servo = c;
  }
  ASSERT_GT(servo, 0);
  ::kill(servo, SIGKILL);
  const auto code = launcher.wait_for(20s);
  ASSERT_TRUE(code.has_value()) << "the launcher did not end";
  EXPECT_EQ(*code, 1) << launcher.log();
  EXPECT_NE(launcher.log().find("quell-launch: servo was killed by SIGKILL"), std::string::npos) << launcher.log();
  for (pid_t c : children) EXPECT_NE(::kill(c, 0), 0) << "process " << c << " was left behind";
}

TEST_F(Launch, BadInputExitsTwoAndStartsNothing) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--payload", "-3"},
                                                                {"--mode", "none,zz"},
                                                                {"--trajectory", "/nonexistent.toml"},
                                                                {"--deployment", "cloud"},
                                                                {"--seed", "x"}}) {
    const auto r = launch(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << "\n" << r.log;
    EXPECT_FALSE(std::filesystem::exists(r.out)) << "nothing written for " << args[0];
    EXPECT_NE(r.log.find("quell-launch: "), std::string::npos) << r.log;
  }
}

}  // namespace
}  // namespace quell::test
