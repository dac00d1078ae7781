// What the shaper computes for one Trial, tick by tick: the reference trajectory shaped per
// axis as the Trial's AxisShaper says. JointCommand(n) depends only on the Trial and, for
// TVIST, on the measured link angles of tick n−1 (eq. 21: T2(t) from the positions, one tick
// old so that the shaper stays off the plant-servo critical path).
#pragma once

#include <memory>
#include <optional>

#include "Trial.h"
#include "quell/analysis/frequency_map.hpp"
#include "quell/robot/params.hpp"
#include "quell/shaper/shaped_reference.hpp"

namespace quell::shaper {

// The trajectory of a Trial (throws std::invalid_argument on a bad one).
motion::TrajectorySpec trajectory_of(const quell_Trial& trial);

class TrialShaper {
 public:
  // `robot` and `servo` are what the frequency map is computed from (TVIST).
  TrialShaper(const quell_Trial& trial, const robot::RobotParams& robot, const servo::ServoParams& servo);

  // The command of `tick`; `previous_link_angles` are PlantState(tick−1)'s (absent for tick 0).
  motion::JointSample command(uint32_t tick, const std::optional<Vector3>& previous_link_angles);

  [[nodiscard]] const motion::Trajectory& trajectory() const noexcept { return trajectory_; }
  [[nodiscard]] bool time_varying() const noexcept { return tvist_.any(); }
  // TVIST's T2 of the last command [s].
  [[nodiscard]] const Vector3& last_t2() const noexcept { return t2_; }

 private:
  motion::Trajectory trajectory_;
  std::unique_ptr<ShapedReference> shaped_;
  std::unique_ptr<analysis::FrequencyMap> map_;
  Eigen::Array<bool, 3, 1> tvist_ = Eigen::Array<bool, 3, 1>::Constant(false);
  Vector3 a1_ = Vector3::Ones(), zeta_ = Vector3::Zero(), t2_ = Vector3::Zero(), t2_rate_ = Vector3::Zero();
  double dt_;
};

}  // namespace quell::shaper
