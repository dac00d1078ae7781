// Cyclone's ddsperf on a launch's own domain, with the same loopback configuration and
// discovery tag (so that its participants and Quell's discover each other), exchanging ping/pong
// and a 1 kHz stream while the launch runs: the launch's results are not changed by it.
#include <gtest/gtest.h>
#include <signal.h>

#include "interop.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

class Ddsperf : public InteropTest {};

TEST_F(Ddsperf, AnotherApplicationOnTheDomainLeavesTheDigestsUnchanged) {
  const std::vector<std::string> modes{"--mode", "none,ist"};
  // The reference: one process, no DDS (the same digests as five processes: launch_test).
  auto args = modes;
  args.insert(args.end(), {"--deployment", "single"});
  const auto reference = launch("reference", args);
  ASSERT_EQ(reference.exit_code, 0) << reference.log;

  // deploy/cyclonedds-loopback.xml as a file, as a user would run a tool; QUELL_DDS_TAG (set
  // by isolate_dds, inherited) is the launch's tag too.
  const std::map<std::string, std::string> perf_env{
      {"CYCLONEDDS_URI", "file://" + std::string(QUELL_DEPLOY_DIR) + "/cyclonedds-loopback.xml"}};
  const std::string domain = std::to_string(iso.domain);
  Child pong({QUELL_DDSPERF_BIN, "-i", domain, "-D", "60", "pong", "sub"}, perf_env, dir + "/ddsperf-pong.log");
  Child ping({QUELL_DDSPERF_BIN, "-i", domain, "-D", "60", "ping", "500Hz", "pub", "1kHz", "size", "1k"}, perf_env,
             dir + "/ddsperf-ping.log");
  // Both ddsperf processes discovered each other before the launch starts.
  ASSERT_TRUE(ping.wait_for_log("participant", 10s) && pong.wait_for_log("size 1024", 20s)) << pong.log() << ping.log();

  args = modes;
  args.insert(args.end(), {"--deployment", "processes"});
  const auto shared = launch("shared", args);
  ASSERT_TRUE(ping.running() && pong.running()) << "ddsperf ran through the whole launch\n" << pong.log() << ping.log();
  ping.signal(SIGINT);
  pong.signal(SIGINT);
  EXPECT_TRUE(ping.wait_for(10s).has_value());
  EXPECT_TRUE(pong.wait_for(10s).has_value());
  ASSERT_EQ(shared.exit_code, 0) << shared.log << "\n" << pong.log();
  EXPECT_EQ(digests(shared.summary), digests(reference.summary));
  EXPECT_EQ(digests(shared.summary).size(), 2u);
}

}  // namespace
}  // namespace quell::test
