#include "quell/app/trial_topic.hpp"

#include <algorithm>
#include <stdexcept>

#include "quell/limits.hpp"
#include "quell/lockstep/session.hpp"

namespace quell::app {

using namespace campaign;

static_assert(quell_MAX_IMPULSES == limits::kMaxImpulses, "one limit of a shaper's impulses");
static_assert(static_cast<int>(UpdateRule::kBest) == quell_RULE_BEST &&
                  static_cast<int>(UpdateRule::kRetrySecant) == quell_RULE_RETRY_SECANT &&
                  static_cast<int>(UpdateRule::kRetryAverage) == quell_RULE_RETRY_AVERAGE,
              "UpdateRule follows idl/Common.idl's order");

namespace {
// quell/impulse_rule.hpp's ShaperType is the IDL's, in order (checked in validate.cpp).
quell_ShaperType idl_type(ShaperType type) { return static_cast<quell_ShaperType>(static_cast<int32_t>(type)); }

}  // namespace

quell_AxisShaper to_topic(const Shaper& s) {
  if (s.impulses.empty() || s.impulses.size() > quell_MAX_IMPULSES)
    throw std::logic_error("a shaper of " + std::to_string(s.impulses.size()) + " impulses does not fit a Trial");
  quell_AxisShaper a{};
  a.type = idl_type(s.type);
  a.impulse_count = static_cast<uint8_t>(s.impulses.size());
  for (std::size_t k = 0; k < s.impulses.size(); ++k) {
    a.amplitude[k] = s.impulses[k].amplitude;
    a.time_s[k] = s.impulses[k].time_s;
  }
  a.frequency_hz = s.frequency_hz;
  a.damping_ratio = s.damping_ratio;
  return a;
}

quell_Trial to_topic(const Trial& trial) {
  quell_Trial t{};
  t.robot = trial.robot;
  t.number = trial.index;
  t.run_index = trial.index;
  if (trial.mode.size() >= sizeof t.mode) throw std::logic_error("mode '" + trial.mode + "' is too long for a Trial");
  lockstep::copy_text(t.mode, trial.mode);
  t.seed = trial.seed;
  t.dt_s = trial.dt_s;
  t.tick_count = trial.tick_count;
  t.payload_kg = trial.payload_kg;
  const auto& points = trial.trajectory.points_rad;
  if (points.size() > quell_MAX_POINTS) throw std::logic_error("a trajectory of more points than a Trial holds");
  t.point_count = static_cast<uint8_t>(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int i = 0; i < 3; ++i) t.points_rad[k][i] = points[k][i];
  }
  for (std::size_t k = 0; k < trial.trajectory.durations_s.size(); ++k)
    t.durations_s[k] = trial.trajectory.durations_s[k];
  t.ramp_fraction = trial.trajectory.ramp_fraction;
  for (int i = 0; i < 3; ++i) t.shaper[i] = to_topic(trial.shapers[i]);
  t.residual_start_s = trial.window.start_s;
  t.residual_window_s = trial.window.length_s;
  return t;
}

quell_TrialResult to_topic(uint32_t robot, const RunRecord& r) {
  quell_TrialResult out{};
  out.robot = robot;
  out.trial = r.trial;
  out.run_index = r.index;
  lockstep::copy_text(out.mode, r.mode);
  out.M = r.M;
  for (int i = 0; i < 3; ++i) {
    auto& a = out.axis[i];
    const ShaperRecord sh = record_of(r.shaper[i]);
    a.type = idl_type(r.shaper[i].type);
    a.A1 = sh.A.empty() ? 1.0 : sh.A[0];
    a.T2_s = sh.T.size() >= 2 ? sh.T[1] : 0.0;
    a.M_axis = r.M_axis[i];
    a.phi_rad = r.phi ? (*r.phi)[i] : 0.0;
    a.phi_valid = r.phi && r.phi_valid[i];
    a.rule = r.rule ? static_cast<quell_UpdateRule>((*r.rule)[i]) : quell_RULE_NONE;
    a.clipped = r.clipped[i];
    // TVIST's T2 varies: the record holds its first impulse's time only, so only that is given.
    a.impulse_count = static_cast<uint8_t>(std::min({sh.A.size(), sh.T.size(), std::size_t{quell_MAX_IMPULSES}}));
    for (std::size_t k = 0; k < a.impulse_count; ++k) {
      a.amplitude[k] = sh.A[k];
      a.time_s[k] = sh.T[k];
    }
  }
  lockstep::copy_text(out.accel_sha256, r.accel_sha256);
  out.predicted_M = r.mlist ? r.mlist->predicted_M : 0.0;
  return out;
}

}  // namespace quell::app
