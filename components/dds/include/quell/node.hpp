// What every Quell component process shares: its command line (domain, robot, timeouts) and
// how it ends (exit codes, the error reported on Status).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>

#include "quell/command_line.hpp"
#include "quell/exit_codes.hpp"
#include "quell/lockstep/session.hpp"

namespace quell {

struct NodeOptions {
  uint32_t domain = 0;
  uint32_t robot = 0;
  std::string coordinator = "learner";
  int stall_timeout_ms = 1000;
  int ready_timeout_ms = 60000;
};

void add_node_options(CLI::App& app, NodeOptions& options);

lockstep::SessionParams session_params(const NodeOptions& options, const std::string& component, uint32_t inputs);

// A component on DDS: its participant on the options' domain and its Session, whose Status
// declares `inputs` (quell_INPUT_* bits). Every node's main starts from one.
struct NodeSession {
  NodeSession(const NodeOptions& options, const std::string& component, uint32_t inputs)
      : participant(options.domain, component), session(participant, session_params(options, component, inputs)) {}
  dds::Participant participant;
  lockstep::Session session;
};

// A component's life: for every Trial the coordinator publishes, `run_trial(trial, tick)`
// (which reports READY and DONE itself and counts `tick` as it goes), until the coordinator
// FINISHES. Whatever ends a trial early is reported as ERROR on Status, naming the tick, so
// that every peer learns why, and then rethrown.
template <class RunTrial>
int serve_trials(lockstep::Session& session, RunTrial&& run_trial) {
  uint32_t trial_number = 0;
  uint32_t tick = 0;
  try {
    while (auto trial = session.await_trial()) {
      trial_number = trial->number;
      tick = 0;
      run_trial(*trial, tick);
    }
    // Peers still waiting for the coordinator's FINISHED learn from this one that our
    // leaving is the end of the run, not a death.
    session.report(quell_STATUS_FINISHED, trial_number);
    return kExitOk;
  } catch (const std::exception& e) {
    session.report(quell_STATUS_ERROR, trial_number, "tick " + std::to_string(tick) + ": " + e.what());
    throw;
  }
}

// How a component that serves ticks enters a trial (docs/architecture.md "The deterministic cycle handshake"): its
// inputs matched and expecting this trial's ticks, READY reported, the coordinator's RUNNING
// awaited, then its output's readers. `Output` is a TickOutput, `Inputs` TickInputs.
template <class Output, class... Inputs>
void enter_trial(lockstep::Session& session, const quell_Trial& trial, Output& output, Inputs&... inputs) {
  (inputs.await_matched(), ...);
  (inputs.start_trial(trial.number, trial.tick_count), ...);
  output.start_trial(trial.tick_count);
  session.report(quell_STATUS_READY, trial.number);
  session.await_start(trial.number);
  output.await_readers(trial.number);
}

// Parses the command line and runs `body`, turning what it throws into an exit code and a
// message on stderr naming `program` (std::invalid_argument: bad input, exit 2; any other
// std::exception: exit 1). For the tools beside the nodes (tests/bench).
int run_program(const std::string& program, CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// run_program for a component, with Ctrl-C and SIGTERM turned into a clean stop (exit 130,
// through dds::ShutdownGuard): parses the command line and runs `body`, turning what it throws
// into an exit code and a message on stderr naming the component. `body` reports ERROR on its Session itself (it
// knows the trial); this catches what escapes.
int run_node(const std::string& component, CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace quell
