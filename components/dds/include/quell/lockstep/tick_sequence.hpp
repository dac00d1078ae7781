// The tick-level rule of the cycle handshake, as pure logic: a node computes tick n only from
// inputs stamped n. Each arriving sample is classified; duplicates, stale and foreign samples
// are dropped and counted, a gap is an error, never a silent guess.
#pragma once

#include <cstdint>
#include <string>

#include "Common.h"

namespace quell::lockstep {

enum class Verdict {
  kAccept,      // the next expected tick of this trial
  kForeign,     // another robot's sample
  kInvalid,     // a field not finite or out of range
  kWrongTrial,  // stamped with another trial
  kOutOfRange,  // tick at or beyond the trial's tick count
  kDuplicate,   // the tick accepted last, again
  kStale,       // older than the tick accepted last
  kGap,         // newer than the next expected tick: samples are missing
};

const char* to_string(Verdict verdict) noexcept;

class TickSequence {
 public:
  TickSequence(uint32_t robot, std::string stream) : robot_(robot), stream_(std::move(stream)) {}

  // Starts a trial: the next accepted tick is 0; the drop counters restart.
  void start_trial(uint32_t trial, uint32_t tick_count);

  // Classifies one sample and counts it. kAccept advances the expected tick. The order of the
  // checks is part of the contract: robot, validity, trial, range, then the tick itself, so a
  // NaN sample stamped with a future tick is dropped as invalid, not taken for a gap.
  Verdict classify(uint32_t robot, uint32_t trial, uint32_t tick, bool valid);

  [[nodiscard]] uint32_t next_tick() const noexcept { return next_; }
  [[nodiscard]] uint32_t trial() const noexcept { return trial_; }
  [[nodiscard]] uint32_t tick_count() const noexcept { return tick_count_; }
  [[nodiscard]] const quell_DropCounts& dropped() const noexcept { return dropped_; }
  [[nodiscard]] const std::string& stream() const noexcept { return stream_; }

  // Text of a gap: "PlantState: expected tick 12 of trial 3, got 15 (3 missing)".
  [[nodiscard]] std::string gap_message(uint32_t got_tick) const;

 private:
  uint32_t robot_;
  std::string stream_;
  uint32_t trial_ = 0;
  uint32_t tick_count_ = 0;
  uint32_t next_ = 0;
  quell_DropCounts dropped_{};
};

// Adds the counters of `b` to `a`.
void accumulate(quell_DropCounts& a, const quell_DropCounts& b) noexcept;
// "2 duplicate, 3 invalid" (only the non-zero ones), or "none".
std::string drop_text(const quell_DropCounts& counts);

}  // namespace quell::lockstep
