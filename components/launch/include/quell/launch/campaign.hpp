// A launch's campaign of trials (docs/architecture.md "Outputs of a launch"): the unshaped baseline first (run 0: the
// identification and φ need it), then each requested mode. For every run it builds the Trial,
// has it executed (over DDS by the learner node, or in one process), and measures the
// residual vibration of the raw Acceleration samples it gets back.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "Trial.h"
#include "quell/learner/identify.hpp"
#include "quell/learner/list.hpp"
#include "quell/learner/measures.hpp"
#include "quell/learner/mlist.hpp"
#include "quell/motion/trajectory.hpp"
#include "quell/robot/params.hpp"
#include "quell/servo/servo.hpp"

namespace quell::launch {

// The learner's core, which the campaign runs trial by trial.
using learner::AxisLearner;
using learner::AxisVibration;
using learner::IdentifiedMode;
using learner::LearnedParameter;
using learner::ListSettings;
using learner::Matrix3;
using learner::Measures;
using learner::MlistLearner;
using learner::MlistSettings;
using learner::MlistStep;
using learner::ResidualWindow;
using learner::ShaperParameters;
using learner::Signals;
using learner::SpectralPeak;
using learner::UpdateRule;
using learner::Vector3;

// MLIST's delay budget ([mlist] max_delay): its FIR's last impulse at most `seconds`, or where
// none is given the duration of the standard shaper `shaper` at the lowest identified mode.
struct MlistDelay {
  shaper::ShaperKind shaper = shaper::ShaperKind::kEi3Hump;
  std::optional<double> seconds;
  [[nodiscard]] bool is_default() const { return !seconds && shaper == shaper::ShaperKind::kEi3Hump; }
  // "3hump_ei", or the seconds (the shortest text that reads back exactly), as describe() writes it.
  [[nodiscard]] std::string text() const;
};

struct CampaignConfig {
  motion::TrajectorySpec trajectory;
  std::string trajectory_label = "1";  // as given on the command line
  double payload_kg = 120;
  uint64_t seed = 1;
  uint32_t robot = 0;
  double dt_s = 1e-3;
  double residual_window_s = 1.5;      // t_f − t_i
  double record_after_window_s = 0.5;  // recorded past t_f
  std::vector<std::string> modes;      // after the baseline: ist, tvist, zv, ...
  robot::RobotParams robot_params = robot::RobotParams::defaults();
  servo::ServoParams servo = servo::ServoParams::defaults();  // for the frequency map
  std::string deployment = "processes";
  uint32_t list_trials = 10;             // LIST's trial budget, its final trial included
  std::array<bool, 3> list_fixed_ist{};  // axes held at conventional IST during LIST
  // A user's own Step 1 per axis ([list] initial_a1, initial_t2_s), in place of eq. 16 and eq. 17.
  std::array<std::optional<double>, 3> list_initial_a1{}, list_initial_t2_s{};
  ListSettings list;
  uint32_t mlist_trials = 10;  // MLIST's trial budget, its final trial included
  MlistSettings mlist;         // max_duration_s is set from mlist_delay and the identified modes
  MlistDelay mlist_delay;      // [mlist] max_delay
  // [mlist] start, --mlist-start: the FIRs per axis (unshaped: one impulse at 0) that MLIST's
  // first trial runs in place of the fit.
  std::optional<std::array<shaper::ImpulseSequence, 3>> mlist_start;
  // Mode `given`: the user's shaper per axis (--shaper FILE, shaper.toml).
  std::optional<std::array<shaper::ImpulseSequence, 3>> given_shaper;
};

struct AxisShaperRecord {
  std::string type;
  std::vector<double> A, T;
};

// How an MLIST trial's shaper was found (mlist.hpp).
struct MlistRecord {
  MlistStep step = MlistStep::kFit;
  double predicted_M = 0;              // what the learner's model predicted for this trial
  std::optional<double> trust_radius;  // the step's region (none for the fit to the baseline)
};

struct RunRecord {
  uint32_t index = 0;
  std::string mode;
  uint32_t trial = 0;
  std::array<AxisShaperRecord, 3> shaper;
  double residual_start_s = 0, residual_window_s = 0;
  double M = 0;
  Vector3 M_axis = Vector3::Zero();
  std::optional<Vector3> phi;                     // null for the baseline
  std::array<bool, 3> phi_valid{};                // φ trustworthy: the residual rings near the identified frequency
  double M_arm = 0;                               // θ2 and θ3 together (measures.hpp): the arm group's measure
  Vector3 peak_hz = Vector3::Zero();              // spectral peak of each axis's residual vibration
  std::optional<std::array<UpdateRule, 3>> rule;  // LIST runs: how each axis's A1, T2 were found
  std::array<bool, 3> clipped{};                  // LIST: the update left its band and was clipped
  std::optional<MlistRecord> mlist;               // MLIST runs
  // From t_i until ‖ν‖ stays below 5 % of the baseline's peak in the window [s] (the record's
  // end, t_i + window + 0.5 s, when it never does).
  double settling_s = 0;
  std::string accel_sha256;
  std::vector<Vector3> samples;  // raw Acceleration, tick order; the campaign keeps only the baseline's after on_run
};

// What the campaign measures against: where the residual window lies, how long a record is,
// the tip's Jacobian and the swing's angle at the final pose (measures.hpp splits ν into the
// axes with them), and which axes move (MLIST shapes those). A launch derives it from its
// trajectory and robot; quell-learn, for a machine of the user's, from the recordings: the
// sensor's axes as the machine's (identity, no swing), every axis moving.
struct MachineGeometry {
  ResidualWindow window;
  uint32_t tick_count = 0;
  Matrix3 jacobian_final = Matrix3::Identity();
  double theta1_final = 0;
  std::array<bool, 3> moving{true, true, true};
};

// Runs one Trial and returns its raw Acceleration samples in tick order (tick_count of them).
using TrialExecutor = std::function<std::vector<Vector3>(const quell_Trial&)>;
// Sees each run as it completes; `replayed` runs come from a resumed launch's learning.db and
// were not executed again.
using RunObserver = std::function<void(const RunRecord&, bool replayed)>;

class Campaign {
 public:
  explicit Campaign(CampaignConfig config);
  // The same on a machine whose geometry is given (quell-learn): config's trajectory and robot
  // are not read for it.
  Campaign(CampaignConfig config, const MachineGeometry& machine);

  // Runs the baseline and every mode; `on_run` sees each run as it completes. `history` holds
  // the runs of an interrupted launch (learning.db; samples only for MLIST's learning trials): the baseline is executed
  // again and must reproduce its digest, the others are replayed, each checked against the
  // Trial this launch would run, and the launch continues from the first run missing.
  std::vector<RunRecord> run(const TrialExecutor& execute, const RunObserver& on_run,
                             const std::vector<RunRecord>& history = {});

  [[nodiscard]] const CampaignConfig& config() const noexcept { return config_; }
  // The modes identified from the baseline, per axis (nullopt: the axis does not move, or
  // showed no clear vibration).
  [[nodiscard]] const std::array<std::optional<IdentifiedMode>, 3>& identified() const noexcept { return identified_; }
  // The arm's upper mode in θ3's baseline residual, where it rings clearly (campaign.cpp).
  [[nodiscard]] const std::optional<SpectralPeak>& elbow_upper_mode() const noexcept { return elbow_upper_mode_; }
  [[nodiscard]] const ResidualWindow& window() const noexcept { return window_; }
  // MLIST's settings for this launch: the configured ones, at most the IDL's MAX_IMPULSES taps,
  // and D from mlist_delay: its seconds, or its shaper's last impulse time at the lowest
  // identified mode (needs run 0).
  [[nodiscard]] MlistSettings mlist_settings() const;
  [[nodiscard]] uint32_t tick_count() const noexcept { return tick_count_; }
  // The Trial of run `index`, the `number_in_mode`th of mode `mode` (the baseline: 0), with
  // these shapers; its noise seed is run_seed's.
  [[nodiscard]] quell_Trial make_trial(uint32_t index, const std::string& mode, uint32_t number_in_mode,
                                       const std::array<quell_AxisShaper, 3>& shapers) const;
  // Measures a run's samples (run 0 is the baseline: it sets what φ is measured against).
  RunRecord measure_run(uint32_t index, const std::string& mode, const quell_Trial& trial,
                        std::vector<Vector3> samples);

 private:
  std::array<quell_AxisShaper, 3> design_shapers(const std::string& mode) const;
  // Runs `trial` and measures it, or returns history[index] when that is stored.
  RunRecord run_one(uint32_t index, const std::string& mode, const quell_Trial& trial, const TrialExecutor& execute,
                    const std::vector<RunRecord>& history);
  void run_list(uint32_t& index, std::vector<RunRecord>& runs, const TrialExecutor& execute, const RunObserver& on_run,
                const std::vector<RunRecord>& history);
  void run_mlist(uint32_t& index, std::vector<RunRecord>& runs, const TrialExecutor& execute, const RunObserver& on_run,
                 const std::vector<RunRecord>& history);

  CampaignConfig config_;
  motion::Trajectory trajectory_;
  ResidualWindow window_;
  uint32_t tick_count_;
  Matrix3 jacobian_final_;
  double theta1_final_;
  std::array<bool, 3> moving_{};
  std::array<std::optional<IdentifiedMode>, 3> identified_;
  std::optional<SpectralPeak> elbow_upper_mode_;
  AxisVibration baseline_;
  Signals baseline_nu_;       // the baseline's ν in the sensor frame (MLIST's model)
  double baseline_peak_ = 0;  // the baseline's largest ‖ν‖ in the window (settling_s)
};

// Every mode a launch can run, the one table of their names (the command line, summary.json,
// learning.db, TrialResult), in the order the command line lists them.
struct ModeInfo {
  const char* name;
  quell_ShaperType type;  // the IDL shaper type its trials carry
  bool learns;            // LIST and MLIST: trial after trial; the rest are fixed shapers (and none)
  bool in_all;            // run by --mode all
};
std::span<const ModeInfo> modes();
// "none, ist, tvist, list, mlist, zv, ..." (help texts and errors).
std::string mode_list();
// The modes `--mode all` runs: "none, ist, tvist, list, mlist".
std::vector<std::string> all_modes();
// A fixed shaper Quell designs: neither the baseline, a learning mode nor the user's `given` one
// (the best fixed shaper of a launch is the lowest of these).
bool is_fixed_mode(const std::string& name);

// An axis's shaper of `type` as a Trial carries it (impulses, and the mode it was designed for);
// a sequence that is empty or beyond the IDL's MAX_IMPULSES is a bug (std::logic_error).
quell_AxisShaper from_impulses(quell_ShaperType type, const shaper::ImpulseSequence& seq, double frequency_hz = 0,
                               double damping_ratio = 0);

// The name of an IDL shaper type in summary.json ("zv", "list", ...; "?" for none known), and
// back (quell_SHAPER_NONE for a name that is none).
const char* shaper_type_name(quell_ShaperType type);
quell_ShaperType shaper_type_of(const std::string& name);

// The run record of `trial` before it is measured: index, mode and the shaper of each axis.
RunRecord describe_shapers(uint32_t index, const std::string& mode, const quell_Trial& trial);

// A name of modes(); anything else is refused.
bool is_mode(const std::string& name);

// The accelerometer's noise seed of a run: the launch's seed, the run's mode and its number
// within that mode (1, 2, ...; the baseline's 0: the seed alone). A mode's runs draw the same
// noise whichever other modes the launch runs (docs/architecture.md "The chain of a trial").
uint64_t run_seed(uint64_t seed, const std::string& mode, uint32_t number_in_mode);

// SHA-256 of the samples as IEEE doubles, little-endian, ax ay az per tick.
std::string accel_digest(const std::vector<Vector3>& samples);

}  // namespace quell::launch
