// The random-move generator (random_move.hpp): reproducible, inside every limit, covering what
// it promises (1-3 segments of 0.5-2 s, 1-3 axes moving, 0-120 kg), and written to a trajectory
// file that reads back to the same move bit for bit.
#include "quell/motion/random_move.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "process.hpp"
#include "quell/units.hpp"

namespace quell::motion {
namespace {

TEST(RandomMove, OneSeedGivesOneMoveAndAnotherSeedAnother) {
  const RandomMove a = random_move(7), b = random_move(7), c = random_move(8);
  EXPECT_EQ(a.spec.points_rad, b.spec.points_rad);
  EXPECT_EQ(a.spec.durations_s, b.spec.durations_s);
  EXPECT_EQ(a.payload_kg, b.payload_kg);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_NE(a.spec.points_rad, c.spec.points_rad);
}

TEST(RandomMove, EveryMoveKeepsTheLimitsAndTheRangesAreCovered) {
  const JointLimits limits = JointLimits::defaults();
  std::set<std::size_t> segments, moving_counts;
  double lightest = 1e9, heaviest = -1, shortest = 1e9, longest = -1;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    const RandomMove m = random_move(seed);
    EXPECT_NO_THROW((void)Trajectory(m.spec, limits)) << seed;
    const auto& p = m.spec.points_rad;
    segments.insert(m.spec.durations_s.size());
    ASSERT_EQ(p.size(), m.spec.durations_s.size() + 1);
    std::size_t moving = 0;
    for (int i = 0; i < 3; ++i) {
      bool moved = false;
      for (const auto& q : p) moved = moved || q[i] != p.front()[i];
      EXPECT_EQ(moved, m.moving[static_cast<std::size_t>(i)]) << seed << " axis " << i;
      moving += moved;
    }
    moving_counts.insert(moving);
    for (double d : m.spec.durations_s) {
      EXPECT_GE(d, 0.5);
      EXPECT_LE(d, 2.0);
      shortest = std::min(shortest, d), longest = std::max(longest, d);
    }
    EXPECT_GE(m.payload_kg, 0);
    EXPECT_LE(m.payload_kg, 120);
    EXPECT_GE(m.noise_seed, 1u);
    lightest = std::min(lightest, m.payload_kg), heaviest = std::max(heaviest, m.payload_kg);
  }
  EXPECT_EQ(segments, (std::set<std::size_t>{1, 2, 3}));
  EXPECT_EQ(moving_counts, (std::set<std::size_t>{1, 2, 3}));
  EXPECT_LT(lightest, 5);
  EXPECT_GT(heaviest, 115);
  EXPECT_LT(shortest, 0.6);
  EXPECT_GT(longest, 1.9);
}

TEST(RandomMove, AMovesFileReadsBackToTheSameMoveBitForBit) {
  for (uint64_t seed : {1u, 2u, 3u, 1001u, 123456u}) {
    const RandomMove m = random_move(seed);
    const std::string path = test::test_dir() + "/random-" + std::to_string(seed) + ".toml";
    std::ofstream(path) << trajectory_file_text(m.spec);
    JointLimits limits = JointLimits::defaults();
    const TrajectorySpec read = load_trajectory_file(path, limits);
    EXPECT_EQ(read.name, m.spec.name);
    EXPECT_EQ(read.points_rad, m.spec.points_rad) << trajectory_file_text(m.spec);
    EXPECT_EQ(read.durations_s, m.spec.durations_s);
    EXPECT_EQ(read.ramp_fraction, m.spec.ramp_fraction);
  }
}

}  // namespace
}  // namespace quell::motion
