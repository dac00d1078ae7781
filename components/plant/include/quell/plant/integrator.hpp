// Integrates the robot model with SUNDIALS CVODE (BDF, Newton iteration, dense linear
// solver, the model's analytic Jacobian) under a zero-order-hold torque: each tick is integrated up to a stop time at the
// tick boundary, and the integrator is re-initialised when the torque changes (the input is
// discontinuous there; SUNDIALS 6.4 has no CVodeClearStopTime, so the stop time is set anew).
#pragma once

#include <array>
#include <memory>

#include "quell/plant/robot.hpp"

namespace quell::plant {

struct Tolerances {
  double relative = 1e-8;
  // Absolute tolerance per state: motor angles, link angles [rad], motor rates, link rates
  // [rad/s]. Link angles are tight: the deflection θ_m/r - θ of interest is ~1e-4 rad.
  double motor_angle_rad = 1e-7;
  double link_angle_rad = 1e-10;
  double motor_rate_rad_s = 1e-5;
  double link_rate_rad_s = 1e-8;
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long reinitialisations = 0;
};

class Integrator {
 public:
  Integrator(const RobotModel& model, const State& initial, Tolerances tolerances = {});
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;
  ~Integrator();

  // Integrates from the current time over `dt` with the motor torques held at `tau`.
  void advance(const Vector3& tau, double dt);

  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] const State& state() const noexcept { return x_; }
  // dx/dt at the current time with the current torque (θ̈ and the tip acceleration come from
  // here, not from finite differences).
  [[nodiscard]] State derivative() const;
  [[nodiscard]] IntegratorStats stats() const;

 private:
  struct Cvode;
  const RobotModel& model_;
  std::unique_ptr<Cvode> cvode_;
  State x_;
  double t_ = 0;
  Vector3 tau_ = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  IntegratorStats before_reinit_;  // CVodeReInit restarts CVODE's counters: totals kept here
  long reinitialisations_ = 0;
};

}  // namespace quell::plant
