#include "quell/learner/measures.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "quell/learner/filter.hpp"

namespace quell::learner {

Signals residual_vibration(const std::vector<Vector3>& raw, double dt_s) {
  const IirFilter band = butterworth_bandpass(2, 2.0, 30.0, 1.0 / dt_s);
  Signals nu;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> x(raw.size());
    double mean = 0;
    for (std::size_t n = 0; n < raw.size(); ++n) {
      x[n] = raw[n][axis];
      mean += x[n];
    }
    mean /= static_cast<double>(raw.size());
    for (double& v : x) v -= mean;
    nu[axis] = filtfilt(band, x);
  }
  return nu;
}

// A hair of slack for rounding at both ends.
std::pair<std::size_t, std::size_t> window_samples(std::size_t size, double dt, const ResidualWindow& w) {
  const auto first = static_cast<std::size_t>(std::ceil(w.start_s / dt - 1e-9));
  const auto last = static_cast<std::size_t>(std::floor((w.start_s + w.length_s) / dt + 1e-9));
  if (last >= size || first >= last) {
    throw std::invalid_argument("the residual window [" + std::to_string(w.start_s) + ", " +
                                std::to_string(w.start_s + w.length_s) + "] s is not inside the " +
                                std::to_string(static_cast<double>(size) * dt) + " s recorded");
  }
  return {first, last};
}

double integrate_window(const std::vector<double>& signal, double dt, const ResidualWindow& w) {
  const auto [first, last] = window_samples(signal.size(), dt, w);
  double sum = 0;
  for (std::size_t n = first; n < last; ++n) sum += 0.5 * (signal[n] + signal[n + 1]) * dt;
  return sum;
}

std::vector<double> norm_of(const Signals& nu) {
  std::vector<double> out(nu[0].size());
  for (std::size_t n = 0; n < out.size(); ++n)
    out[n] = std::sqrt(nu[0][n] * nu[0][n] + nu[1][n] * nu[1][n] + nu[2][n] * nu[2][n]);
  return out;
}

AxisVibration split_by_axis(const Signals& nu, const Matrix3& J, double theta1) {
  const double c = std::cos(theta1), s = std::sin(theta1);
  const Eigen::PartialPivLU<Matrix3> lu(J);
  AxisVibration out;
  for (int i = 0; i < 3; ++i) {
    out.joint_accel[i].resize(nu[0].size());
    out.tip_share[i].resize(nu[0].size());
  }
  for (std::size_t n = 0; n < nu[0].size(); ++n) {
    const Vector3 nu_W(c * nu[0][n] - s * nu[1][n], s * nu[0][n] + c * nu[1][n], nu[2][n]);  // R_z(θ1) ν_S
    const Vector3 qdd = lu.solve(nu_W);
    for (int i = 0; i < 3; ++i) {
      out.joint_accel[i][n] = qdd[i];
      out.tip_share[i][n] = J.col(i).norm() * std::abs(qdd[i]);
    }
  }
  return out;
}

Measures measure(const Signals& nu, const Matrix3& J, double theta1, double dt, const ResidualWindow& w) {
  Measures m;
  m.M = integrate_window(norm_of(nu), dt, w);
  const AxisVibration axes = split_by_axis(nu, J, theta1);
  for (int i = 0; i < 3; ++i) m.M_axis[i] = integrate_window(axes.tip_share[i], dt, w);
  std::vector<double> arm(nu[0].size());
  for (std::size_t n = 0; n < arm.size(); ++n)
    arm[n] = (J.col(1) * axes.joint_accel[1][n] + J.col(2) * axes.joint_accel[2][n]).norm();
  m.M_arm = integrate_window(arm, dt, w);
  return m;
}

double phase_against(const std::vector<double>& x, const std::vector<double>& ref, double omega, double dt,
                     const ResidualWindow& w) {
  const auto [first, last] = window_samples(std::min(x.size(), ref.size()), dt, w);
  // A Hann taper keeps the leakage of a window that is not a whole number of periods small.
  std::complex<double> a = 0, b = 0;
  const double span = static_cast<double>(last - first);
  for (std::size_t n = first; n <= last; ++n) {
    const double taper = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(n - first) / span);
    const std::complex<double> e = taper * std::exp(std::complex<double>(0, -omega * static_cast<double>(n) * dt));
    a += x[n] * e;
    b += ref[n] * e;
  }
  return std::remainder(std::arg(a) - std::arg(b), 2 * std::numbers::pi);
}

}  // namespace quell::learner
