// LIST end to end: the learning loop meets its targets on trajectory 1 (short residual window),
// learning.db holds every run, a learner killed mid-launch resumes to exactly the uninterrupted
// end, and a learning.db that is corrupt, foreign, unfinished or of another configuration is
// refused with exit code 2 and left untouched.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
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

class List : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();

  std::string config(double window_s = 0.8) {
    const std::string path = dir + "/launch.toml";
    write_launch_config(path, iso.domain, QUELL_DEPLOY_DIR, window_s);
    return path;
  }

  LaunchResult launch(const std::string& out, std::vector<std::string> args, const std::string& log_name) {
    std::vector<std::string> argv{QUELL_LAUNCH_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    if (std::find(args.begin(), args.end(), "--resume") == args.end())
      argv.insert(argv.end(), {"--config", config(), "--out", out});
    return run_launch(argv, out, dir + "/" + log_name + ".log");
  }

  static int stored_runs(const std::string& out) {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2((out + "/learning.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    int n = -1;
    if (sqlite3_prepare_v2(db, "SELECT count(*) FROM runs", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      n = sqlite3_column_int(st, 0);
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return n;
  }
};

TEST_F(List, LearnsToTheTargetsOnTrajectoryOne) {
  const std::string out = dir + "/all";
  const auto r = launch(out, {"--deployment", "single", "--payload", "120", "--mode", "all"}, "all");
  ASSERT_EQ(r.exit_code, 0) << r.log;
  const auto& result = r.summary["result"];
  std::vector<nlohmann::json> list;
  for (const auto& run : r.summary["runs"]) {
    if (run["mode"] == "list") list.push_back(run);
  }
  ASSERT_GE(list.size(), 2u);
  EXPECT_EQ(result["list_trials"], list.size());
  EXPECT_LE(list.size(), 10u);
  EXPECT_EQ(result["M_list"], list.back()["M"]) << "M_list is the last trial's, measured on the best parameters";
  const double m_list = result["M_list"], m_none = result["M_none"], m_tvist = result["M_tvist"];
  EXPECT_LT(m_list, list.front()["M"].get<double>()) << "LIST ends better than its first trial";
  EXPECT_LE(m_list, 1.1 * m_tvist);
  EXPECT_LE(m_list, 0.2 * m_none);
  for (int i : {1, 2}) {
    EXPECT_EQ(list.front()["rule"][i], "initial");
    EXPECT_EQ(list.back()["rule"][i], "best");
    const double a1 = list.back()["shaper"][i == 1 ? "theta2" : "theta3"]["A"][0];
    EXPECT_GE(a1, 0.5);
    EXPECT_LE(a1, 1.0);
  }
  EXPECT_EQ(list.front()["rule"][0], "none") << "trajectory 1 does not move the swing axis";
  EXPECT_EQ(stored_runs(out), static_cast<int>(r.summary["runs"].size()));
  std::cout << r.log;
}

// Kill the learner after trial 3, resume: the same runs, digests and final parameters as a
// launch never interrupted (run in one process: digests do not depend on the placement).
TEST_F(List, AKilledLearnerResumesToTheUninterruptedEnd) {
  // Trajectory 2 at 60 kg: the arm's upper mode rings, so run 2 tries θ3 on its own shaper and
  // the resumed launch must replay that decision from learning.db.
  const std::vector<std::string> flags{"--trajectory", "2", "--payload", "60", "--mode", "list", "--trials", "6"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), flags.begin(), flags.end());
    return more;
  };
  const auto reference = launch(dir + "/reference", with({"--deployment", "single"}), "reference");
  ASSERT_EQ(reference.exit_code, 0) << reference.log;
  {
    const auto& split = reference.summary["runs"][2];  // the trial after Step 1
    ASSERT_EQ(split["mode"], "list");
    EXPECT_EQ(split["rule"][2], "initial") << "θ3 starts again, at the arm's upper mode";
    const double t2_elbow = split["shaper"]["theta3"]["T"][1], t2_shoulder = split["shaper"]["theta2"]["T"][1];
    EXPECT_LT(t2_elbow, 0.8 * t2_shoulder) << reference.log;
    const auto& later = reference.summary["runs"][3];
    EXPECT_NE(later["shaper"]["theta2"], later["shaper"]["theta3"]) << "θ2 and θ3 learn apart";
  }

  const std::string out = dir + "/interrupted";
  std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config(), "--out", out, "--deployment", "processes"};
  argv.insert(argv.end(), flags.begin(), flags.end());
  Child launcher(argv, {}, dir + "/interrupted.log");
  ASSERT_TRUE(launcher.wait_for_log("run   3 list", 120s)) << launcher.log();
  const pid_t learner = child_named(launcher.pid(), "quell-learner");
  ASSERT_GT(learner, 0);
  ::kill(learner, SIGKILL);
  const auto code = launcher.wait_for(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1) << launcher.log();
  EXPECT_NE(launcher.log().find("learner was killed by SIGKILL"), std::string::npos) << launcher.log();
  const int stored = stored_runs(out);
  EXPECT_GE(stored, 4) << "runs 0-3 were complete when the learner died";

  // A fresh launch into the folder of an unfinished one, and a resume under another
  // configuration, are refused; the database is left as it was.
  const std::string db_before = bytes_of(out + "/learning.db");
  const auto fresh = launch(out, with({"--deployment", "single"}), "fresh");
  EXPECT_EQ(fresh.exit_code, 2) << fresh.log;
  EXPECT_NE(fresh.log.find("unfinished launch"), std::string::npos) << fresh.log;
  config(0.9);
  const auto changed = launch(out, {"--resume", out, "--deployment", "single"}, "changed");
  EXPECT_EQ(changed.exit_code, 2) << changed.log;
  EXPECT_NE(changed.log.find("from another configuration (stored 'residual_window_s = 0.80000000000000004'"),
            std::string::npos)
      << changed.log;
  EXPECT_EQ(bytes_of(out + "/learning.db"), db_before);
  config(0.8);

  const auto resumed = launch(out, {"--resume", out, "--deployment", "processes"}, "resumed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.log;
  EXPECT_NE(resumed.log.find("(stored) run   1 list"), std::string::npos) << resumed.log;
  const auto& a = reference.summary["runs"];
  const auto& b = resumed.summary["runs"];
  ASSERT_EQ(a.size(), b.size()) << resumed.log;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k]["accel_sha256"], b[k]["accel_sha256"]) << "run " << k;
    EXPECT_EQ(a[k]["shaper"], b[k]["shaper"]) << "run " << k;
    EXPECT_EQ(a[k]["rule"], b[k]["rule"]) << "run " << k;
  }
  EXPECT_EQ(reference.summary["result"], resumed.summary["result"]);
  EXPECT_EQ(stored_runs(out), static_cast<int>(a.size()));
  const auto again = launch(out, {"--resume", out}, "again");
  EXPECT_EQ(again.exit_code, 2) << "a finished launch cannot be resumed";
}

// An external tool's view: TrialResult of every run while the launch goes on, with LIST's
// parameters and rules; an axis fixed to IST stays IST through LIST.
TEST_F(List, TrialResultReachesAnExternalReaderAndFixedAxesStayIst) {
  const std::string out = dir + "/watched";
  write_launch_config(dir + "/fixed.toml", iso.domain, QUELL_DEPLOY_DIR, 0.8, "[list]\nfixed_ist_axes = [1]\n");
  Child launcher({QUELL_LAUNCH_BIN, "--config", dir + "/fixed.toml", "--out", out, "--trajectory", "2", "--mode",
                  "none,zv,list", "--trials", "3", "--deployment", "processes"},
                 {}, dir + "/watched.log");
  dds::Participant participant(iso.domain, "watcher");
  dds::Topic<quell_TrialResult> topic(participant);
  dds::Reader<quell_TrialResult> reader(participant, topic, dds::qos::for_reader(dds::qos::event(64)));
  std::vector<quell_TrialResult> seen;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (seen.size() < 5 && std::chrono::steady_clock::now() < deadline) {
    reader.take_each([&](const quell_TrialResult& r, const dds_sample_info_t& info) {
      if (info.valid_data) seen.push_back(r);
    });
    std::this_thread::sleep_for(20ms);
  }
  const auto code = launcher.wait_for(120s);
  ASSERT_EQ(code, 0) << launcher.log();
  ASSERT_EQ(seen.size(), 5u) << launcher.log();
  const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const auto& run = summary["runs"][k];
    EXPECT_EQ(seen[k].run_index, k);
    EXPECT_EQ(std::string(seen[k].mode), run["mode"].get<std::string>());
    EXPECT_EQ(std::string(seen[k].accel_sha256), run["accel_sha256"].get<std::string>());
    EXPECT_EQ(seen[k].M, run["M"].get<double>());
  }
  EXPECT_EQ(seen[2].axis[1].type, quell_SHAPER_LIST);
  EXPECT_EQ(seen[2].axis[1].rule, quell_RULE_INITIAL);
  EXPECT_EQ(seen[4].axis[2].rule, quell_RULE_BEST);
  for (std::size_t k = 2; k < 5; ++k) {
    EXPECT_EQ(seen[k].axis[0].type, quell_SHAPER_IST) << "the swing axis was fixed to IST";
    EXPECT_EQ(summary["runs"][k]["shaper"]["theta1"]["type"], "ist");
  }
}

TEST_F(List, ACorruptOrForeignLearningDbIsRefusedAndLeftUntouched) {
  const std::string corrupt = dir + "/corrupt", foreign = dir + "/foreign";
  std::filesystem::create_directories(corrupt);
  std::filesystem::create_directories(foreign);
  std::ofstream(corrupt + "/learning.db", std::ios::binary) << std::string(4096, '\x5a') << "not sqlite";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((foreign + "/learning.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE photos (id INTEGER, name TEXT); INSERT INTO photos VALUES (1, 'cat');",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  // A Quell database (application_id "QUEL") of an older schema (version 1: runs without M_arm).
  const std::string older = dir + "/older";
  std::filesystem::create_directories(older);
  ASSERT_EQ(sqlite3_open((older + "/learning.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA application_id=1364542796; PRAGMA user_version=1;", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  for (const auto& [folder, message] :
       {std::pair{corrupt, "not a database, or corrupt"}, std::pair{foreign, "not a Quell learning database"},
        std::pair{older, "schema version 1, this Quell reads version 3"}}) {
    const std::string before = bytes_of(folder + "/learning.db");
    for (const auto& args :
         std::vector<std::vector<std::string>>{{"--deployment", "single", "--mode", "none"}, {"--resume", folder}}) {
      const auto r = launch(folder, args, "refused");
      EXPECT_EQ(r.exit_code, 2) << r.log;
      EXPECT_NE(r.log.find(message), std::string::npos) << r.log;
      EXPECT_NE(r.log.find("learning.db"), std::string::npos) << r.log;
      EXPECT_EQ(bytes_of(folder + "/learning.db"), before);
      EXPECT_FALSE(std::filesystem::exists(folder + "/summary.json"));
    }
  }
}

// A folder a launch is writing into is refused to a second launch, which changes nothing.
// A finished launch of an older Quell (schema version 1) is replaced by a new launch given
// --overwrite (without it, refused); it cannot
// be resumed, and an unfinished one of that version is refused and left untouched.
TEST_F(List, AnOlderFinishedLaunchIsReplacedAndAnOlderUnfinishedOneRefused) {
  auto older = [&](const std::string& folder, const char* state) {
    std::filesystem::create_directories(folder);
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((folder + "/learning.db").c_str(), &db), SQLITE_OK);
    const std::string sql = std::string("PRAGMA application_id=1364542796; PRAGMA user_version=1;") +
                            "CREATE TABLE launch (key TEXT PRIMARY KEY, value TEXT NOT NULL);" +
                            "INSERT INTO launch VALUES ('fingerprint', 'f'), ('state', '" + state + "');";
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  };
  const std::string unfinished = dir + "/unfinished", finished = dir + "/finished";
  older(unfinished, "running");
  older(finished, "finished");
  const std::string before = bytes_of(unfinished + "/learning.db");
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--deployment", "single", "--mode", "none"}, {"--resume", unfinished}}) {
    const auto r = launch(unfinished, args, "unfinished");
    EXPECT_EQ(r.exit_code, 2) << r.log;
    EXPECT_NE(r.log.find("schema version 1, this Quell reads version 3"), std::string::npos) << r.log;
    EXPECT_NE(r.log.find("unfinished"), std::string::npos) << r.log;
    EXPECT_EQ(bytes_of(unfinished + "/learning.db"), before);
  }
  const auto resumed = launch(finished, {"--resume", finished}, "resume-finished");
  EXPECT_EQ(resumed.exit_code, 2) << resumed.log;
  EXPECT_NE(resumed.log.find("finished already"), std::string::npos) << resumed.log;
  const std::string stored = bytes_of(finished + "/learning.db");
  const auto refused = launch(finished, {"--deployment", "single", "--mode", "none"}, "refused");
  EXPECT_EQ(refused.exit_code, 2) << refused.log;
  EXPECT_NE(refused.log.find(finished + " holds a finished launch (0 runs): choose another --out, or replace it with "
                                        "--overwrite"),
            std::string::npos)
      << refused.log;
  EXPECT_EQ(bytes_of(finished + "/learning.db"), stored) << "refused, and nothing changed";
  const auto fresh = launch(finished, {"--deployment", "single", "--mode", "none", "--overwrite"}, "replace");
  ASSERT_EQ(fresh.exit_code, 0) << fresh.log;
  EXPECT_NE(fresh.log.find("quell-launch: --overwrite: replacing the finished launch in " + finished),
            std::string::npos)
      << fresh.log;
  EXPECT_EQ(fresh.summary["runs"].size(), 1u);
  EXPECT_EQ(stored_runs(finished), 1);
}

TEST_F(List, AFolderInUseByAnotherLaunchIsRefused) {
  const std::string out = dir + "/busy";
  std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config(),    "--out",    out, "--deployment",
                                "processes",      "--mode",   "none,list", "--trials", "4"};
  Child first(argv, {}, dir + "/first.log");
  ASSERT_TRUE(first.wait_for_log("quell: trajectory", 60s)) << first.log();
  const auto second = launch(out, {"--deployment", "single", "--mode", "none"}, "second");
  const auto resumed = launch(out, {"--resume", out}, "resumed");
  EXPECT_EQ(first.wait_for(300s), 0) << first.log();
  for (const auto* r : {&second, &resumed}) {
    EXPECT_EQ(r->exit_code, 2) << r->log;
    EXPECT_NE(r->log.find(out + " is in use (pid " + std::to_string(first.pid()) + ", quell-launch)"),
              std::string::npos)
        << r->log;
  }
  const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  EXPECT_EQ(stored_runs(out), static_cast<int>(summary["runs"].size())) << "each run of the first launch, once";
}

// learning.db held by another program (here an exclusive SQLite lock): a clear error, untouched.
TEST_F(List, ALockedLearningDbIsRefusedAndLeftUntouched) {
  const std::string out = dir + "/locked";
  ASSERT_EQ(launch(out, {"--deployment", "single", "--mode", "none"}, "first").exit_code, 0);
  const std::string before = bytes_of(out + "/learning.db");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((out + "/learning.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA locking_mode = EXCLUSIVE; BEGIN EXCLUSIVE; SELECT count(*) FROM runs;", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  const auto r = launch(out, {"--deployment", "single", "--mode", "none"}, "refused");
  sqlite3_exec(db, "COMMIT;", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_NE(r.log.find("learning.db: cannot read: locked by another process"), std::string::npos) << r.log;
  EXPECT_EQ(bytes_of(out + "/learning.db"), before);
}

}  // namespace
}  // namespace quell::test
