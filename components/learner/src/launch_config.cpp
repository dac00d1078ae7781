#include "quell/learner/launch_config.hpp"

#include <algorithm>
#include <filesystem>

#include "quell/config.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/config.hpp"

namespace quell::learner {

LaunchConfig load_launch_config(const std::string& path) {
  LaunchConfig c;
  ConfigReader r(path);
  std::string trajectory = c.campaign.trajectory_label;
  r.text("run.trajectory", trajectory, 4096);
  r.number("run.payload_kg", c.campaign.payload_kg, 0, 200, "kg");
  int64_t seed = static_cast<int64_t>(c.campaign.seed);
  r.integer("run.seed", seed, 0, INT64_MAX);
  r.text("run.mode", c.mode, 256);
  r.text("run.deployment", c.campaign.deployment, 16);
  r.integer("run.trials", c.list_trials, 1, 1000);
  r.number("run.dt_s", c.campaign.dt_s, 1e-4, 0.01, "s");
  r.number("run.residual_window_s", c.campaign.residual_window_s, 0.2, 10, "s");
  r.text("run.out", c.out_dir, 4096);
  int64_t domain = c.domain, robot = c.campaign.robot;
  r.integer("dds.domain", domain, 0, 230);
  r.integer("dds.robot", robot, 0, 1000000);
  std::string plant = "plant.toml", servo = "servo.toml", accel = "accel.toml";
  r.text("files.plant", plant, 4096);
  r.text("files.servo", servo, 4096);
  r.text("files.accel", accel, 4096);
  r.reject_unknown_keys();
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  auto relative = [&](const std::string& p) {
    return std::filesystem::path(p).is_absolute() ? p : (base / p).lexically_normal().string();
  };
  c.campaign.trajectory_label = (trajectory == "1" || trajectory == "2") ? trajectory : relative(trajectory);
  c.campaign.seed = static_cast<uint64_t>(seed);
  c.domain = static_cast<uint32_t>(domain);
  c.campaign.robot = static_cast<uint32_t>(robot);
  c.plant_config = plant.empty() ? "" : relative(plant);
  c.servo_config = servo.empty() ? "" : relative(servo);
  c.accel_config = accel.empty() ? "" : relative(accel);
  c.out_dir = relative(c.out_dir);
  return c;
}

std::vector<std::string> expand_modes(const std::string& mode) {
  std::vector<std::string> out{"none"};
  if (mode == "all") {
    out.insert(out.end(), {"ist", "tvist"});  // and LIST, with issue #5
    return out;
  }
  std::string::size_type start = 0;
  while (start <= mode.size()) {
    const auto end = std::min(mode.find(',', start), mode.size());
    const std::string name = mode.substr(start, end - start);
    start = end + 1;
    if (name.empty()) continue;
    if (!is_mode(name)) {
      throw ConfigError("--mode: unknown mode '" + name +
                        "' (all, or a comma list of none, ist, tvist, list, zv, zvd, mzv, ei, 2hump_ei, 3hump_ei)");
    }
    if (name == "list") throw ConfigError("--mode: 'list' (the LIST learner) arrives with issue #5");
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

shaper::TrajectorySpec resolve_trajectory(const std::string& which) {
  if (which == "1") return shaper::table3_trajectory(1);
  if (which == "2") return shaper::table3_trajectory(2);
  if (!std::filesystem::exists(which)) {
    throw ConfigError("--trajectory: '" + which + "' is neither 1, 2 nor an existing trajectory file");
  }
  shaper::JointLimits limits = shaper::JointLimits::defaults();
  return shaper::load_trajectory_file(which, limits);
}

void finalise(LaunchConfig& c) {
  if (c.campaign.deployment != "processes" && c.campaign.deployment != "single" && c.campaign.deployment != "netns") {
    throw ConfigError("--deployment: '" + c.campaign.deployment + "' is not one of processes, single, netns");
  }
  c.campaign.trajectory = resolve_trajectory(c.campaign.trajectory_label);
  c.campaign.modes = expand_modes(c.mode);
  c.campaign.modes.erase(c.campaign.modes.begin());  // the baseline always runs first
}

}  // namespace quell::learner

namespace quell::learner {

void add_launch_flags(CLI::App& app, LaunchFlags& f) {
  app.add_option("--config", f.config_file, "launch configuration (TOML); default deploy/default.toml");
  app.add_option("--out", f.out, "output folder (summary.json, runs/, ...)");
  app.add_option("--mode", f.mode, "all, or a comma list of none, ist, tvist, list, zv, zvd, mzv, ei, 2hump_ei, 3hump_ei");
  app.add_option("--trajectory", f.trajectory, "1, 2 or a trajectory file");
  app.add_option("--payload", f.payload, "payload [kg], 0-200");
  app.add_option("--trials", f.trials, "LIST trial budget");
  app.add_option("--seed", f.seed, "seed of every random source");
  app.add_option("--deployment", f.deployment, "processes, single or netns");
  app.add_flag("--secure", f.secure, "DDS Security (issue #7)");
}

LaunchConfig resolve_launch(const LaunchFlags& f, const std::string& default_config) {
  LaunchConfig config = load_launch_config(f.config_file.empty() ? default_config : f.config_file);
  if (!f.out.empty()) config.out_dir = f.out;
  if (!f.mode.empty()) config.mode = f.mode;
  if (!f.trajectory.empty()) config.campaign.trajectory_label = f.trajectory;
  if (!f.deployment.empty()) config.campaign.deployment = f.deployment;
  if (f.payload != -1) {
    if (!(f.payload >= 0 && f.payload <= 200)) throw ConfigError("--payload must be in [0, 200] kg, got " + std::to_string(f.payload));
    config.campaign.payload_kg = f.payload;
  }
  if (f.seed != -1) {
    if (f.seed < 0) throw ConfigError("--seed must be >= 0");
    config.campaign.seed = static_cast<uint64_t>(f.seed);
  }
  if (f.trials != -1) {
    if (f.trials < 1 || f.trials > 1000) throw ConfigError("--trials must be in [1, 1000], got " + std::to_string(f.trials));
    config.list_trials = f.trials;
  }
  if (f.secure) throw ConfigError("--secure: DDS Security arrives with issue #7");
  finalise(config);
  if (!config.servo_config.empty()) config.campaign.servo = servo::load_servo_config(config.servo_config);
  if (!config.plant_config.empty()) config.campaign.robot_params = plant::load_plant_config(config.plant_config).robot;
  if (config.campaign.deployment == "netns") throw ConfigError("--deployment netns arrives with issue #6");
  return config;
}

}  // namespace quell::learner
