// quell-learn: the launch's learner on recordings made outside Quell, one at a time
// (docs/architecture.md "quell-learn"). The state is a folder holding a learning.db that the
// first, unshaped recording creates; every call restores the campaign (Campaign: identification,
// LIST, MLIST) from the stored runs as a resumed launch does, measures one new recording, and
// answers with the shaper to apply for the next one, or, when the learning is done, the final shaper. So a
// launch's CSVs, fed in order, give that launch's shapers exactly.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quell/app/launch_config.hpp"
#include "quell/campaign/campaign.hpp"
#include "quell/shaper/shaper_file.hpp"

namespace quell::app {

// A recording: the tip's acceleration in the sensor's frame, evenly sampled.
struct Recording {
  std::vector<campaign::Vector3> samples;  // [m/s²], ax ay az per sample
  double dt_s = 0;
  double t0_s = 0;  // the first sample's t: --motion-end is in the recording's own time
};
inline constexpr double kMinRecordingRate_Hz = 200, kMaxRecordingRate_Hz = 1e6;

// Reads a CSV of `t,ax,ay,az` (s, m/s²; a header line, then one row per sample; spaces around a
// field, CRLF, a UTF-8 byte order mark, a '+' sign and blank lines taken). Refused with a
// ConfigError naming the file and row: another header, a row that is not four numbers, a value
// that is not finite, an acceleration beyond limits::kMaxAcceleration_m_s2, times that do not
// increase evenly (a gap, a jitter above 1 % of the period), a rate outside kMinRecordingRate_Hz
// to kMaxRecordingRate_Hz, fewer than 100 samples, and a clipped sensor (an axis held at its
// record's extreme, 1 m/s² or more from its mean, for 8 samples and 20 ms at least).
// Klipper's raw accelerometer file (header `#time,accel_x,accel_y,accel_z`, mm/s², uneven MCU
// times) is read too: scaled to m/s² and taken onto an even grid at its rate rounded to a whole
// hertz (a gap of more than three periods refused).
Recording read_recording(const std::string& path);

// quell-learn's flags that configure a state (its first recording's call): the state's own,
// and those that choose the launch of Quell's robot, each with its key in the stored launch.
inline constexpr const char* kStateFlags[] = {"--mode", "--trials", "--motion-end", "--window", "--mlist-start"};
struct LaunchFlagKey {
  const char* flag;
  const char* key;
};
inline constexpr LaunchFlagKey kLaunchFlags[] = {
    {"--config", "config"}, {"--trajectory", "trajectory"}, {"--payload", "payload"}, {"--set", "set"}};
// The stored key of a flag of kLaunchFlags (a flag not in it does not compile).
consteval const char* launch_flag_key(std::string_view flag) {
  for (const auto& f : kLaunchFlags) {
    if (flag == f.flag) return f.key;
  }
  throw "not a launch flag of quell-learn";
}
// The refusal of a state that holds no recording yet (--again on it).
std::string no_recording_yet(const std::string& state_dir);
// The trial budget of a machine of the user's when --trials is not given.
inline constexpr int64_t kMachineTrials = 10;

struct OfflineRequest {
  std::string recording;               // the CSV; empty: the state's answer again (nothing stored)
  std::optional<std::string> applied;  // the shaper.toml it was recorded with (none: unshaped)
  // The state's configuration, given with the first recording only (the state keeps it):
  std::string mode = "mlist";  // a learning mode of the campaign's table
  // The budget, the final trial included: given, or the launch's (run.trials) for Quell's
  // robot, 10 for a machine of the user's.
  std::optional<int64_t> trials;
  // A machine of the user's: when its commanded motion ended in the recording [s], and the
  // residual window after it [s]; the sensor's axes are the machine's.
  std::optional<double> motion_end_s;
  double window_s = 1.5;
  // MLIST's warm start: a shaper.toml whose FIR its first trial proposes instead of the fit.
  std::string mlist_start;
  // Else Quell's robot, as the launch these flags resolve to runs it (its trajectory, robot and
  // window): the way to replay a simulated launch's CSVs.
  LaunchFlags launch;
  // The configuration flags given on the command line (e.g. "--mode"): a later recording's call
  // may repeat them only as the state holds them.
  std::vector<std::string> given;
};

struct OfflineStep {
  uint32_t recordings = 0;   // in the state, this one included
  campaign::RunRecord last;  // what the learner made of this recording: M, M_axis, LIST's rule, MLIST's step
  double M_none = 0;         // the first (unshaped) recording's M
  std::array<std::optional<campaign::IdentifiedMode>, 3> identified;
  bool finished = false;       // the recording was the final trial's: nothing more to record
  shaper::ShaperFile shaper;   // the shaper to record with next, or (finished) the final one
  std::string mode;            // the state's: list or mlist
  int64_t trials = 0;          // its budget of shaped recordings (the first, unshaped, not counted)
  bool machine = false;        // a machine of the user's (--motion-end): the axes are the sensor's x, y, z
  std::string report_warning;  // the state's summary.json or CSVs could not be written: why
};

// One step in `state_dir` (created on the first call). A refused recording or request (a
// ConfigError naming why) leaves the state exactly as it was.
OfflineStep learn_step(const std::string& state_dir, const OfflineRequest& request, const std::string& default_config);

}  // namespace quell::app
