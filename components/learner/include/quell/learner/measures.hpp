// Residual-vibration measures (paper section 3.1, docs/architecture.md "Measures").
//
//   ν(t)     raw acceleration minus its mean over the trial, band-passed 2-30 Hz (filter.hpp)
//   M        = ∫_{t_i}^{t_f} ‖ν‖ dt (eq. 18, trapezoidal rule, ‖·‖ over the 3 sensor axes)
//   M_axis   the same of the part of ν belonging to axis i: ν rotated into W at the final swing
//            angle, mapped to joint space with the inverse Jacobian at the final configuration
//            (a = J q̈ at rest), q̈_i mapped back to the tip: ν_i = J_i q̈_i, M_i = ∫ ‖ν_i‖ dt
//   M_arm    θ2 and θ3 together: ∫ ‖J_2 q̈_2 + J_3 q̈_3‖ dt, the tip vibration of the arm (its two
//            shares can oppose at the tip, so M_arm can be well below M_axis of either)
//   φ_i      phase of axis i's vibration q̈_i against the unshaped baseline's, at the axis's
//            identified frequency, over the residual window (single-bin DFT with a Hann taper),
//            in (−π, π]
#pragma once

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <vector>

namespace quell::learner {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Signals = std::array<std::vector<double>, 3>;

struct ResidualWindow {
  double start_s = 1.0;   // t_i: end of the unshaped reference motion
  double length_s = 1.5;  // t_f − t_i
};

// ν of each sensor axis from the raw samples (one per tick, dt apart).
Signals residual_vibration(const std::vector<Vector3>& raw_S, double dt_s);

// The sample indices [first, last] with t_i ≤ n dt ≤ t_f; throws std::invalid_argument when the
// window is not inside `size` samples.
std::pair<std::size_t, std::size_t> window_samples(std::size_t size, double dt_s, const ResidualWindow& window);

// ∫ over [t_i, t_f] of `signal` by the trapezoidal rule on the samples inside the window.
double integrate_window(const std::vector<double>& signal, double dt_s, const ResidualWindow& window);

// ‖ν‖ per sample.
std::vector<double> norm_of(const Signals& nu);

// Joint-space vibration q̈_i(t) = (J⁻¹ R_z(θ1) ν_S)_i, and the tip-space share ‖J_i‖ |q̈_i|.
struct AxisVibration {
  Signals joint_accel;  // q̈_i [rad/s²]
  Signals tip_share;    // ‖J_i‖ |q̈_i| [m/s²]
};
AxisVibration split_by_axis(const Signals& nu_S, const Matrix3& jacobian_final, double theta1_final_rad);

struct Measures {
  double M = 0;
  Vector3 M_axis = Vector3::Zero();
  double M_arm = 0;
};
Measures measure(const Signals& nu_S, const Matrix3& jacobian_final, double theta1_final_rad, double dt_s,
                 const ResidualWindow& window);

// Phase of `signal` at ω over the window relative to `reference`'s: arg(X) − arg(X_ref) wrapped.
double phase_against(const std::vector<double>& signal, const std::vector<double>& reference, double omega_rad_s,
                     double dt_s, const ResidualWindow& window);

}  // namespace quell::learner
