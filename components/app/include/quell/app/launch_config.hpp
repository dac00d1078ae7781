// What a launch runs (docs/architecture.md "The launch: flags and deploy/default.toml"): deploy/default.toml's keys,
// each overridden by its command-line flag. Shared by quell-launch and quell-learner.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "quell/campaign/campaign.hpp"

namespace quell::app {

struct LaunchConfig {
  campaign::CampaignConfig campaign;
  std::string mode = "all";
  std::string out_dir = "out";
  uint32_t domain = 0;
  // How long a silent peer may be before it counts as stalled or dead, passed to every
  // process (--stall-timeout-ms): raise it where many processes share few cores.
  int64_t stall_timeout_ms = 1000;
  int64_t list_trials = 10;
  bool secure = false;
  std::string plant_config;      // path of plant.toml ("" = built-in defaults)
  std::string servo_config;      // servo.toml
  std::string accel_config;      // accel.toml
  std::string shaper_file;       // run.shaper, --shaper: the shaper mode `given` runs ("" = none)
  std::string mlist_start_file;  // mlist.start, --mlist-start: MLIST's warm start ("" = the fit)
  bool resume = false;           // continue the launch in out_dir (learning.db)
  bool plots = true;             // draw the report (deploy/report) when the launch ends
  // --deployment processes: components something outside plays (a real sensor, another
  // DDS vendor's program), which the launcher does not start. Not part of the fingerprint.
  std::vector<std::string> external;
  std::string external_list;  // as given (run.external, --external)
  // What fixes a launch's results, one item per line (deployment and domain do not), its
  // SHA-256, and the flags that reproduce it (JSON): learning.db keeps all three.
  std::string description, fingerprint, flags_json;
  bool operator==(const LaunchConfig&) const = default;
};

// Reads `path` (strict: unknown keys, types and ranges are ConfigErrors), each of `sets`
// (--set KEY=VALUE) applied to it first. Relative file paths in it are relative to its folder.
LaunchConfig load_launch_config(const std::string& path, const std::vector<std::string>& sets = {});

// "all" → none, ist, tvist; a comma list of modes → the baseline first, then the list without
// repetitions. Throws ConfigError naming a mode that does not exist.
std::vector<std::string> expand_modes(const std::string& mode);

// The trajectory: "1", "2" (Table 3) or a trajectory file (load_trajectory_file).
motion::TrajectorySpec resolve_trajectory(const std::string& which);

// The command-line flags of a launch (docs/architecture.md), each overriding a key of the file.
struct LaunchFlags {
  std::string config_file, out, mode, trajectory, deployment;
  std::optional<double> payload;  // each empty when not given
  std::optional<int64_t> seed, trials;
  bool secure = false;
  std::string resume;             // DIR of an interrupted launch: continue it (only --deployment may change)
  std::string external;           // --external: comma list (run.external)
  std::string shaper;             // --shaper FILE (run.shaper): run that shaper.toml as mode given
  std::string mlist_start;        // --mlist-start FILE (mlist.start): MLIST's first trial runs its FIR
  std::vector<std::string> sets;  // --set KEY=VALUE: a key of the launch file (the flags still win)
  bool print_config = false;      // --print-config: print the resolved launch, run nothing
  bool overwrite = false;         // --overwrite: replace a finished launch in the output folder
  int plots = 0;                  // --plots (> 0) / --no-plots (< 0): report.plots; 0 when neither is given
};
void add_launch_flags(CLI::App& app, LaunchFlags& flags);
// Loads the file (flags.config_file, or `default_config`), applies the flags, checks the
// placement and plans the campaign (its trajectory, modes, given shaper, warm start, budgets).
// Throws ConfigError (or std::invalid_argument) on bad input.
// With flags.resume, the launch stored in that folder's learning.db is resolved again from its
// flags and must have the same fingerprint (a ConfigError names the first item that differs).
LaunchConfig resolve_launch(const LaunchFlags& flags, const std::string& default_config);

// Before a fresh launch starts: it refuses a folder whose learning.db is unfinished or not
// Quell's, and one that holds a finished launch unless `overwrite`: then it deletes that
// launch's outputs (learning.db, summary.json, shaper.toml, runs/, logs/, the report) and says
// so on stderr. (A resumed launch was checked by resolve_launch.)
// Throws ConfigError naming the problem (nothing is changed then).
void check_output_folder(const LaunchConfig& config, bool overwrite = false);

// MLIST's warm start from a shaper file (--mlist-start): each axis's FIR (one impulse at 0 where
// unshaped), non-negative, at least one axis shaped; a ConfigError naming the file and the
// problem otherwise.
std::array<shaper::ImpulseSequence, 3> read_mlist_start(const std::string& path);

// What --print-config prints: the resolved launch as a launch file (every parameter, paths
// absolute), which --config reads back to the same launch, then what its fingerprint covers
// (comments).
std::string config_text(const LaunchConfig& config);

}  // namespace quell::app
