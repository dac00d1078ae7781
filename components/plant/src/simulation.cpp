#include "quell/plant/simulation.hpp"

#include <stdexcept>

namespace quell::plant {

PlantSimulation::PlantSimulation(RobotParams params, const Vector3& initial_link_angles, double dt_s,
                                 Tolerances tolerances)
    : model_(std::move(params)), dt_(dt_s) {
  if (!(dt_s > 0)) throw std::invalid_argument("PlantSimulation: dt must be positive");
  const State x0 = model_.equilibrium(initial_link_angles);
  holding_torque_ = model_.holding_torque(x0);
  last_torque_ = holding_torque_;
  integrator_.emplace(model_, x0, tolerances);
}

PlantSample PlantSimulation::sample() const {
  const State& x = integrator_->state();
  State dx;
  model_.derivative(x, last_torque_, dx);
  PlantSample s;
  s.tick = tick_;
  s.time_s = tick_ * dt_;
  s.motor_angle_rad = x.segment<3>(0);
  s.link_angle_rad = x.segment<3>(3);
  s.motor_rate_rad_s = x.segment<3>(6);
  s.link_rate_rad_s = x.segment<3>(9);
  s.link_accel_rad_s2 = dx.segment<3>(9);
  const Kinematics k = model_.kinematics(s.link_angle_rad, s.link_rate_rad_s);
  s.p_WTip_W_m = k.p_WTip_W;
  s.a_WTip_W_m_s2 = k.J * s.link_accel_rad_s2 + k.Jdot_thetadot;
  return s;
}

void PlantSimulation::step(const Vector3& motor_torque_Nm) {
  integrator_->advance(motor_torque_Nm, dt_);
  last_torque_ = motor_torque_Nm;
  ++tick_;
}

}  // namespace quell::plant
