// Faults survived end to end (issue #7): kill -9 of every component in turn at a seeded tick of
// a seeded trial, then --resume; SIGSTOP longer and shorter than the stall timeout, and short pauses of
// every component in turn; robots sharing a domain. The random choices come from
// QUELL_FAULT_SEED (1 unless set), printed so that a failing case can be rerun.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "process.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

#ifdef QUELL_SANITIZED
constexpr auto kEveryoneEndsWithin = 6s;  // ASan/UBSan slow every process down about twice
#else
constexpr auto kEveryoneEndsWithin = 3s;  // the bound
#endif

uint64_t fault_seed() {
  static const uint64_t seed = [] {
    if (const char* s = std::getenv("QUELL_FAULT_SEED")) return static_cast<uint64_t>(std::strtoull(s, nullptr, 10));
    return uint64_t{1};  // fixed, so that every run kills at the same ticks unless asked otherwise
  }();
  return seed;
}

class Faults : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();
  int runs_ = 0;

  // `more` lands in the [dds] table (e.g. "robot = 3\n").
  std::string config(const std::string& more = "") {
    std::string path = dir + "/launch-" + std::to_string(++runs_) + ".toml";
    // The product's 1 s stall timeout, unless asked otherwise: these tests bound how soon a
    // dead or stopped component is named.
    const std::string stall = more.find("stall_timeout_ms") == std::string::npos ? "stall_timeout_ms = 1000\n" : "";
    write_launch_config(path, iso.domain, QUELL_DEPLOY_DIR, 0.6, stall + more);
    return path;
  }
  std::vector<std::string> launcher(const std::string& out, const std::vector<std::string>& args,
                                    const std::string& more = "") {
    std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config(more), "--out", out};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  nlohmann::json run_to_end(const std::string& out, const std::vector<std::string>& args,
                            const std::string& more = "") {
    Child child(launcher(out, args, more), {}, out + ".log");
    const auto code = child.wait_for(300s);
    EXPECT_EQ(code, 0) << child.log();
    if (!std::filesystem::exists(out + "/summary.json")) return nullptr;
    return nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  }
  static std::vector<std::string> digests(const nlohmann::json& summary) {
    std::vector<std::string> d;
    if (summary.is_null()) return d;
    for (const auto& run : summary["runs"]) d.push_back(run["accel_sha256"]);
    return d;
  }
  static int stored_runs(const std::string& out) {
    sqlite3* db = nullptr;
    int n = -1;
    if (sqlite3_open_v2((out + "/learning.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
      sqlite3_stmt* st = nullptr;
      if (sqlite3_prepare_v2(db, "SELECT count(*) FROM runs", -1, &st, nullptr) == SQLITE_OK &&
          sqlite3_step(st) == SQLITE_ROW)
        n = sqlite3_column_int(st, 0);
      sqlite3_finalize(st);
    }
    sqlite3_close(db);
    return n;
  }
  static pid_t child_named(pid_t parent, const std::string& name) {
    for (pid_t c : children_of(parent))
      if (name_of(c) == name) return c;
    return -1;
  }

  // A five-process launch of every shaper mode while `victim(k)` (a component's name) is
  // stopped for `pause` before the k-th of up to 20 pauses: it ends as the single-process
  // launch does, leaving no process behind.
  void expect_pauses_change_nothing(const std::function<std::string(int)>& victim, std::chrono::milliseconds pause) {
    const std::vector<std::string> modes{"--mode", "none,ist,tvist,zv,zvd,mzv,ei,2hump_ei,3hump_ei"};
    auto single = modes;
    single.insert(single.end(), {"--deployment", "single"});
    const auto reference = run_to_end(dir + "/reference", single);
    ASSERT_FALSE(reference.is_null());
    auto processes = modes;
    processes.insert(processes.end(), {"--deployment", "processes"});
    const std::string out = dir + "/paused";
    Child launch(launcher(out, processes), {}, out + ".log");
    ASSERT_TRUE(launch.wait_for_log("run   0 none", 120s)) << launch.log();
    const auto children = children_of(launch.pid());
    int pauses = 0;
    for (; pauses < 20 && !launch.wait_for(100ms).has_value(); ++pauses) {
      // Looked up each time among the launcher's children: never a reused PID.
      const pid_t stopped = child_named(launch.pid(), "quell-" + victim(pauses));
      if (stopped <= 0) break;
      ::kill(stopped, SIGSTOP);
      std::this_thread::sleep_for(pause);
      ::kill(stopped, SIGCONT);
    }
    std::cout << pauses << " pauses of " << pause.count() << " ms\n";
    ASSERT_EQ(launch.wait_for(300s), 0) << launch.log();
    for (pid_t c : children) EXPECT_NE(::kill(c, 0), 0) << "process " << c << " was left behind";
    EXPECT_GE(pauses, 5) << "the launch ended before it was paused five times";
    EXPECT_EQ(digests(nlohmann::json::parse(std::ifstream(out + "/summary.json"))), digests(reference));
  }
};

// kill -9 of every component in turn, each at a tick of a trial drawn from the seed: every
// other process ends within the bound, the launcher names the dead one and exits 1 leaving
// nothing behind, learning.db holds every trial before the killed one and not the launch's
// end, and --resume continues from there to where an uninterrupted launch ends. A watcher on
// the launch's domain sends the SIGKILL the moment the trial's Acceleration passes the tick.
TEST_F(Faults, EachComponentKilledAtASeededTickResumesToTheUninterruptedEnd) {
  std::mt19937_64 random(fault_seed());
  std::cout << "QUELL_FAULT_SEED=" << fault_seed() << "\n";
  const std::vector<std::string> learning{"--mode", "none,list", "--trials", "6", "--payload", "60"};
  std::vector<std::string> with_single = learning;
  with_single.insert(with_single.end(), {"--deployment", "single"});
  const auto reference = run_to_end(dir + "/reference", with_single);
  ASSERT_FALSE(reference.is_null());
  const auto runs = reference["runs"].size();
  ASSERT_EQ(runs, 7u);
  for (const std::string component : {"plant", "servo", "shaper", "accel", "learner"}) {
    SCOPED_TRACE(component);
    // Trial 2 .. runs-2: the watcher is matched long before, and a launch killed there always
    // has trials left to resume. A trial has ~2000 ticks; the kill lands within its first 600.
    // Should the watcher match late, it kills at that tick of the next trial: still one with a
    // trial after it, and the checks below follow the trial it names.
    const auto k = std::uniform_int_distribution<std::size_t>(2, runs - 2)(random);
    const auto tick = std::uniform_int_distribution<int>(100, 600)(random);
    std::cout << component << ": kill -9 at tick " << tick << " of run " << k << "\n";
    const std::string out = dir + "/killed-" + component;
    std::vector<std::string> args = learning;
    args.insert(args.end(), {"--deployment", "processes"});
    Child launch(launcher(out, args), {}, out + ".log");
    // All five started under their own names (a spawned child shows the launcher's until its exec).
    std::vector<pid_t> children;
    const auto all_named = [&] {
      children = children_of(launch.pid());
      if (children.size() != 5) return false;
      for (const char* c : {"plant", "servo", "shaper", "accel", "learner"})
        if (child_named(launch.pid(), std::string("quell-") + c) <= 0) return false;
      return true;
    };
    const auto started_by = Clock::now() + 60s;
    while (!all_named() && launch.running() && Clock::now() < started_by) std::this_thread::sleep_for(10ms);
    ASSERT_EQ(children.size(), 5u) << launch.log();
    const pid_t victim = child_named(launch.pid(), "quell-" + component);
    ASSERT_GT(victim, 0) << launch.log();
    Child watcher(
        {built_program("topic_injector"), "--domain", std::to_string(iso.domain), "--what", "watch", "--trial",
         std::to_string(k), "--after-tick", std::to_string(tick), "--kill", std::to_string(victim)},
        {}, out + "-watcher.log");
    ASSERT_EQ(watcher.wait_for(120s), 0) << watcher.log() << launch.log();
    // The trial and tick it killed at, and its steady clock then (CLOCK_MONOTONIC: one clock
    // for every process of the machine, so the bound below starts at the kill itself).
    unsigned killed_trial = 0, killed_tick = 0;
    long long killed_ns = 0;
    const auto line = watcher.log().find("topic_injector: trial ");
    ASSERT_NE(line, std::string::npos) << watcher.log();
    ASSERT_EQ(std::sscanf(watcher.log().c_str() + line, "topic_injector: trial %u at tick %u: killed %*d at %lld ns",
                          &killed_trial, &killed_tick, &killed_ns),
              3)
        << watcher.log();
    EXPECT_GE(killed_trial, k);
    ASSERT_LT(killed_trial, runs) << "no trial left to resume";
    const Clock::time_point killed_at{std::chrono::nanoseconds(killed_ns)};
    const auto code = launch.wait_for(20s);
    const auto took = Clock::now() - killed_at;
    ASSERT_TRUE(code.has_value()) << "the launcher did not end";
    EXPECT_EQ(*code, 1) << launch.log();
    EXPECT_LE(took, kEveryoneEndsWithin) << std::chrono::duration_cast<std::chrono::milliseconds>(took).count()
                                         << " ms\n"
                                         << launch.log();
    EXPECT_NE(launch.log().find("quell-launch: " + component + " was killed by SIGKILL"), std::string::npos)
        << launch.log();
    for (pid_t c : children) EXPECT_NE(::kill(c, 0), 0) << "process " << c << " was left behind";
    const int stored = stored_runs(out);
    EXPECT_EQ(stored, static_cast<int>(killed_trial)) << "the runs before the killed one complete, it not";

    Child resume({QUELL_LAUNCH_BIN, "--resume", out, "--deployment", "processes"}, {}, out + "-resume.log");
    ASSERT_EQ(resume.wait_for(300s), 0) << resume.log();
    EXPECT_NE(resume.log().find("resuming " + out + ": " + std::to_string(stored) + " runs stored"), std::string::npos)
        << resume.log();
    EXPECT_EQ(stored_runs(out), static_cast<int>(runs));
    const auto resumed = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    EXPECT_EQ(digests(resumed), digests(reference));
    EXPECT_EQ(resumed["result"], reference["result"]);
    EXPECT_EQ(resumed["runs"].back()["shaper"], reference["runs"].back()["shaper"]) << "the same final parameters";
  }
}

// SIGSTOP for longer than the stall timeout is reported as a stall naming the component; a
// stop shorter than it (SIGCONT in time) changes nothing, digests included.
TEST_F(Faults, AStoppedComponentIsAStallAndAShortStopChangesNothing) {
  const std::vector<std::string> args{"--mode", "none,ist,tvist", "--deployment", "processes"};
  const auto reference = run_to_end(dir + "/reference", {"--mode", "none,ist,tvist", "--deployment", "single"});
  ASSERT_FALSE(reference.is_null());

  {
    const std::string out = dir + "/short-stop";
    Child launch(launcher(out, args), {}, out + ".log");
    ASSERT_TRUE(launch.wait_for_log("run   0 none", 120s)) << launch.log();
    const pid_t servo = child_named(launch.pid(), "quell-servo");
    ASSERT_GT(servo, 0);
    ::kill(servo, SIGSTOP);
    std::this_thread::sleep_for(200ms);
    ::kill(servo, SIGCONT);
    ASSERT_EQ(launch.wait_for(300s), 0) << launch.log();
    EXPECT_EQ(digests(nlohmann::json::parse(std::ifstream(out + "/summary.json"))), digests(reference));
  }
  {
    const std::string out = dir + "/long-stop";
    Child launch(launcher(out, args), {}, out + ".log");
    ASSERT_TRUE(launch.wait_for_log("run   0 none", 120s)) << launch.log();
    const auto children = children_of(launch.pid());
    const pid_t servo = child_named(launch.pid(), "quell-servo");
    ASSERT_GT(servo, 0);
    ::kill(servo, SIGSTOP);
    const auto code = launch.wait_for(20s);
    ::kill(servo, SIGCONT);  // in case it was left: then the check below fails
    ASSERT_TRUE(code.has_value()) << "the launcher did not end";
    EXPECT_EQ(*code, 1) << launch.log();
    const std::string log = launch.log();
    EXPECT_TRUE(log.find("servo lost liveliness") != std::string::npos ||
                log.find("from servo: stalled or died") != std::string::npos)
        << "reported as a stall of the servo:\n"
        << log;
    for (pid_t c : children) EXPECT_NE(::kill(c, 0), 0) << "process " << c << " was left behind";
  }
}

// A component off the plant-servo path that pauses (descheduled on a loaded machine; here
// SIGSTOP) for less than the stall timeout changes nothing. The learner is the one that
// deadlocked the lockstep before readers had no sample limit (qos.hpp, lockstep_reader): its
// pause blocked the accelerometer's Acceleration write while the accelerometer's PlantState
// reader filled, and the plant's write then waited 2 s for an acknowledgement that the
// accelerometer's receive thread, retrying the full reader, never sent.
TEST_F(Faults, PausesOfTheLearnerDoNotStallTheLockstep) {
  expect_pauses_change_nothing([](int) { return std::string("learner"); }, 300ms);
}

// Every component in turn paused for 250 ms (less than the stall timeout, more than the
// slack of Cyclone's liveliness assertions, which go out every 4/5 of the 400 ms lease): no
// failure, the same digests. A writer whose lease expired is alive again only once it writes
// (Cyclone revives a writer on DATA alone), so each Session restates its Status every half
// lease; before that, a pause left a peer "lost" until its next report, which the 600 ms grace
// did not wait for.
TEST_F(Faults, PausesOfEveryComponentInTurnChangeNothing) {
  const std::vector<std::string> components{"learner", "accel", "shaper", "plant", "servo"};
  expect_pauses_change_nothing([&](int k) { return components[k % components.size()]; }, 250ms);
}

// Robots on one domain and one discovery tag, at the same time: each launch's digests equal
// its robot's launch alone (the robot key is in the noise seed, so each has its own). Eight
// robots are 40 processes on the test machine's 2 cores: a tick may wait for a core far
// longer than the default 1 s stall timeout allows, so these launches take 10 s.
TEST_F(Faults, RobotsSharingADomainDoNotMeet) {
  constexpr int kRobots = 8;
  const std::vector<std::string> args{"--mode", "none"};
  std::vector<std::vector<std::string>> solo(kRobots);
  for (int r = 0; r < kRobots; ++r) {
    auto single = args;
    single.insert(single.end(), {"--deployment", "single"});
    solo[r] = digests(run_to_end(dir + "/solo-" + std::to_string(r), single, "robot = " + std::to_string(r) + "\n"));
    ASSERT_EQ(solo[r].size(), 1u);
  }
  EXPECT_NE(solo[0], solo[1]) << "robots have their own noise";
  // One tag for every launch (the launcher keeps a tag it is given): they discover each other.
  setenv("QUELL_DDS_TAG", (iso.tag + "-shared").c_str(), 1);
#ifdef QUELL_SANITIZED
  const std::vector<int> counts{2};  // 40 sanitized processes on 2 cores take minutes: the ci preset runs 8
#else
  const std::vector<int> counts{2, kRobots};
#endif
  for (int count : counts) {
    SCOPED_TRACE(std::to_string(count) + " robots");
    std::vector<std::unique_ptr<Child>> launches;
    for (int r = 0; r < count; ++r) {
      auto multi = args;
      multi.insert(multi.end(), {"--deployment", "processes"});
      const std::string out = dir + "/shared-" + std::to_string(count) + "-" + std::to_string(r);
      launches.push_back(
          std::make_unique<Child>(launcher(out, multi, "robot = " + std::to_string(r) + "\nstall_timeout_ms = 10000\n"),
                                  std::map<std::string, std::string>{}, out + ".log"));
    }
    for (int r = 0; r < count; ++r) {
      ASSERT_EQ(launches[r]->wait_for(600s), 0) << launches[r]->log();
      const std::string out = dir + "/shared-" + std::to_string(count) + "-" + std::to_string(r);
      EXPECT_EQ(digests(nlohmann::json::parse(std::ifstream(out + "/summary.json"))), solo[r]) << "robot " << r;
    }
  }
}

}  // namespace
}  // namespace quell::test
