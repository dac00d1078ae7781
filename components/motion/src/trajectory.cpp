#include "quell/motion/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include "quell/units.hpp"

namespace quell::motion {

namespace {
std::string degrees(double rad) {
  std::ostringstream out;
  out.precision(4);
  out << rad / kDeg;
  return out.str();
}
}  // namespace

JointLimits JointLimits::defaults() {
  JointLimits l;
  l.min_rad = Vector3(-180, -10, -90) * kDeg;
  l.max_rad = Vector3(180, 160, 90) * kDeg;
  l.min_parallelogram_rad = 10 * kDeg;
  l.max_parallelogram_rad = 170 * kDeg;
  l.max_speed_rad_s = Vector3(150, 150, 150) * kDeg;
  l.max_acceleration_rad_s2 = Vector3(600, 600, 600) * kDeg;
  return l;
}

Trajectory::Trajectory(TrajectorySpec spec, const JointLimits& limits) : spec_(std::move(spec)) {
  const auto& p = spec_.points_rad;
  const auto& d = spec_.durations_s;
  if (p.size() < 2)
    throw std::invalid_argument("a trajectory needs at least 2 points, got " + std::to_string(p.size()));
  if (d.size() != p.size() - 1) {
    throw std::invalid_argument("durations_s needs one entry per segment: " + std::to_string(p.size() - 1) + " for " +
                                std::to_string(p.size()) + " points, got " + std::to_string(d.size()));
  }
  if (!(spec_.ramp_fraction > 0 && spec_.ramp_fraction <= 0.5)) {
    throw std::invalid_argument("ramp_fraction must be in (0, 0.5], got " + std::to_string(spec_.ramp_fraction));
  }
  for (std::size_t j = 0; j < d.size(); ++j) {
    if (!(d[j] > 0) || !std::isfinite(d[j])) {
      throw std::invalid_argument("durations_s[" + std::to_string(j) + "] must be positive, got " +
                                  std::to_string(d[j]));
    }
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(p[k][i])) throw std::invalid_argument("point " + std::to_string(k) + " is not finite");
      if (p[k][i] < limits.min_rad[i] || p[k][i] > limits.max_rad[i]) {
        throw std::invalid_argument("point " + std::to_string(k) + ": " + kAxisNames[i] + " = " + degrees(p[k][i]) +
                                    " deg is outside its range [" + degrees(limits.min_rad[i]) + ", " +
                                    degrees(limits.max_rad[i]) + "] deg");
      }
    }
    const double fold = p[k][1] - p[k][2];
    if (fold < limits.min_parallelogram_rad || fold > limits.max_parallelogram_rad) {
      throw std::invalid_argument("point " + std::to_string(k) + ": theta2 - theta3 = " + degrees(fold) +
                                  " deg is outside the parallelogram's range [" +
                                  degrees(limits.min_parallelogram_rad) + ", " + degrees(limits.max_parallelogram_rad) +
                                  "] deg");
    }
  }
  // Velocities at the points: rest at the ends; at via points the rule in the header.
  point_velocities_.assign(p.size(), Vector3::Zero());
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double before = (p[k][i] - p[k - 1][i]) / d[k - 1];
      const double after = (p[k + 1][i] - p[k][i]) / d[k];
      point_velocities_[k][i] = before * after > 0 ? 0.5 * (before + after) : 0.0;
    }
  }
  start_times_.resize(d.size());
  cruise_velocities_.resize(d.size());
  double t = 0;
  for (std::size_t j = 0; j < d.size(); ++j) {
    start_times_[j] = t;
    const double ta = spec_.ramp_fraction * d[j];
    for (int i = 0; i < 3; ++i) {
      const double delta = p[j + 1][i] - p[j][i];
      const double vs = point_velocities_[j][i], ve = point_velocities_[j + 1][i];
      const double vc = (delta - 0.5 * (vs + ve) * ta) / (d[j] - ta);
      cruise_velocities_[j][i] = vc;
      const double speed = std::max({std::abs(vs), std::abs(ve), std::abs(vc)});
      const double accel = std::max(std::abs(vc - vs), std::abs(ve - vc)) / ta;
      const std::string where = "segment " + std::to_string(j) + ": " + kAxisNames[i];
      if (speed > limits.max_speed_rad_s[i] * (1 + 1e-12)) {
        throw std::invalid_argument(where + " needs " + degrees(speed) + " deg/s, above its limit of " +
                                    degrees(limits.max_speed_rad_s[i]) + " deg/s: lengthen durations_s[" +
                                    std::to_string(j) + "]");
      }
      if (accel > limits.max_acceleration_rad_s2[i] * (1 + 1e-12)) {
        throw std::invalid_argument(where + " needs " + degrees(accel) + " deg/s^2, above its limit of " +
                                    degrees(limits.max_acceleration_rad_s2[i]) + " deg/s^2: lengthen durations_s[" +
                                    std::to_string(j) + "] or raise ramp_fraction");
      }
    }
    t += d[j];
  }
  end_time_ = t;
}

JointSample Trajectory::at(double t) const {
  const auto& p = spec_.points_rad;
  JointSample s;
  if (t <= 0) {
    s.position_rad = p.front();
    return s;
  }
  if (t >= end_time_) {
    s.position_rad = p.back();
    return s;
  }
  const auto it = std::upper_bound(start_times_.begin(), start_times_.end(), t);
  const std::size_t j = static_cast<std::size_t>(it - start_times_.begin()) - 1;
  const double D = spec_.durations_s[j];
  const double ta = spec_.ramp_fraction * D;
  const double tau = t - start_times_[j];
  for (int i = 0; i < 3; ++i) {
    const double vs = point_velocities_[j][i], ve = point_velocities_[j + 1][i], vc = cruise_velocities_[j][i];
    double x, v, a;
    if (tau < ta) {
      a = (vc - vs) / ta;
      v = vs + a * tau;
      x = vs * tau + 0.5 * a * tau * tau;
    } else if (tau < D - ta) {
      a = 0;
      v = vc;
      x = 0.5 * (vs + vc) * ta + vc * (tau - ta);
    } else {
      const double u = tau - (D - ta);
      a = (ve - vc) / ta;
      v = vc + a * u;
      x = 0.5 * (vs + vc) * ta + vc * (D - 2 * ta) + vc * u + 0.5 * a * u * u;
    }
    s.position_rad[i] = p[j][i] + x;
    s.velocity_rad_s[i] = v;
    s.acceleration_rad_s2[i] = a;
  }
  return s;
}

TrajectorySpec table3_trajectory(int number) {
  if (number == 1) return {"table3-1", {Vector3(0, 90, 0) * kDeg, Vector3(0, 57, 36) * kDeg}, {1.0}, 0.25};
  if (number == 2) {
    return {"table3-2",
            {Vector3(58.6, 26, 0) * kDeg, Vector3(0, 90, 0) * kDeg, Vector3(-45, 132, 14) * kDeg},
            {1.0, 0.75},
            0.25};
  }
  throw std::invalid_argument("the built-in trajectories are 1 and 2, got " + std::to_string(number));
}

}  // namespace quell::motion
