#include "quell/node.hpp"

#include <cstdlib>
#include <iostream>
#include <string_view>

#include "quell/cli.hpp"
#include "quell/dds/error.hpp"
#include "quell/dds/waitset.hpp"
#include "quell/limits.hpp"

namespace quell {

void add_node_options(CLI::App& app, NodeOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id")
      ->transform(decimal<uint32_t>())
      ->check(CLI::Range(0U, limits::kMaxDomainId));
  app.add_option("--robot", o.robot, "robot id (the topics' key)")->transform(decimal<uint32_t>());
  app.add_option("--coordinator", o.coordinator, "component that runs the trials");
  app.add_option("--stall-timeout-ms", o.stall_timeout_ms, "a peer silent this long has died or stalled [ms]")
      ->transform(decimal<int>())
      ->check(CLI::Range(limits::kMinStallTimeout_ms, limits::kMaxStallTimeout_ms));
  app.add_option("--ready-timeout-ms", o.ready_timeout_ms, "wait for trials, peers and matches [ms]")
      ->transform(decimal<int>())
      ->check(CLI::Range(limits::kMinReadyTimeout_ms, limits::kMaxReadyTimeout_ms));
}

lockstep::SessionParams session_params(const NodeOptions& o, const std::string& component, uint32_t inputs) {
  lockstep::SessionParams p;
  p.robot = o.robot;
  p.component = component;
  p.coordinator = o.coordinator;
  p.inputs = inputs;
  p.stall_timeout = std::chrono::milliseconds(o.stall_timeout_ms);
  // The liveliness lease scales with it (400 ms at the default 1 s): a longer stall timeout
  // is asked for where processes wait long for a core, and there a short lease would lapse
  // and return in bursts too fast to follow for every writer.
  p.liveliness_lease = std::chrono::milliseconds(o.stall_timeout_ms * 2 / 5);
  p.ready_timeout = std::chrono::milliseconds(o.ready_timeout_ms);
  return p;
}

int run_program(const std::string& program, CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  if (const auto code = parse_command_line(program, app, argc, argv)) return *code;
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": bad input: " << e.what() << std::endl;
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << std::endl;
    return kExitFailure;
  }
}

int run_node(const std::string& component, CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  // Started by quell-launch (QUELL_SUPERVISED=1): stopped by its SIGTERM, not by the terminal's
  // Ctrl-C (waitset.hpp).
  const char* supervised = std::getenv("QUELL_SUPERVISED");
  dds::ShutdownGuard::install(supervised == nullptr || std::string_view(supervised) != "1");
  return run_program(component, app, argc, argv, [&] {
    try {
      return body();
    } catch (const dds::ShutdownRequested& e) {
      std::cerr << component << ": " << e.what() << std::endl;
      return kExitStopped;
    }
  });
}

}  // namespace quell
