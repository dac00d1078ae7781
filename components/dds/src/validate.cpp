#include "quell/lockstep/validate.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "quell/config.hpp"
#include "quell/impulse_rule.hpp"

namespace quell::lockstep {

static_assert(quell_MAX_POINTS == limits::kMaxPoints, "the IDL's MAX_POINTS and quell/limits.hpp differ");
namespace {
constexpr bool same(ShaperType a, quell_ShaperType b) { return static_cast<int>(a) == static_cast<int>(b); }
}  // namespace
static_assert(quell_SHAPER_GIVEN + 1 == kShaperTypeCount && same(ShaperType::kNone, quell_SHAPER_NONE) &&
                  same(ShaperType::kZv, quell_SHAPER_ZV) && same(ShaperType::kZvd, quell_SHAPER_ZVD) &&
                  same(ShaperType::kMzv, quell_SHAPER_MZV) && same(ShaperType::kEi, quell_SHAPER_EI) &&
                  same(ShaperType::kEi2Hump, quell_SHAPER_EI_2HUMP) &&
                  same(ShaperType::kEi3Hump, quell_SHAPER_EI_3HUMP) && same(ShaperType::kIst, quell_SHAPER_IST) &&
                  same(ShaperType::kTvist, quell_SHAPER_TVIST) && same(ShaperType::kList, quell_SHAPER_LIST) &&
                  same(ShaperType::kMlist, quell_SHAPER_MLIST) && same(ShaperType::kGiven, quell_SHAPER_GIVEN),
              "quell/impulse_rule.hpp's ShaperType follows idl/Common.idl's order, every value");

namespace {

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// `field` = v must be finite and in [lo, hi]. Every sample of every stream passes here: text
// is made only for a refusal.
std::optional<std::string> in_range(double v, double lo, double hi, std::string_view field, const char* unit) {
  if (within(v, lo, hi)) return std::nullopt;
  const std::string name(field);
  if (!std::isfinite(v)) return name + " = " + number_text(v) + " is not finite";
  return name + " = " + number_text(v) + " is outside " + closed_range(lo, hi, unit);
}

template <std::size_t N>
std::optional<std::string> all_within(const double (&values)[N], double bound, const char* field, const char* unit) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!within(values[i], -bound, bound))
      return in_range(values[i], -bound, bound, std::string(field) + "[" + std::to_string(i) + "]", unit);
  }
  return std::nullopt;
}

// The first reason of several, in order.
template <class... Checks>
std::optional<std::string> first_of(const Checks&... checks) {
  std::optional<std::string> result;
  ((result = result ? result : checks), ...);
  return result;
}

}  // namespace

std::optional<std::string> invalid_reason(const quell_AxisShaper& a, int axis) {
  const std::string at = "shaper[" + std::to_string(axis) + "]";
  // The enum's bytes as they came off the wire: a value outside the enum must not be loaded as
  // one (undefined behaviour, and UBSan's abort).
  int32_t type = 0;
  static_assert(sizeof type == sizeof a.type);
  std::memcpy(&type, &a.type, sizeof type);
  if (type < 0 || type >= kShaperTypeCount) return at + ".type = " + std::to_string(type) + " is no known shaper";
  if (a.impulse_count < 1 || a.impulse_count > quell_MAX_IMPULSES) {
    return at + ".impulse_count = " + std::to_string(a.impulse_count) + " is outside [1, " +
           std::to_string(quell_MAX_IMPULSES) + "]";
  }
  const std::size_t n = a.impulse_count;
  return shaper_reason(static_cast<ShaperType>(type), std::span(a.amplitude).first(n), std::span(a.time_s).first(n),
                       a.frequency_hz, a.damping_ratio, at);
}

std::optional<std::string> invalid_reason(const quell_JointTorque& s) {
  return all_within(s.motor_torque_Nm, limits::kMaxTorque_Nm, "motor_torque_Nm", "N·m");
}

std::optional<std::string> invalid_reason(const quell_JointCommand& s) {
  return first_of(all_within(s.position_rad, limits::kMaxLinkAngle_rad, "position_rad", "rad"),
                  all_within(s.velocity_rad_s, limits::kMaxLinkRate_rad_s, "velocity_rad_s", "rad/s"),
                  all_within(s.acceleration_rad_s2, limits::kMaxAngularAccel_rad_s2, "acceleration_rad_s2", "rad/s²"));
}

std::optional<std::string> invalid_reason(const quell_PlantState& s) {
  return first_of(in_range(s.time_s, 0, limits::kMaxTime_s, "time_s", "s"),
                  all_within(s.motor_angle_rad, limits::kMaxMotorAngle_rad, "motor_angle_rad", "rad"),
                  all_within(s.motor_rate_rad_s, limits::kMaxMotorRate_rad_s, "motor_rate_rad_s", "rad/s"),
                  all_within(s.link_angle_rad, limits::kMaxLinkAngle_rad, "link_angle_rad", "rad"),
                  all_within(s.link_rate_rad_s, limits::kMaxLinkRate_rad_s, "link_rate_rad_s", "rad/s"),
                  all_within(s.link_accel_rad_s2, limits::kMaxAngularAccel_rad_s2, "link_accel_rad_s2", "rad/s²"),
                  all_within(s.p_WTip_W_m, limits::kMaxPosition_m, "p_WTip_W_m", "m"),
                  all_within(s.a_WTip_W_m_s2, limits::kMaxAcceleration_m_s2, "a_WTip_W_m_s2", "m/s²"));
}

std::optional<std::string> invalid_reason(const quell_Acceleration& s) {
  return first_of(in_range(s.time_s, 0, limits::kMaxTime_s, "time_s", "s"),
                  all_within(s.specific_force_S_m_s2, limits::kMaxAcceleration_m_s2, "specific_force_S_m_s2", "m/s²"));
}

std::optional<std::string> invalid_reason(const quell_Trial& s) {
  if (std::memchr(s.mode, '\0', sizeof s.mode) == nullptr || s.mode[0] == '\0') return std::string("mode is empty");
  if (auto r =
          first_of(in_range(s.dt_s, limits::kMinDt_s, limits::kMaxDt_s, "dt_s", "s"),
                   in_range(s.payload_kg, 0, limits::kMaxPayload_kg, "payload_kg", "kg"),
                   in_range(s.ramp_fraction, limits::kMinRampFraction, limits::kMaxRampFraction, "ramp_fraction", "")))
    return r;
  const double duration = static_cast<double>(s.tick_count) * s.dt_s;
  if (s.tick_count == 0 || duration > limits::kMaxTrialDuration_s) {
    return "tick_count = " + std::to_string(s.tick_count) + " at dt_s " + number_text(s.dt_s) + " is outside (0, " +
           number_text(limits::kMaxTrialDuration_s) + "] s of trial";
  }
  // One point holds a pose (hold_trial); the shaper needs two, and says so itself.
  if (s.point_count < 1 || s.point_count > quell_MAX_POINTS) {
    return "point_count = " + std::to_string(s.point_count) + " is outside [1, " + std::to_string(quell_MAX_POINTS) +
           "]";
  }
  for (int p = 0; p < s.point_count; ++p) {
    if (auto r = all_within(s.points_rad[p], limits::kMaxLinkAngle_rad,
                            ("points_rad[" + std::to_string(p) + "]").c_str(), "rad"))
      return r;
  }
  for (int k = 0; k + 1 < s.point_count; ++k) {
    if (auto r = in_range(s.durations_s[k], limits::kMinSegment_s, limits::kMaxSegment_s,
                          "durations_s[" + std::to_string(k) + "]", "s"))
      return r;
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (auto r = invalid_reason(s.shaper[axis], axis)) return r;
  }
  return first_of(
      in_range(s.residual_start_s, 0, duration, "residual_start_s", "s (the trial's length)"),
      in_range(s.residual_window_s, 1e-3, duration - (std::isfinite(s.residual_start_s) ? s.residual_start_s : 0),
               "residual_window_s", "s (what is left of the trial)"));
}

quell_Trial hold_trial(uint32_t robot, uint32_t number, uint32_t tick_count, double dt_s, const double (&pose_rad)[3]) {
  quell_Trial t{};
  t.robot = robot;
  t.number = number;
  std::strncpy(t.mode, "none", sizeof t.mode - 1);
  t.dt_s = dt_s;
  t.tick_count = tick_count;
  t.point_count = 1;
  for (int i = 0; i < 3; ++i) t.points_rad[0][i] = pose_rad[i];
  t.ramp_fraction = 0.25;
  for (auto& axis : t.shaper) {
    axis.type = quell_SHAPER_NONE;
    axis.impulse_count = 1;
    axis.amplitude[0] = 1;
  }
  t.residual_window_s = static_cast<double>(tick_count) * dt_s;
  return t;
}

}  // namespace quell::lockstep
