#include "quell/servo/servo.hpp"

#include <algorithm>
#include <stdexcept>

namespace quell::servo {

Servo::Servo(ServoParams params, const robot::RobotModel& model, double dt_s)
    : params_(std::move(params)), model_(model), dt_(dt_s) {
  if (!(dt_s > 0)) throw std::invalid_argument("servo: dt must be positive");
  for (const auto& g : params_.axes) {
    if (!(g.torque_limit_Nm > 0)) throw std::invalid_argument("servo: torque limits must be positive");
  }
}

void Servo::reset() { integral_.setZero(); }

Vector3 Servo::motor_reference(const Vector3& u) const {
  const Vector3 gravity = model_.gravity(u);
  Vector3 ref;
  for (int i = 0; i < 3; ++i) {
    const auto& d = model_.params().drives[i];
    ref[i] = d.gear_ratio * (u[i] + d.stiffness.deflection_for(gravity[i]));
  }
  return ref;
}

ServoOutput Servo::update(const motion::JointSample& reference, const Vector3& theta_m, const Vector3& theta_m_dot) {
  const Vector3& u = reference.position_rad;
  const Vector3 gravity = model_.gravity(u);
  const robot::Matrix3 inertia = model_.inertia(u);
  const Vector3 motor_ref = motor_reference(u);
  ServoOutput out;
  for (int i = 0; i < 3; ++i) {
    const auto& g = params_.axes[i];
    const auto& d = model_.params().drives[i];
    const double r = d.gear_ratio;
    const double rate_ref =
        g.position_gain_1_s * (motor_ref[i] - theta_m[i]) + g.velocity_feedforward * r * reference.velocity_rad_s[i];
    const double rate_error = rate_ref - theta_m_dot[i];
    const double feedforward =
        g.acceleration_feedforward * (d.motor_inertia_kgm2 * r + inertia(i, i) / r) * reference.acceleration_rad_s2[i] +
        gravity[i] / r;
    const double candidate_integral = integral_[i] + g.velocity_integral_Nm * dt_ * rate_error;
    const double unclipped = g.velocity_gain_Nms * rate_error + candidate_integral + feedforward;
    const double clipped = std::clamp(unclipped, -g.torque_limit_Nm, g.torque_limit_Nm);
    out.saturated[i] = clipped != unclipped ? 1.0 : 0.0;
    // Anti-windup: integrate only while unsaturated, or when integrating eases the saturation.
    if (clipped == unclipped || (unclipped > 0) != (rate_error > 0)) integral_[i] = candidate_integral;
    out.torque_Nm[i] = clipped;
  }
  return out;
}

}  // namespace quell::servo
