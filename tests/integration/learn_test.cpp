// quell-learn end to end: a simulated launch's CSVs, fed one at a time, give that launch's
// shapers exactly (LIST and MLIST), and a bad recording or request is refused by name, leaving
// the state as it was.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "process.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

class Learn : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();

  std::string config() {
    const std::string path = dir + "/launch.toml";
    write_launch_config(path, iso.domain, QUELL_DEPLOY_DIR, 0.8);
    return path;
  }

  struct Answer {
    int code;
    nlohmann::json json;
    std::string log;
  };
  Answer learn(const std::vector<std::string>& args, const std::string& name) {
    std::vector<std::string> argv{QUELL_LEARN_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    Child child(argv, {}, dir + "/" + name + ".log");
    Answer a{child.wait_for(120s).value_or(-1), nullptr, child.log()};
    if (a.code == 0) a.json = nlohmann::json::parse(a.log.substr(0, a.log.rfind('}') + 1));
    return a;
  }

  nlohmann::json launch(const std::string& out, const std::vector<std::string>& args) {
    std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config(),    "--out", out,
                                  "--deployment",   "single",   "--no-plots"};
    argv.insert(argv.end(), args.begin(), args.end());
    Child child(argv, {}, out + ".log");
    EXPECT_EQ(child.wait_for(300s).value_or(-1), 0) << child.log();
    return nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  }
};

std::string csv_of(const std::string& out, const nlohmann::json& run) {
  char name[64];
  std::snprintf(name, sizeof name, "/runs/%03d-%s.csv", run["index"].get<int>(),
                run["mode"].get<std::string>().c_str());
  return out + name;
}

TEST_F(Learn, ALaunchsRecordingsFedOneAtATimeGiveItsShapersExactly) {
  const std::string out = dir + "/launch";
  const auto summary =
      launch(out, {"--trajectory", "2", "--payload", "80", "--mode", "none,list,mlist", "--set", "run.trials=5"});
  for (const std::string mode : {"list", "mlist"}) {
    std::vector<nlohmann::json> runs{summary["runs"][0]};
    for (const auto& r : summary["runs"]) {
      if (r["mode"] == mode) runs.push_back(r);
    }
    const std::string state = dir + "/state-" + mode;
    std::string applied;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      std::vector<std::string> args{"--state", state, "--recording", csv_of(out, runs[k])};
      // The launch's own budget, from its flags (--set run.trials), not a --trials of quell-learn's.
      if (k == 0) {
        args.insert(args.end(), {"--config", config(), "--trajectory", "2", "--payload", "80", "--set", "run.trials=5",
                                 "--mode", mode});
      }
      if (!applied.empty()) args.insert(args.end(), {"--applied", applied});
      const auto a = learn(args, mode + std::to_string(k));
      ASSERT_EQ(a.code, 0) << a.log;
      EXPECT_EQ(a.json["last"]["M"], runs[k]["M"]) << mode << " recording " << k;
      // In words on stderr: the recording taken, and what to do next (or that it is done).
      EXPECT_NE(a.log.find("quell-learn: recording " + std::to_string(k) + " ("), std::string::npos) << a.log;
      if (k + 1 == runs.size()) {
        EXPECT_NE(a.log.find("quell-learn: finished after " + std::to_string(k + 1) +
                             " recordings: the final shaper is "
                             "in " +
                             state + "/shaper.toml"),
                  std::string::npos)
            << a.log;
        EXPECT_TRUE(a.json["finished"]) << a.log;
        for (const char* axis : {"theta1", "theta2", "theta3"}) {
          EXPECT_EQ(a.json["final"][axis]["A"], runs[k]["shaper"][axis]["A"]) << mode << " final " << axis;
          EXPECT_EQ(a.json["final"][axis]["T"], runs[k]["shaper"][axis]["T"]) << mode << " final " << axis;
        }
        break;
      }
      ASSERT_FALSE(a.json["finished"]) << mode << " finished early at " << k << ": " << a.log;
      EXPECT_NE(a.log.find("quell-learn: next (recording " + std::to_string(k + 1) + ", at most "), std::string::npos)
          << a.log;
      EXPECT_NE(a.log.find("  quell-learn --state " + state + " --recording NEW.csv --applied " + state +
                           "/next-shaper.toml"),
                std::string::npos)
          << a.log;
      for (const char* axis : {"theta1", "theta2", "theta3"}) {
        EXPECT_EQ(a.json["next"][axis]["A"], runs[k + 1]["shaper"][axis]["A"]) << mode << " trial " << k + 1 << axis;
        EXPECT_EQ(a.json["next"][axis]["T"], runs[k + 1]["shaper"][axis]["T"]) << mode << " trial " << k + 1 << axis;
      }
      if (mode == "list" && k > 0) {
        EXPECT_TRUE(a.json["last"]["rule"].is_array()) << a.log;
      }
      if (mode == "mlist" && k > 0) {
        EXPECT_TRUE(a.json["last"]["mlist_step"].is_string()) << a.log;
      }
      applied = a.json["file"];
    }
  }
}

// A warm start (--mlist-start, a launch's shaper.toml): MLIST's first trial runs that FIR (the
// same grid: the same trajectory and payload), five processes give the single process's digests,
// and quell-learn, given the same start with the first recording, answers the launch's shapers.
TEST_F(Learn, AWarmStartRunsItsShaperFirstInEveryDeploymentAndInQuellLearn) {
  const std::string first = dir + "/first", warm = dir + "/warm", five = dir + "/five";
  launch(first, {"--trajectory", "1", "--payload", "60", "--mode", "none,mlist", "--trials", "3"});
  const std::string start = first + "/shaper.toml";
  const std::vector<std::string> args{"--trajectory", "1", "--payload",     "60", "--mode", "none,mlist",
                                      "--trials",     "4", "--mlist-start", start};
  const auto summary = launch(warm, args);
  std::vector<nlohmann::json> runs{summary["runs"][0]};
  for (const auto& r : summary["runs"]) {
    if (r["mode"] == "mlist") runs.push_back(r);
  }
  ASSERT_GE(runs.size(), 3U);
  EXPECT_EQ(runs[1]["mlist"]["step"], "start");
  for (const auto& r : runs) {
    if (r["mode"] == "mlist") {
      EXPECT_NE(r["mlist"]["step"], "standard") << "no standard trial after a warm start";
    }
  }
  const auto stored = nlohmann::json::parse(std::ifstream(first + "/summary.json"));
  const auto& learned = stored["result"]["shapers"]["mlist"]["shaper"]["theta2"];
  const auto& ran = runs[1]["shaper"]["theta2"];
  ASSERT_EQ(ran["A"].size(), learned["A"].size());
  for (std::size_t k = 0; k < ran["A"].size(); ++k) {
    EXPECT_NEAR(ran["A"][k].get<double>(), learned["A"][k].get<double>(), 1e-12) << k;
    EXPECT_NEAR(ran["T"][k].get<double>(), learned["T"][k].get<double>(), 1e-12) << k;
  }
  {
    std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config",  config(),    "--out", five,
                                  "--deployment",   "processes", "--no-plots"};
    argv.insert(argv.end(), args.begin(), args.end());
    Child child(argv, {}, five + ".log");
    ASSERT_EQ(child.wait_for(300s).value_or(-1), 0) << child.log();
    const auto processes = nlohmann::json::parse(std::ifstream(five + "/summary.json"));
    ASSERT_EQ(processes["runs"].size(), summary["runs"].size());
    for (std::size_t k = 0; k < summary["runs"].size(); ++k)
      EXPECT_EQ(processes["runs"][k]["accel_sha256"], summary["runs"][k]["accel_sha256"]) << "run " << k;
  }
  const std::string state = dir + "/state-warm";
  std::string applied;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::vector<std::string> a{"--state", state, "--recording", csv_of(warm, runs[k])};
    if (k == 0)
      a.insert(a.end(),
               {"--config", config(), "--trajectory", "1", "--payload", "60", "--trials", "4", "--mlist-start", start});
    if (k == 1) a.insert(a.end(), {"--mlist-start", start});  // the state's own start, given again: accepted
    if (!applied.empty()) a.insert(a.end(), {"--applied", applied});
    const auto answer = learn(a, "warm" + std::to_string(k));
    ASSERT_EQ(answer.code, 0) << answer.log;
    const auto& expect = k + 1 == runs.size() ? runs[k]["shaper"] : runs[k + 1]["shaper"];
    const auto& got = k + 1 == runs.size() ? answer.json["final"] : answer.json["next"];
    EXPECT_EQ(got["theta2"]["A"], expect["theta2"]["A"]) << "recording " << k;
    EXPECT_EQ(got["theta2"]["T"], expect["theta2"]["T"]) << "recording " << k;
    if (k + 1 == runs.size()) break;
    applied = answer.json["file"];
  }
  // A later recording may not change the state's start: refused by name, the state untouched.
  const std::string other = dir + "/other.toml";
  std::ofstream(other) << "[theta1]\namplitude = [1]\ntime_s = [0]\n[theta2]\namplitude = [0.5, 0.5]\ntime_s = [0, "
                          "0.1]\n[theta3]\namplitude = [0.5, 0.5]\ntime_s = [0, 0.1]\n";
  const auto read_db = [&] {
    std::ifstream in(state + "/learning.db", std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string before = read_db();
  const auto changed = learn({"--state", state, "--recording", csv_of(warm, runs[1]), "--mlist-start", other}, "other");
  EXPECT_EQ(changed.code, 2) << changed.log;
  EXPECT_NE(changed.log.find("--mlist-start " + other + ": " + state + " was made with another warm start"),
            std::string::npos)
      << changed.log;
  EXPECT_EQ(read_db(), before);
}

// A warm-started launch stopped by Ctrl-C (five processes) resumes, its learner replayed from
// the same start, to the uninterrupted launch's end bit for bit.
TEST_F(Learn, AWarmStartedLaunchResumesToTheUninterruptedEnd) {
  const std::string first = dir + "/first", whole = dir + "/whole", out = dir + "/interrupted";
  launch(first, {"--trajectory", "1", "--payload", "60", "--mode", "none,mlist", "--trials", "3"});
  const std::vector<std::string> args{
      "--trajectory",        "1", "--payload", "20", "--mode", "mlist", "--trials", "6", "--mlist-start",
      first + "/shaper.toml"};
  const auto reference = launch(whole, args);
  std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config",  config(),    "--out", out,
                                "--deployment",   "processes", "--no-plots"};
  argv.insert(argv.end(), args.begin(), args.end());
  {
    Child launcher(argv, {}, out + ".log");
    ASSERT_TRUE(launcher.wait_for_log("run   2 mlist", 120s)) << launcher.log();
    ::kill(launcher.pid(), SIGINT);
    const auto code = launcher.wait_for(30s);
    ASSERT_TRUE(code.has_value());
    if (*code == 0) GTEST_SKIP() << "the launch ended before the signal: nothing to resume";
    ASSERT_EQ(*code, 130) << launcher.log();
  }
  Child resumed({QUELL_LAUNCH_BIN, "--resume", out, "--deployment", "single", "--no-plots"}, {}, out + "-resumed.log");
  ASSERT_EQ(resumed.wait_for(300s).value_or(-1), 0) << resumed.log();
  const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  ASSERT_EQ(summary["runs"].size(), reference["runs"].size());
  for (std::size_t k = 0; k < summary["runs"].size(); ++k) {
    EXPECT_EQ(summary["runs"][k]["accel_sha256"], reference["runs"][k]["accel_sha256"]) << "run " << k;
    EXPECT_EQ(summary["runs"][k]["mlist"], reference["runs"][k]["mlist"]) << "run " << k;
  }
  EXPECT_EQ(summary["runs"][1]["mlist"]["step"], "start");
}

// Each bad input: exit 2, a message naming it, and learning.db byte for byte as it was.
TEST_F(Learn, ABadRecordingIsRefusedByNameAndTheStateIsUntouched) {
  const std::string out = dir + "/launch";
  const auto summary = launch(out, {"--trajectory", "1", "--payload", "60", "--mode", "none,mlist", "--trials", "3"});
  const std::string state = dir + "/state";
  const std::string base_csv = csv_of(out, summary["runs"][0]);
  const auto first =
      learn({"--state", state, "--recording", base_csv, "--config", config(), "--trajectory", "1", "--payload", "60"},
            "first");
  ASSERT_EQ(first.code, 0) << first.log;
  const std::string proposed = first.json["file"];
  const std::string db = state + "/learning.db";
  {  // The same recording as a spreadsheet writes it: a byte order mark, ", ", CRLF, a blank end.
    std::ifstream plain(base_csv);
    std::ofstream styled(dir + "/styled.csv", std::ios::binary);
    styled << "\xEF\xBB\xBFt, ax, ay, az\r\n";
    std::string line;
    for (std::getline(plain, line); std::getline(plain, line);) {
      for (std::size_t at = line.find(','); at != std::string::npos; at = line.find(',', at + 2))
        line.insert(at + 1, " ");
      styled << line << "\r\n";
    }
    styled << "\r\n";
  }
  const auto styled = learn({"--state", dir + "/styled-state", "--recording", dir + "/styled.csv", "--config", config(),
                             "--trajectory", "1", "--payload", "60"},
                            "styled");
  ASSERT_EQ(styled.code, 0) << styled.log;
  EXPECT_EQ(styled.json["next"], first.json["next"]);
  const std::string before = bytes_of(db);

  // Bad recordings, made from the trial's real one.
  std::ifstream in(csv_of(out, summary["runs"][1]));
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  auto write = [&](const std::string& name, const std::vector<std::string>& lines) {
    const std::string path = dir + "/" + name + ".csv";
    std::ofstream f(path);
    for (const auto& l : lines) f << l << "\n";
    return path;
  };
  std::vector<std::string> header = rows, shortened(rows.begin(), rows.begin() + 50), nan = rows, slow{rows[0]},
                           gap = rows, clipped = rows;
  header[0] = "time,x,y,z";
  std::vector<std::string> units = rows;  // az in mm/s² from row 401 on
  units[400] = units[400].substr(0, units[400].rfind(',')) + ",9810";
  nan[700] = "0.699000,nan,0,9.8";
  for (std::size_t k = 1; k < rows.size(); k += 10) {  // every tenth sample: 100 Hz
    slow.push_back(rows[k]);
  }
  gap.erase(gap.begin() + 900);
  std::vector<std::string> half{rows[0]}, cut(rows.begin(), rows.begin() + 1500);
  for (std::size_t k = 1; k < rows.size(); k += 2) half.push_back(rows[k]);  // 500 Hz
  for (std::size_t k = 1200; k < 1230; ++k) {
    std::ostringstream row;
    row << rows[k].substr(0, rows[k].find(',')) << ",200,0,9.8";
    clipped[k] = row.str();
  }
  const std::pair<std::string, std::string> cases[] = {
      {write("header", header), ":1: the header must be t,ax,ay,az"},
      {write("short", shortened), "a recording has 100 at least"},
      {write("nan", nan), ":701: a value that is not finite"},
      {write("slow", slow), "quell-learn needs 200 Hz at least"},
      {write("gap", gap), ":901: t steps by"},
      {write("clipped", clipped), "the sensor is clipped: ax held at 200"},
      {write("units", units), ":401: az = 9810 m/s² is beyond ±2000 m/s²"},
      {dir + "/missing.csv", "cannot read the recording: No such file or directory"},
      {write("half", half), "sampled every 0.002 s, the state every 0.001 s"},
      {write("cut", cut), "1499 samples, the state's recordings have"},
  };
  for (const auto& [path, expected] : cases) {
    const auto a = learn({"--state", state, "--recording", path, "--applied", proposed}, "bad");
    EXPECT_EQ(a.code, 2) << path << "\n" << a.log;
    EXPECT_NE(a.log.find(expected), std::string::npos) << a.log;
    EXPECT_NE(a.log.find("(the state is as it was)"), std::string::npos) << a.log;
    EXPECT_EQ(bytes_of(db), before) << path;
  }
  // The right recording, with another shaper than the one proposed, or none.
  const auto unshaped = learn({"--state", state, "--recording", csv_of(out, summary["runs"][1])}, "unshaped");
  EXPECT_EQ(unshaped.code, 2) << unshaped.log;
  EXPECT_NE(unshaped.log.find("recording 1 is to be made with the shaper of the last answer (next-shaper.toml in "
                              "the state): record the move with it applied, then give that file as --applied FILE"),
            std::string::npos)
      << unshaped.log;
  EXPECT_EQ(bytes_of(db), before);
  const std::string other_file = dir + "/other-shaper.toml";
  std::ofstream(other_file)
      << "[theta1]\namplitude = [1]\ntime_s = [0]\n[theta2]\namplitude = [0.5, 0.5]\ntime_s = [0, 0.1]\n"
         "[theta3]\namplitude = [0.5, 0.5]\ntime_s = [0, 0.1]\n";
  const auto other_shaper =
      learn({"--state", state, "--recording", csv_of(out, summary["runs"][1]), "--applied", other_file}, "other");
  EXPECT_EQ(other_shaper.code, 2) << other_shaper.log;
  EXPECT_NE(other_shaper.log.find("'s shaper is not the one proposed for recording 1 (next-shaper.toml in the state): "
                                  "apply that file as it is, record the move again"),
            std::string::npos)
      << other_shaper.log;
  EXPECT_EQ(bytes_of(db), before);
  // And then it is taken.
  const auto taken =
      learn({"--state", state, "--recording", csv_of(out, summary["runs"][1]), "--applied", proposed}, "taken");
  ASSERT_EQ(taken.code, 0) << taken.log;
  EXPECT_NE(bytes_of(db), before);
  EXPECT_EQ(taken.json["recordings"], 2);
  // The answer again (one lost): the same answer, nothing stored.
  const std::string after = bytes_of(db);
  const auto again = learn({"--state", state, "--again"}, "again");
  ASSERT_EQ(again.code, 0) << again.log;
  EXPECT_EQ(again.json["next"], taken.json["next"]);
  EXPECT_EQ(again.json["recordings"], 2);
  EXPECT_EQ(bytes_of(db), after);

  // A configuration flag repeated as the state holds it is taken; with another value, or one
  // --again would ignore, it is refused.
  const auto next_csv = csv_of(out, summary["runs"][2]);
  const std::string next_shaper = taken.json["file"];
  const auto other =
      learn({"--state", state, "--recording", next_csv, "--applied", next_shaper, "--payload", "70"}, "other-payload");
  EXPECT_EQ(other.code, 2) << other.log;
  EXPECT_NE(other.log.find("--payload 70: " + state + " was made with --payload 60"), std::string::npos) << other.log;
  const auto unset =
      learn({"--state", state, "--recording", next_csv, "--applied", next_shaper, "--set", "run.seed=2"}, "other-set");
  EXPECT_EQ(unset.code, 2) << unset.log;
  EXPECT_NE(unset.log.find("--set run.seed=2: " + state + " was made with no --set (the launch file's)"),
            std::string::npos)
      << unset.log;
  const auto ignored = learn({"--state", state, "--again", "--applied", next_shaper}, "again-applied");
  EXPECT_EQ(ignored.code, 2) << ignored.log;
  EXPECT_NE(ignored.log.find("--applied"), std::string::npos) << ignored.log;
  EXPECT_EQ(bytes_of(db), after);

  // One call at a time: a state another process holds is refused, naming the holder its lock
  // file names (none: a holder that wrote nothing, as flock(1)).
  {
    const std::string lock_file = state + "/.quell-launch.lock";
    const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0) << "the lock file is held by a stale call";
    ASSERT_EQ(::ftruncate(fd, 0), 0);
    const auto anonymous = learn({"--state", state, "--again"}, "busy-anonymous");
    EXPECT_EQ(anonymous.code, 2) << anonymous.log;
    EXPECT_NE(anonymous.log.find("--state " + state + " is in use: wait for it to end; nothing was changed"),
              std::string::npos)
        << anonymous.log;
    const std::string who = "pid 4242, a test";
    ASSERT_EQ(::pwrite(fd, who.data(), who.size(), 0), static_cast<ssize_t>(who.size()));
    const auto busy = learn({"--state", state, "--again"}, "busy");
    EXPECT_EQ(busy.code, 2) << busy.log;
    EXPECT_NE(busy.log.find("--state " + state + " is in use (pid 4242, a test)"), std::string::npos) << busy.log;
    ::close(fd);
  }
  EXPECT_EQ(bytes_of(db), after);
  const auto same = learn(
      {"--state", state, "--recording", next_csv, "--applied", next_shaper, "--payload", "60", "--trajectory", "1"},
      "same-flags");
  EXPECT_EQ(same.code, 0) << same.log;

  // A refused first call, or --again on no state, leaves no folder behind, however deep; a
  // folder that was there stays.
  const auto nothing = learn({"--state", dir + "/never", "--again"}, "never");
  EXPECT_EQ(nothing.code, 2) << nothing.log;
  EXPECT_NE(nothing.log.find("holds no recording yet"), std::string::npos) << nothing.log;
  const auto refused = learn({"--state", dir + "/never/a/b/", "--recording", dir + "/missing.csv"}, "never-first");
  EXPECT_EQ(refused.code, 2) << refused.log;
  EXPECT_FALSE(std::filesystem::exists(dir + "/never"));
  const auto dotted = learn({"--state", dir + "/new/../made", "--recording", dir + "/missing.csv"}, "dotted-first");
  EXPECT_EQ(dotted.code, 2) << dotted.log;
  EXPECT_FALSE(std::filesystem::exists(dir + "/new"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/made"));
  std::filesystem::create_directories(dir + "/kept");
  const auto kept = learn({"--state", dir + "/kept/s", "--recording", dir + "/missing.csv"}, "kept-first");
  EXPECT_EQ(kept.code, 2) << kept.log;
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/kept"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/kept/s"));
}

}  // namespace
}  // namespace quell::test
