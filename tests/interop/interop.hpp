// What the interoperability tests share: launches of their own (short residual window, the
// test's domain), the summary they write, and the network conditions a foreign DDS tool needs.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.hpp"

namespace quell::test {

// True when this process has a network namespace of its own, apart from its parent's
// (tests/support/test_main.cpp makes one unless it may not, or QUELL_TEST_SHARED_NETWORK is
// set).
bool in_private_network();

// deploy/cyclonedds-loopback.xml without its discovery tag, written into `dir`; returns the
// CYCLONEDDS_URI that names it. Cyclone ignores participants that do not announce its tag,
// and Fast DDS cannot announce one: Quell's processes use this when a Fast DDS program joins
// them, and only inside the test's private network namespace, which isolates them instead.
std::string untagged_loopback_config(const std::string& dir);

struct LaunchResult {
  int exit_code = -1;
  nlohmann::json summary;  // null when the launch wrote none
  std::string out, log;
};

class InteropTest : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();

  // The stall timeout of every process of these launches and of the programs standing in for
  // a component: these tests are about what crosses the wire, and a process that waits a
  // second for a core (tshark, ddsperf and Fast DDS beside five processes on two) must not
  // fail them. A peer that dies is still named, later.
  static constexpr int kStallTimeoutMs = 5000;

  // The launcher's command line into `out`, with a launch file of this test's own (the
  // test's domain, a 0.8 s residual window, kStallTimeoutMs, no plots).
  std::vector<std::string> launch_argv(const std::string& out, const std::vector<std::string>& args);
  // Waits for a launch started with launch_argv and reads what it wrote.
  static LaunchResult finish(Child& launcher, const std::string& out,
                             std::chrono::milliseconds timeout = std::chrono::seconds(120));
  // Runs a launch to its end.
  LaunchResult launch(const std::string& name, const std::vector<std::string>& args,
                      const std::map<std::string, std::string>& env = {});

  static std::map<std::string, std::string> digests(const nlohmann::json& summary);
};

}  // namespace quell::test
