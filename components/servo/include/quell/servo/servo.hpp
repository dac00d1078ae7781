// The joint servo of each axis (paper section 4.1): a P position loop around a PI velocity
// loop, both on the motor side, with feed-forward from the shaped reference, torque limits and
// anti-windup. Runs once per control tick (sampled at t_n, torque held over the tick).
//
//   θ_m,ref = r (u + δ_g(u))                  motor reference; δ_g: the spring's deflection under
//                                             gravity at u (τ_s⁻¹(G_i(u))), so the link, not the
//                                             motor, ends on target
//   ω_ref   = K_p (θ_m,ref − θ_m) + k_v r u̇      P position loop + velocity feed-forward
//   τ       = K_v (ω_ref − θ̇_m) + I + τ_ff        PI velocity loop, I += K_i dt (ω_ref − θ̇_m)
//   τ_ff    = k_a (J_m r + M_ii(u)/r) ü + G_i(u)/r   acceleration and gravity feed-forward
//   |τ| ≤ τ_max; while saturated, I is not integrated further in the saturating direction.
#pragma once

#include <array>

#include "quell/motion/trajectory.hpp"
#include "quell/robot/model.hpp"

namespace quell::servo {

using Vector3 = Eigen::Vector3d;

struct AxisGains {
  double position_gain_1_s = 0;           // K_p [1/s]
  double velocity_gain_Nms = 0;           // K_v [N·m·s/rad], motor side
  double velocity_integral_Nm = 0;        // K_i [N·m/rad], motor side (N·m per rad of velocity error·s)
  double torque_limit_Nm = 0;             // τ_max at the motor [N·m]
  double velocity_feedforward = 1.0;      // k_v [1]
  double acceleration_feedforward = 1.0;  // k_a [1]
  bool operator==(const AxisGains&) const = default;
};

struct ServoParams {
  std::array<AxisGains, 3> axes;
  static ServoParams defaults();
  bool operator==(const ServoParams&) const = default;
};

struct ServoOutput {
  Vector3 torque_Nm;
  Vector3 saturated;  // 1 where the limit clipped the torque this tick
};

class Servo {
 public:
  // `model` gives what a real controller knows of its robot: gear ratios, motor inertias,
  // the link inertia's diagonal, gravity and the drive's stiffness curve.
  Servo(ServoParams params, const robot::RobotModel& model, double dt_s);

  // One tick: reference (shaped link-side position, velocity, acceleration) and measured
  // motor angles and rates → motor torques.
  ServoOutput update(const motion::JointSample& reference, const Vector3& motor_angle_rad,
                     const Vector3& motor_rate_rad_s);

  void reset();
  [[nodiscard]] const Vector3& integrator() const noexcept { return integral_; }
  [[nodiscard]] const ServoParams& params() const noexcept { return params_; }
  // The motor angle the servo aims for at reference u (including the gravity deflection).
  [[nodiscard]] Vector3 motor_reference(const Vector3& link_reference_rad) const;

 private:
  ServoParams params_;
  const robot::RobotModel& model_;
  double dt_;
  Vector3 integral_ = Vector3::Zero();
};

}  // namespace quell::servo
