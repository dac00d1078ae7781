// End to end: deploy's launcher with the real components, five processes on loopback (in the
// test's private network namespace) and one process; short residual windows to stay fast.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "process.hpp"
#include "skip.hpp"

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

// Every launch writes its best shaper to shaper.toml (summary.json's result.recommended), and
// --shaper runs that file as mode given, with the same impulses and the same digests in five
// processes and in one.
TEST_F(Launch, TheBestShaperIsWrittenAndReplayedByShaper) {
  const auto first = launch({"--deployment", "single", "--mode", "none,zv,zvd"});
  ASSERT_EQ(first.exit_code, 0) << first.log;
  const auto& result = first.summary["result"];
  const std::string best = result["recommended"];
  EXPECT_EQ(best, result["shapers"]["zv"]["M"] < result["shapers"]["zvd"]["M"] ? "zv" : "zvd");
  const std::string file = first.out + "/shaper.toml";
  ASSERT_TRUE(std::filesystem::exists(file)) << first.log;
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("mode = \"" + best + "\""), std::string::npos) << text;

  const auto multi = launch({"--deployment", "processes", "--mode", "none", "--shaper", file});
  const auto single = launch({"--deployment", "single", "--mode", "none", "--shaper", file});
  ASSERT_EQ(multi.exit_code, 0) << multi.log;
  ASSERT_EQ(single.exit_code, 0) << single.log;
  EXPECT_EQ(digests(multi.summary), digests(single.summary));
  ASSERT_EQ(single.summary["runs"].size(), 2u);
  const auto& given = single.summary["runs"][1];
  EXPECT_EQ(given["mode"], "given");
  for (const char* axis : {"theta1", "theta2", "theta3"}) {
    EXPECT_EQ(given["shaper"][axis]["A"], result["shapers"][best]["shaper"][axis]["A"]) << axis;
    EXPECT_EQ(given["shaper"][axis]["T"], result["shapers"][best]["shaper"][axis]["T"]) << axis;
    EXPECT_EQ(given["shaper"][axis]["type"], "given") << axis;
  }
  // Another run index, another noise realisation: the same shaper's M within the noise.
  EXPECT_NEAR(given["M"].get<double>(), result["shapers"][best]["M"].get<double>(),
              0.05 * result["shapers"][best]["M"].get<double>());
  EXPECT_FALSE(single.summary["result"]["best_fixed"].is_string()) << "given is no standard shaper to beat";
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

// Under the sanitizers (debug preset) one payload per trajectory: they look for memory and
// undefined behaviour, which the other payloads run through the same code; the ci preset
// checks all six cases.
TEST_F(Launch, EveryShaperLowersTheResidualVibration) {
#ifdef QUELL_SANITIZED
  const std::vector<std::pair<std::string, std::string>> cases{{"1", "120"}, {"2", "60"}};
#else
  const std::vector<std::pair<std::string, std::string>> cases{{"1", "0"}, {"1", "60"}, {"1", "120"},
                                                               {"2", "0"}, {"2", "60"}, {"2", "120"}};
#endif
  const std::vector<std::string> shapers{"ist", "tvist", "zv", "zvd", "mzv", "ei", "2hump_ei", "3hump_ei"};
  for (const auto& [trajectory, payload] : cases) {
    const auto r = launch({"--deployment", "single", "--trajectory", trajectory, "--payload", payload, "--mode",
                           "none,ist,tvist,zv,zvd,mzv,ei,2hump_ei,3hump_ei"});
    ASSERT_EQ(r.exit_code, 0) << r.log;
    const auto m = measures(r.summary);
    ASSERT_EQ(m.size(), shapers.size() + 1) << r.log;
    // Every mode asked for ran, and lowered M.
    for (const auto& mode : shapers) {
      ASSERT_TRUE(m.count(mode)) << mode << " did not run on trajectory " << trajectory << " at " << payload << " kg";
      EXPECT_LT(m.at(mode), m.at("none")) << mode << " on trajectory " << trajectory << " at " << payload << " kg\n"
                                          << r.log;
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

// UDP datagrams this network namespace has sent (/proc/net/snmp, Udp OutDatagrams).
std::optional<long long> udp_datagrams_sent() {
  std::ifstream snmp("/proc/net/snmp");
  std::string header, values;
  while (std::getline(snmp, header) && std::getline(snmp, values)) {
    if (header.rfind("Udp:", 0) != 0) continue;
    std::istringstream names(header), numbers(values);
    std::string name, number;
    while (names >> name && numbers >> number) {
      if (name == "OutDatagrams") return std::stoll(number);
    }
  }
  return std::nullopt;
}

// The streams off the plant-servo path (PlantState's batched copy to the accelerometer and a
// shaper without TVIST, JointCommand without TVIST, Acceleration) leave a batch of ticks per
// datagram: a tick costs the PlantState to the servo and the servo's JointTorque, 2
// datagrams, plus 4/32 for the batches, and the acknowledgements and heartbeats (the sanitizers'
// slower ticks see more of the timed ones); any one off-path stream sent per tick adds 1.
// Counted in the test's own network namespace, where nothing else sends.
TEST_F(Launch, OffPathStreamsSendABatchOfTicksPerDatagram) {
  if (std::getenv("QUELL_TEST_PRIVATE_NETWORK") == nullptr)
    QUELL_SKIP("needs the test's private network namespace (root)");
  const auto before = udp_datagrams_sent();
  ASSERT_TRUE(before.has_value());
  const auto r = launch({"--trajectory", "1", "--mode", "none,zv,ei", "--deployment", "processes"});
  ASSERT_EQ(r.exit_code, 0) << r.log;
  const long long sent = *udp_datagrams_sent() - *before;
  long long ticks = 0;
  for (const auto& entry : std::filesystem::directory_iterator(r.out + "/runs")) {
    std::ifstream csv(entry.path());
    std::string line;
    std::getline(csv, line);  // header
    while (std::getline(csv, line)) ++ticks;
  }
  ASSERT_GT(ticks, 6000);
  const double per_tick = static_cast<double>(sent) / static_cast<double>(ticks);
  std::cout << sent << " datagrams over " << ticks << " ticks: " << per_tick << " per tick\n";
  EXPECT_LT(per_tick, 3.3);
  EXPECT_GT(per_tick, 1.9) << "the plant-servo path sends each tick at once";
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

// Ctrl-C at a terminal (SIGINT to the launcher's whole process group, as the terminal sends
// it): every process stops cleanly, no component's stop is told as a failure, the launcher
// names the run under way and how to continue, exits 130, and nothing is left.
TEST_F(Launch, CtrlCStopsEveryProcessAndExits130) {
  const std::string out = dir + "/out-interrupted";
  // setsid: the launcher leads a process group of its own, as a shell's foreground job does.
  Child launcher({"/usr/bin/setsid", QUELL_LAUNCH_BIN, "--config", config(), "--out", out, "--mode",
                  "none,ist,tvist,zv,zvd,mzv,ei"},
                 {}, dir + "/interrupted.log");
  ASSERT_TRUE(launcher.wait_for_log("run   1 ist", 120s)) << launcher.log();
  const auto children = children_of(launcher.pid());
  ASSERT_EQ(children.size(), 5u) << launcher.log();
  ASSERT_EQ(::getpgid(launcher.pid()), launcher.pid()) << "setsid made no group of its own";
  ::kill(-launcher.pid(), SIGINT);
  const auto code = launcher.wait_for(20s);
  ASSERT_TRUE(code.has_value()) << "the launcher did not end";
  EXPECT_EQ(*code, 130) << launcher.log();
  const std::string log = launcher.log();
  const auto said = log.find("quell-launch: stopped by SIGINT in run ");
  ASSERT_NE(said, std::string::npos) << log;
  EXPECT_NE(log.find(" and learning.db are kept (--resume " + out + " continues)", said), std::string::npos) << log;
  EXPECT_EQ(log.find("failed"), std::string::npos) << "a stop is no failure:\n" << log;
  for (pid_t c : children) EXPECT_NE(::kill(c, 0), 0) << "process " << c << " was left behind";
  EXPECT_TRUE(std::filesystem::exists(out + "/runs/001-ist.csv")) << "completed runs are kept";
}

// The single-process deployment stops on SIGTERM as the five processes do: exit 130, the
// completed runs and learning.db kept, and --resume ends it with the digests of a launch never
// stopped.
TEST_F(Launch, SigtermStopsASingleProcessLaunchWith130AndResumeFinishesIt) {
  const std::string out = dir + "/out-single-stopped";
  // Long enough that the signal lands while it runs (under the sanitizers each trial is slower).
#ifdef QUELL_SANITIZED
  const char* trials = "12";
#else
  const char* trials = "50";
#endif
  const std::vector<std::string> what{"--deployment", "single", "--mode", "none,ist,list,mlist", "--trials", trials};
  std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config(), "--out", out};
  argv.insert(argv.end(), what.begin(), what.end());
  Child launcher(argv, {}, dir + "/single-stopped.log");
  ASSERT_TRUE(launcher.wait_for_log("run   2 list", 120s)) << launcher.log();
  launcher.signal(SIGTERM);
  const auto code = launcher.wait_for(30s);
  ASSERT_TRUE(code.has_value()) << "the launcher did not end";
  EXPECT_EQ(*code, 130) << launcher.log();
  EXPECT_NE(launcher.log().find("quell-launch: stopped by SIGTERM in run "), std::string::npos) << launcher.log();
  EXPECT_NE(launcher.log().find(" and learning.db are kept (--resume " + out + " continues)"), std::string::npos)
      << launcher.log();
  EXPECT_TRUE(std::filesystem::exists(out + "/runs/002-list.csv")) << "completed runs are kept";
  EXPECT_FALSE(std::filesystem::exists(out + "/report.md")) << "no report of a stopped launch";

  Child resumed({QUELL_LAUNCH_BIN, "--resume", out, "--no-plots"}, {}, dir + "/single-resumed.log");
  ASSERT_EQ(resumed.wait_for(300s).value_or(-1), 0) << resumed.log();
  EXPECT_NE(resumed.log().find("(stored) run   2 list"), std::string::npos) << resumed.log();
  const auto stopped_and_resumed = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  std::vector<std::string> again = what;
  again.emplace_back("--no-plots");
  const auto whole = launch(again);
  ASSERT_EQ(whole.exit_code, 0) << whole.log;
  ASSERT_EQ(stopped_and_resumed["runs"].size(), whole.summary["runs"].size());
  for (std::size_t k = 0; k < whole.summary["runs"].size(); ++k) {
    EXPECT_EQ(stopped_and_resumed["runs"][k]["accel_sha256"], whole.summary["runs"][k]["accel_sha256"]) << "run " << k;
  }
}

// A signal after the last run, while the report is drawn, stops the report too and still ends
// the launch with 130, every result written.
TEST_F(Launch, SigtermWhileTheReportIsDrawnStopsItWith130AndKeepsEveryRun) {
  const std::string out = dir + "/out-report-stopped";
  Child launcher(
      {QUELL_LAUNCH_BIN, "--config", config(), "--out", out, "--deployment", "single", "--mode", "none,ist", "--plots"},
      {}, dir + "/report-stopped.log");
  ASSERT_TRUE(launcher.wait_for_log("less vibration  added delay", 120s)) << launcher.log();
  std::vector<pid_t> report;
  for (int n = 0; n < 3000 && report.empty() && launcher.running(); ++n) {
    report = children_of(launcher.pid());
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(report.size(), 1u) << "no report process under the launcher: " << launcher.log();
  launcher.signal(SIGTERM);
  const auto code = launcher.wait_for(60s);
  ASSERT_TRUE(code.has_value()) << "the launcher did not end";
  EXPECT_EQ(*code, 130) << launcher.log();
  EXPECT_NE(launcher.log().find("every run is complete in " + out + "; the report was stopped"), std::string::npos)
      << launcher.log();
  EXPECT_FALSE(std::filesystem::exists("/proc/" + std::to_string(report[0]))) << "the report outlived the launcher";
  const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  EXPECT_EQ(summary["runs"].size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(out + "/shaper.toml"));
}

// --deployment netns: three network namespaces on a bridge, one component group in each;
// the same digests as one process, and the namespaces gone afterwards, also after Ctrl-C.
TEST_F(Launch, ThreeNetworkNamespacesGiveTheLoopbackDigests) {
  if (::geteuid() != 0) QUELL_SKIP("--deployment netns needs root");
  const std::string out = dir + "/out-netns";
  Child launcher({QUELL_LAUNCH_BIN, "--config", config(), "--out", out, "--trajectory", "2", "--mode", "none,ist,tvist",
                  "--deployment", "netns"},
                 {}, dir + "/netns.log");
  ASSERT_TRUE(launcher.wait_for_log("run   0 none", 120s)) << launcher.log();
  const std::string prefix = "q" + std::to_string(launcher.pid()) + "-";
  // Each group runs in a namespace of its own, none in ours.
  auto net_of = [](pid_t pid) {
    std::error_code ec;
    return std::filesystem::read_symlink("/proc/" + std::to_string(pid) + "/ns/net", ec).string();
  };
  std::map<std::string, std::string> net;
  for (pid_t c : children_of(launcher.pid())) net[name_of(c)] = net_of(c);
  ASSERT_EQ(net.size(), 5u) << launcher.log();
  EXPECT_NE(net["quell-plant"], net["quell-servo"]);
  EXPECT_EQ(net["quell-servo"], net["quell-shaper"]);
  EXPECT_NE(net["quell-servo"], net["quell-learner"]);
  EXPECT_EQ(net["quell-accel"], net["quell-learner"]);
  for (const auto& [name, ns] : net) EXPECT_NE(ns, net_of(::getpid())) << name << " runs in the test's namespace";
  const auto code = launcher.wait_for(300s);
  ASSERT_EQ(code, 0) << launcher.log();
  const auto multi = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  EXPECT_EQ(multi["config"]["deployment"], "netns");
  const auto single = launch({"--trajectory", "2", "--mode", "none,ist,tvist", "--deployment", "single"});
  ASSERT_EQ(single.exit_code, 0) << single.log;
  EXPECT_EQ(digests(multi), digests(single.summary));
  auto left = [&](const std::string& p) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/run/netns", ec))
      if (e.path().filename().string().rfind(p, 0) == 0) names.push_back(e.path().filename().string());
    return names;
  };
  EXPECT_TRUE(left(prefix).empty()) << "namespaces left behind: " << left(prefix).front();

  // Interrupted: the processes stop and the namespaces go all the same.
  Child interrupted({QUELL_LAUNCH_BIN, "--config", config(), "--out", dir + "/out-netns-int", "--mode",
                     "none,ist,tvist,zv,zvd", "--deployment", "netns"},
                    {}, dir + "/netns-int.log");
  ASSERT_TRUE(interrupted.wait_for_log("run   0 none", 120s)) << interrupted.log();
  interrupted.signal(SIGINT);
  EXPECT_EQ(interrupted.wait_for(20s), 130) << interrupted.log();
  EXPECT_TRUE(left("q" + std::to_string(interrupted.pid()) + "-").empty()) << interrupted.log();
}

// Every command says its version and the commit it is built from, as summary.json does.
TEST_F(Launch, EveryCommandSaysItsVersionAndCommit) {
  std::vector<std::string> commands{QUELL_LAUNCH_BIN, QUELL_LEARN_BIN, QUELL_REPORT_BIN};
  std::stringstream nodes(QUELL_NODE_BINS);
  for (std::string bin; std::getline(nodes, bin, ',');) commands.push_back(bin);
  ASSERT_EQ(commands.size(), 8u);
  std::string first_line;
  for (const auto& bin : commands) {
    const std::string name = std::filesystem::path(bin).filename().string();
    Child child({bin, "--version"}, {}, dir + "/" + name + "-version.log");
    EXPECT_EQ(child.wait_for(30s).value_or(-1), 0) << name << ": " << child.log();
    const std::string log = child.log();
    EXPECT_EQ(log.rfind(name + " ", 0), 0u) << log;
    const auto open = log.find(" (commit ");
    ASSERT_NE(open, std::string::npos) << log;
    if (first_line.empty()) first_line = log.substr(log.find(' '));
    EXPECT_EQ(log.substr(log.find(' ')), first_line) << name << ": one version and commit";
  }
  const auto run = launch({"--deployment", "single", "--mode", "none"});
  ASSERT_EQ(run.exit_code, 0) << run.log;
  const std::string version = run.summary["config"]["version"], commit = run.summary["config"]["commit"];
  EXPECT_EQ(" " + version + " (commit " + commit + ")\n", first_line);
}

// A launch never deletes an earlier one's results silently: into a folder that holds a finished
// launch it is refused (exit 2, nothing changed); --overwrite replaces that launch's outputs,
// says so, and leaves the folder's other files alone. --print-config runs nothing and writes
// nothing; --set sets a key of the launch file.
TEST_F(Launch, AFinishedLaunchIsReplacedOnlyWithOverwrite) {
  const auto first = launch({"--deployment", "single", "--mode", "none,zv"});
  ASSERT_EQ(first.exit_code, 0) << first.log;
  std::ofstream(first.out + "/notes.txt") << "mine";
  // What a launch with plots and processes leaves beside its runs, planted (this one ran without).
  std::ofstream(first.out + "/report.md") << "# report";
  std::ofstream(first.out + "/fig-compare.png") << "png";
  std::filesystem::create_directories(first.out + "/logs");
  std::ofstream(first.out + "/logs/plant.log") << "log";
  ASSERT_NE(bytes_of(first.out + "/shaper.toml").find("mode = \"zv\""), std::string::npos);
  const auto summary_before = first.summary.dump();
  std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config(), "--out", first.out,
                                "--deployment",   "single",   "--mode", "none"};
  Child refused(argv, {}, dir + "/refused.log");
  EXPECT_EQ(refused.wait_for(60s).value_or(-1), 2) << refused.log();
  EXPECT_NE(
      refused.log().find("holds a finished launch (2 runs): choose another --out, or replace it with --overwrite"),
      std::string::npos)
      << refused.log();
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(first.out + "/summary.json")).dump(), summary_before);
  EXPECT_TRUE(std::filesystem::exists(first.out + "/runs/001-zv.csv"));

  const std::vector<std::string> print{QUELL_LAUNCH_BIN, "--config",       config(), "--out",
                                       dir + "/never",   "--print-config", "--set",  "run.payload_kg=50"};
  Child printed(print, {}, dir + "/printed.log");
  EXPECT_EQ(printed.wait_for(60s).value_or(-1), 0) << printed.log();
  EXPECT_NE(printed.log().find("\npayload_kg = 50\n"), std::string::npos) << printed.log();
  EXPECT_FALSE(std::filesystem::exists(dir + "/never")) << "--print-config makes no folder";

  argv.insert(argv.end(), {"--overwrite", "--set", "run.payload_kg=50", "--no-plots"});
  Child replaced(argv, {}, dir + "/replaced.log");
  ASSERT_EQ(replaced.wait_for(120s).value_or(-1), 0) << replaced.log();
  EXPECT_NE(replaced.log().find("--overwrite: replacing the finished launch in " + first.out + " (2 runs)"),
            std::string::npos)
      << replaced.log();
  const auto now = nlohmann::json::parse(std::ifstream(first.out + "/summary.json"));
  EXPECT_EQ(now["runs"].size(), 1u);
  EXPECT_EQ(now["config"]["payload_kg"], 50.0);
  EXPECT_FALSE(std::filesystem::exists(first.out + "/runs/001-zv.csv")) << "the replaced launch's runs are gone";
  EXPECT_FALSE(std::filesystem::exists(first.out + "/report.md")) << "and its report";
  EXPECT_FALSE(std::filesystem::exists(first.out + "/fig-compare.png")) << "and its plots";
  EXPECT_FALSE(std::filesystem::exists(first.out + "/logs")) << "and its logs";
  EXPECT_FALSE(std::filesystem::exists(first.out + "/shaper.toml"))
      << "the replaced launch's shaper.toml is gone (a baseline alone recommends none)";
  EXPECT_TRUE(std::filesystem::exists(first.out + "/notes.txt")) << "the user's own file stays";
}

// The sample figures README.md shows are drawn by deploy/sample/regenerate from a default launch
// whose runs' digests it writes to deploy/sample/digests.txt: when the default launch no longer
// gives those digests, the figures are stale and regenerate must run. (The figures themselves
// are not compared: matplotlib's pixels vary between versions; the runs they plot do not.)
TEST_F(Launch, TheSampleFiguresRunsAreTheDefaultLaunchsRuns) {
  const std::string out = dir + "/out-sample";
  Child child({QUELL_LAUNCH_BIN, "--config", std::string(QUELL_DEPLOY_DIR) + "/default.toml", "--deployment", "single",
               "--out", out, "--no-plots"},
              {}, dir + "/sample.log");
  ASSERT_EQ(child.wait_for(600s).value_or(-1), 0) << child.log();
  const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  std::ifstream sample(std::string(QUELL_DEPLOY_DIR) + "/sample/digests.txt");
  ASSERT_TRUE(sample) << "deploy/sample/digests.txt";
  std::vector<std::string> stored, now;
  for (std::string line; std::getline(sample, line);) {
    if (!line.empty() && line[0] != '#') stored.push_back(line);
  }
  for (const auto& run : summary["runs"]) {
    now.push_back(std::to_string(run["index"].get<int>()) + " " + run["mode"].get<std::string>() + " " +
                  run["accel_sha256"].get<std::string>());
  }
  EXPECT_EQ(now, stored) << "the sample figures are stale: run deploy/sample/regenerate";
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
