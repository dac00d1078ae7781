#include "quell/analysis/frequency_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quell/analysis/closed_loop.hpp"
#include "quell/analysis/modes.hpp"

namespace quell::analysis {

namespace {
constexpr double kStep = 2.0 * std::numbers::pi / 180.0;
constexpr double kMapAmplitude = 3e-3;  // [rad] of spring deflection

// The closed loop's lightly damped modes at (θ2, θ3): the swing mode, and the two arm modes.
Eigen::Vector3d closed_loop_modes(const robot::RobotModel& model, const servo::ServoParams& servo, double dt,
                                  double theta2, double theta3) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int arm = 0;
  for (const auto& p : closed_loop_poles(servo, model, Eigen::Vector3d(0, theta2, theta3), dt)) {
    if (p.frequency_hz < 0.5 || p.damping_ratio > 0.5) continue;
    if (p.swing_share > 0.5) {
      if (f[0] == 0) f[0] = p.frequency_hz;
    } else if (arm < 2) {
      f[1 + arm++] = p.frequency_hz;
    }
  }
  return f;
}
}  // namespace

FrequencyMap::FrequencyMap(const robot::RobotParams& robot, const servo::ServoParams& servo, double dt,
                           const Eigen::Vector3d& final_pose, const Eigen::Vector3d& anchor_hz, double t2_min,
                           double t2_max, double t3_min, double t3_max)
    : anchor_hz_(anchor_hz), t2_min_(t2_min - kStep), t3_min_(t3_min - kStep), step_(kStep) {
  // The map's model: each drive's spring linearised at its effective stiffness for a vibration
  // of kMapAmplitude (harmonic balance), not at zero deflection: a harmonic drive that gravity
  // unloads (θ2 at 90°) is soft only for vibrations far smaller than a move leaves, and the
  // small-signal stiffness would put a sharp dip into the map there.
  robot::RobotParams linear = robot;
  for (auto& d : linear.drives) {
    const double k = robot::effective_stiffness(d.stiffness, kMapAmplitude);
    d.stiffness.k_low_Nm_rad = d.stiffness.k_high_Nm_rad = k;
  }
  const robot::RobotModel model(linear);
  n2_ = static_cast<int>(std::ceil((t2_max + kStep - t2_min_) / step_)) + 1;
  n3_ = static_cast<int>(std::ceil((t3_max + kStep - t3_min_) / step_)) + 1;
  grid_.resize(static_cast<std::size_t>(n2_ * n3_));
  for (int i = 0; i < n2_; ++i) {
    for (int j = 0; j < n3_; ++j) {
      grid_[static_cast<std::size_t>(i * n3_ + j)] =
          closed_loop_modes(model, servo, dt, t2_min_ + i * step_, t3_min_ + j * step_);
    }
  }
  // From the table itself, so that the map gives the anchor exactly at the final pose.
  final_ = lookup(final_pose[1], final_pose[2]);
  for (int i = 1; i < 3; ++i) {
    const double a = anchor_hz[i];
    if (a > 0 && final_[1] > 0 && final_[2] > 0) {
      follows_[i] = std::abs(std::log(a / final_[1])) <= std::abs(std::log(a / final_[2])) ? 1 : 2;
    }
  }
}

FrequencyMap::JointRange FrequencyMap::range_of(const std::vector<Eigen::Vector3d>& points) {
  JointRange r;
  for (const auto& p : points) {
    r.t2_lo = std::min(r.t2_lo, p[1]);
    r.t2_hi = std::max(r.t2_hi, p[1]);
    r.t3_lo = std::min(r.t3_lo, p[2]);
    r.t3_hi = std::max(r.t3_hi, p[2]);
  }
  return r;
}

FrequencyMap::FrequencyMap(const robot::RobotParams& robot, const servo::ServoParams& servo, double dt_s,
                           const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& anchor_hz)
    : FrequencyMap(robot, servo, dt_s, points.back(), anchor_hz, range_of(points)) {}

FrequencyMap::FrequencyMap(const robot::RobotParams& robot, const servo::ServoParams& servo, double dt_s,
                           const Eigen::Vector3d& final_pose, const Eigen::Vector3d& anchor_hz, const JointRange& r)
    : FrequencyMap(robot, servo, dt_s, final_pose, anchor_hz, r.t2_lo, r.t2_hi, r.t3_lo, r.t3_hi) {}

Eigen::Vector3d FrequencyMap::lookup(double theta2, double theta3) const {
  const double u = std::clamp((theta2 - t2_min_) / step_, 0.0, n2_ - 1.000001);
  const double v = std::clamp((theta3 - t3_min_) / step_, 0.0, n3_ - 1.000001);
  const int i = static_cast<int>(u), j = static_cast<int>(v);
  const double a = u - i, b = v - j;
  auto at = [&](int ii, int jj) { return grid_[static_cast<std::size_t>(ii * n3_ + jj)]; };
  return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
         a * b * at(i + 1, j + 1);
}

Eigen::Vector3d FrequencyMap::frequency_hz(const Eigen::Vector3d& theta) const {
  const Eigen::Vector3d now = lookup(theta[1], theta[2]);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const int k = follows_[i];
    if (anchor_hz_[i] > 0 && final_[k] > 0 && now[k] > 0) f[i] = anchor_hz_[i] * now[k] / final_[k];
  }
  return f;
}

}  // namespace quell::analysis
