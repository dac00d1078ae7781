// Poses of the robot model's tests, written in degrees.
#pragma once

#include "quell/robot/model.hpp"
#include "quell/units.hpp"

namespace quell::robot {

inline Vector3 deg(double a, double b, double c) { return {a * kDeg, b * kDeg, c * kDeg}; }

}  // namespace quell::robot
