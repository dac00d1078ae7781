// Validators of topic samples: every floating-point field finite. (Physical ranges of what
// comes from outside are the business of the component that uses it.)
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "quell/dds/topics.hpp"

namespace quell::lockstep {

namespace detail {
template <std::size_t N>
std::optional<std::string> finite(const double (&values)[N], const char* field) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(values[i])) return std::string(field) + "[" + std::to_string(i) + "] is not finite";
  }
  return std::nullopt;
}
inline std::optional<std::string> finite(double value, const char* field) {
  if (!std::isfinite(value)) return std::string(field) + " is not finite";
  return std::nullopt;
}
template <class... Checks>
std::optional<std::string> first_of(const Checks&... checks) {
  std::optional<std::string> result;
  ((result = result ? result : checks), ...);
  return result;
}
}  // namespace detail

// Why a sample must not be used, or nullopt when it may.
inline std::optional<std::string> invalid_reason(const quell_JointTorque& s) {
  return detail::finite(s.motor_torque_Nm, "motor_torque_Nm");
}
inline std::optional<std::string> invalid_reason(const quell_JointCommand& s) {
  using detail::finite;
  return detail::first_of(finite(s.position_rad, "position_rad"),
                          finite(s.velocity_rad_s, "velocity_rad_s"),
                          finite(s.acceleration_rad_s2, "acceleration_rad_s2"));
}
inline std::optional<std::string> invalid_reason(const quell_PlantState& s) {
  using detail::finite;
  return detail::first_of(finite(s.time_s, "time_s"), finite(s.motor_angle_rad, "motor_angle_rad"),
                          finite(s.motor_rate_rad_s, "motor_rate_rad_s"),
                          finite(s.link_angle_rad, "link_angle_rad"),
                          finite(s.link_rate_rad_s, "link_rate_rad_s"),
                          finite(s.link_accel_rad_s2, "link_accel_rad_s2"),
                          finite(s.p_WTip_W_m, "p_WTip_W_m"), finite(s.a_WTip_W_m_s2, "a_WTip_W_m_s2"));
}
inline std::optional<std::string> invalid_reason(const quell_Acceleration& s) {
  using detail::finite;
  return detail::first_of(finite(s.time_s, "time_s"),
                          finite(s.specific_force_S_m_s2, "specific_force_S_m_s2"));
}

}  // namespace quell::lockstep
