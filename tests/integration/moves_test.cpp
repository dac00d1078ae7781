// Moves no design looked at, end to end: seeded random moves (quell/motion/random_move.hpp) run
// with every mode in five processes and in one give the same digest for every trial, even
// where MLIST proposes a FIR whose first tap carries nothing (the topic's validation once
// refused it in five processes while one process ran it); and a mode's runs are its own,
// whichever other modes the launch runs (their noise is drawn from the seed, the mode and the
// run's number within it).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "launch.hpp"
#include "process.hpp"
#include "quell/motion/random_move.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

constexpr const char* kEveryMode = "none,ist,tvist,zv,zvd,mzv,ei,2hump_ei,3hump_ei,list,mlist";

class Moves : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();
  int launches_ = 0;

  // A launch with the default residual window (1.5 s: the benchmark's), its own domain.
  LaunchResult launch(std::vector<std::string> args) {
    const std::string out = dir + "/out-" + std::to_string(++launches_);
    write_launch_config(dir + "/launch.toml", iso.domain, QUELL_DEPLOY_DIR, 1.5);
    std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", dir + "/launch.toml", "--out", out};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_launch(argv, out, out + ".log", 600s);
  }

  // The launch arguments of random move `seed`: its trajectory file, payload and noise seed.
  std::vector<std::string> move_args(uint64_t seed) {
    const motion::RandomMove move = motion::random_move(seed);
    const std::string file = dir + "/random-" + std::to_string(seed) + ".toml";
    std::ofstream(file) << motion::trajectory_file_text(move.spec);
    return {
        "--trajectory", file, "--payload", std::to_string(move.payload_kg), "--seed", std::to_string(move.noise_seed)};
  }

  using Runs = std::vector<std::tuple<int, std::string, std::string>>;  // index, mode, accel_sha256
  static Runs runs(const nlohmann::json& summary, const std::string& only_mode = "") {
    Runs out;
    for (const auto& r : summary["runs"]) {
      if (only_mode.empty() || r["mode"] == only_mode) out.emplace_back(r["index"], r["mode"], r["accel_sha256"]);
    }
    return out;
  }
  static std::vector<std::string> digests_of(const nlohmann::json& summary, const std::string& mode) {
    std::vector<std::string> out;
    for (const auto& [index, m, digest] : runs(summary, mode)) out.push_back(digest);
    return out;
  }
};

// Move 10: the swing axis alone at an extended pose, where MLIST's first step (its third trial,
// after the standard one) leaves tap 0 empty (a delay ahead of the FIR); move 21: all three axes
// over three segments, whose standard trial gives each axis its own FIR.
TEST_F(Moves, RandomMovesGiveEveryTrialsDigestInFiveProcessesAndOneWithEveryMode) {
#ifdef QUELL_SANITIZED
  const std::vector<uint64_t> seeds{10};  // the sanitizers look at the code, which one move runs through
#else
  const std::vector<uint64_t> seeds{10, 21};
#endif
  for (const uint64_t seed : seeds) {
    std::vector<std::string> args = move_args(seed);
    args.insert(args.end(), {"--mode", kEveryMode, "--trials", "4"});
    std::vector<std::string> single = args, multi = args;
    single.insert(single.end(), {"--deployment", "single"});
    multi.insert(multi.end(), {"--deployment", "processes"});
    const auto one = launch(single);
    const auto five = launch(multi);
    ASSERT_EQ(one.exit_code, 0) << "move " << seed << ":\n" << one.log;
    ASSERT_EQ(five.exit_code, 0) << "move " << seed << ":\n" << five.log;
    EXPECT_EQ(runs(five.summary), runs(one.summary)) << "move " << seed;
    EXPECT_EQ(runs(one.summary).size(), 1u + 8u + 4u + 4u) << "move " << seed;
    if (seed == 10) {
      bool empty_first_tap = false;
      for (const auto& r : one.summary["runs"]) {
        if (r["mode"] != "mlist") continue;
        const auto& swing = r["shaper"]["theta1"];
        ASSERT_EQ(swing["T"][0], 0.0) << "every shaper's first impulse is at 0";
        empty_first_tap = empty_first_tap || swing["A"][0] == 0.0;
      }
      EXPECT_TRUE(empty_first_tap) << "move 10 no longer exercises an MLIST FIR whose first tap is empty";
    }
    if (seed == 21) {
      bool apart = false;
      for (const auto& r : one.summary["runs"]) {
        if (r["mode"] == "mlist" && r["mlist"]["step"] == "standard")
          apart = r["shaper"]["theta1"] != r["shaper"]["theta2"] && r["shaper"]["theta2"] != r["shaper"]["theta3"];
      }
      EXPECT_TRUE(apart) << "move 21 no longer exercises a standard trial whose axes' FIRs differ";
    }
  }
}

// The issue's own case: MLIST on trajectory 1 at 120 kg, seed 1, once gave three results for
// three sets of modes. LIST and a fixed shaper are held to the same.
TEST_F(Moves, AModesRunsAreItsOwnWhicheverOtherModesRun) {
  const std::vector<std::string> common{"--deployment", "single", "--trajectory", "1", "--payload", "120",
                                        "--seed",       "1",      "--trials",     "4"};
  auto with = [&](const char* modes) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--mode", modes});
    const auto r = launch(args);
    EXPECT_EQ(r.exit_code, 0) << modes << ":\n" << r.log;
    return r.summary;
  };
  const auto alone = with("none,mlist");
  const auto list_alone = with("none,list");
  const auto fixed_alone = with("none,3hump_ei");
  const auto every = with(kEveryMode);
  ASSERT_FALSE(alone.is_null() || list_alone.is_null() || fixed_alone.is_null() || every.is_null());
  EXPECT_EQ(digests_of(fixed_alone, "3hump_ei"), digests_of(every, "3hump_ei"));
  EXPECT_EQ(digests_of(alone, "mlist"), digests_of(every, "mlist"));
  EXPECT_EQ(digests_of(list_alone, "list"), digests_of(every, "list"));
  EXPECT_EQ(alone["result"]["M_mlist"], every["result"]["M_mlist"]);
  EXPECT_EQ(digests_of(alone, "none"), digests_of(every, "none")) << "the baseline's noise is the seed's alone";
  EXPECT_EQ(digests_of(alone, "mlist").size(), 4u);
  // Each run its own noise: no two runs of a mode, or of two modes, draw the same.
  const Runs all = runs(every);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j)
      EXPECT_NE(std::get<2>(all[i]), std::get<2>(all[j])) << i << " " << j;
  }
}

}  // namespace
}  // namespace quell::test
