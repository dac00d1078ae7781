#include "trial_shaper.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quell/limits.hpp"

namespace quell::shaper {

motion::TrajectorySpec trajectory_of(const quell_Trial& trial) {
  if (trial.point_count < 2 || trial.point_count > quell_MAX_POINTS) {
    throw std::invalid_argument("Trial " + std::to_string(trial.number) + ": point_count must be in [2, 8], got " +
                                std::to_string(trial.point_count));
  }
  motion::TrajectorySpec spec;
  spec.name = "trial";
  for (int k = 0; k < trial.point_count; ++k) {
    spec.points_rad.emplace_back(trial.points_rad[k][0], trial.points_rad[k][1], trial.points_rad[k][2]);
  }
  for (int k = 0; k + 1 < trial.point_count; ++k) spec.durations_s.push_back(trial.durations_s[k]);
  spec.ramp_fraction = trial.ramp_fraction;
  return spec;
}

namespace {
// T2 of eq. 17 and eq. 21: half the damped period of a mode of natural frequency `f_hz`.
double half_damped_period_s(double f_hz, double zeta) { return 0.5 / (f_hz * std::sqrt(1 - zeta * zeta)); }

ImpulseSequence impulses_of(const quell_AxisShaper& axis, int index) {
  if (axis.type == quell_SHAPER_NONE) return {{1.0, 0.0}};
  if (axis.impulse_count < 1 || axis.impulse_count > quell_MAX_IMPULSES) {
    throw std::invalid_argument("axis " + std::to_string(index + 1) + ": impulse_count must be in [1, " +
                                std::to_string(quell_MAX_IMPULSES) + "]");
  }
  ImpulseSequence seq;
  // The rest of the rule (quell/impulse_rule.hpp) is ShapedReference's, in both chains.
  for (int k = 0; k < axis.impulse_count; ++k) seq.push_back({axis.amplitude[k], axis.time_s[k]});
  return seq;
}
}  // namespace

TrialShaper::TrialShaper(const quell_Trial& trial, const robot::RobotParams& robot, const servo::ServoParams& servo)
    : trajectory_(trajectory_of(trial)), dt_(trial.dt_s) {
  std::array<ImpulseSequence, 3> axes;
  Vector3 anchor = Vector3::Zero();
  for (int i = 0; i < 3; ++i) {
    const quell_AxisShaper& axis = trial.shaper[i];
    if (axis.type == quell_SHAPER_TVIST) {
      // A1 from eq. 16 (in amplitude[0]); T2(t) from the map anchored at the identified frequency.
      // A1's range is the rule of a shaper's two-impulse form (quell/impulse_rule.hpp).
      const double a1 = axis.amplitude[0];
      const auto form =
          invalid_reason({{a1, 0.0}, {1 - a1, 0.5 / axis.frequency_hz}}, "TVIST", {.count = 2, .two_impulse = true});
      if (!(axis.frequency_hz > 0) || !(axis.damping_ratio >= 0 && axis.damping_ratio < 1) || form) {
        throw std::invalid_argument("axis " + std::to_string(i + 1) +
                                    ": TVIST needs frequency > 0, 0 <= zeta < 1, A1 in [0.5, 1]");
      }
      tvist_[i] = true;
      a1_[i] = axis.amplitude[0];
      zeta_[i] = axis.damping_ratio;
      anchor[i] = axis.frequency_hz;
      axes[i] = {{1.0, 0.0}};
    } else {
      axes[i] = impulses_of(axis, i);
    }
  }
  shaped_ = std::make_unique<ShapedReference>(trajectory_, axes);
  if (tvist_.any()) {
    map_ = std::make_unique<analysis::FrequencyMap>(robot.with_payload(trial.payload_kg), servo, trial.dt_s,
                                                    trajectory_.spec().points_rad, anchor);
    const Vector3 f0 = map_->frequency_hz(trajectory_.spec().points_rad.front());
    for (int i = 0; i < 3; ++i) {
      if (tvist_[i]) t2_[i] = half_damped_period_s(f0[i], zeta_[i]);  // eq. 17 at the start
    }
  }
}

motion::JointSample TrialShaper::command(uint32_t tick, const std::optional<Vector3>& previous_link_angles) {
  const double t = tick * dt_;
  if (!tvist_.any()) return shaped_->at(t);
  if (previous_link_angles) {
    // eq. 21: T2(t) = π / (ω(θ(t)) √(1 − ζ²)) = 1 / (2 f_d(θ)), from the measured pose.
    // T2 may change by at most half a tick per tick: the delayed reference r(t − T2(t)) then
    // always moves forward in time (d(t − T2)/dt ≥ 1/2), however fast the pose changes.
    const Vector3 f = map_->frequency_hz(*previous_link_angles);
    for (int i = 0; i < 3; ++i) {
      if (!tvist_[i] || !(f[i] > 0)) continue;
      const double target = half_damped_period_s(f[i], zeta_[i]);
      const double next = std::clamp(target, t2_[i] - 0.5 * dt_, t2_[i] + 0.5 * dt_);
      t2_rate_[i] = (next - t2_[i]) / dt_;
      t2_[i] = next;
    }
  }
  motion::JointSample fixed = shaped_->at(t);
  const motion::JointSample varying = shaped_->at_time_varying(t, a1_, t2_, t2_rate_);
  for (int i = 0; i < 3; ++i) {
    if (!tvist_[i]) continue;
    fixed.position_rad[i] = varying.position_rad[i];
    fixed.velocity_rad_s[i] = varying.velocity_rad_s[i];
    fixed.acceleration_rad_s2[i] = varying.acceleration_rad_s2[i];
  }
  return fixed;
}

}  // namespace quell::shaper
