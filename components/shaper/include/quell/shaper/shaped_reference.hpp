// The shaped reference of each axis (paper eq. 15 and, for TVIST, eq. 21):
//   u_i(t) = Σ_k A_ik r_i(t − T_ik)          fixed impulses (none, ZV…, IST, LIST)
//   u_i(t) = A1_i r_i(t) + A2_i r_i(t − T2_i(t))   TVIST, T2 given at each tick
// r is evaluated exactly (the trajectory is analytic), so impulse times need not be whole
// ticks; velocity and acceleration feed-forward are the same sums of ṙ and r̈, for TVIST
// with the chain rule's (1 − dT2/dt) factors (d²T2/dt² left out).
#pragma once

#include <array>

#include "quell/motion/trajectory.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::shaper {

using Vector3 = Eigen::Vector3d;

class ShapedReference {
 public:
  ShapedReference(const motion::Trajectory& trajectory, std::array<ImpulseSequence, 3> axes);

  [[nodiscard]] motion::JointSample at(double t) const;
  // TVIST: the two-impulse form with this tick's A1, T2 and dT2/dt for every axis.
  [[nodiscard]] motion::JointSample at_time_varying(double t, const Vector3& a1, const Vector3& t2_s,
                                                    const Vector3& t2_rate = Vector3::Zero()) const;
  // When the shaped reference comes to rest: the trajectory's end plus the longest delay.
  [[nodiscard]] double end_time() const noexcept { return end_time_; }
  [[nodiscard]] const std::array<ImpulseSequence, 3>& axes() const noexcept { return axes_; }

 private:
  const motion::Trajectory& trajectory_;
  std::array<ImpulseSequence, 3> axes_;
  double end_time_;
};

}  // namespace quell::shaper
