// The tick-level handshake on one lockstep stream: TickInput delivers exactly the sample
// stamped with the tick asked for; TickOutput writes one sample per tick, starting only once
// every reader of this robot's trial has matched.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "quell/dds/entities.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_sequence.hpp"
#include "quell/lockstep/validate.hpp"

namespace quell::lockstep {

using dds::matched_identities;

// Waits (servicing the session) until `satisfied()` or the session's ready timeout, then
// throws LockstepError with `what_missing()`.
template <class Satisfied, class Missing>
void await_condition(Session& session, Satisfied&& satisfied, Missing&& what_missing) {
  const auto deadline = Session::Clock::now() + session.params().ready_timeout;
  // Matching is not a DDS event we attach to: poll it at a short period.
  constexpr auto kPoll = std::chrono::milliseconds(5);
  while (!satisfied()) {
    if (Session::Clock::now() >= deadline) throw dds::LockstepError(what_missing());
    session.wait_until(std::min(deadline, Session::Clock::now() + kPoll));
  }
}

// How a reader's process is woken. On the plant-servo path every sample matters at once
// (kEverySample). A consumer off that path (the accelerometer, the learner, a shaper that reads
// no positions) loses nothing by taking its samples kWakeBatch at a time (kInBatches): a query
// condition fires only for the last tick of each batch (and, near the trial's end, for every
// tick), so its process wakes once per batch instead of once per tick, and leaves the cores to
// the plant and the servo. What it computes is unchanged: it still takes every tick in order.
enum class Wake { kEverySample, kInBatches };

// The stream's name in messages: the topic, and which copy of it.
inline std::string stream_name(std::string_view topic, dds::qos::Partition partition) {
  return std::string(topic) + (partition == dds::qos::Partition::kRobotBatched ? " (batched copy)" : "");
}
inline constexpr uint32_t kWakeBatch = 32;  // ≪ the 256 samples a writer may run ahead

template <dds::TickStamped T>
class TickInput {
 public:
  TickInput(Session& session, const dds::Topic<T>& topic, Wake wake = Wake::kEverySample,
            dds::qos::Partition partition = dds::qos::Partition::kRobot)
      : session_(session),
        own_topic_(filtered_topic(session, foreign_)),
        reader_(session.participant(), own_topic_,
                dds::qos::lockstep_reader(session.params().robot, partition)
                    .identity(session.params().component, session.params().robot)),
        condition_(dds::check(dds_create_readcondition(reader_.handle(), DDS_ANY_STATE), "dds_create_readcondition",
                              topic.name())),
        sequence_(session.params().robot, stream_name(topic.name(), partition)) {
    set_wake(wake);
  }
  TickInput(const TickInput&) = delete;
  TickInput& operator=(const TickInput&) = delete;
  ~TickInput() {
    if (attached_ != 0) session_.waitset().detach(attached_);
  }

  // Before READY: a writer for this robot (or an anonymous tool) has matched.
  void await_matched() {
    const uint32_t robot = session_.params().robot;
    await_condition(
        session_,
        [&] {
          for (const auto& id : matched_identities(reader_.handle(), true)) {
            if (id.robot == robot || id.component.empty()) return true;
          }
          return false;
        },
        [&] {
          return "no writer of " + sequence_.stream() + " for robot " + std::to_string(robot) +
                 " matched within the ready timeout";
        });
  }

  // Between trials: how the next one wakes this reader's process.
  void set_wake(Wake wake) {
    batches_ = wake == Wake::kInBatches;
    if (batches_ && batch_condition_.handle() == 0) {
      batch_condition_ =
          dds::Entity(dds::check(dds_create_querycondition(reader_.handle(), DDS_ANY_STATE, &ends_a_batch),
                                 "dds_create_querycondition", sequence_.stream()));
    }
    attach(batches_ ? batch_condition_.handle() : condition_.handle());
  }

  // Until the next await(): this reader wakes nobody, however many samples wait in it (a
  // shaper under TVIST takes the batched PlantState copy only at the trial's end).
  void pause_wakes() { attach(0); }

  void start_trial(uint32_t trial, uint32_t tick_count) {
    sequence_.start_trial(trial, tick_count);
    foreign_at_start_ = foreign_.count.load();
    tick_count_ = tick_count;
    first_invalid_.clear();
    queue_.clear();
    popped_ = false;
    consumed_ = 0;
  }

  // The sample stamped with `tick` if it has arrived, else nullptr; never waits (ticks in
  // order, as for await). For a caller that is woken by the reader's data-available listener
  // and takes its ticks there: the same checks, drops and gap errors as await(), without the
  // stall timeout, which that caller keeps itself (timeout_for, timeout_message).
  const T* try_take(uint32_t tick) {
    begin_take(tick);
    drain();
    return queue_.empty() ? nullptr : &hand_out();
  }
  [[nodiscard]] std::chrono::milliseconds timeout_for(uint32_t tick) const {
    return tick == 0 ? session_.params().ready_timeout : session_.params().stall_timeout;
  }
  // The error for no `tick` within timeout_for(tick): names the writers.
  [[nodiscard]] std::string timeout_message(uint32_t tick) const {
    std::string writers = join([&] {
      std::vector<std::string> names;
      for (const auto& id : matched_identities(reader_.handle(), true)) {
        if (id.robot == session_.params().robot || id.component.empty())
          names.push_back(id.component.empty() ? "an unnamed writer" : id.component);
      }
      return names;
    }());
    return "no " + sequence_.stream() + " for tick " + std::to_string(tick) + " of trial " +
           std::to_string(sequence_.trial()) + " within " + std::to_string(timeout_for(tick).count()) + " ms from " +
           (writers.empty() ? std::string("any writer (none matched)") : writers) + ": stalled or died";
  }

  // The sample stamped with `tick` (ticks are asked for in order 0, 1, ...). Throws
  // LockstepError on a gap, on no input within the stall timeout (naming the writers), or
  // when a peer fails. Tick 0 may take up to the ready timeout: it waits for every
  // component upstream to see RUNNING, match its readers and prepare its trial, which on a
  // loaded machine takes longer than a steady tick ever may. A peer that dies meanwhile is
  // still named within the stall timeout, through its liveliness (PeerTable).
  const T& await(uint32_t tick) {
    begin_take(tick);
    const auto deadline = Session::Clock::now() + timeout_for(tick);
    drain();
    if (attached_ == 0) attach(condition_.handle());  // after pause_wakes()
    if (queue_.empty() && batches_) {
      // The batch that holds `tick` ends at its last tick, unless the trial ends first.
      const uint32_t batch_end = tick | (kWakeBatch - 1);
      attach(batch_end < tick_count_ ? batch_condition_.handle() : condition_.handle());
    }
    while (queue_.empty()) {
      session_.service();
      if (Session::Clock::now() >= deadline) throw dds::LockstepError(timeout_message(tick));
      ++waits_;
      session_.wait_until(deadline);
      drain();
    }
    return hand_out();
  }

  [[nodiscard]] quell_DropCounts dropped() const noexcept {
    quell_DropCounts d = sequence_.dropped();
    d.foreign += static_cast<uint32_t>(foreign_.count.load() - foreign_at_start_);
    return d;
  }
  // How often await() blocked since this reader was made (kInBatches: about once per batch).
  [[nodiscard]] uint64_t waits() const noexcept { return waits_; }
  // What this trial's drops were, for a DONE Status: empty when none, else the counts and why
  // the first invalid sample was refused.
  [[nodiscard]] std::string drop_note() const {
    const auto d = dropped();
    if (d.duplicate + d.stale + d.wrong_trial + d.out_of_range + d.invalid + d.foreign == 0) return {};
    return sequence_.stream() + " dropped " + drop_text(d) +
           (first_invalid_.empty() ? "" : " (first invalid: " + first_invalid_ + ")");
  }
  [[nodiscard]] const dds::Reader<T>& reader() const noexcept { return reader_; }

 private:
  // Other robots' samples are dropped as they arrive, in the receive thread (a Cyclone topic
  // filter, on a topic entity of this reader's own): they take no room in the history and
  // wake nobody. Counted as foreign. Quell's other robots publish in partitions of their own
  // (qos::robot_partition) and never reach this reader; what the filter still meets is a
  // tool that writes another robot's samples into this robot's partition.
  struct ForeignFilter {
    uint32_t robot = 0;
    std::atomic<uint64_t> count{0};
  };
  static bool same_robot(const void* sample, void* arg) {
    auto* filter = static_cast<ForeignFilter*>(arg);
    if (static_cast<const T*>(sample)->robot == filter->robot) return true;
    filter->count.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  static dds::Topic<T> filtered_topic(Session& session, ForeignFilter& filter) {
    dds::Topic<T> topic(session.participant());
    filter.robot = session.params().robot;
    dds_topic_filter f{};
    f.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
    f.f.sample_arg = &same_robot;
    f.arg = &filter;
    dds::check(dds_set_topic_filter_extended(topic.handle(), &f), "dds_set_topic_filter_extended", topic.name());
    return topic;
  }

  static bool ends_a_batch(const void* sample) {
    return (static_cast<const T*>(sample)->tick % kWakeBatch) == kWakeBatch - 1;
  }

  void attach(dds_entity_t condition) {
    if (condition == attached_) return;
    if (attached_ != 0) session_.waitset().detach(attached_);
    if (condition != 0) session_.waitset().attach(condition, static_cast<dds_attach_t>(condition));
    attached_ = condition;
  }

  void drain() {
    reader_.take_each([&](const T& sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const auto reason = invalid_reason(sample);
      switch (sequence_.classify(sample.robot, sample.trial, sample.tick, !reason)) {
        case Verdict::kAccept:
          queue_.push_back(sample);
          break;
        case Verdict::kGap:
          throw dds::LockstepError(sequence_.gap_message(sample.tick));
        case Verdict::kInvalid:
          if (first_invalid_.empty()) first_invalid_ = "tick " + std::to_string(sample.tick) + ": " + *reason;
          break;
        default:
          break;  // dropped and counted
      }
    });
  }

  // await() and try_take(): ticks in order; the sample handed out last is dropped now.
  void begin_take(uint32_t tick) {
    if (tick != consumed_) {
      throw dds::LockstepError(sequence_.stream() + ": tick " + std::to_string(tick) +
                               " asked for out of order (next is " + std::to_string(consumed_) + ")");
    }
    if (!queue_.empty() && popped_) {
      queue_.pop_front();
      popped_ = false;
    }
  }
  // The front sample, which stays valid until the next await() or try_take().
  const T& hand_out() {
    ++consumed_;
    popped_ = true;
    return queue_.front();
  }

  Session& session_;
  ForeignFilter foreign_;
  uint64_t foreign_at_start_ = 0;
  dds::Topic<T> own_topic_;  // before reader_: the filter is set before the reader exists
  dds::Reader<T> reader_;
  dds::Entity condition_;
  dds::Entity batch_condition_;  // made when first asked for
  bool batches_ = false;
  dds_entity_t attached_ = 0;  // the one of the two on the session's waitset
  TickSequence sequence_;
  uint32_t tick_count_ = 0;
  uint64_t waits_ = 0;
  std::deque<T> queue_;
  std::string first_invalid_;
  uint32_t consumed_ = 0;
  bool popped_ = false;
};

// How a TickOutput sends. On the plant-servo path a sample is sent as it is written
// (kEveryTick). A writer whose readers take kWakeBatch ticks at a time anyway (the
// accelerometer's Acceleration), or that runs ahead of its reader by more than a batch (a
// shaper without TVIST), sends each batch's ticks as one datagram (kInBatches): the batch's last
// tick, or the trial's, sends it. Every datagram costs a send and a receive-thread wake-up on a
// machine whose cores the plant and the servo need.
enum class Send { kEveryTick, kInBatches };

// Where an output is written from. kListener: also from a data-available listener, in Cyclone's
// receive thread, which must never wait (it takes the acknowledgements a held-back writer
// waits for; docs/performance.md). Such a writer never blocks: try_write() says when readers
// hold it back, and the caller hands the sample to a thread, whose write() retries for up to
// kMaxBlockingTime, as a blocking writer would wait.
enum class WriteFrom { kThread, kListener };

// Two inputs' drop notes in one DONE text.
inline std::string join_drop_notes(const std::string& a, const std::string& b) {
  return a.empty() || b.empty() ? a + b : a + "; " + b;
}

template <dds::TickStamped T>
class TickOutput {
 public:
  // `send` kInBatches makes a writer that can gather (set_send switches it per trial); a
  // kEveryTick one always sends at once.
  TickOutput(Session& session, const dds::Topic<T>& topic, uint32_t input_bit, Send send = Send::kEveryTick,
             dds::qos::Partition partition = dds::qos::Partition::kRobot, WriteFrom from = WriteFrom::kThread)
      : session_(session),
        writer_(session.participant(), topic, writer_qos(session, partition, from),
                send == Send::kInBatches ? dds::Sending::kUntilFlush : dds::Sending::kImmediate),
        input_bit_(input_bit),
        stream_(stream_name(topic.name(), partition)),
        send_(send),
        from_(from) {}

  // Between trials, for a writer made with kInBatches: whether the next trial gathers.
  void set_send(Send send) {
    if (send == Send::kInBatches && writer_.sending() != dds::Sending::kUntilFlush) {
      throw std::logic_error(stream_ + ": set_send(kInBatches) on a writer made to send every tick");
    }
    send_ = send;
  }

  // The trial's tick count: its last tick always sends (enter_trial sets it).
  void start_trial(uint32_t tick_count) noexcept { tick_count_ = tick_count; }

  // After RUNNING(trial): every component of the trial that reads this stream has matched.
  void await_readers(uint32_t trial) {
    const uint32_t robot = session_.params().robot;
    std::vector<std::string> required;
    auto candidates = session_.trial_components(trial);
    candidates.push_back(session_.params().coordinator);
    for (const auto& name : candidates) {
      const auto* peer = session_.peers().find(name);
      if (peer != nullptr && (peer->inputs & input_bit_) != 0) required.push_back(name);
    }
    auto missing = [&] {
      std::vector<std::string> absent = required;
      for (const auto& id : matched_identities(writer_.handle(), false)) {
        if (id.robot != robot) continue;
        std::erase(absent, id.component);
      }
      return absent;
    };
    await_condition(
        session_, [&] { return missing().empty(); },
        [&] { return stream_ + " readers of " + join(missing()) + " did not match within the ready timeout"; });
  }

  // Writes one tick. A reader that does not acknowledge (a keep-all tool with a sample limit
  // that stops taking, or a process that is stopped) holds a reliable keep-all writer back;
  // after the maximum blocking time that is an error naming the readers, not a silent stall.
  // Quell's own readers have no sample limit (qos.hpp) and acknowledge as samples arrive.
  void write(const T& sample) const {
    if (from_ == WriteFrom::kListener) {
      // Not from the listener: a thread, which may wait (see WriteFrom).
      const auto deadline = Session::Clock::now() + dds::qos::kMaxBlockingTime;
      while (!try_write(sample)) {
        if (Session::Clock::now() >= deadline) throw blocked(sample.tick);
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      return;
    }
    try {
      writer_.write(sample);
    } catch (const dds::DdsError& e) {
      if (e.code() != DDS_RETCODE_TIMEOUT) throw;
      throw blocked(sample.tick);
    }
    sent(sample);
  }

  // For a kListener output: writes unless readers hold the writer back (then false, nothing
  // written). Never waits.
  [[nodiscard]] bool try_write(const T& sample) const {
    const dds_return_t rc = dds_write(writer_.handle(), &sample);
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    dds::check(rc, "dds_write", stream_.c_str());
    sent(sample);
    return true;
  }
  [[nodiscard]] const dds::Writer<T>& writer() const noexcept { return writer_; }

 private:
  static dds::Qos writer_qos(const Session& session, dds::qos::Partition partition, WriteFrom from) {
    dds::Qos q = dds::qos::lockstep_writer(session.params().robot, session.params().liveliness_lease, partition);
    if (from == WriteFrom::kListener) dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, 0);
    q.identity(session.params().component, session.params().robot);
    return q;
  }

  void sent(const T& sample) const {
    const bool ends_batch = (sample.tick + 1) % kWakeBatch == 0 || sample.tick + 1 >= tick_count_;
    if (send_ == Send::kEveryTick || ends_batch) writer_.flush();
  }

  // The error of a write held back for kMaxBlockingTime: names the readers.
  [[nodiscard]] dds::LockstepError blocked(uint32_t tick) const {
    std::vector<std::string> readers;
    for (const auto& id : matched_identities(writer_.handle(), false)) {
      readers.push_back(id.component.empty() ? "an unnamed reader" : id.component);
    }
    return dds::LockstepError(stream_ + ": writing tick " + std::to_string(tick) + " blocked for " +
                              std::to_string(dds::qos::kMaxBlockingTime.count()) +
                              " s: a reader stopped taking samples (readers: " + join(readers) + ")");
  }

  Session& session_;
  dds::Writer<T> writer_;
  uint32_t input_bit_;
  std::string stream_;
  Send send_;
  WriteFrom from_;
  uint32_t tick_count_ = 0;  // none known: every tick sends
};

}  // namespace quell::lockstep
