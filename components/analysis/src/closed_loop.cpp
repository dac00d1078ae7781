#include "quell/analysis/closed_loop.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numbers>

#include "quell/analysis/modes.hpp"

namespace quell::analysis {

std::vector<ClosedLoopPole> closed_loop_poles(const servo::ServoParams& params, const robot::RobotModel& model,
                                              const robot::Vector3& theta, double dt_s, double gain_scale) {
  const auto lin = discretize_at(model, theta, dt_s);
  // Deviations: Δτ = −K_v K_p Δθ_m − K_v Δθ̇_m + ΔI;  ΔI⁺ = ΔI + K_i dt (−K_p Δθ_m − Δθ̇_m).
  Eigen::Matrix<double, 3, 12> K = Eigen::Matrix<double, 3, 12>::Zero();
  Eigen::Matrix<double, 3, 12> C = Eigen::Matrix<double, 3, 12>::Zero();
  Eigen::Vector3d ki;
  for (int i = 0; i < 3; ++i) {
    const auto& g = params.axes[i];
    const double kp = g.position_gain_1_s * gain_scale, kv = g.velocity_gain_Nms * gain_scale;
    K(i, i) = kv * kp;
    K(i, 6 + i) = kv;
    C(i, i) = kp;
    C(i, 6 + i) = 1.0;
    ki[i] = g.velocity_integral_Nm * gain_scale * dt_s;
  }
  Eigen::Matrix<double, 15, 15> F = Eigen::Matrix<double, 15, 15>::Zero();
  F.topLeftCorner<12, 12>() = lin.phi - lin.gamma * K;
  F.topRightCorner<12, 3>() = lin.gamma;
  F.bottomLeftCorner<3, 12>() = -(ki.asDiagonal() * C);
  F.bottomRightCorner<3, 3>().setIdentity();
  Eigen::EigenSolver<Eigen::Matrix<double, 15, 15>> solver(F);
  // eigenvectors() builds a new matrix on every call: take it once, and keep it alive.
  const Eigen::Matrix<std::complex<double>, 15, 15> vectors = solver.eigenvectors();
  std::vector<ClosedLoopPole> poles;
  for (int k = 0; k < 15; ++k) {
    const std::complex<double> z = solver.eigenvalues()[k];
    if (z.imag() < 0) continue;  // one of each conjugate pair
    const std::complex<double> s = std::log(z) / dt_s;
    const auto v = vectors.col(k);
    const double link = std::abs(v[3]) + std::abs(v[4]) + std::abs(v[5]);
    poles.push_back({z, std::abs(s.imag()) / (2 * std::numbers::pi), std::abs(s) > 0 ? -s.real() / std::abs(s) : 1.0,
                     link > 0 ? std::abs(v[3]) / link : 0.0});
  }
  std::sort(poles.begin(), poles.end(), [](const auto& a, const auto& b) { return a.frequency_hz < b.frequency_hz; });
  return poles;
}

double spectral_radius(const std::vector<ClosedLoopPole>& poles) {
  double r = 0;
  for (const auto& p : poles) r = std::max(r, std::abs(p.z));
  return r;
}

}  // namespace quell::analysis
