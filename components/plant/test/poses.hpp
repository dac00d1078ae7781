// Poses of the plant tests, written in degrees.
#pragma once

#include "quell/plant/robot.hpp"
#include "quell/units.hpp"

namespace quell::plant {

inline Vector3 deg(double a, double b, double c) { return {a * kDeg, b * kDeg, c * kDeg}; }

}  // namespace quell::plant
