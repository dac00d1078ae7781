#include "quell/app/resolved_launch.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "quell/app/atomic_file.hpp"
#include "quell/app/impulses_json.hpp"
#include "quell/config.hpp"

// The fields of each configuration, one list per type, for nlohmann's (de)serialisation; every
// one is written and read back (a field missing from a read file is an error, never a default).
namespace nlohmann {
template <>
struct adl_serializer<Eigen::Vector3d> {
  static void to_json(json& j, const Eigen::Vector3d& v) { j = json::array({v[0], v[1], v[2]}); }
  static void from_json(const json& j, Eigen::Vector3d& v) {
    v = {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
  }
};
template <class T>
struct adl_serializer<std::optional<T>> {
  static void to_json(json& j, const std::optional<T>& v) { j = v ? json(*v) : json(nullptr); }
  static void from_json(const json& j, std::optional<T>& v) {
    v = j.is_null() ? std::nullopt : std::optional<T>(j.get<T>());
  }
};
}  // namespace nlohmann

namespace quell::robot {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LinkParams, l_a_m, l_b_m, l_c_m, l_d_m, m_a_kg, m_b_kg, m_c_kg, m_d_kg, l_ga_m,
                                   l_gb_m, l_gc_m, l_gd_m, J_a_kgm2, J_b_kgm2, J_c_kgm2, J_d_kgm2)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Stiffness, k_low_Nm_rad, k_high_Nm_rad, transition_rad)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DriveParams, motor_inertia_kgm2, gear_ratio, motor_viscous_Nms, link_viscous_Nms,
                                   spring_damping_Nms, stiffness)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RobotParams, links, drives, payload_kg, gravity_m_s2)
}  // namespace quell::robot
namespace quell::servo {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AxisGains, position_gain_1_s, velocity_gain_Nms, velocity_integral_Nm,
                                   torque_limit_Nm, velocity_feedforward, acceleration_feedforward)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ServoParams, axes)
}  // namespace quell::servo
namespace quell::motion {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrajectorySpec, name, points_rad, durations_s, ramp_fraction)
}  // namespace quell::motion
namespace quell::learner {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ListSettings, a1_min, a1_max, t2_band, t2_probe, a1_probe, t2_resolution,
                                   a1_resolution, max_phase_trials, improvement)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MlistSettings, tap_spacing_s, max_duration_s, max_taps, first_radius, min_radius,
                                   improvement, agreement, prior_weight, cg_iterations, remembered_trials,
                                   standard_within)
}  // namespace quell::learner
namespace quell::campaign {
void to_json(nlohmann::json& j, const MlistDelay& d) {
  j = {{"shaper", shaper::to_string(d.shaper)}, {"seconds", d.seconds}};
}
void from_json(const nlohmann::json& j, MlistDelay& d) {
  d.shaper = shaper::parse_shaper_kind(j.at("shaper").get<std::string>());
  d.seconds = j.at("seconds").get<std::optional<double>>();
}
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CampaignConfig, trajectory, trajectory_label, payload_kg, seed, robot, dt_s,
                                   residual_window_s, record_after_window_s, modes, robot_params, servo, deployment,
                                   list_trials, list_fixed_ist, list_initial_a1, list_initial_t2_s, list, mlist_trials,
                                   mlist, mlist_delay, mlist_start, given_shaper)
}  // namespace quell::campaign

namespace quell::app {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LaunchConfig, campaign, mode, out_dir, domain, stall_timeout_ms, list_trials, secure,
                                   plant_config, servo_config, accel_config, shaper_file, mlist_start_file, resume,
                                   plots, external, external_list, description, fingerprint, flags_json)

namespace {}

std::string resolved_launch_text(const LaunchConfig& config) {
  return nlohmann::json{{"format", kResolvedLaunchFormat}, {"launch", config}}.dump(1) + "\n";
}

LaunchConfig read_resolved_launch(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("--launch: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError("--launch: " + path + ": " + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kResolvedLaunchFormat)
    throw ConfigError("--launch: " + path + " is not a resolved launch (" + kResolvedLaunchFormat +
                      "): quell-launch writes one");
  try {
    return j.at("launch").get<LaunchConfig>();
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError("--launch: " + path + ": " + e.what());
  } catch (const std::invalid_argument& e) {  // a shaper's name that is none, an impulse list unpaired
    throw ConfigError("--launch: " + path + ": " + e.what());
  }
}

void write_resolved_launch(const std::string& path, const LaunchConfig& config) {
  write_atomically(path, resolved_launch_text(config));
}

}  // namespace quell::app
