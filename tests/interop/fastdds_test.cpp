// Eclipse Fast DDS 2.9 programs, with type support generated from Quell's IDL files, meet a
// five-process launch (Cyclone DDS 0.10) on loopback: quell_fastdds_listener watches it and
// receives every Acceleration sample and every TrialResult, bit for bit, from Quell's
// accelerometer and from quell_fastdds_accel, which plays it (`--external accel`) through
// LIST to a sane end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "interop.hpp"
#include "skip.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

// The listener's record (its --json) agrees with what the launch wrote, run by run: every
// sample of every trial (tick_count of them, with the learner's digest) and every TrialResult.
void expect_received_every_run(const nlohmann::json& received, const nlohmann::json& summary, const std::string& log) {
  ASSERT_TRUE(received.is_object()) << "the listener wrote no record\n" << log;
  EXPECT_EQ(received["foreign"], 0) << "samples keyed with another robot: " << log;
  std::map<uint32_t, nlohmann::json> by_trial;
  for (const auto& t : received["trials"]) by_trial[t["trial"].get<uint32_t>()] = t;
  const auto tick_count = summary["config"]["tick_count"].get<uint32_t>();
  for (const auto& run : summary["runs"]) {
    const auto trial = run["trial"].get<uint32_t>();
    ASSERT_TRUE(by_trial.contains(trial)) << "nothing received of trial " << trial << "\n" << log;
    const auto& got = by_trial[trial];
    EXPECT_EQ(got["samples"], tick_count) << "trial " << trial;
    EXPECT_EQ(got["digest"], run["accel_sha256"]) << "trial " << trial << ": the samples differ from the learner's";
    ASSERT_TRUE(got["result"].is_object()) << "no TrialResult of trial " << trial;
    EXPECT_EQ(got["result"]["run_index"], run["index"]);
    EXPECT_EQ(got["result"]["mode"], run["mode"]);
    EXPECT_EQ(got["result"]["M"].get<double>(), run["M"].get<double>());
    EXPECT_EQ(got["result"]["accel_sha256"], run["accel_sha256"]);
  }
}

class FastDds : public InteropTest {
 protected:
  void SetUp() override {
    if (!in_private_network()) {
      QUELL_SKIP(
          "needs a private network namespace (root): Quell's processes run without a discovery tag here, so that "
          "Fast DDS is discovered, and only the namespace keeps other runs out");
    }
    env_["CYCLONEDDS_URI"] = untagged_loopback_config(dir);
  }

  // The accelerometer `argv` (Quell's or Fast DDS's), then quell_fastdds_listener, then the
  // launch without its own accelerometer. In this order because Quell waits for its
  // components, never for a tool: in a plain launch the accelerometer may write its first
  // sample 30 ms after it starts, before a Fast DDS tool is discovered by it (about 20 to 60
  // ms), and a volatile stream's samples from before are lost to the tool. Started first,
  // the accelerometer has matched the listener long before trial 0.
  LaunchResult watched_launch(const std::vector<std::string>& accel_argv, const std::string& accel_name) {
    Child accel(accel_argv, env_, dir + "/accel.log");
    Child listener({QUELL_FASTDDS_LISTENER_BIN, "--domain", std::to_string(iso.domain), "--expect-trials",
                    std::to_string(kRuns), "--timeout-s", "90", "--json", dir + "/listener.json"},
                   env_, dir + "/listener.log");
    const bool matched = listener.wait_for_log("matched an Acceleration writer: " + accel_name, 20s);
    EXPECT_TRUE(matched) << listener.log() << accel.log();
    if (!matched) return {};
    // Fast DDS has matched the writer; Cyclone matches our reader in the same exchange.
    std::this_thread::sleep_for(300ms);
    const std::string out = dir + "/launch";
    auto args = modes_;
    args.insert(args.end(), {"--external", "accel"});
    Child launcher(launch_argv(out, args), env_, out + ".log");
    auto launch = finish(launcher, out);
    EXPECT_EQ(launch.exit_code, 0) << launch.log << "\n" << accel.log();
    EXPECT_EQ(accel.wait_for(10s), 0) << accel.log();
    EXPECT_EQ(listener.wait_for(30s), 0) << listener.log();
    std::cout << launch.log << listener.log();
    if (std::filesystem::exists(dir + "/listener.json"))
      received_ = nlohmann::json::parse(std::ifstream(dir + "/listener.json"));
    listener_log_ = listener.log();
    return launch;
  }

  std::map<std::string, std::string> env_;
  const std::vector<std::string> modes_{"--mode", "none,ist,list", "--trials", "3", "--deployment", "processes"};
  static constexpr int kRuns = 5;  // none, ist and LIST's three trials (its last one included)
  nlohmann::json received_;
  std::string listener_log_;
};

TEST_F(FastDds, AListenerReceivesEveryAccelerationSampleAndEveryTrialResult) {
  const auto launch =
      watched_launch({QUELL_ACCEL_BIN, "--domain", std::to_string(iso.domain), "--robot", "0", "--stall-timeout-ms",
                      std::to_string(kStallTimeoutMs), "--config", std::string(QUELL_DEPLOY_DIR) + "/accel.toml"},
                     "accel (robot 0)");
  ASSERT_EQ(launch.exit_code, 0);
  ASSERT_EQ(launch.summary["runs"].size(), static_cast<std::size_t>(kRuns));
  expect_received_every_run(received_, launch.summary, listener_log_);
}

// The Fast DDS accelerometer plays the sensor; the Fast DDS listener watches it too.
TEST_F(FastDds, AFastDdsAccelerometerPlaysTheSensorThroughList) {
  const auto launch =
      watched_launch({QUELL_FASTDDS_ACCEL_BIN, "--domain", std::to_string(iso.domain), "--stall-timeout-ms",
                      std::to_string(kStallTimeoutMs), "--ready-timeout-ms", "30000"},
                     "accel (robot 0)");
  ASSERT_EQ(launch.exit_code, 0);
  EXPECT_NE(launch.log.find("accel is external: not started"), std::string::npos) << launch.log;
  ASSERT_EQ(launch.summary["runs"].size(), static_cast<std::size_t>(kRuns));
  expect_received_every_run(received_, launch.summary, listener_log_);

  double m_none = -1;
  std::vector<double> list;
  std::map<std::string, double> shaped;
  for (const auto& run : launch.summary["runs"]) {
    const double m = run["M"];
    if (run["mode"] == "none") {
      m_none = m;
    } else if (run["mode"] == "list") {
      list.push_back(m);
    } else {
      shaped[run["mode"]] = m;
    }
  }
  ASSERT_GT(m_none, 0) << launch.log;
  ASSERT_GE(list.size(), 2u) << "LIST ran" << launch.log;
  for (const auto& [mode, m] : shaped) EXPECT_LT(m, m_none) << mode;
  for (const double m : list) EXPECT_LT(m, m_none) << "list";
  EXPECT_LE(list.back(), list.front()) << "LIST's final trial (on its best parameters) is no worse than its first";
  EXPECT_EQ(launch.summary["result"]["list_trials"], list.size());
}

}  // namespace
}  // namespace quell::test
