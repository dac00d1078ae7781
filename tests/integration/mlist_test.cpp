// MLIST end to end at a short residual window (0.8 s): it meets its targets against the fixed
// shapers and LIST in the same launch, the five-process deployment gives the single process's
// digests, an external reader sees every MLIST shaper in TrialResult, and a learner killed
// mid-launch resumes, from learning.db's stored samples, to exactly the uninterrupted end.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "launch.hpp"
#include "process.hpp"
#include "quell/dds/entities.hpp"
#include "quell/dds/participant.hpp"
#include "quell/dds/qos.hpp"
#include "quell/dds/topics.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

class Mlist : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();

  LaunchResult launch(const std::string& out, std::vector<std::string> args, const std::string& log_name) {
    std::vector<std::string> argv{QUELL_LAUNCH_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    if (std::find(args.begin(), args.end(), "--resume") == args.end()) {
      write_launch_config(dir + "/launch.toml", iso.domain, QUELL_DEPLOY_DIR, 0.8);
      argv.insert(argv.end(), {"--config", dir + "/launch.toml", "--out", out});
    }
    return run_launch(argv, out, dir + "/" + log_name + ".log");
  }
};

std::vector<nlohmann::json> runs_of(const nlohmann::json& summary, const std::string& mode) {
  std::vector<nlohmann::json> out;
  for (const auto& run : summary["runs"]) {
    if (run["mode"] == mode) out.push_back(run);
  }
  return out;
}

double last_impulse_s(const nlohmann::json& run) {
  double t = 0;
  for (const auto& [axis, shaper] : run["shaper"].items()) {
    if (!shaper["T"].empty()) t = std::max(t, shaper["T"].back().get<double>());
  }
  return t;
}

// docs/learning.md's targets, on trajectory 2 at 120 kg (the swing's stop loading the arm, the
// arm's two modes) and trajectory 1 at 60 kg (the arm alone).
TEST_F(Mlist, BeatsTheBestFixedShaperAndListSafelyWithinItsDelay) {
  const std::vector<std::string> fixed{"ist", "tvist", "zv", "zvd", "mzv", "ei", "2hump_ei", "3hump_ei"};
  std::string modes = "none";
  for (const auto& m : fixed) modes += "," + m;
  for (const auto& [trajectory, payload] : {std::pair{"2", "120"}, std::pair{"1", "60"}}) {
    SCOPED_TRACE(std::string("trajectory ") + trajectory + ", " + payload + " kg");
    const std::string out = dir + "/t" + trajectory;
    const auto r = launch(
        out,
        {"--deployment", "single", "--trajectory", trajectory, "--payload", payload, "--mode", modes + ",list,mlist"},
        std::string("t") + trajectory);
    ASSERT_EQ(r.exit_code, 0) << r.log;
    const auto& result = r.summary["result"];
    const auto mlist = runs_of(r.summary, "mlist");
    ASSERT_GE(mlist.size(), 2u);
    ASSERT_LE(mlist.size(), 10u);
    EXPECT_EQ(result["mlist_trials"], mlist.size());
    const double m = mlist.back()["M"], first = mlist.front()["M"];
    EXPECT_EQ(result["M_mlist"], m) << "M_mlist is the final trial's";
    EXPECT_EQ(mlist.front()["mlist"]["step"], "fit");
    EXPECT_EQ(mlist.back()["mlist"]["step"], "best");
    double best_fixed = 1e300;
    std::string best_mode;
    for (const auto& run : r.summary["runs"]) {
      const std::string mode = run["mode"];
      if (std::find(fixed.begin(), fixed.end(), mode) != fixed.end() && run["M"].get<double>() < best_fixed) {
        best_fixed = run["M"];
        best_mode = mode;
      }
    }
    EXPECT_EQ(result["best_fixed"], best_mode);
    EXPECT_EQ(result["M_best_fixed"], best_fixed);
    EXPECT_LE(m, 0.7 * best_fixed) << best_mode << "\n" << r.log;
    EXPECT_LE(m, 0.15 * r.summary["result"]["M_none"].get<double>()) << r.log;
    EXPECT_LE(m, r.summary["result"]["M_list"].get<double>());
    EXPECT_LE(m, first) << "never ends worse than its first trial";
    for (const auto& run : mlist) EXPECT_LE(run["M"].get<double>(), 1.5 * first) << "run " << run["index"];
    // Its delay: at most 3-hump EI's at the lowest identified mode, the same FIR on every moving axis.
    // (3-hump EI is designed per axis at that axis's mode: its longest is the lowest mode's.)
    const double ei3 = last_impulse_s(runs_of(r.summary, "3hump_ei").front());
    EXPECT_GT(ei3, 0.2);
    EXPECT_LE(last_impulse_s(mlist.back()), ei3 + 1e-12);
    EXPECT_NEAR(result["mlist_duration_s"].get<double>(), last_impulse_s(mlist.back()), 1e-15);
    // One FIR on every moving axis (trajectory 1 does not move the swing), non-negative, summing to 1.
    const auto& final_shaper = mlist.back()["shaper"];
    const auto& shared = final_shaper["theta2"];
    EXPECT_EQ(final_shaper["theta1"]["type"], trajectory == std::string("2") ? "mlist" : "none");
    for (const char* axis : {"theta1", "theta2", "theta3"}) {
      if (final_shaper[axis]["type"] != "mlist") continue;
      EXPECT_EQ(final_shaper[axis], shared) << axis;
    }
    EXPECT_EQ(shared["type"], "mlist");
    double sum = 0;
    for (double a : shared["A"]) {
      EXPECT_GE(a, 0);
      sum += a;
    }
    EXPECT_NEAR(sum, 1, 1e-12);
    EXPECT_NE(r.log.find("x the best fixed (" + best_mode + ")"), std::string::npos) << r.log;
    EXPECT_EQ(result["mlist_settling_s"], mlist.back()["settling_s"]);
  }
}

// [mlist] max_delay bounds the FIR's last impulse: ZVD's duration at the lowest identified mode
// (ZVD is designed per axis at that axis's mode: its longest is the lowest mode's), or seconds.
TEST_F(Mlist, TheDelayBudgetIsAStandardShapersDurationOrSeconds) {
  for (const std::string budget : {"zvd", "0.2"}) {
    SCOPED_TRACE("mlist.max_delay=" + budget);
    const std::string out = dir + "/delay-" + budget;
    const auto r = launch(out,
                          {"--deployment", "single", "--trajectory", "1", "--payload", "60", "--mode", "none,zvd,mlist",
                           "--trials", "3", "--set", "mlist.max_delay=" + budget},
                          "delay-" + budget);
    ASSERT_EQ(r.exit_code, 0) << r.log;
    const auto& result = r.summary["result"];
    EXPECT_EQ(r.summary["config"]["mlist_max_delay"], budget);
    const double allowed = budget == "zvd" ? last_impulse_s(runs_of(r.summary, "zvd").front()) : 0.2;
    EXPECT_NEAR(result["mlist_max_delay_s"].get<double>(), allowed, 1e-12);
    for (const auto& run : runs_of(r.summary, "mlist")) EXPECT_LE(last_impulse_s(run), allowed + 1e-12);
    EXPECT_GT(result["mlist_duration_s"].get<double>(), 0.5 * allowed) << "the budget is used";
  }
}

// A budget of one trial is the fit to the baseline, not an unshaped run.
TEST_F(Mlist, OneTrialIsTheFit) {
  const std::string out = dir + "/one";
  const auto r =
      launch(out, {"--deployment", "single", "--trajectory", "2", "--mode", "mlist", "--trials", "1"}, "one");
  ASSERT_EQ(r.exit_code, 0) << r.log;
  const auto mlist = runs_of(r.summary, "mlist");
  ASSERT_EQ(mlist.size(), 1u);
  EXPECT_EQ(mlist[0]["mlist"]["step"], "fit");
  EXPECT_GT(mlist[0]["shaper"]["theta2"]["A"].size(), 5u);
  EXPECT_LT(mlist[0]["M"].get<double>(), 0.5 * r.summary["result"]["M_none"].get<double>());
}

// Five processes give the single process's samples bit for bit; TrialResult carries each MLIST
// trial's FIR; the learner killed after run 3 resumes, its learner replayed from the samples
// learning.db keeps, to the uninterrupted end.
TEST_F(Mlist, FiveProcessesMatchOneAndAKilledLearnerResumesToTheUninterruptedEnd) {
  const std::vector<std::string> flags{"--trajectory", "2", "--payload", "60", "--mode", "mlist", "--trials", "6"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), flags.begin(), flags.end());
    return more;
  };
  const auto reference = launch(dir + "/reference", with({"--deployment", "single"}), "reference");
  ASSERT_EQ(reference.exit_code, 0) << reference.log;
  ASSERT_EQ(runs_of(reference.summary, "mlist").size(), 6u) << reference.log;

  const std::string out = dir + "/interrupted";
  write_launch_config(dir + "/launch.toml", iso.domain, QUELL_DEPLOY_DIR, 0.8);
  std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config",  dir + "/launch.toml", "--out", out,
                                "--deployment",   "processes", "--no-plots"};
  argv.insert(argv.end(), flags.begin(), flags.end());
  dds::Participant participant(iso.domain, "watcher");
  dds::Topic<quell_TrialResult> topic(participant);
  dds::Reader<quell_TrialResult> reader(participant, topic, dds::qos::for_reader(dds::qos::event(64)));
  Child launcher(argv, {}, dir + "/interrupted.log");
  ASSERT_TRUE(launcher.wait_for_log("run   3 mlist", 120s)) << launcher.log();
  const pid_t learner = child_named(launcher.pid(), "quell-learner");
  ASSERT_GT(learner, 0);
  ::kill(learner, SIGKILL);
  const auto code = launcher.wait_for(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1) << launcher.log();

  std::vector<quell_TrialResult> seen;
  reader.take_each([&](const quell_TrialResult& r, const dds_sample_info_t& info) {
    if (info.valid_data) seen.push_back(r);
  });
  ASSERT_GE(seen.size(), 3u) << "runs 0-2 were published before the kill";
  const auto& ref_runs = reference.summary["runs"];
  for (const auto& r : seen) {
    const auto& run = ref_runs[r.run_index];
    EXPECT_EQ(std::string(r.accel_sha256), run["accel_sha256"].get<std::string>()) << "run " << r.run_index;
    if (run["mode"] != "mlist") continue;
    const char* const axes[] = {"theta1", "theta2", "theta3"};
    for (int i = 0; i < 3; ++i) {
      const auto& A = run["shaper"][axes[i]]["A"];
      const auto& T = run["shaper"][axes[i]]["T"];
      EXPECT_EQ(r.axis[i].type, quell_SHAPER_MLIST) << axes[i];
      ASSERT_EQ(r.axis[i].impulse_count, A.size()) << axes[i];
      for (std::size_t k = 0; k < A.size(); ++k) {
        EXPECT_EQ(r.axis[i].amplitude[k], A[k].get<double>());
        EXPECT_EQ(r.axis[i].time_s[k], T[k].get<double>());
      }
    }
    EXPECT_EQ(r.predicted_M, run["mlist"]["predicted_M"].get<double>());
  }

  const auto resumed = launch(out, {"--resume", out, "--deployment", "processes"}, "resumed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.log;
  EXPECT_NE(resumed.log.find("(stored) run   1 mlist"), std::string::npos) << resumed.log;
  const auto& b = resumed.summary["runs"];
  ASSERT_EQ(ref_runs.size(), b.size()) << resumed.log;
  for (std::size_t k = 0; k < ref_runs.size(); ++k) {
    EXPECT_EQ(ref_runs[k]["accel_sha256"], b[k]["accel_sha256"]) << "run " << k;
    EXPECT_EQ(ref_runs[k]["shaper"], b[k]["shaper"]) << "run " << k;
    EXPECT_EQ(ref_runs[k]["mlist"], b[k]["mlist"]) << "run " << k;
  }
  EXPECT_EQ(reference.summary["result"], resumed.summary["result"]);
}

// Runs `sql` on DIR/learning.db.
void alter(const std::string& dir, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/learning.db").c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

// A launch stopped after MLIST's final trial (stored without samples: it teaches the learner
// nothing) resumes through it to the uninterrupted end; a learning trial's row that lost its
// samples is refused before anything runs, and the file is left as it was.
TEST_F(Mlist, TheFinalTrialReplaysWithoutSamplesAndALearningTrialWithoutThemIsRefused) {
  const std::vector<std::string> flags{"--deployment", "single", "--trajectory", "1",        "--payload",
                                       "60",           "--mode", "mlist,zv",     "--trials", "4"};
  const auto reference = launch(dir + "/reference", flags, "reference");
  ASSERT_EQ(reference.exit_code, 0) << reference.log;
  const auto mlist = runs_of(reference.summary, "mlist");
  ASSERT_EQ(mlist.back()["mlist"]["step"], "best");
  const auto final_index = mlist.back()["index"].get<int>();

  // As if stopped after MLIST's final trial: the zv run missing, the launch unfinished.
  for (const char* name : {"/cut", "/stripped"}) {
    std::filesystem::create_directories(dir + name);
    std::filesystem::copy_file(dir + "/reference/learning.db", dir + name + "/learning.db");
    alter(dir + name, "UPDATE launch SET value = 'running' WHERE key = 'state'; DELETE FROM runs WHERE mode = 'zv'");
  }
  alter(dir + "/stripped", "UPDATE runs SET samples = NULL WHERE idx = 2");

  const auto resumed = launch(dir + "/cut", {"--resume", dir + "/cut"}, "resumed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.log;
  EXPECT_NE(resumed.log.find("(stored) run   " + std::to_string(final_index) + " mlist"), std::string::npos)
      << resumed.log;
  const auto& a = reference.summary["runs"];
  const auto& b = resumed.summary["runs"];
  ASSERT_EQ(a.size(), b.size()) << resumed.log;
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << "run " << k;

  const std::string before = bytes_of(dir + "/stripped/learning.db");
  const auto refused = launch(dir + "/stripped", {"--resume", dir + "/stripped"}, "refused");
  EXPECT_EQ(refused.exit_code, 2) << refused.log;
  EXPECT_NE(refused.log.find("MLIST run 2 has no samples"), std::string::npos) << refused.log;
  EXPECT_EQ(bytes_of(dir + "/stripped/learning.db"), before);
}

}  // namespace
}  // namespace quell::test
