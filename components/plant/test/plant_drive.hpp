// The torque law and digest of the plant node test, shared by the driver process and the
// in-process reference: a gentle excitation around the holding torque, with a little motor
// damping so that the torque depends on the state the plant published.
#pragma once

#include <cmath>
#include <numbers>

#include "PlantState.h"
#include "quell/digest.hpp"
#include "quell/plant/simulation.hpp"

namespace quell::plant::test {

inline Vector3 drive_torque(const Vector3& holding, const quell_PlantState& s) {
  Vector3 tau;
  for (int i = 0; i < 3; ++i) {
    tau[i] = holding[i] + 0.4 * std::sin(2 * std::numbers::pi * (1.5 + i) * s.time_s) - 0.002 * s.motor_rate_rad_s[i];
  }
  return tau;
}

inline void hash(Sha256& sha, const quell_PlantState& s) {
  sha.update(s.time_s);
  sha.update(s.motor_angle_rad);
  sha.update(s.motor_rate_rad_s);
  sha.update(s.link_angle_rad);
  sha.update(s.link_rate_rad_s);
  sha.update(s.link_accel_rad_s2);
  sha.update(s.p_WTip_W_m);
  sha.update(s.a_WTip_W_m_s2);
}

}  // namespace quell::plant::test
