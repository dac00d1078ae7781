// Ticks computed where their inputs arrive: in the readers' data-available listener, which
// Cyclone runs in its receive thread, rather than on a node thread that the receive thread
// would have to wake: a futex wake and a thread switch per tick and per hop are a large part of
// a tick on two cores (docs/performance.md); the plant, the servo and a TVIST shaper each save
// one per tick.
//
// What runs in the listener must never wait on DDS: the receive thread it blocks is the one
// that takes the acknowledgements a blocked writer waits for. Work that may wait (the plant's
// batched copy, whose readers take 32 ticks at a time) is handed to the node's thread through
// `on_thread`, which the listener wakes with wake().
//
// The node's thread sets each trial up, then run() watches it: stalls (with the input's own
// timeout and message), errors thrown by `advance` in the listener, peers' faults
// (Session::service) and signals (ShutdownGuard).
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <initializer_list>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "quell/lockstep/session.hpp"

namespace quell::lockstep {

class TicksOnArrival {
 public:
  struct Trial {
    uint32_t tick_count = 0;
    // Under the lock, in the listener or on the node's thread: computes every tick whose
    // inputs are in, and returns the next tick to compute (tick_count: the trial's last is done).
    // What it throws ends the trial with that error.
    std::function<uint32_t()> advance;
    // On the node's thread, lock not held, at each wake-up (wake(), every kServicePeriod, and
    // once after the last tick): work that may wait. Returns whether it did any (which restarts
    // the stall clock: its waiting is not the inputs'). Empty: none.
    std::function<bool()> on_thread;
    // For no progress at tick n: how long is a stall, and the error naming what is missing
    // (called under the lock).
    std::function<std::chrono::milliseconds(uint32_t)> timeout_for;
    std::function<std::string(uint32_t)> timeout_message;
  };

  // Sets the data-available listener of these readers (for this object's lifetime).
  explicit TicksOnArrival(std::initializer_list<dds_entity_t> readers);
  TicksOnArrival(const TicksOnArrival&) = delete;
  TicksOnArrival& operator=(const TicksOnArrival&) = delete;
  ~TicksOnArrival();

  // Runs one trial's ticks; returns once the last is done and on_thread has run after it.
  // Throws what `advance` or `on_thread` threw, LockstepError on a stall, and what
  // session.service() throws. `tick` follows the ticks done. The listener touches nothing of
  // the trial once this returns or throws.
  void run(Session& session, const Trial& trial, uint32_t& tick);

  // From `advance`: have the node's thread run on_thread soon.
  void wake();

  static constexpr auto kServicePeriod = std::chrono::milliseconds(20);

 private:
  static void on_data(dds_entity_t reader, void* arg);
  void advance_or_fail();  // under mutex_
  void deactivate();

  std::vector<dds_entity_t> readers_;
  std::mutex mutex_;  // the listener and the node's thread; held briefly by both
  std::condition_variable wakeup_;
  bool active_ = false;  // the listener calls advance only while set
  bool woken_ = false;
  const Trial* trial_ = nullptr;
  uint32_t next_ = 0;
  std::optional<std::string> error_;
};

// A sample that a listener could not write without waiting (TickOutput::try_write false), kept
// for the node's thread; the listener computes no further tick while one is held.
template <class T>
class HeldBack {
 public:
  [[nodiscard]] bool holding() const {
    const std::lock_guard lock(mutex_);
    return sample_.has_value();
  }
  void hold(const T& sample) {
    const std::lock_guard lock(mutex_);
    sample_ = sample;
  }
  // On the node's thread: writes the held sample, waiting as TickOutput::write does (and
  // throwing its error). Returns whether there was one.
  template <class Output>
  bool write_to(const Output& output) {
    std::optional<T> sample;
    {
      const std::lock_guard lock(mutex_);
      sample = sample_;
    }
    if (!sample) return false;
    output.write(*sample);
    const std::lock_guard lock(mutex_);
    sample_.reset();
    return true;
  }

 private:
  mutable std::mutex mutex_;  // the listener and the node's thread
  std::optional<T> sample_;
};

}  // namespace quell::lockstep
