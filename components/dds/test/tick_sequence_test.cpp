// The tick-level rule: only the next tick is accepted; duplicates, stale, foreign, wrong-trial,
// out-of-range and invalid samples are dropped and counted; a gap is reported as such.
#include "quell/lockstep/tick_sequence.hpp"

#include <gtest/gtest.h>

namespace quell::lockstep {
namespace {

TEST(TickSequence, AcceptsTicksInOrderOnly) {
  TickSequence seq(4, "PlantState");
  seq.start_trial(2, 10);
  EXPECT_EQ(seq.classify(4, 2, 0, true), Verdict::kAccept);
  EXPECT_EQ(seq.classify(4, 2, 1, true), Verdict::kAccept);
  EXPECT_EQ(seq.next_tick(), 2u);
  EXPECT_EQ(seq.classify(4, 2, 1, true), Verdict::kDuplicate);
  EXPECT_EQ(seq.classify(4, 2, 0, true), Verdict::kStale);
  EXPECT_EQ(seq.classify(4, 2, 4, true), Verdict::kGap);
  EXPECT_EQ(seq.next_tick(), 2u) << "a gap does not advance";
  EXPECT_EQ(seq.gap_message(4), "PlantState: expected tick 2 of trial 2, got 4 (2 missing)");
  EXPECT_EQ(seq.dropped().duplicate, 1u);
  EXPECT_EQ(seq.dropped().stale, 1u);
}

TEST(TickSequence, ChecksRobotThenValidityThenTrialThenRange) {
  TickSequence seq(1, "JointTorque");
  seq.start_trial(3, 100);
  EXPECT_EQ(seq.classify(2, 3, 0, false), Verdict::kForeign);
  EXPECT_EQ(seq.classify(1, 3, 50, false), Verdict::kInvalid) << "a NaN stamped in the future is no gap";
  EXPECT_EQ(seq.classify(1, 9, 50, true), Verdict::kWrongTrial);
  EXPECT_EQ(seq.classify(1, 3, 100, true), Verdict::kOutOfRange);
  EXPECT_EQ(seq.classify(1, 3, 0, true), Verdict::kAccept);
  const auto& d = seq.dropped();
  EXPECT_EQ(d.foreign, 1u);
  EXPECT_EQ(d.invalid, 1u);
  EXPECT_EQ(d.wrong_trial, 1u);
  EXPECT_EQ(d.out_of_range, 1u);
  EXPECT_EQ(drop_text(d), "1 wrong trial, 1 out of range, 1 invalid, 1 foreign");
}

TEST(TickSequence, ANewTrialRestartsAtZeroAndResetsCounts) {
  TickSequence seq(0, "Acceleration");
  seq.start_trial(0, 3);
  for (uint32_t n = 0; n < 3; ++n) EXPECT_EQ(seq.classify(0, 0, n, true), Verdict::kAccept);
  EXPECT_EQ(seq.classify(0, 0, 2, true), Verdict::kDuplicate);
  seq.start_trial(1, 3);
  EXPECT_EQ(seq.dropped().duplicate, 0u);
  EXPECT_EQ(seq.classify(0, 0, 0, true), Verdict::kWrongTrial) << "the old trial's samples are refused";
  EXPECT_EQ(seq.classify(0, 1, 0, true), Verdict::kAccept);
}

TEST(DropCounts, AccumulateAndDescribe) {
  quell_DropCounts total{};
  EXPECT_EQ(drop_text(total), "none");
  quell_DropCounts a{};
  a.duplicate = 2;
  a.invalid = 3;
  accumulate(total, a);
  accumulate(total, a);
  EXPECT_EQ(drop_text(total), "4 duplicate, 6 invalid");
}

}  // namespace
}  // namespace quell::lockstep
