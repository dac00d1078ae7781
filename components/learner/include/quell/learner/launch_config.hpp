// What a launch runs (ARCHITECTURE.md "Command-line contract"): deploy/default.toml's keys,
// each overridden by its command-line flag. Shared by quell-launch and quell-learner.
#pragma once

#include <string>
#include <vector>

#include "quell/learner/campaign.hpp"

namespace quell::learner {

struct LaunchConfig {
  CampaignConfig campaign;
  std::string mode = "all";
  std::string out_dir = "out";
  uint32_t domain = 0;
  int64_t list_trials = 10;
  bool secure = false;
  std::string plant_config;  // path of plant.toml ("" = built-in defaults)
};

// Reads `path` (strict: unknown keys, types and ranges are ConfigErrors). Relative file paths
// in it are relative to its folder.
LaunchConfig load_launch_config(const std::string& path);

// "all" → none, ist, tvist; a comma list of modes → the baseline first, then the list without
// repetitions. Throws ConfigError naming a mode that does not exist.
std::vector<std::string> expand_modes(const std::string& mode);

// The trajectory: "1", "2" (Table 3) or a trajectory file (load_trajectory_file).
shaper::TrajectorySpec resolve_trajectory(const std::string& which);

// Fills campaign.trajectory and campaign.modes from the other fields; call after overrides.
void finalise(LaunchConfig& config);

}  // namespace quell::learner
