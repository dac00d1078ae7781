// Seeded random moves of the robot, to judge learning on moves no design choice looked at
// (docs/learning.md "The random-move benchmark"): 1 to 3 segments of 0.5-2 s, one, two or
// three axes moving, the start anywhere in the joint ranges and each next point anywhere the
// segment's duration reaches within the speed and acceleration limits, a payload of 0-120 kg
// and a noise seed. The same generator seed gives the same move on every machine (its own
// uniform draws from mt19937_64's bits: the standard distributions are not specified bit for bit).
#pragma once

#include <array>
#include <cstdint>

#include "quell/motion/trajectory.hpp"

namespace quell::motion {

struct RandomMove {
  TrajectorySpec spec;  // points on a 0.1° grid, durations on a 10 ms grid: a file writes them exactly
  std::array<bool, 3> moving{};
  double payload_kg = 0;    // on a 0.1 kg grid
  uint64_t noise_seed = 1;  // 1 to 10^6
};

// The move of generator seed `seed`, within `limits` (it passes Trajectory's checks).
RandomMove random_move(uint64_t seed, const JointLimits& limits = JointLimits::defaults());

}  // namespace quell::motion
