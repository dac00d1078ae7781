// Poses of the robot model's tests (the robot's, the plant's, the analysis'), written in degrees.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "quell/units.hpp"

namespace quell::test {

inline Eigen::Vector3d deg(double a, double b, double c) { return {a * kDeg, b * kDeg, c * kDeg}; }

// Poses across the workspace: upright, trajectory 1's final pose, trajectory 2's, a folded arm
// and a bent one.
inline const std::vector<Eigen::Vector3d>& test_poses() {
  static const std::vector<Eigen::Vector3d> qs{deg(0, 90, 0), deg(0, 57, 36), deg(58.6, 26, 0), deg(-45, 132, 14),
                                               deg(10, 70, -20)};
  return qs;
}

}  // namespace quell::test
