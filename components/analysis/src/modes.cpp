#include "quell/analysis/modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

namespace quell::analysis {

using robot::RobotModel;
using robot::State;
using robot::Vector3;

Matrix12 state_jacobian(const RobotModel& model, const State& x, const Vector3& tau) {
  Matrix12 A;
  for (int j = 0; j < 12; ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(x[j]));
    State xp = x, xm = x, fp, fm;
    xp[j] += h;
    xm[j] -= h;
    model.derivative(xp, tau, fp);
    model.derivative(xm, tau, fm);
    A.col(j) = (fp - fm) / (2 * h);
  }
  return A;
}

std::vector<Mode> modes_at(const RobotModel& model, const Vector3& theta, Motors motors) {
  const State x = model.equilibrium(theta);
  const Vector3 tau = model.holding_torque(x);
  const Matrix12 A = state_jacobian(model, x, tau);
  std::vector<Mode> modes;
  auto collect = [&](const Eigen::MatrixXd& system, const std::vector<int>& states) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(system);
    const Eigen::MatrixXcd vectors = solver.eigenvectors();  // built anew on every call: once
    for (Eigen::Index i = 0; i < system.rows(); ++i) {
      const auto lambda = solver.eigenvalues()[i];
      if (lambda.imag() <= 1e-6) continue;  // one of each conjugate pair; no rigid-body modes
      Mode mode{lambda.imag() / (2 * std::numbers::pi), -lambda.real() / std::abs(lambda),
                Eigen::Matrix<std::complex<double>, 12, 1>::Zero()};
      for (std::size_t j = 0; j < states.size(); ++j) mode.shape[states[j]] = vectors(static_cast<Eigen::Index>(j), i);
      modes.push_back(mode);
    }
  };
  if (motors == Motors::kFree) {
    std::vector<int> all(12);
    for (int i = 0; i < 12; ++i) all[i] = i;
    collect(A, all);
  } else {
    const std::vector<int> link{3, 4, 5, 9, 10, 11};
    Eigen::MatrixXd held(6, 6);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) held(r, c) = A(link[r], link[c]);
    collect(held, link);
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.frequency_hz < b.frequency_hz; });
  return modes;
}

DiscreteLinearization discretize_at(const RobotModel& model, const Vector3& theta, double dt_s) {
  DiscreteLinearization out;
  out.x_equilibrium = model.equilibrium(theta);
  out.tau_equilibrium = model.holding_torque(out.x_equilibrium);
  Matrix12 A;
  model.jacobian(out.x_equilibrium, out.tau_equilibrium, A);
  Eigen::Matrix<double, 15, 15> augmented = Eigen::Matrix<double, 15, 15>::Zero();
  augmented.topLeftCorner<12, 12>() = A * dt_s;
  for (int i = 0; i < 3; ++i) augmented(6 + i, 12 + i) = dt_s / model.params().drives[i].motor_inertia_kgm2;  // ∂f/∂τ
  const Eigen::Matrix<double, 15, 15> e = augmented.exp();
  out.phi = e.topLeftCorner<12, 12>();
  out.gamma = e.topRightCorner<12, 3>();
  return out;
}

}  // namespace quell::analysis
