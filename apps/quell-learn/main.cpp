// quell-learn: learns a shaper from recordings made outside Quell, one per call
// (docs/architecture.md "quell-learn"). Exit codes: 0 a step made, 2 bad input (named; the
// state is left as it was), 1 a failure.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "quell/app/atomic_file.hpp"
#include "quell/app/folder_lock.hpp"
#include "quell/app/offline.hpp"
#include "quell/app/resources.hpp"
#include "quell/cli.hpp"
#include "quell/command_line.hpp"
#include "quell/config.hpp"
#include "quell/exit_codes.hpp"
#include "quell/limits.hpp"

namespace {

nlohmann::json shaper_json(const quell::shaper::ShaperFile& f) {
  nlohmann::json axes = nlohmann::json::object();
  for (std::size_t i = 0; i < 3; ++i) {
    std::vector<double> a, t;
    for (const auto& impulse : f.axes[i]) {
      a.push_back(impulse.amplitude);
      t.push_back(impulse.time_s);
    }
    axes[quell::motion::kAxisNames[i]] = {{"A", a}, {"T", t}};
  }
  return axes;
}

// The command line: the state, the recording and the answer's flags, and the state's
// configuration (first recording only).
struct Flags {
  std::string state, recording, applied;
  quell::app::OfflineRequest req;
  double motion_end = -1;
  bool again = false;
};

void add_flags(CLI::App& app, Flags& f) {
  app.add_option("--state", f.state, "the learning state's folder (its learning.db; made by the first recording)")
      ->required();
  auto* rec_option = app.add_option("--recording", f.recording,
                                    "the recording: CSV t,ax,ay,az [s, m/s²], evenly sampled at 200 Hz to 1 MHz");
  auto* again_flag =
      app.add_flag("--again", f.again, "the state's answer again, recording nothing (one lost, or never read)")
          ->excludes(rec_option);
  app.add_option("--applied", f.applied,
                 "the shaper.toml the recording was made with (the one proposed; none: unshaped)");
  auto& req = f.req;
  app.add_option(
      "--mode", req.mode,
      "first recording: the learning mode, " + quell::campaign::learning_mode_list() + " (mlist when not given)");
  app.add_option_function<int64_t>(
         "--trials", [&req](const int64_t& n) { req.trials = n; },
         "first recording: the budget, the final trial included, " + std::to_string(quell::limits::kMinTrials) + "-" +
             std::to_string(quell::limits::kMaxTrials) + " (the launch's run.trials; " +
             std::to_string(quell::app::kMachineTrials) + " for a machine of yours)")
      ->transform(quell::decimal<int64_t>());
  app.add_option("--motion-end", f.motion_end,
                 "first recording: when the commanded motion ended [s] (a machine of yours)")
      ->transform(quell::decimal_number());
  app.add_option("--window", req.window_s,
                 "first recording: the residual window after it [s] (" + quell::number_text(req.window_s) + ")")
      ->transform(quell::decimal_number());
  app.add_option("--mlist-start", req.mlist_start,
                 "first recording: MLIST's first proposal is the shaper of FILE (a shaper.toml of one non-negative FIR "
                 "on every shaped axis, as MLIST learns them) instead of the fit");
  app.add_option("--config", req.launch.config_file, "without --motion-end: Quell's robot as this launch file runs it");
  app.add_option("--trajectory", req.launch.trajectory, "without --motion-end: the launch's trajectory");
  app.add_option_function<double>(
         "--payload", [&req](const double& kg) { req.launch.payload = kg; },
         "without --motion-end: the launch's payload [kg]")
      ->transform(quell::decimal_number());
  app.add_option("--set", req.launch.sets, "without --motion-end: KEY=VALUE of the launch file")
      ->allow_extra_args(false);
  // --again answers from the state alone: a flag it would ignore is refused.
  again_flag->excludes("--applied");
  for (const char* flag : quell::app::kStateFlags) again_flag->excludes(flag);
  for (const auto& launch_flag : quell::app::kLaunchFlags) again_flag->excludes(launch_flag.flag);
}

// The outermost of the state's folders missing now (a refused call removes what it made; ""
// when the folder exists). `state` is resolved first where ".." would make a folder beside it.
// False, with the message on stderr, when the file system cannot tell.
bool find_top_missing(std::string& state, std::string& top_missing) {
  std::error_code error;
  // "new/../s" would make new/ beside s/: the folder itself is meant.
  const auto& parts = std::filesystem::path(state);
  if (std::find(parts.begin(), parts.end(), "..") != parts.end()) {
    const auto resolved = std::filesystem::weakly_canonical(state, error);
    if (error) {
      error.clear();
      state = std::filesystem::absolute(state, error).lexically_normal().string();
    } else {
      state = resolved.string();
    }
  }
  auto folder = std::filesystem::path(state);
  if (!folder.has_filename()) folder = folder.parent_path();  // "a/b/" is a/b
  for (; !folder.empty() && !std::filesystem::exists(folder, error) && !error; folder = folder.parent_path())
    top_missing = folder.string();
  if (error) {
    std::cerr << "quell-learn: --state " << state << ": " << error.message() << " (nothing was changed)\n";
    return false;
  }
  return true;
}

// The step's shaper into `file`, whole or not at all (an answer lost after the state took the
// recording: --again answers again).
void write_shaper(const std::string& file, const quell::shaper::ShaperFile& shaper) {
  quell::app::write_atomically(file, quell::shaper::shaper_file_text(shaper));
}

// The answer on stdout: the recordings, the identified modes, the last recording's measures,
// and the next (or final) shaper with its file.
nlohmann::json answer_json(const quell::app::OfflineStep& step, const std::string& file) {
  nlohmann::json identified = nlohmann::json::array();
  for (const auto& m : step.identified) {
    identified.push_back(m ? nlohmann::json{{"natural_hz", m->natural_hz}, {"damping_ratio", m->damping_ratio}}
                           : nlohmann::json(nullptr));
  }
  nlohmann::json last = {{"recording", step.recordings - 1},
                         {"mode", step.last.mode},
                         {"M", step.last.M},
                         {"M_over_M_none", step.M_none > 0 ? step.last.M / step.M_none : 1.0},
                         {"M_axis", {step.last.M_axis[0], step.last.M_axis[1], step.last.M_axis[2]}}};
  if (step.last.rule) {
    nlohmann::json rules = nlohmann::json::array();
    for (const auto r : *step.last.rule) rules.push_back(quell::learner::rule_name(r));
    last["rule"] = rules;
  }
  if (step.last.mlist) last["mlist_step"] = quell::learner::mlist_step_name(step.last.mlist->step);
  return {{"recordings", step.recordings},
          {"identified", identified},
          {"last", last},
          {"finished", step.finished},
          {step.finished ? "final" : "next", shaper_json(step.shaper)},
          {"file", file}};
}

// The answer in words on stderr (the JSON on stdout is for programs): where the learning is and
// what to do next.
void say_next_step(const quell::app::OfflineStep& step, const std::string& state, const std::string& file, bool again) {
  const double ratio = step.M_none > 0 ? step.last.M / step.M_none : 1.0;
  std::fprintf(stderr, "quell-learn: %s %u (%s): M %.4f m/s, %.3f x the first, unshaped one\n",
               again ? "the last answer again, after recording" : "recording", step.recordings - 1,
               step.recordings == 1 ? "unshaped" : step.mode.c_str(), step.last.M, ratio);
  if (!step.report_warning.empty()) std::fprintf(stderr, "quell-learn: warning: %s\n", step.report_warning.c_str());
  const char* axes = step.machine ? "theta1..theta3: the sensor's x, y, z axes" : "theta1..theta3: the robot's joints";
  if (step.finished) {
    std::fprintf(stderr,
                 "quell-learn: finished after %u recordings: the final shaper is in %s (%s); apply it in the "
                 "controller for this move\n",
                 step.recordings, file.c_str(), axes);
    return;
  }
  std::fprintf(stderr,
               "quell-learn: next (recording %u, at most %lld more): apply %s in the controller (%s), "
               "record the same move, then\n  quell-learn --state %s --recording NEW.csv --applied %s\n",
               step.recordings, static_cast<long long>(step.trials + 1 - step.recordings), file.c_str(), axes,
               state.c_str(), file.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-learn: the next shaper from a recording of your machine's move, the learner of a launch"};
  Flags f;
  add_flags(app, f);
  if (const auto code = quell::parse_command_line("quell-learn", app, argc, argv)) return *code;
  if (f.state.empty()) {
    std::cerr << "quell-learn: --state: the state's folder is required, not an empty name\n";
    return quell::kExitBadInput;
  }
  if (f.recording.empty() && !f.again) {
    std::cerr << "quell-learn: --recording FILE (or --again) is required\n";
    return quell::kExitBadInput;
  }
  auto& req = f.req;
  for (const char* flag : quell::app::kStateFlags)
    if (app.count(flag) > 0) req.given.emplace_back(flag);
  for (const auto& launch_flag : quell::app::kLaunchFlags)
    if (app.count(launch_flag.flag) > 0) req.given.emplace_back(launch_flag.flag);
  req.recording = f.recording;
  if (!f.applied.empty()) req.applied = f.applied;
  if (app.count("--motion-end") > 0) req.motion_end_s = f.motion_end;
  // A refused call leaves no folder it made: the outermost of the state's folders missing now.
  std::string top_missing;
  if (!find_top_missing(f.state, top_missing)) return quell::kExitBadInput;
  const std::string& state = f.state;
  std::optional<quell::app::FolderLock> lock;
  const auto forget_folder = [&] {
    if (lock && !top_missing.empty()) lock->remove_made_folders(top_missing);
  };
  try {
    // Before any folder is made: a missing state for --again, the install's launch file.
    if (f.again && !top_missing.empty()) throw quell::ConfigError(quell::app::no_recording_yet(state));
    const std::string default_config = quell::app::deploy_file("default.toml");
    // One call at a time on a state: a second is refused, naming the first.
    lock.emplace(state, "--state", "quell-learn");
    const auto step = quell::app::learn_step(state, req, default_config);
    const std::string file =
        (std::filesystem::path(state) / (step.finished ? "shaper.toml" : "next-shaper.toml")).string();
    write_shaper(file, step.shaper);
    std::cout << answer_json(step, file).dump(2) << "\n";
    std::cout.flush();
    say_next_step(step, state, file, f.again);
    return quell::kExitOk;
  } catch (const std::invalid_argument& e) {
    forget_folder();
    std::cerr << "quell-learn: " << e.what() << " (the state is as it was)\n";
    return quell::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "quell-learn: " << e.what() << "\n";
    return quell::kExitFailure;
  }
}
