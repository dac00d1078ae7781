#include "quell/app/offline.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "quell/app/impulses_json.hpp"
#include "quell/app/learning_db.hpp"
#include "quell/app/output.hpp"
#include "quell/config.hpp"
#include "quell/digest.hpp"
#include "quell/limits.hpp"
#include "quell/shaper/impulses.hpp"
#include "quell/version.hpp"

namespace quell::app {

using namespace campaign;  // the core this application runs

namespace {

// The state's configuration as learning.db's flags keep it.
struct StateConfig {
  std::string mode;
  int64_t trials = kMachineTrials;
  std::optional<double> motion_end_s;  // a machine of the user's
  double window_s = 1.5, dt_s = 0;
  uint32_t tick_count = 0;
  nlohmann::json launch;  // Quell's robot: the flags of the launch whose geometry it uses
  std::optional<std::array<shaper::ImpulseSequence, 3>> mlist_start;  // --mlist-start's FIRs, per axis
};

nlohmann::json axes_json(const std::array<shaper::ImpulseSequence, 3>& axes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& axis : axes) out.push_back(axis);
  return out;
}

LaunchFlags flags_from(const nlohmann::json& j) {
  LaunchFlags f;
  f.config_file = j.value(launch_flag_key("--config"), std::string());
  f.trajectory = j.value(launch_flag_key("--trajectory"), std::string());
  if (j.contains(launch_flag_key("--payload"))) f.payload = j.at(launch_flag_key("--payload")).get<double>();
  if (j.contains("seed")) f.seed = j.at("seed").get<int64_t>();
  f.sets = j.value(launch_flag_key("--set"), std::vector<std::string>());
  f.deployment = "single";
  return f;
}

nlohmann::json flags_json(const LaunchFlags& f) {
  // Paths absolute: a later call from another folder resolves the same files.
  const auto absolute = [](const std::string& p) {
    return p.empty() ? p : std::filesystem::absolute(p).lexically_normal().string();
  };
  const bool table3 = f.trajectory.empty() || f.trajectory == "1" || f.trajectory == "2";
  nlohmann::json j = {{launch_flag_key("--config"), absolute(f.config_file)},
                      {launch_flag_key("--trajectory"), table3 ? f.trajectory : absolute(f.trajectory)},
                      {launch_flag_key("--set"), f.sets}};
  if (f.payload) j[launch_flag_key("--payload")] = *f.payload;
  if (f.seed) j["seed"] = *f.seed;
  return j;
}

// The campaign of the state: Quell's robot as its launch has it, or the user's machine.
Campaign campaign_of(const StateConfig& s, const std::string& default_config) {
  CampaignConfig cc;
  if (s.motion_end_s) {
    cc.dt_s = s.dt_s;
    cc.residual_window_s = s.window_s;
    // The machine's own motion is not Quell's to know: its Trials hold a standstill as long as
    // the move (only their shapers are read: the recordings answer them).
    const Vector3 rest(0, std::numbers::pi / 2, 0);  // trajectory 1's start: a pose the robot's checks accept
    cc.trajectory = {"machine", {rest, rest}, {*s.motion_end_s}, 0.25};
    cc.trajectory_label = "machine";
  } else {
    const LaunchConfig lc = resolve_launch(flags_from(s.launch), default_config);
    cc = lc.campaign;
  }
  cc.modes = {s.mode};
  cc.list_trials = cc.mlist_trials = static_cast<uint32_t>(s.trials);
  cc.mlist_start = s.mlist_start;
  if (!s.motion_end_s) return Campaign(cc);
  MachineGeometry machine;
  machine.window = {*s.motion_end_s, s.window_s};
  machine.tick_count = s.tick_count;
  return Campaign(cc, machine);
}

std::string fingerprint_items(const StateConfig& s) {
  std::string d = "quell-learn\nmode = " + s.mode + "\ntrials = " + std::to_string(s.trials) + "\n";
  // Only when given, so that the states made without one keep their fingerprints.
  if (s.mlist_start) d += "mlist_start = " + axes_json(*s.mlist_start).dump() + "\n";
  if (s.motion_end_s) {
    char b[160];
    std::snprintf(b, sizeof b, "motion_end_s = %.17g\nwindow_s = %.17g\ndt_s = %.17g\ntick_count = %u\n",
                  *s.motion_end_s, s.window_s, s.dt_s, s.tick_count);
    return d + b;
  }
  return d + "launch = " + s.launch.dump() + "\n";
}

nlohmann::json state_json(const StateConfig& s) {
  nlohmann::json j = {{"tool", "quell-learn"}, {"mode", s.mode}, {"trials", s.trials}};
  if (s.mlist_start) j["mlist_start"] = axes_json(*s.mlist_start);
  if (s.motion_end_s) {
    j["motion_end_s"] = *s.motion_end_s;
    j["window_s"] = s.window_s;
    j["dt_s"] = s.dt_s;
    j["tick_count"] = s.tick_count;
  } else {
    j["launch"] = s.launch;
  }
  return j;
}

StateConfig state_from(const std::string& flags) {
  const auto j = nlohmann::json::parse(flags);
  if (j.value("tool", "") != "quell-learn") throw ConfigError("its learning.db is a launch's, not quell-learn's state");
  StateConfig s;
  s.mode = j.at("mode").get<std::string>();
  s.trials = j.at("trials").get<int64_t>();
  if (j.contains("mlist_start")) {
    const auto& axes = j.at("mlist_start");
    if (axes.is_object())
      throw ConfigError(
          "its mlist_start is one FIR for every axis, as an earlier Quell kept it; this Quell learns "
          "MLIST otherwise (its standard trial): start a new state");
    if (!axes.is_array() || axes.size() != 3) throw ConfigError("its mlist_start is not one shaper per axis, three");
    s.mlist_start.emplace();
    for (std::size_t i = 0; i < 3; ++i) {
      shaper::ImpulseSequence seq;
      try {
        seq = axes[i].get<shaper::ImpulseSequence>();
      } catch (const std::invalid_argument& e) {
        throw ConfigError(std::string("its mlist_start has ") + e.what());
      }
      if (const auto why = shaper::invalid_reason(seq, "mlist_start", shaper::ImpulseRule{.non_negative = true}))
        throw ConfigError("its " + *why);
      (*s.mlist_start)[i] = seq;
    }
  }
  if (j.contains("motion_end_s")) {
    s.motion_end_s = j.at("motion_end_s").get<double>();
    s.window_s = j.at("window_s").get<double>();
    s.dt_s = j.at("dt_s").get<double>();
    s.tick_count = j.at("tick_count").get<uint32_t>();
  } else {
    s.launch = j.at("launch");
  }
  return s;
}

// An axis's impulses as the controller applies them (unshaped: one impulse at 0).
shaper::ImpulseSequence impulses_of(const Shaper& a) {
  if (a.type == ShaperType::kNone) return {{1.0, 0.0}};
  return a.impulses;
}

bool same_impulses(const shaper::ImpulseSequence& a, const shaper::ImpulseSequence& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::abs(a[k].amplitude - b[k].amplitude) > 1e-12 || std::abs(a[k].time_s - b[k].time_s) > 1e-12) return false;
  }
  return true;
}

shaper::ShaperFile unshaped() {
  shaper::ShaperFile f;
  for (auto& a : f.axes) a = {{1.0, 0.0}};
  return f;
}

// A launch flag's stored part as the command line gives it ("--set a=1 --set b=2"), or that it
// was not given.
std::string flag_text(const std::string& flag, const nlohmann::json& part) {
  if (part.is_null() || (part.is_string() && part.get<std::string>().empty()) || (part.is_array() && part.empty()))
    return "no " + flag + " (the launch file's)";
  if (part.is_string()) return flag + " " + part.get<std::string>();
  if (part.is_number()) return flag + " " + number_text(part.get<double>());
  std::string text;
  for (const auto& item : part)
    text += (text.empty() ? "" : " ") + flag + " " + (item.is_string() ? item.get<std::string>() : item.dump());
  return text;
}

bool was_given(const OfflineRequest& req, const char* flag) {
  return std::find(req.given.begin(), req.given.end(), flag) != req.given.end();
}

// A later call keeps the state's configuration: a flag given again must say the same, else it
// is refused (it would be ignored).
void check_same_configuration(const OfflineRequest& req, const StateConfig& state, double t0_s,
                              const std::string& state_dir) {
  const auto refuse = [&](const std::string& flag, const std::string& stored) {
    throw ConfigError(flag + ": " + state_dir + " was made with " + stored +
                      " (a state keeps its first recording's configuration)");
  };
  const auto given = [&](const char* flag) { return was_given(req, flag); };
  if (given("--mode") && req.mode != state.mode) refuse("--mode " + req.mode, "--mode " + state.mode);
  if (req.trials && *req.trials != state.trials)
    refuse("--trials " + std::to_string(*req.trials), "--trials " + std::to_string(state.trials));
  if (given("--mlist-start") && (!state.mlist_start || read_mlist_start(req.mlist_start) != *state.mlist_start))
    refuse("--mlist-start " + req.mlist_start, state.mlist_start ? "another warm start" : "no warm start");
  if (state.motion_end_s) {
    if (given("--window") && std::abs(req.window_s - state.window_s) > 1e-12)
      refuse("--window", "--window " + number_text(state.window_s));
    if (req.motion_end_s && std::abs(*req.motion_end_s - t0_s - *state.motion_end_s) > 1e-9)
      refuse("--motion-end", "the motion's end " + number_text(*state.motion_end_s) + " s after its first sample");
    for (const auto& launch_flag : kLaunchFlags)
      if (given(launch_flag.flag))
        refuse(launch_flag.flag, "--motion-end (a machine of the user's, not Quell's robot)");
  } else {
    if (req.motion_end_s || given("--window")) refuse(req.motion_end_s ? "--motion-end" : "--window", "Quell's robot");
    // Each given flag against its own part of the stored launch (a flag not given is the state's).
    const nlohmann::json asked = flags_json(req.launch);
    for (const auto& launch_flag : kLaunchFlags) {
      const char* key = launch_flag.key;
      const auto part = [key](const nlohmann::json& j) {
        return j.contains(key) ? j.at(key) : nlohmann::json(nullptr);
      };
      if (given(launch_flag.flag) && part(asked) != part(state.launch))
        refuse(flag_text(launch_flag.flag, part(asked)), flag_text(launch_flag.flag, part(state.launch)));
    }
  }
}

}  // namespace

std::string no_recording_yet(const std::string& state_dir) {
  return state_dir + " holds no recording yet: its first recording (--recording) makes the state";
}

namespace {
// The first recording's flags, each checked, and nothing the state would ignore.
void check_first_flags(const OfflineRequest& req) {
  if (const ModeInfo* m = find_mode(req.mode); m == nullptr || !m->learns())
    throw ConfigError("--mode: quell-learn learns " + learning_mode_list() + ", not '" + req.mode + "'");
  if (req.trials && (*req.trials < limits::kMinTrials || *req.trials > limits::kMaxTrials)) {
    throw ConfigError("--trials must be in " + closed_range(static_cast<double>(limits::kMinTrials),
                                                            static_cast<double>(limits::kMaxTrials), ""));
  }
  if (!(req.window_s >= limits::kMinWindow_s && req.window_s <= limits::kMaxWindow_s)) {
    throw ConfigError("--window must be in " + closed_range(limits::kMinWindow_s, limits::kMaxWindow_s, "s") +
                      " (run.residual_window_s's range)");
  }
  // A flag that would be ignored is refused.
  for (const auto& launch_flag : kLaunchFlags) {
    if (req.motion_end_s && was_given(req, launch_flag.flag))
      throw ConfigError(std::string(launch_flag.flag) +
                        ": a machine of the user's (--motion-end) runs no launch of Quell's robot");
  }
  if (!req.motion_end_s && was_given(req, "--window"))
    throw ConfigError("--window: Quell's robot's window is its launch's run.residual_window_s (--set it)");
}

// A new state's configuration, from the first recording and its flags.
StateConfig first_state(const OfflineRequest& req, const Recording& rec,
                        const std::optional<shaper::ShaperFile>& applied, const std::string& default_config) {
  check_first_flags(req);
  StateConfig state;
  state.mode = req.mode;
  state.trials = req.trials.value_or(kMachineTrials);
  if (!req.mlist_start.empty()) {
    if (req.mode != "mlist") throw ConfigError("--mlist-start: MLIST's warm start, and --mode is " + req.mode);
    state.mlist_start = read_mlist_start(req.mlist_start);
  }
  if (req.motion_end_s) {
    state.motion_end_s = *req.motion_end_s - rec.t0_s;  // from the first sample
    state.window_s = req.window_s;
    state.dt_s = rec.dt_s;
    state.tick_count = static_cast<uint32_t>(rec.samples.size());
    const double duration = rec.dt_s * static_cast<double>(rec.samples.size() - 1);
    if (!(*state.motion_end_s > 0) || *state.motion_end_s + req.window_s > duration + 1e-9) {
      char b[200];
      std::snprintf(b, sizeof b,
                    ": the residual window (%.4g s from the motion's end at %.4g s) does not fit the recording, "
                    "t from %.4g s to %.4g s",
                    req.window_s, *req.motion_end_s, rec.t0_s, rec.t0_s + duration);
      throw ConfigError(req.recording + b);
    }
  } else {
    state.launch = flags_json(req.launch);
    const LaunchConfig launch = resolve_launch(req.launch, default_config);
    if (!req.trials) state.trials = launch.list_trials;
    // The launch file's own warm start (mlist.start), kept in the state as --mlist-start's is:
    // a later call replays the same start whatever the file holds by then.
    if (req.mlist_start.empty() && launch.campaign.mlist_start) {
      if (req.mode != "mlist") throw ConfigError("mlist.start: MLIST's warm start, and --mode is " + req.mode);
      state.mlist_start = launch.campaign.mlist_start;
    }
  }
  if (applied) {
    for (int i = 0; i < 3; ++i) {
      if (!same_impulses(applied->axes[i], {{1.0, 0.0}}))
        throw ConfigError("the first recording is the unshaped baseline: --applied shapes " +
                          std::string(motion::kAxisNames[i]));
    }
  }
  return state;
}

// This call's recording against the state's: its period, its length (a longer one is cut to
// the state's), and a learning not yet finished.
void check_recording(const OfflineRequest& req, Recording& rec, const Campaign& campaign,
                     const std::optional<StoredLaunch>& stored, const std::string& state_dir) {
  const double dt = campaign.config().dt_s;
  if (std::abs(rec.dt_s - dt) > 1e-6 * dt) {
    char b[160];
    std::snprintf(b, sizeof b, ": sampled every %.6g s, the state every %.6g s", rec.dt_s, dt);
    throw ConfigError(req.recording + b);
  }
  if (rec.samples.size() < campaign.tick_count()) {
    throw ConfigError(req.recording + ": " + std::to_string(rec.samples.size()) +
                      " samples, the state's recordings have " + std::to_string(campaign.tick_count()));
  }
  rec.samples.resize(campaign.tick_count());  // a longer record: its first tick_count samples
  if (stored && stored->finished)
    throw ConfigError(state_dir + ": the learning is finished: its final shaper is in shaper.toml");
}

// The state restored and this call's recording told: the baseline is measured again (φ needs
// its samples), every later stored run is taken as stored (Campaign::replay, as a resumed
// launch's), and the new recording, checked against the shaper its trial carries, is measured.
// Gives every run, and the trial no recording answers yet (none: the learning is finished).
struct Replayed {
  std::vector<RunRecord> seen;
  std::optional<Trial> next;
};
Replayed replay(Campaign& campaign, const std::optional<StoredLaunch>& stored, const Recording* fresh,
                const std::optional<shaper::ShaperFile>& applied, const OfflineRequest& req) {
  Replayed out;
  const std::size_t stored_runs = stored ? stored->runs.size() : 0;
  for (std::size_t k = 0; k < stored_runs; ++k) {
    if (!campaign.next()) throw ConfigError("the state's recording " + std::to_string(k) + " is one too many");
    try {
      out.seen.push_back(k == 0 ? campaign.observe(stored->runs[k].samples) : campaign.replay(stored->runs[k]));
    } catch (const StoredRunRefused& e) {
      throw ConfigError("the state's recording " + std::to_string(k) + ": " + e.what());
    }
  }
  if (fresh != nullptr) {
    const auto trial = campaign.next();
    if (!trial) {
      throw ConfigError(req.recording +
                        ": the learning finished with the recording before: nothing more to record (--again gives "
                        "its final shaper)");
    }
    // The recording was made with the shaper its trial carries.
    const shaper::ShaperFile made = applied.value_or(unshaped());
    for (int i = 0; i < 3; ++i) {
      if (same_impulses(made.axes[i], impulses_of(trial->shapers[i]))) continue;
      if (!applied) {
        throw ConfigError(req.recording + ": recording " + std::to_string(trial->index) +
                          " is to be made with the shaper of the last answer (next-shaper.toml in the state): "
                          "record the move with it applied, then give that file as --applied FILE");
      }
      throw ConfigError(std::string("--applied: ") + motion::kAxisNames[i] +
                        "'s shaper is not the one proposed for recording " + std::to_string(trial->index) +
                        " (next-shaper.toml in the state): apply that file as it is, record the move again");
    }
    out.seen.push_back(campaign.observe(fresh->samples));
  }
  out.next = campaign.next();
  return out;
}
// What deploy/report draws a state from, as a launch's folder holds it: summary.json (its config
// block names quell-learn, the machine or the robot's launch) and runs/NNN-MODE.csv of the new
// recording. Written after the state took the recording: a failure here loses no learning.
// A state made before Quell wrote these gets every recording's CSV from its stored samples
// (every run seen holds its samples: observed, or replayed from learning.db).
void write_state_report_files(const std::string& state_dir, const StateConfig& state, const Campaign& campaign,
                              const Replayed& replayed) {
  for (const RunRecord& r : replayed.seen) {
    const bool fresh = &r == &replayed.seen.back();
    if (fresh || (r.samples.size() == campaign.tick_count() && !std::filesystem::exists(run_csv_path(state_dir, r))))
      write_run_csv(state_dir, r, campaign.config().dt_s);
  }
  nlohmann::json config = {{"version", version()},
                           {"commit", commit()},
                           {"tool", "quell-learn"},
                           {"machine", state.motion_end_s.has_value()},
                           {"modes", {state.mode}},
                           {"trials", state.trials},
                           {"dt_s", campaign.config().dt_s},
                           {"tick_count", campaign.tick_count()},
                           {"mlist_max_delay", campaign.config().mlist_delay.text()}};
  if (state.motion_end_s) config["motion_end_s"] = *state.motion_end_s;
  std::vector<RunRecord> runs = replayed.seen;
  for (auto& r : runs) std::vector<Vector3>().swap(r.samples);
  write_summary(state_dir, config, campaign, runs, !replayed.next, false);
}

// The state's configuration: a new one from the first recording and its flags, or the stored
// one, which a later call's flags may only repeat.
StateConfig state_of(const OfflineRequest& req, const Recording& rec, const std::optional<shaper::ShaperFile>& applied,
                     const std::optional<StoredLaunch>& stored, const std::string& state_dir,
                     const std::string& default_config) {
  const bool again = req.recording.empty();
  if (again && (!stored || stored->runs.empty())) throw ConfigError(no_recording_yet(state_dir));
  if (!stored) return first_state(req, rec, applied, default_config);
  StateConfig state;
  try {
    state = state_from(stored->flags);
  } catch (const std::exception& e) {
    throw ConfigError(state_dir + ": " + e.what());
  }
  check_same_configuration(req, state, again ? 0.0 : rec.t0_s, state_dir);
  return state;
}

// An accepted recording (its run, with its samples; none for --again) into the state (created
// by the first), and the learning's end.
void store(const std::string& state_dir, const StateConfig& state, const std::optional<StoredLaunch>& stored,
           const RunRecord* fresh, bool finished) {
  if (stored && stored->finished) return;
  LearningDb db = stored ? LearningDb::resume(state_dir, stored->fingerprint) : [&] {
    const std::string description = fingerprint_items(state);
    Sha256 sha;
    sha.update(description);
    return LearningDb::create(state_dir, sha.hex(), description, state_json(state).dump());
  }();
  if (fresh != nullptr) db.append(*fresh, true);
  if (finished) db.finish();
}
}  // namespace

OfflineStep learn_step(const std::string& state_dir, const OfflineRequest& req, const std::string& default_config) {
  const bool again = req.recording.empty();  // the state's answer, again: no recording
  Recording rec;
  if (!again) rec = read_recording(req.recording);
  std::optional<shaper::ShaperFile> applied;
  if (req.applied) applied = shaper::read_shaper_file(*req.applied);

  std::optional<StoredLaunch> stored;
  try {
    stored = LearningDb::inspect(state_dir);
  } catch (const LearningDbError& e) {
    throw ConfigError(e.what());
  }
  const StateConfig state = state_of(req, rec, applied, stored, state_dir, default_config);

  Campaign campaign = campaign_of(state, default_config);
  if (!again) check_recording(req, rec, campaign, stored, state_dir);
  const Replayed replayed = replay(campaign, stored, again ? nullptr : &rec, applied, req);
  const std::size_t fresh = replayed.seen.size() - 1;

  // Accepted: stored (--again stores nothing), then answered. The state's summary.json and the
  // recording's CSV, as a launch's, are what deploy/report draws it from.
  store(state_dir, state, stored, again ? nullptr : &replayed.seen.at(fresh), !replayed.next);
  OfflineStep out;
  if (!again) {
    // The learning has the recording: a report file that cannot be written is told, not fatal.
    try {
      write_state_report_files(state_dir, state, campaign, replayed);
    } catch (const std::exception& e) {
      out.report_warning = std::string(e.what()) + " (the state took the recording; deploy/report " + state_dir +
                           " draws it once the next call writes them)";
    }
  }
  out.recordings = static_cast<uint32_t>(replayed.seen.size());
  out.last = replayed.seen.at(fresh);
  out.last.samples.clear();
  out.M_none = replayed.seen.front().M;
  out.identified = campaign.identified();
  out.finished = !replayed.next;
  out.mode = state.mode;
  out.trials = state.trials;
  out.machine = state.motion_end_s.has_value();
  if (replayed.next) {
    for (int i = 0; i < 3; ++i) out.shaper.axes[i] = impulses_of(replayed.next->shapers[i]);
    out.shaper.mode = state.mode;
  } else {
    out.shaper = best_shaper(replayed.seen).value();
  }
  return out;
}

}  // namespace quell::app
