// A trial's ticks run in the DDS receive thread, as their inputs arrive.
//
// A waitset costs every hop of the lockstep two thread wake-ups: Cyclone's receive thread,
// which stores the sample and signals, then the process's own thread, which takes it. On this
// kind of machine (a VM of two vCPUs that halt when idle) the second wake-up is ~20 µs: ddsperf
// ping/pong measures 12 µs one way with a listener and 33 µs with a waitset. A component on the
// plant-servo path therefore computes each tick in a data-available listener of its inputs:
// `try_tick(n)` is called whenever a sample arrives and does tick n if every input of n is
// there (TickInput::has), writing its outputs from the receive thread.
//
// The component's own thread meanwhile watches the trial as before: its peers (Status,
// liveliness) and the stall timeout, which runs from the last tick done. What a tick throws
// ends the trial there and is rethrown by run(). The ticks are the same pure function of the
// stamped inputs, so every digest is unchanged; only the thread that computes them differs.
//
// Only for components whose outputs never block: a write that waits for a reader's
// acknowledgement would hold the receive thread that has to deliver it.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "quell/dds/entities.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_io.hpp"

namespace quell::lockstep {

class TicksOnArrival {
 public:
  // Listens on the readers of `inputs` (TickInputs, then woken by the listener only) for the
  // lifetime of this object.
  template <class... Inputs>
  explicit TicksOnArrival(Session& session, Inputs&... inputs)
      : TicksOnArrival(session, std::vector<dds_entity_t>{(inputs.set_wake(Wake::kByListener), inputs.reader_handle())...}) {}
  TicksOnArrival(const TicksOnArrival&) = delete;
  TicksOnArrival& operator=(const TicksOnArrival&) = delete;
  ~TicksOnArrival();

  // Runs ticks `tick` .. `count`−1: `try_tick(n)` returns false while an input of tick n is
  // missing. Returns when all are done, counting `tick` up as they are; throws what a tick
  // threw, a peer's fault (Session), or, after the stall timeout (the ready timeout for tick
  // 0) without a tick done, LockstepError(stall_message(n)).
  void run(uint32_t& tick, uint32_t count, const std::function<bool(uint32_t)>& try_tick,
           const std::function<std::string(uint32_t)>& stall_message);

 private:
  TicksOnArrival(Session& session, const std::vector<dds_entity_t>& readers);
  static void on_data_available(dds_entity_t reader, void* self);
  void pump();  // with mutex_ held

  Session& session_;
  std::vector<dds_entity_t> readers_;
  dds::Entity woken_;  // a guard condition on the session's waitset: the trial ended
  std::mutex mutex_;
  // Set by run() for the trial, read by the listener: all under mutex_.
  bool armed_ = false;
  uint32_t* tick_ = nullptr;
  uint32_t count_ = 0;
  const std::function<bool(uint32_t)>* try_tick_ = nullptr;
  std::exception_ptr failure_;
  std::atomic<int64_t> last_progress_ns_{0};
};

}  // namespace quell::lockstep
