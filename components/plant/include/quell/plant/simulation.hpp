// One robot, tick by tick: what the plant node publishes and consumes, without DDS.
//
// Tick n: sample() gives the state at t_n = n·dt; step(τ_n) integrates over [t_n, t_n+1)
// with τ_n held (zero-order hold). The accelerations in a sample are the right-hand side at
// t_n under the torque of the tick that just ended (τ_{n-1}; the holding torque for n = 0):
// the left limit at t_n, what a sensor sampling at the end of a control period sees.
#pragma once

#include <cstdint>
#include <optional>

#include "quell/plant/integrator.hpp"

namespace quell::plant {

struct PlantSample {
  uint32_t tick = 0;
  double time_s = 0;
  Vector3 motor_angle_rad, motor_rate_rad_s;
  Vector3 link_angle_rad, link_rate_rad_s, link_accel_rad_s2;
  Vector3 p_WTip_W_m, a_WTip_W_m_s2;  // tip position and acceleration, gravity excluded
};

class PlantSimulation {
 public:
  // Starts at rest in the static equilibrium of `initial_link_angles`.
  PlantSimulation(RobotParams params, const Vector3& initial_link_angles, double dt_s, Tolerances tolerances = {});

  [[nodiscard]] PlantSample sample() const;
  void step(const Vector3& motor_torque_Nm);

  [[nodiscard]] uint32_t tick() const noexcept { return tick_; }
  [[nodiscard]] const RobotModel& model() const noexcept { return model_; }
  // The motor torques that hold the initial equilibrium.
  [[nodiscard]] const Vector3& holding_torque() const noexcept { return holding_torque_; }
  [[nodiscard]] const Integrator& integrator() const noexcept { return *integrator_; }

 private:
  RobotModel model_;
  double dt_;
  Vector3 holding_torque_;
  Vector3 last_torque_;
  std::optional<Integrator> integrator_;
  uint32_t tick_ = 0;
};

}  // namespace quell::plant
