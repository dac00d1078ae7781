// Topic data from outside, end to end (issue #7): a participant on the launch's domain writes
// bad Acceleration samples (refused, counted, reported, the run unchanged) or an impossible
// Trial (every component refuses it and the run stops, naming the writer).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

class TopicInput : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();
  int runs_ = 0;

  struct Result {
    int exit_code;
    nlohmann::json summary;
    std::string log;
    // From the injector's line `until_line` (seen within 10 ms of its writing) to the
    // launcher's exit; zero without it.
    std::chrono::steady_clock::duration line_to_exit{};
  };

  // A five-process launch; with `what`, topic_injector writes into it past tick 300.
  Result launch(const std::vector<std::string>& args, const std::string& what = "",
                const std::string& until_line = "") {
    const std::string out = dir + "/out-" + std::to_string(++runs_);
    const std::string config = out + ".toml";
    write_launch_config(config, iso.domain, QUELL_DEPLOY_DIR, 0.8);
    std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config, "--out", out, "--deployment", "processes"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::optional<Child> injector;
    if (!what.empty()) {
      injector.emplace(std::vector<std::string>{built_program("topic_injector"), "--domain", std::to_string(iso.domain),
                                                "--what", what, "--after-tick", "300"},
                       std::map<std::string, std::string>{}, out + "-injector.log");
    }
    Child launcher(argv, {}, out + ".log");
    std::optional<std::chrono::steady_clock::time_point> line_seen;
    if (injector && !until_line.empty() && injector->wait_for_log(until_line, 240s))
      line_seen = std::chrono::steady_clock::now();
    const auto code = launcher.wait_for(300s);
    Result r{code.value_or(-1), nullptr, launcher.log()};
    if (line_seen) r.line_to_exit = std::chrono::steady_clock::now() - *line_seen;
    if (injector) {
      EXPECT_EQ(injector->wait_for(60s), 0) << injector->log();
      r.log += injector->log();
    }
    if (std::filesystem::exists(out + "/summary.json"))
      r.summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    return r;
  }
};

std::vector<std::string> digests(const nlohmann::json& summary) {
  std::vector<std::string> d;
  if (!summary.is_null())
    for (const auto& run : summary["runs"]) d.push_back(run["accel_sha256"]);
  return d;
}

TEST_F(TopicInput, BadAccelerationSamplesAreRefusedCountedReportedAndChangeNothing) {
  const std::vector<std::string> args{"--trajectory", "1", "--mode", "none"};
  const auto clean = launch(args);
  const auto injected = launch(args, "acceleration");
  ASSERT_EQ(clean.exit_code, 0) << clean.log;
  ASSERT_EQ(injected.exit_code, 0) << injected.log;
  ASSERT_NE(injected.log.find("topic_injector: wrote 7 bad Acceleration samples"), std::string::npos) << injected.log;
  EXPECT_EQ(digests(injected.summary), digests(clean.summary)) << "a refused sample must change nothing";
  // The learner's line for the run: what it dropped, and why the first invalid one.
  for (const char* count : {"Acceleration dropped", "1 stale", "1 wrong trial", "1 out of range", "3 invalid",
                            "specific_force_S_m_s2[0] = nan is not finite"}) {
    EXPECT_NE(injected.log.find(count), std::string::npos) << count << "\n" << injected.log;
  }
  EXPECT_EQ(clean.log.find("dropped"), std::string::npos) << clean.log;
}

TEST_F(TopicInput, AnImpossibleTrialStopsTheRunNamingItsWriterAndTheField) {
  const auto r = launch({"--trajectory", "1", "--mode", "none,ist,tvist"}, "trial");
  ASSERT_NE(r.log.find("topic_injector: wrote Trial"), std::string::npos) << r.log;
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_NE(r.log.find("from injector rejected: shaper[0].amplitude[0] (A1) = 1.7 is outside [0.5, 1]"),
            std::string::npos)
      << r.log;
}

// A tool's keep-all PlantState reader that stops taking holds the plant's writer back. The
// plant writes PlantState in its listener, in Cyclone's receive thread, which must not wait:
// the write goes to the plant's thread, which waits the 2 s any writer would, and the run ends
// naming the readers (a write that waited in the receive thread could not have taken the
// acknowledgements that end the wait). The wait is timed from the injector's line (seen within
// 10 ms of its writing, after the reader was made) to the launch's end, which also holds the
// writer's history filling and the teardown: at least the 2 s, and well under the 10 s after
// which the injector's reader goes away by itself (else the run ended for another reason).
TEST_F(TopicInput, AToolsReaderThatStopsTakingEndsTheRunNamingItAfterTheBlockingTime) {
  const auto r = launch({"--trajectory", "2", "--mode", "none,ist,tvist"}, "stuck-reader",
                        "topic_injector: holding a PlantState reader");
  ASSERT_NE(r.log.find("topic_injector: holding a PlantState reader"), std::string::npos) << r.log;
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_NE(r.log.find("PlantState: writing tick"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("blocked for 2 s: a reader stopped taking samples"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("stuck-tool"), std::string::npos) << r.log;
  const double waited_s = std::chrono::duration<double>(r.line_to_exit).count();
  EXPECT_GE(waited_s, 1.98) << "the launch ended before the writer's 2 s blocking time";
  EXPECT_LT(waited_s, 10.0) << "the launch ended only when the stuck reader went away, not after its 2 s";
}

}  // namespace
}  // namespace quell::test
