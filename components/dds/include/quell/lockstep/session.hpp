// The trial-level cycle handshake over the Status and Trial topics.
//
//   coordinator (learner)             every other component
//   publish Trial k          ───────▶ await_trial() → k, prepares, matches its streams
//                            ◀─────── report(READY, k)
//   await_all(READY, k)               await_start(k)
//   report(RUNNING, k)       ───────▶ (every listed peer ready, every reader matched)
//                                     ticks 0 .. tick_count-1 (TickInput / TickOutput)
//   await_all(DONE, k)       ◀─────── report(DONE, k) or report(ERROR, k, why)
//   ... next trial ...  report(FINISHED) ───▶ await_trial() → nullopt: exit
//
// While any of these waits, the session watches its peers (PeerTable): a peer that reports
// ERROR, loses liveliness for longer than the grace, or leaves, ends the wait with a
// LockstepError naming it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "quell/dds/entities.hpp"
#include "quell/dds/waitset.hpp"
#include "quell/identity_tag.hpp"
#include "quell/lockstep/peer_table.hpp"

namespace quell::lockstep {

using namespace std::chrono_literals;

struct SessionParams {
  uint32_t robot = 0;
  std::string component;                // this process's role: plant, servo, ...
  std::string coordinator = "learner";  // who publishes Trial and RUNNING/FINISHED
  uint32_t inputs = 0;                  // quell_INPUT_* bits this component reads
  // A peer silent this long (no input, no liveliness) has died or stalled. With the 400 ms
  // lease, a dead peer is named about 1 s after it died, in every process.
  std::chrono::milliseconds stall_timeout = 1000ms;
  std::chrono::milliseconds liveliness_lease = dds::kDefaultLivelinessLease;
  // How long to wait for a trial, for peers to become ready, for streams to match.
  std::chrono::milliseconds ready_timeout = 60000ms;
};

class Session {
 public:
  using Clock = std::chrono::steady_clock;

  Session(dds::Participant& participant, SessionParams params);
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  ~Session();

  [[nodiscard]] const SessionParams& params() const noexcept { return params_; }
  // Between trials: the quell_INPUT_* bits the next report() publishes (a shaper reads the
  // primary PlantState stream only under TVIST).
  void set_inputs(uint32_t inputs) noexcept { params_.inputs = inputs; }
  [[nodiscard]] dds::Participant& participant() noexcept { return participant_; }
  [[nodiscard]] dds::WaitSet& waitset() noexcept { return waitset_; }
  [[nodiscard]] const PeerTable& peers() const noexcept { return peers_; }

  // Publishes this component's Status. A thread of the session writes it again every half of
  // the liveliness lease, so that a paused process's lost liveliness comes back (Cyclone revives
  // a writer only when it sends data; docs/architecture.md "The deterministic cycle handshake").
  void report(quell_StatusState state, uint32_t trial, const std::string& text = {}, uint32_t ticks_done = 0,
              const quell_DropCounts& dropped = {});

  // Node side. The next Trial for this robot (number above the last one returned), or
  // nullopt once the coordinator has FINISHED. A Trial for this robot that fails
  // invalid_reason (validate.hpp) throws LockstepError naming its writer and the field, here
  // or from service() when it arrives during a trial.
  std::optional<quell_Trial> await_trial();
  // Node side: returns when the coordinator has started `trial` and every component it
  // listed has reported for it.
  void await_start(uint32_t trial);

  // Coordinator side: returns when every one of `components` has reported `state` (or, for
  // READY, a later state) for `trial`; throws LockstepError naming the missing ones after
  // `timeout`, or at once when a peer fails.
  void await_all(quell_StatusState state, uint32_t trial, const std::vector<std::string>& components,
                 std::chrono::milliseconds timeout);

  // Waits until something attached to the waitset triggers or `deadline` passes, then
  // services the Status reader. Throws LockstepError on a peer's fault, ShutdownRequested on
  // a signal. Lockstep inputs attach their read conditions to this waitset.
  void wait_until(Clock::time_point deadline);
  // Reads the Status topic and liveliness; throws LockstepError on a peer's fault.
  void service();

  // Components listed in the coordinator's RUNNING text for `trial` (empty until seen).
  [[nodiscard]] std::vector<std::string> trial_components(uint32_t trial) const;

 private:
  void drain_trials();
  [[nodiscard]] std::string writer_name(const dds_sample_info_t& info) const;

  dds::Participant& participant_;
  SessionParams params_;
  PeerTable peers_;
  dds::Topic<quell_Status> status_topic_;
  dds::Topic<quell_Trial> trial_topic_;
  dds::Writer<quell_Status> status_writer_;
  dds::Reader<quell_Status> status_reader_;
  dds::Reader<quell_Trial> trial_reader_;
  dds::Entity trial_condition_;
  dds::Entity status_condition_;
  dds::WaitSet waitset_;
  std::optional<quell_Trial> pending_trial_;
  std::optional<uint32_t> last_trial_;
  void restate_statuses(const std::stop_token& stop);
  std::mutex status_mutex_;                    // report() and the restating thread: writes in order
  std::condition_variable_any restate_timer_;  // never notified: a sleep that a stop ends
  std::optional<quell_Status> last_status_;
  std::jthread restater_;  // last: stopped before anything it uses is destroyed
};

// Coordinator side of the Trial topic.
class TrialPublisher {
 public:
  explicit TrialPublisher(dds::Participant& participant);
  void publish(const quell_Trial& trial) const { writer_.write(trial); }

 private:
  dds::Topic<quell_Trial> topic_;
  dds::Writer<quell_Trial> writer_;
};

// Joins names with commas (the RUNNING text) and splits them again.
inline std::string join(const std::vector<std::string>& names) { return join_names(names); }
inline std::vector<std::string> split(const std::string& text) { return split_names(text); }

// Copies `text` into a bounded IDL string field, truncating.
template <std::size_t N>
void copy_text(char (&field)[N], const std::string& text) {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  text.copy(field, n);
  field[n] = '\0';
}

}  // namespace quell::lockstep
