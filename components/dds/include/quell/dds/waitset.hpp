// A waitset with a timeout and a SIGINT/SIGTERM guard (the Cyclone examples' pattern, with
// the signal taken on a thread of our own so that no DDS call runs in a signal handler).
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <vector>

#include "quell/dds/entities.hpp"
#include "quell/dds/participant.hpp"

namespace quell::dds {

// Process-wide: call install() at the top of main, before any thread (Cyclone's included)
// starts, so that every thread inherits the blocked SIGINT/SIGTERM and only our thread takes
// them. Every WaitSet then wakes up, and throws ShutdownRequested, on either signal.
// `take_sigint` false (a node the launcher supervises): SIGINT is ignored, SIGTERM alone stops
// it, so that a terminal's Ctrl-C, sent to the whole foreground group, reaches the launcher,
// which stops its nodes in order.
class ShutdownGuard {
 public:
  static void install(bool take_sigint = true);
  // The signal received, or 0.
  static int requested() noexcept;
  // Behave as if `signal_number` arrived (tests; a node stopping itself).
  static void request(int signal_number);
  // Forget a request (tests only).
  static void clear() noexcept;

 private:
  friend class WaitSet;
  static void attach(dds_entity_t guard_condition);
  static void detach(dds_entity_t guard_condition);
};

class WaitSet {
 public:
  using Clock = std::chrono::steady_clock;

  explicit WaitSet(const Participant& participant);
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;
  ~WaitSet();

  // Wakes the waitset when `entity` triggers (a read condition, or an entity whose status
  // mask is set); `token` is what wait() reports for it.
  void attach(dds_entity_t entity, dds_attach_t token);
  void detach(dds_entity_t entity);

  // Blocks until something attached triggers or `deadline` passes; returns the tokens of the
  // triggered entities (empty on timeout). Throws ShutdownRequested on SIGINT/SIGTERM.
  const std::vector<dds_attach_t>& wait_until(Clock::time_point deadline);

 private:
  Entity waitset_;
  Entity shutdown_;
  std::vector<dds_attach_t> triggered_;
};

}  // namespace quell::dds
