// The cycle handshake between real processes on loopback (each test on its own domain, in the
// test's private network namespace): determinism, the ready gate, dead and stalled peers,
// bad samples and gaps.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <tuple>

#include "pingpong_model.hpp"
#include "process.hpp"
#include "skip.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class Lockstep : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();
  std::string program = built_program("lockstep_peer");

  Child start(const std::string& role, std::vector<std::string> extra = {},
              const std::map<std::string, std::string>& env = {}) {
    std::vector<std::string> argv{program, role, "--domain", std::to_string(iso.domain)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return Child(argv, env, dir + "/" + role + "-" + std::to_string(++started_) + ".log");
  }

  // Runs coordinator, plant and servo to the end; returns the coordinator's log.
  std::string run(uint32_t ticks, const std::vector<std::string>& servo_extra = {}, bool injector = false,
                  const std::map<std::string, std::string>& env = {}) {
    auto coordinator = start("coordinator", {"--ticks", std::to_string(ticks)}, env);
    auto plant = start("plant", {}, env);
    auto servo = start("servo", servo_extra, env);
    std::optional<Child> inject;
    if (injector) inject.emplace(start("injector", {}, env));
    const auto timeout = 120s;
    EXPECT_EQ(coordinator.wait_for(timeout), 0) << coordinator.log();
    EXPECT_EQ(plant.wait_for(10s), 0) << plant.log();
    EXPECT_EQ(servo.wait_for(10s), 0) << servo.log();
    if (inject) {
      EXPECT_EQ(inject->wait_for(10s), 0) << inject->log();
    }
    return coordinator.log();
  }

  static std::string digest_of(const std::string& log, const std::string& component) {
    std::smatch m;
    const std::regex re("trial 0 " + component + " ([0-9a-f]{64})");
    return std::regex_search(log, m, re) ? m[1].str() : "(no digest in log)";
  }

  // `skipper` stamps its tick 500 as 501: `detector` ends with the gap error on `stream`
  // (exit 1), the coordinator names it, and `skipper` ends too.
  void expect_gap_error(const std::string& skipper, const std::string& detector, const std::string& stream) {
    auto coordinator = start("coordinator", {"--ticks", "2000"});
    auto skipping = start(skipper, {"--misstamp-tick", "500"});
    auto detecting = start(detector);
    const auto code = detecting.wait_for(30s);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 1);
    EXPECT_NE(detecting.log().find(stream + ": expected tick 500 of trial 0, got 501 (1 missing)"), std::string::npos)
        << detecting.log();
    EXPECT_EQ(coordinator.wait_for(5s), 1) << coordinator.log();
    EXPECT_NE(coordinator.log().find(detector + " failed"), std::string::npos) << coordinator.log();
    EXPECT_TRUE(skipping.wait_for(5s).has_value());
  }

  int started_ = 0;
};

TEST_F(Lockstep, TwoProcessesAreBitIdenticalAcrossRunsAndToOneProcess) {
  constexpr uint32_t kTicks = 20000;
  const auto reference = pingpong_reference(1, kTicks);
  for (int run_number = 0; run_number < 3; ++run_number) {
    const auto log = run(kTicks);
    EXPECT_EQ(digest_of(log, "plant"), reference.plant) << "run " << run_number << "\n" << log;
    EXPECT_EQ(digest_of(log, "servo"), reference.servo) << "run " << run_number << "\n" << log;
    EXPECT_NE(log.find("plant " + reference.plant + " ticks 20000 dropped none"), std::string::npos) << log;
  }
}

TEST_F(Lockstep, SlowedAtRandomStillBitIdentical) {
  constexpr uint32_t kTicks = 20000;
  const auto reference = pingpong_reference(1, kTicks);
  for (const char* seed : {"7", "8"}) {
    const auto log = run(kTicks, {"--jitter", seed});
    EXPECT_EQ(digest_of(log, "plant"), reference.plant) << log;
    EXPECT_EQ(digest_of(log, "servo"), reference.servo) << log;
  }
}

TEST_F(Lockstep, ATrialStartsOnlyWhenEveryComponentIsReady) {
  auto coordinator = start("coordinator", {"--ticks", "2000"});
  auto plant = start("plant");
  // Longer than the stall timeout: waiting for a peer to become ready is not a stall.
  std::this_thread::sleep_for(2500ms);
  EXPECT_EQ(coordinator.log().find("started"), std::string::npos) << coordinator.log();
  EXPECT_EQ(plant.log().find("started"), std::string::npos) << plant.log();
  EXPECT_TRUE(plant.running());
  auto servo = start("servo");
  ASSERT_EQ(coordinator.wait_for(60s), 0) << coordinator.log();
  EXPECT_EQ(plant.wait_for(10s), 0) << plant.log();
  EXPECT_EQ(servo.wait_for(10s), 0) << servo.log();
  EXPECT_EQ(digest_of(coordinator.log(), "plant"), pingpong_reference(1, 2000).plant);
}

TEST_F(Lockstep, AKilledPeerIsNamedByEveryOtherProcessWithinTwoSeconds) {
  auto coordinator = start("coordinator", {"--ticks", "100000000"});
  auto plant = start("plant");
  auto servo = start("servo");
  ASSERT_TRUE(servo.wait_for_log("servo: trial 0 started", 30s)) << servo.log();
  std::this_thread::sleep_for(300ms);
  servo.signal(SIGKILL);
  const auto killed = Clock::now();
  const auto plant_code = plant.wait_for(5s);
  const auto plant_took = Clock::now() - killed;
  const auto coordinator_code = coordinator.wait_for(5s);
  const auto coordinator_took = Clock::now() - killed;
  ASSERT_TRUE(plant_code.has_value()) << "the plant did not end";
  ASSERT_TRUE(coordinator_code.has_value()) << "the coordinator did not end";
  EXPECT_NE(*plant_code, 0);
  EXPECT_NE(*coordinator_code, 0);
  EXPECT_LT(plant_took, 2s) << plant.log();
  EXPECT_LT(coordinator_took, 2s) << coordinator.log();
  EXPECT_NE(plant.log().find("servo"), std::string::npos) << plant.log();
  EXPECT_NE(coordinator.log().find("servo"), std::string::npos) << coordinator.log();
  std::cout << "plant ended " << std::chrono::duration_cast<std::chrono::milliseconds>(plant_took).count()
            << " ms after the kill: " << plant.log() << "coordinator ended "
            << std::chrono::duration_cast<std::chrono::milliseconds>(coordinator_took).count()
            << " ms after: " << coordinator.log();
}

TEST_F(Lockstep, AStoppedPeerIsReportedAsStalled) {
  auto coordinator = start("coordinator", {"--ticks", "100000000"});
  auto plant = start("plant");
  auto servo = start("servo");
  ASSERT_TRUE(servo.wait_for_log("servo: trial 0 started", 30s)) << servo.log();
  servo.signal(SIGSTOP);
  const auto stopped = Clock::now();
  const auto plant_code = plant.wait_for(5s);
  const auto took = Clock::now() - stopped;
  servo.signal(SIGCONT);
  ASSERT_TRUE(plant_code.has_value());
  EXPECT_EQ(*plant_code, 1);
  EXPECT_LT(took, 2s);
  EXPECT_NE(plant.log().find("servo"), std::string::npos) << plant.log();
  EXPECT_NE(plant.log().find("stalled"), std::string::npos) << plant.log();
  EXPECT_TRUE(coordinator.wait_for(5s).has_value());
  EXPECT_TRUE(servo.wait_for(5s).has_value()) << "the resumed servo must see the failure and end";
}

TEST_F(Lockstep, BadSamplesAreDroppedCountedAndReported) {
  constexpr uint32_t kTicks = 20000;
  const auto log = run(kTicks, {"--duplicate-every", "1000"}, true);
  EXPECT_EQ(digest_of(log, "plant"), pingpong_reference(1, kTicks).plant) << log;
  // 20 duplicates from the servo; from the injector 2 stale, 2 of another trial, 2 beyond the
  // trial's length and 3 NaN; all reported in the plant's DONE Status.
  EXPECT_NE(log.find("dropped 20 duplicate, 2 stale, 2 wrong trial, 2 out of range, 3 invalid"), std::string::npos)
      << log;
}

TEST_F(Lockstep, AGapIsAnErrorNotAGuess) { expect_gap_error("servo", "plant", "JointTorque"); }

// A consumer off the critical path woken in batches (tick_io.hpp: the accelerometer's and the
// learner's way) takes every tick in order, the same bits as one woken by every sample, blocks
// about once per batch, and finishes a trial whose length is no multiple of the batch.
TEST_F(Lockstep, AReaderWokenInBatchesTakesEveryTickAndBlocksOncePerBatch) {
  constexpr uint32_t kTicks = 1000;  // 31 batches of 32, then 8 ticks
  auto coordinator = start("coordinator", {"--ticks", std::to_string(kTicks), "--trials", "2", "--components",
                                           "plant,servo,batched,unbatched"});
  auto plant = start("plant");
  auto servo = start("servo");
  auto batched = start("monitor", {"--name", "batched", "--wake", "batches"});
  auto unbatched = start("monitor", {"--name", "unbatched", "--wake", "every"});
  ASSERT_EQ(coordinator.wait_for(60s), 0) << coordinator.log();
  for (auto* peer : {&plant, &servo, &batched, &unbatched}) EXPECT_EQ(peer->wait_for(10s), 0) << peer->log();
  const std::string log = coordinator.log();
  for (int trial = 0; trial < 2; ++trial) {
    const auto report = [&](const std::string& name) {
      std::smatch m;
      const std::regex re("trial " + std::to_string(trial) + " " + name +
                          " ([0-9a-f]{64}) waits ([0-9]+) ticks ([0-9]+)");
      EXPECT_TRUE(std::regex_search(log, m, re)) << name << " reported no digest for trial " << trial << ":\n" << log;
      return m.size() == 4 ? std::make_tuple(m[1].str(), std::stoul(m[2].str()), std::stoul(m[3].str()))
                           : std::make_tuple(std::string("none"), 0UL, 0UL);
    };
    const auto [digest_b, waits_b, ticks_b] = report("batched");
    const auto [digest_u, waits_u, ticks_u] = report("unbatched");
    EXPECT_EQ(digest_b, digest_u) << log;
    EXPECT_EQ(ticks_b, kTicks);
    EXPECT_EQ(ticks_u, kTicks);
    // 31 batch ends and the 8 ticks after the last one, plus tick 0's wait for the start;
    // each of the four peers' Status restatements (every 200 ms, session.hpp) may wake it once
    // more: at most as many again within a trial, still far fewer than once per tick.
    EXPECT_LE(waits_b, 2 * (31U + 8U + 2U)) << log;
    std::cout << "trial " << trial << ": batched reader blocked " << waits_b << " times, unbatched " << waits_u
              << " times in " << kTicks << " ticks\n";
  }
}

// The other way round: a gap the servo half meets ends its trial with the same error, and
// every peer learns it.
TEST_F(Lockstep, AGapMetByTheServoIsTheSameError) { expect_gap_error("plant", "servo", "PlantState"); }

// Packets sent on `interface`, from /proc/net/dev (per network namespace, unlike /sys here).
uint64_t tx_packets(const std::string& interface) {
  std::ifstream in("/proc/net/dev");
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto name_start = line.find_first_not_of(' ');
    if (line.substr(name_start, colon - name_start) != interface) continue;
    std::istringstream fields(line.substr(colon + 1));
    uint64_t value = 0;
    for (int i = 0; i < 10; ++i) fields >> value;  // 8 receive fields, then tx bytes, tx packets
    return value;
  }
  ADD_FAILURE() << interface << " not in /proc/net/dev";
  return 0;
}

// Nothing Quell starts by default sends to any interface but lo: with a second, multicast
// capable interface up (one end of a veth pair in the test's own namespace), a whole run
// leaves its transmit counter unchanged; the same run configured onto that interface does not
// (so the probe can fail).
TEST_F(Lockstep, NothingLeavesLoopbackByDefault) {
  if (std::system("ip link add quell-probe type veth peer name quell-sink 2>/dev/null && "
                  "ip addr add 198.18.0.1/24 dev quell-probe && "
                  // no IPv6 on the probe: the kernel's own neighbour discovery would count
                  "sysctl -qw net.ipv6.conf.quell-probe.disable_ipv6=1 && "
                  "sysctl -qw net.ipv6.conf.quell-sink.disable_ipv6=1 && "
                  "ip link set quell-sink up && ip link set quell-probe up") != 0) {
    QUELL_SKIP("cannot add a veth pair here (needs root in a private network namespace)");
  }
  const uint64_t before = tx_packets("quell-probe");
  const auto log = run(2000);
  EXPECT_EQ(digest_of(log, "plant"), pingpong_reference(1, 2000).plant) << log;
  EXPECT_EQ(tx_packets("quell-probe"), before) << "a default run sent packets to a non-loopback interface";

  const std::map<std::string, std::string> on_probe{
      {"CYCLONEDDS_URI",
       "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"quell-probe\"/>"
       "</Interfaces></General></Domain></CycloneDDS>"}};
  run(2000, {}, false, on_probe);
  EXPECT_GT(tx_packets("quell-probe"), before) << "the probe saw nothing even when DDS was told to use it";
  std::system("ip link del quell-probe 2>/dev/null");
}

}  // namespace
}  // namespace quell::test
