// The configuration-dependent frequency map TVIST and conventional IST use: the residual
// mode frequency of each axis as a function of the arm's pose, anchored at the frequency
// identified at the final pose (the model supplies only how it varies, as Rappole's look-up
// table does):
//   f_i(θ) = f_i,id · f_k(θ) / f_k(θ_final)
// with f_k the closed-loop mode (plant and servo linearised at θ, closed_loop.hpp) that
// axis i follows: the swing mode for θ1; for θ2 and θ3 the arm mode (of the two, lower first)
// nearest to the identified frequency at the final pose. Tabulated on a 2° grid over the
// trajectory's range of θ2, θ3 and interpolated bilinearly.
#pragma once

#include <array>
#include <vector>

#include "quell/robot/model.hpp"
#include "quell/servo/servo.hpp"

namespace quell::analysis {

class FrequencyMap {
 public:
  // `anchor_hz[i]` ≤ 0: axis i has no identified mode; its frequency is reported as 0.
  FrequencyMap(const robot::RobotParams& robot, const servo::ServoParams& servo, double dt_s,
               const Eigen::Vector3d& final_pose_rad, const Eigen::Vector3d& anchor_hz, double theta2_min,
               double theta2_max, double theta3_min, double theta3_max);

  // The same over the range of θ2, θ3 that `trajectory`'s points span, anchored at its last point.
  FrequencyMap(const robot::RobotParams& robot, const servo::ServoParams& servo, double dt_s,
               const std::vector<Eigen::Vector3d>& trajectory_points, const Eigen::Vector3d& anchor_hz);

  [[nodiscard]] Eigen::Vector3d frequency_hz(const Eigen::Vector3d& theta) const;

 private:
  struct JointRange {
    double t2_lo = 10, t2_hi = -10, t3_lo = 10, t3_hi = -10;
  };
  static JointRange range_of(const std::vector<Eigen::Vector3d>& points);
  FrequencyMap(const robot::RobotParams& robot, const servo::ServoParams& servo, double dt_s,
               const Eigen::Vector3d& final_pose_rad, const Eigen::Vector3d& anchor_hz, const JointRange& range);

  [[nodiscard]] Eigen::Vector3d lookup(double theta2, double theta3) const;  // swing, arm low, arm high

  Eigen::Vector3d anchor_hz_;
  Eigen::Vector3d final_;
  std::array<int, 3> follows_{0, 1, 1};  // which of (swing, arm low, arm high) each axis follows
  double t2_min_, t3_min_, step_;
  int n2_, n3_;
  std::vector<Eigen::Vector3d> grid_;  // [i2 * n3 + i3]
};

}  // namespace quell::analysis
