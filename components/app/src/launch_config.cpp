#include "quell/app/launch_config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "quell/accel/config.hpp"
#include "quell/app/learning_db.hpp"
#include "quell/app/parameters.hpp"
#include "quell/cli.hpp"
#include "quell/config.hpp"
#include "quell/digest.hpp"
#include "quell/limits.hpp"
#include "quell/names.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/config.hpp"
#include "quell/shaper/shaper_file.hpp"

namespace quell::app {

using namespace campaign;  // the core this application runs

namespace {
using limits::kMaxTrials;
using limits::kMinTrials;
constexpr double kMaxPayload_kg = limits::kMaxPayload_kg;
}  // namespace

LaunchConfig load_launch_config(const std::string& path, const std::vector<std::string>& sets) {
  LaunchConfig c;
  ConfigReader r(path);
  for (const auto& s : sets) r.set(s);
  // The file's own defaults where they are not the launch's: its robot files beside it.
  c.plant_config = "plant.toml";
  c.servo_config = "servo.toml";
  c.accel_config = "accel.toml";
  for (const Parameter& p : parameters()) p.read(r, p, c);
  r.reject_unknown_keys();
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  auto relative = [&](const std::string& p) {
    return std::filesystem::path(p).is_absolute() ? p : (base / p).lexically_normal().string();
  };
  const std::string& trajectory = c.campaign.trajectory_label;
  if (trajectory != "1" && trajectory != "2") c.campaign.trajectory_label = relative(trajectory);
  for (std::string* file : {&c.plant_config, &c.servo_config, &c.accel_config, &c.shaper_file, &c.mlist_start_file})
    *file = file->empty() ? "" : relative(*file);
  // Empty: out/ in the working directory (the installed default.toml's: its own folder is the
  // system's, not the user's).
  c.out_dir = c.out_dir.empty() ? (std::filesystem::current_path() / "out").string() : relative(c.out_dir);
  return c;
}

std::vector<std::string> expand_modes(const std::string& mode) {
  if (mode == "all") return all_modes();
  std::vector<std::string> out{"none"};
  std::string::size_type start = 0;
  while (start <= mode.size()) {
    const auto end = std::min(mode.find(',', start), mode.size());
    const std::string name = mode.substr(start, end - start);
    start = end + 1;
    if (name.empty()) continue;
    if (!is_mode(name)) {
      std::vector<std::string> names{"all"};
      for (const auto& m : modes()) names.emplace_back(m.name);
      throw ConfigError("--mode: unknown mode '" + name + "'" + did_you_mean(name, names) +
                        " (all, or a comma list of " + mode_list() + ")");
    }
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

motion::TrajectorySpec resolve_trajectory(const std::string& which) {
  if (which == "1") return motion::table3_trajectory(1);
  if (which == "2") return motion::table3_trajectory(2);
  if (!std::filesystem::exists(which)) {
    throw ConfigError("--trajectory: '" + which + "' is neither 1, 2 nor an existing trajectory file");
  }
  motion::JointLimits limits = motion::JointLimits::defaults();
  return motion::load_trajectory_file(which, limits);
}

std::array<shaper::ImpulseSequence, 3> read_mlist_start(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw ConfigError("--mlist-start (mlist.start): " + path + " is not a file (a launch's shaper.toml)");
  const shaper::ShaperFile file = shaper::read_shaper_file(path);
  bool any = false;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& axis = file.axes[i];
    if (axis == shaper::ImpulseSequence{{1.0, 0.0}}) continue;  // unshaped
    if (const auto why = shaper::invalid_reason(axis, motion::kAxisNames[i], shaper::ImpulseRule{.non_negative = true}))
      throw ConfigError("--mlist-start: " + path + ": " + *why + " (MLIST's shaper is non-negative)");
    any = true;
  }
  if (!any) throw ConfigError("--mlist-start: " + path + ": every axis is unshaped; there is no shaper to start from");
  return file.axes;
}

namespace {
// Where the launch runs: a deployment Quell knows, and components left to the outside that it
// starts in that deployment.
void check_placement(LaunchConfig& c) {
  if (c.campaign.deployment != "processes" && c.campaign.deployment != "single" && c.campaign.deployment != "netns") {
    throw ConfigError("--deployment: '" + c.campaign.deployment + "' is not one of processes, single, netns");
  }
  c.external.clear();
  for (const auto& name : split_names(c.external_list)) {
    if (name != "plant" && name != "servo" && name != "shaper" && name != "accel") {
      throw ConfigError("--external: '" + name +
                        "' is not a component the launcher starts (plant, servo, shaper, accel)");
    }
    if (std::find(c.external.begin(), c.external.end(), name) == c.external.end()) c.external.push_back(name);
  }
  if (!c.external.empty() && c.campaign.deployment == "single") {
    throw ConfigError("--external: the single-process deployment has no processes to leave out (use processes)");
  }
}

// What the campaign runs: the trajectory, the modes after the baseline, the given shaper (a
// shaper file adds mode given; given without one is refused), MLIST's warm start, the budgets.
void plan_campaign(LaunchConfig& c) {
  c.campaign.trajectory = resolve_trajectory(c.campaign.trajectory_label);
  c.campaign.modes = expand_modes(c.mode);
  const bool given = std::find(c.campaign.modes.begin(), c.campaign.modes.end(), "given") != c.campaign.modes.end();
  c.campaign.given_shaper.reset();
  if (!c.shaper_file.empty()) {
    c.campaign.given_shaper = shaper::read_shaper_file(c.shaper_file).axes;
    if (!given) c.campaign.modes.emplace_back("given");
  } else if (given) {
    throw ConfigError("--mode given runs the shaper of --shaper FILE (run.shaper), and none was given");
  }
  c.campaign.mlist_start.reset();
  if (!c.mlist_start_file.empty()) {
    if (std::find(c.campaign.modes.begin(), c.campaign.modes.end(), "mlist") == c.campaign.modes.end())
      throw ConfigError("--mlist-start (mlist.start): MLIST does not run in this launch (--mode " + c.mode + ")");
    c.campaign.mlist_start = read_mlist_start(c.mlist_start_file);
  }
  c.campaign.list_trials = c.campaign.mlist_trials = static_cast<uint32_t>(c.list_trials);
  c.campaign.modes.erase(c.campaign.modes.begin());  // the baseline always runs first
}
}  // namespace

}  // namespace quell::app

namespace quell::app {

namespace {
// A flag's help: what its key sets, its range and the key (the parameters' table).
std::string help_of(std::string_view key, const std::string& extra = "") {
  const Parameter& p = parameter(key);
  const std::string range = range_text(p);
  return std::string(p.help) + extra + (range.empty() ? "" : ", " + range) + " (" + std::string(p.key) + ")";
}
}  // namespace

void add_launch_flags(CLI::App& app, LaunchFlags& f) {
  app.add_option("--config", f.config_file, "launch configuration (TOML); default deploy/default.toml");
  app.add_option("--out", f.out, help_of("run.out"));
  app.add_option("--mode", f.mode, help_of("run.mode", ": " + mode_list() + "; all is " + join_names(all_modes())));
  app.add_option("--trajectory", f.trajectory, help_of("run.trajectory"));
  // Given or not is told apart by the optionals: any value typed, -1 too, is a value to check.
  app.add_option_function<double>(
         "--payload", [&f](const double& kg) { f.payload = kg; }, help_of("run.payload_kg"))
      ->transform(decimal_number());
  app.add_option_function<int64_t>(
         "--trials", [&f](const int64_t& n) { f.trials = n; }, help_of("run.trials"))
      ->transform(decimal<int64_t>());
  app.add_option_function<int64_t>(
         "--seed", [&f](const int64_t& n) { f.seed = n; }, help_of("run.seed"))
      ->transform(decimal<int64_t>());
  app.add_option("--deployment", f.deployment, help_of("run.deployment"));
  app.add_flag("--secure", f.secure, help_of("dds.secure"));
  app.add_option("--resume", f.resume, "continue the interrupted launch whose outputs are in DIR (learning.db)");
  app.add_option("--external", f.external, help_of("run.external"));
  app.add_option("--set", f.sets, "KEY=VALUE: set a key of the launch file (e.g. run.dt_s=0.002), repeatable")
      ->allow_extra_args(false);
  app.add_flag("--print-config", f.print_config, "print the launch these flags resolve to, and run nothing");
  app.add_flag("--overwrite", f.overwrite, "replace the finished launch in the output folder (else refused)");
  app.add_option("--shaper", f.shaper, help_of("run.shaper"));
  app.add_option("--mlist-start", f.mlist_start, help_of("mlist.start"));
  app.add_flag("--plots,!--no-plots", f.plots, help_of("report.plots"));
}

namespace {

std::string file_digest(const std::string& path) {
  if (path.empty()) return "built-in";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  Sha256 sha;
  sha.update(text.str());
  return sha.hex();
}

// Every digit a double needs to read back the same (the fingerprint is exact).
std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string fingerprint_items(const LaunchConfig& c) {
  const CampaignConfig& campaign = c.campaign;
  std::string d;
  auto line = [&](const std::string& key, const std::string& value) { d += key + " = " + value + "\n"; };
  std::string points, durations;
  for (const auto& p : campaign.trajectory.points_rad)
    points += "[" + exact(p[0]) + " " + exact(p[1]) + " " + exact(p[2]) + "]";
  for (double t : campaign.trajectory.durations_s) durations += exact(t) + " ";
  line("trajectory.points_rad", points);
  line("trajectory.durations_s", durations);
  line("trajectory.ramp_fraction", exact(campaign.trajectory.ramp_fraction));
  line("payload_kg", exact(campaign.payload_kg));
  line("seed", std::to_string(campaign.seed));
  // The noise rule (run_seed): a launch interrupted under the rule before it is not resumed
  // with other noise.
  line("noise", "the seed, the run's mode and its number within the mode");
  line("robot", std::to_string(campaign.robot));
  line("dt_s", exact(campaign.dt_s));
  line("residual_window_s", exact(campaign.residual_window_s));
  line("record_after_window_s", exact(campaign.record_after_window_s));
  std::string modes;
  for (const auto& m : campaign.modes) modes += m + " ";
  line("modes", modes);
  line("list.trials", std::to_string(campaign.list_trials));
  line("list.fixed_ist_axes", std::to_string(campaign.list_fixed_ist[0]) + std::to_string(campaign.list_fixed_ist[1]) +
                                  std::to_string(campaign.list_fixed_ist[2]));
  // Only when given, so that the fingerprints of launches without them stay as they were.
  for (int i = 0; i < 3; ++i) {
    if (campaign.list_initial_a1[i])
      line("list.initial_a1[" + std::to_string(i) + "]", exact(*campaign.list_initial_a1[i]));
    if (campaign.list_initial_t2_s[i])
      line("list.initial_t2_s[" + std::to_string(i) + "]", exact(*campaign.list_initial_t2_s[i]));
  }
  line("list.improvement", exact(campaign.list.improvement));
  line("list.t2_band", exact(campaign.list.t2_band));
  // Only when not the default, so that the fingerprints of launches without it stay as they were.
  if (!campaign.mlist_delay.is_default()) line("mlist.max_delay", campaign.mlist_delay.text());
  line("plant file sha256", file_digest(c.plant_config));
  line("servo file sha256", file_digest(c.servo_config));
  line("accel file sha256", file_digest(c.accel_config));
  // Only when given (the fingerprints of launches without one stay as they were): the impulses
  // themselves, whatever the file's comments or provenance say.
  auto impulses_sha = [](const std::array<shaper::ImpulseSequence, 3>& axes) {
    shaper::ShaperFile impulses;
    impulses.axes = axes;
    Sha256 sha;
    sha.update(shaper::shaper_file_text(impulses));
    return sha.hex();
  };
  if (campaign.given_shaper) line("given shaper sha256", impulses_sha(*campaign.given_shaper));
  // Only when given, as the given shaper: the warm start's impulses.
  if (campaign.mlist_start) line("mlist start sha256", impulses_sha(*campaign.mlist_start));
  return d;
}

std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ha = static_cast<bool>(std::getline(sa, la)), hb = static_cast<bool>(std::getline(sb, lb));
    if (!ha && !hb) return "?";
    if (la != lb || ha != hb) return "stored '" + la + "', now '" + lb + "'";
  }
}

std::string flags_to_json(const LaunchConfig& c, const LaunchFlags& f) {
  auto absolute = [](const std::string& p) {
    return p.empty() ? p : std::filesystem::absolute(p).lexically_normal().string();
  };
  const std::string& t = c.campaign.trajectory_label;
  nlohmann::json j = {{"config", absolute(f.config_file)},
                      {"mode", c.mode},
                      {"trajectory", t == "1" || t == "2" ? t : absolute(t)},
                      {"payload", c.campaign.payload_kg},
                      {"seed", c.campaign.seed},
                      {"trials", c.list_trials},
                      {"deployment", c.campaign.deployment},
                      {"shaper", absolute(c.shaper_file)},
                      {"mlist_start", absolute(c.mlist_start_file)},
                      {"set", f.sets}};
  return j.dump();
}

}  // namespace

namespace {
// --resume DIR: the flags the interrupted launch in DIR was started with (into `f`, its placement
// kept), and what DIR's learning.db holds.
StoredLaunch resumed_flags(const LaunchFlags& given, LaunchFlags& f) {
  // Everything but the placement comes from the interrupted launch.
  if (!given.config_file.empty() || !given.mode.empty() || !given.trajectory.empty() || given.payload || given.seed ||
      given.trials || !given.shaper.empty() || !given.mlist_start.empty() || !given.sets.empty() ||
      (!given.out.empty() && given.out != given.resume)) {
    throw ConfigError("--resume DIR continues a launch as it was started: only --deployment may be given with it");
  }
  std::optional<StoredLaunch> stored;
  try {
    stored = LearningDb::inspect(given.resume);
  } catch (const LearningDbError& e) {
    throw ConfigError(std::string("--resume: ") + e.what());
  }
  if (!stored) throw ConfigError("--resume: " + given.resume + " holds no learning.db: there is no launch to resume");
  if (stored->finished) throw ConfigError("--resume: the launch in " + given.resume + " finished already");
  try {
    const auto j = nlohmann::json::parse(stored->flags);
    f.config_file = j.at("config").get<std::string>();
    f.mode = j.at("mode").get<std::string>();
    f.trajectory = j.at("trajectory").get<std::string>();
    f.payload = j.at("payload").get<double>();
    f.seed = j.at("seed").get<int64_t>();
    f.trials = j.at("trials").get<int64_t>();
    f.shaper = j.value("shaper", std::string());
    f.mlist_start = j.value("mlist_start", std::string());
    f.sets = j.value("set", std::vector<std::string>());
    if (f.deployment.empty()) f.deployment = j.at("deployment").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError("--resume: the stored flags of " + given.resume + "/learning.db cannot be read: " + e.what());
  }
  f.out = given.resume;
  return *stored;
}

// The command line's flags over the launch file's keys, each checked against its range.
void apply_flags(LaunchConfig& config, const LaunchFlags& f, const LaunchFlags& given) {
  if (!f.out.empty()) config.out_dir = f.out;
  if (!f.mode.empty()) config.mode = f.mode;
  if (!f.trajectory.empty()) config.campaign.trajectory_label = f.trajectory;
  if (!f.shaper.empty()) config.shaper_file = f.shaper;
  if (!f.mlist_start.empty()) config.mlist_start_file = f.mlist_start;
  if (!f.deployment.empty()) config.campaign.deployment = f.deployment;
  if (given.plots != 0) config.plots = given.plots > 0;
  if (!given.external.empty()) config.external_list = given.external;
  if (f.payload) {
    if (!(*f.payload >= 0 && *f.payload <= kMaxPayload_kg)) {
      char got[32];
      std::snprintf(got, sizeof got, "%g", *f.payload);
      throw ConfigError("--payload must be in [0, " + std::to_string(static_cast<int>(kMaxPayload_kg)) + "] kg, got " +
                        got);
    }
    config.campaign.payload_kg = *f.payload;
  }
  if (f.seed) {
    if (*f.seed < 0) throw ConfigError("--seed must be in [0, 2^63 - 1], got " + std::to_string(*f.seed));
    config.campaign.seed = static_cast<uint64_t>(*f.seed);
  }
  if (f.trials) {
    if (*f.trials < kMinTrials || *f.trials > kMaxTrials)
      throw ConfigError("--trials must be in [" + std::to_string(kMinTrials) + ", " + std::to_string(kMaxTrials) +
                        "], got " + std::to_string(*f.trials));
    config.list_trials = *f.trials;
  }
  if (f.secure) config.secure = true;
}
}  // namespace

LaunchConfig resolve_launch(const LaunchFlags& given, const std::string& default_config) {
  LaunchFlags f = given;
  std::optional<StoredLaunch> stored;
  if (!given.resume.empty()) stored = resumed_flags(given, f);
  LaunchConfig config = load_launch_config(f.config_file.empty() ? default_config : f.config_file, f.sets);
  apply_flags(config, f, given);
  check_placement(config);
  plan_campaign(config);
  if (config.secure && config.campaign.deployment == "single") {
    throw ConfigError(
        "--secure (dds.secure): a single-process deployment sends nothing over DDS; use --deployment "
        "processes or netns");
  }
  config.campaign.servo = servo::load_servo_config(config.servo_config);
  config.campaign.robot_params = plant::load_plant_config(config.plant_config).robot;
  // Read here only to refuse a bad file before anything starts or any folder is touched; the
  // accelerometer (its process, or the single-process chain) reads it itself.
  (void)accel::load_accel_config(config.accel_config);
  config.description = fingerprint_items(config);
  Sha256 sha;
  sha.update(config.description);
  config.fingerprint = sha.hex();
  config.flags_json = flags_to_json(config, f);
  config.resume = stored.has_value();
  if (stored && stored->fingerprint != config.fingerprint) {
    throw ConfigError("--resume: " + given.resume + "/learning.db is from another configuration (" +
                      first_difference(stored->description, config.description) + "); it was left untouched");
  }
  return config;
}

void check_output_folder(const LaunchConfig& config, bool overwrite) {
  if (config.resume) return;  // resolve_launch found an unfinished launch of this configuration there
  std::optional<StoredLaunch> stored;
  try {
    stored = LearningDb::inspect(config.out_dir);
  } catch (const LearningDbError& e) {
    throw ConfigError(e.what());
  }
  if (!stored) return;
  if (!stored->finished) {
    throw ConfigError(config.out_dir + "/learning.db holds an unfinished launch (" +
                      std::to_string(stored->runs.size()) + " runs): continue it with --resume " + config.out_dir +
                      ", or choose another --out");
  }
  if (!overwrite) {
    throw ConfigError(config.out_dir + " holds a finished launch (" + std::to_string(stored->runs.size()) +
                      " runs): choose another --out, or replace it with --overwrite");
  }
  // A finished launch, replaced by this one: what a launch writes, nothing else in the folder.
  const std::filesystem::path dir(config.out_dir);
  std::fprintf(stderr, "quell-launch: --overwrite: replacing the finished launch in %s (%zu runs)\n",
               config.out_dir.c_str(), stored->runs.size());
  LearningDb::remove(config.out_dir);
  for (const char* d : {"runs", "logs"}) std::filesystem::remove_all(dir / d);
  for (const char* f : {"summary.json", "shaper.toml", "report.md"}) std::filesystem::remove(dir / f);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("fig-") && name.ends_with(".png")) std::filesystem::remove(entry.path());
  }
}

std::string config_text(const LaunchConfig& c) {
  // A launch file --config reads back to this launch (its placement included), then what its
  // fingerprint covers, as comments.
  std::string out =
      "# the launch these flags resolve to, as a launch file (--config FILE reads it back); nothing run\n";
  out += "# fingerprint " + c.fingerprint + "\n\n" + launch_file_text(c) + "\n# what the fingerprint covers:\n";
  std::istringstream items(c.description);
  for (std::string line; std::getline(items, line);) out += "#   " + line + "\n";
  return out;
}

}  // namespace quell::app
