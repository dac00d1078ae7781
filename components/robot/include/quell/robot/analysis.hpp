// Linear analysis of the robot model: the frequency map that identification and TVIST use.
#pragma once

#include <vector>

#include "quell/robot/model.hpp"

namespace quell::robot {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

struct Mode {
  double frequency_hz;    // damped frequency |Im λ| / 2π
  double damping_ratio;   // -Re λ / |λ|
  Eigen::Matrix<std::complex<double>, 12, 1> shape;
};

// ∂(dx/dt)/∂x at (x, τ) by central differences.
Matrix12 state_jacobian(const RobotModel& model, const State& x, const Vector3& tau);

enum class Motors {
  kFree,  // torque held constant: the motor-link (two-inertia) modes; no restoring force on
          // the motors themselves (rigid-body and, under gravity, falling motions are dropped)
  kHeld,  // motor angles fixed, as a stiff servo holds them: the link modes the servo leaves
};

// The oscillatory modes linearised at the static equilibrium of link angles θ, sorted by
// frequency. With kHeld the shapes have zeros in the motor entries.
std::vector<Mode> modes_at(const RobotModel& model, const Vector3& theta, Motors motors = Motors::kFree);

// The swing axis's mode with its motor held: ω² = k(δ) / M22(θ), with k the effective
// (harmonic-balance) stiffness of the spring at vibration amplitude `amplitude_rad`
// (0: the small-amplitude stiffness k_low). [Hz]
double swing_frequency_motor_held(const RobotModel& model, const Vector3& theta, double amplitude_rad);

// The plant linearised at the static equilibrium of θ and discretised with a zero-order hold
// over dt: Δx_{n+1} = Φ Δx_n + Γ Δτ_n (exact for the linear model: exp of the augmented matrix).
struct DiscreteLinearization {
  Matrix12 phi;
  Eigen::Matrix<double, 12, 3> gamma;
  State x_equilibrium;
  Vector3 tau_equilibrium;
};
DiscreteLinearization discretize_at(const RobotModel& model, const Vector3& theta, double dt_s);

// Frequency of a sampled oscillation from its upward zero crossings, counted only while it is
// above 1 % of its initial peak (a decayed vibration's numerical noise does not count); 0 if
// there are fewer than 3 crossings. [Hz]
double zero_crossing_frequency(const std::vector<double>& signal, double dt_s);

// Effective stiffness of a spring vibrating as δ = a sin(ωt): the first harmonic of τ(δ)
// divided by a (harmonic balance); k(0) at a = 0.
double effective_stiffness(const Stiffness& spring, double amplitude_rad);

}  // namespace quell::robot
