// The robot's model linearised: its modes at a pose, with the motors free or held, and its
// zero-order-hold discretisation (which the servo's closed loop, closed_loop.hpp, is built on).
#pragma once

#include <vector>

#include "quell/robot/model.hpp"

namespace quell::analysis {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

struct Mode {
  double frequency_hz;   // damped frequency |Im λ| / 2π
  double damping_ratio;  // -Re λ / |λ|
  Eigen::Matrix<std::complex<double>, 12, 1> shape;
};

// ∂(dx/dt)/∂x at (x, τ) by central differences.
Matrix12 state_jacobian(const robot::RobotModel& model, const robot::State& x, const robot::Vector3& tau);

enum class Motors {
  kFree,  // torque held constant: the motor-link (two-inertia) modes; no restoring force on
          // the motors themselves (rigid-body and, under gravity, falling motions are dropped)
  kHeld,  // motor angles fixed, as a stiff servo holds them: the link modes the servo leaves
};

// The oscillatory modes linearised at the static equilibrium of link angles θ, sorted by
// frequency. With kHeld the shapes have zeros in the motor entries.
std::vector<Mode> modes_at(const robot::RobotModel& model, const robot::Vector3& theta, Motors motors = Motors::kFree);

// The plant linearised at the static equilibrium of θ and discretised with a zero-order hold
// over dt: Δx_{n+1} = Φ Δx_n + Γ Δτ_n (exact for the linear model: exp of the augmented matrix).
struct DiscreteLinearization {
  Matrix12 phi;
  Eigen::Matrix<double, 12, 3> gamma;
  robot::State x_equilibrium;
  robot::Vector3 tau_equilibrium;
};
DiscreteLinearization discretize_at(const robot::RobotModel& model, const robot::Vector3& theta, double dt_s);

}  // namespace quell::analysis
