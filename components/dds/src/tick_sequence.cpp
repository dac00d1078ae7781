#include "quell/lockstep/tick_sequence.hpp"

namespace quell::lockstep {

const char* to_string(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::kAccept:
      return "accept";
    case Verdict::kForeign:
      return "foreign";
    case Verdict::kInvalid:
      return "invalid";
    case Verdict::kWrongTrial:
      return "wrong trial";
    case Verdict::kOutOfRange:
      return "out of range";
    case Verdict::kDuplicate:
      return "duplicate";
    case Verdict::kStale:
      return "stale";
    case Verdict::kGap:
      return "gap";
  }
  return "?";
}

void TickSequence::start_trial(uint32_t trial, uint32_t tick_count) {
  trial_ = trial;
  tick_count_ = tick_count;
  next_ = 0;
  dropped_ = {};
}

Verdict TickSequence::classify(uint32_t robot, uint32_t trial, uint32_t tick, bool valid) {
  if (robot != robot_) {
    ++dropped_.foreign;
    return Verdict::kForeign;
  }
  if (!valid) {
    ++dropped_.invalid;
    return Verdict::kInvalid;
  }
  if (trial != trial_) {
    ++dropped_.wrong_trial;
    return Verdict::kWrongTrial;
  }
  if (tick >= tick_count_) {
    ++dropped_.out_of_range;
    return Verdict::kOutOfRange;
  }
  if (tick == next_) {
    ++next_;
    return Verdict::kAccept;
  }
  if (tick > next_) return Verdict::kGap;
  if (tick + 1 == next_) {
    ++dropped_.duplicate;
    return Verdict::kDuplicate;
  }
  ++dropped_.stale;
  return Verdict::kStale;
}

std::string TickSequence::gap_message(uint32_t got_tick) const {
  return stream_ + ": expected tick " + std::to_string(next_) + " of trial " + std::to_string(trial_) + ", got " +
         std::to_string(got_tick) + " (" + std::to_string(got_tick - next_) + " missing)";
}

void accumulate(quell_DropCounts& a, const quell_DropCounts& b) noexcept {
  a.duplicate += b.duplicate;
  a.stale += b.stale;
  a.wrong_trial += b.wrong_trial;
  a.out_of_range += b.out_of_range;
  a.invalid += b.invalid;
  a.foreign += b.foreign;
}

std::string drop_text(const quell_DropCounts& c) {
  std::string text;
  auto add = [&](uint32_t n, const char* what) {
    if (n == 0) return;
    if (!text.empty()) text += ", ";
    text += std::to_string(n) + " " + what;
  };
  add(c.duplicate, "duplicate");
  add(c.stale, "stale");
  add(c.wrong_trial, "wrong trial");
  add(c.out_of_range, "out of range");
  add(c.invalid, "invalid");
  add(c.foreign, "foreign");
  return text.empty() ? "none" : text;
}

}  // namespace quell::lockstep
