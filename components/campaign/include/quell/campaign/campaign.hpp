// A launch's campaign of trials (docs/architecture.md "The campaign core"): the unshaped baseline
// first (run 0: the identification and φ need it), then each requested mode, LIST and MLIST
// trial after trial. It asks and is told: next() gives the trial to run, observe() takes the
// run's raw Acceleration samples and measures them (the residual vibration, eq. 18), and the
// learners learn from it. Who runs the trial (the learner node over DDS, the single-process
// chain, a user's machine through quell-learn) and where the runs are kept is its callers'.
// No middleware, database, JSON or file here.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quell/campaign/modes.hpp"
#include "quell/learner/identify.hpp"
#include "quell/learner/list.hpp"
#include "quell/learner/measures.hpp"
#include "quell/learner/mlist.hpp"
#include "quell/motion/trajectory.hpp"
#include "quell/robot/params.hpp"
#include "quell/servo/servo.hpp"

namespace quell::campaign {

// The learner's core, which the campaign runs trial by trial.
using learner::AxisVibration;
using learner::IdentifiedMode;
using learner::ListSettings;
using learner::Matrix3;
using learner::MlistLearner;
using learner::MlistSettings;
using learner::MlistStep;
using learner::ResidualWindow;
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
  // "3hump_ei", or the seconds (the shortest text that reads back exactly).
  [[nodiscard]] std::string text() const;
  bool operator==(const MlistDelay&) const = default;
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
  bool operator==(const CampaignConfig&) const = default;
};

// One trial, everything a chain needs to run it: the move, each axis's shaper, the tick count
// and the sensor's noise seed.
struct Trial {
  uint32_t index = 0;           // the run's place in the launch (its Trial number)
  std::string mode;             // a name of modes()
  uint32_t number_in_mode = 0;  // 1, 2, ... within its mode (the baseline: 0)
  uint32_t robot = 0;
  uint64_t seed = 0;  // the accelerometer's noise (run_seed)
  double dt_s = 1e-3;
  uint32_t tick_count = 0;
  double payload_kg = 0;
  motion::TrajectorySpec trajectory;
  std::array<Shaper, 3> shapers;
  ResidualWindow window;  // where the residual vibration is measured
};

// A shaper as a run's record writes it (summary.json, learning.db): its amplitudes and times,
// except TVIST's, whose T2 varies over the move: A1 and 1 − A1, and the first impulse's time.
struct ShaperRecord {
  std::vector<double> A, T;
  friend bool operator==(const ShaperRecord&, const ShaperRecord&) = default;
};
ShaperRecord record_of(const Shaper& shaper);
// The shaper of a record read back (a replayed run: compared and written, never run: its design
// frequency and damping are not recorded, and TVIST's impulses are both at its first time).
Shaper shaper_of_record(ShaperType type, const ShaperRecord& record);

// How an MLIST trial's shaper was found (mlist.hpp).
struct MlistRecord {
  MlistStep step = MlistStep::kFit;
  double predicted_M = 0;              // what the learner's model predicted for this trial
  std::optional<double> trust_radius;  // the step's region (none for the fit to the baseline)
};

// What a learning mode's record says of how a trial was found.
struct PlannedExtras {
  std::optional<std::array<UpdateRule, 3>> rule;  // LIST: how each axis's A1, T2 were found
  std::array<bool, 3> clipped{};                  // LIST: the update left its band and was clipped
  std::optional<MlistRecord> mlist;               // MLIST: its step and prediction
};

struct RunRecord {
  uint32_t index = 0;
  std::string mode;
  uint32_t trial = 0;
  std::array<Shaper, 3> shaper;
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
  std::vector<Vector3> samples;  // raw Acceleration, tick order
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

// A stored run refused in place of the trial asked for: not that trial's run, or without the
// samples its mode learns from.
struct StoredRunRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Campaign {
 public:
  explicit Campaign(CampaignConfig config);
  // The same on a machine whose geometry is given (quell-learn): config's trajectory and robot
  // are not read for it.
  Campaign(CampaignConfig config, const MachineGeometry& machine);

  // The next trial to run, or nothing when every mode has run. It stays the next one (asked
  // again, the same) until observe() or replay() answers it.
  std::optional<Trial> next();
  // The run of next()'s trial from its raw Acceleration samples (tick_count of them, tick
  // order): measured and learned from; the record holds the samples.
  RunRecord observe(std::vector<Vector3> samples);
  // A stored run in place of next()'s trial (a resumed launch): learned from as if observed.
  // Refused (StoredRunRefused, the trial still asked for) when it is not the run of that trial,
  // or when a run its mode learns from comes without its samples. The baseline is always
  // observed (φ needs its samples).
  RunRecord replay(RunRecord stored);

  [[nodiscard]] const CampaignConfig& config() const noexcept { return config_; }
  // The modes identified from the baseline, per axis (nullopt: the axis does not move, or
  // showed no clear vibration).
  [[nodiscard]] const std::array<std::optional<IdentifiedMode>, 3>& identified() const noexcept { return identified_; }
  // The arm's upper mode in θ3's baseline residual, where it rings clearly (campaign.cpp).
  [[nodiscard]] const std::optional<SpectralPeak>& elbow_upper_mode() const noexcept { return elbow_upper_mode_; }
  [[nodiscard]] const ResidualWindow& window() const noexcept { return window_; }
  // MLIST's settings for this launch: the configured ones, at most limits::kMaxImpulses taps,
  // and D from mlist_delay: its seconds, or its shaper's last impulse time at the lowest
  // identified mode (needs run 0).
  [[nodiscard]] MlistSettings mlist_settings() const;
  [[nodiscard]] uint32_t tick_count() const noexcept { return tick_count_; }

  // What the learning modes start from (mode_run.hpp): the axes that move, the baseline's ν in
  // the sensor frame and its M per axis, and the shapers a mode's designs give each axis (the
  // fixed modes', IST's and TVIST's).
  [[nodiscard]] const std::array<bool, 3>& moving() const noexcept { return moving_; }
  [[nodiscard]] const Signals& baseline_nu() const noexcept { return baseline_nu_; }
  [[nodiscard]] const Vector3& baseline_M_axis() const noexcept { return baseline_M_axis_; }
  [[nodiscard]] std::array<Shaper, 3> design_shapers(const std::string& mode) const;

  // For studies outside the campaign's order (tests/bench): the trial of run `index`, the
  // `number_in_mode`th of `mode`, with these shapers (refused, std::logic_error, where one
  // breaks the rule of a shaper), and a run's samples measured (run 0 sets the baseline).
  [[nodiscard]] Trial make_trial(uint32_t index, const std::string& mode, uint32_t number_in_mode,
                                 const std::array<Shaper, 3>& shapers) const;
  RunRecord measure_run(const Trial& trial, std::vector<Vector3> samples);

  Campaign(Campaign&&) noexcept;
  Campaign& operator=(Campaign&&) noexcept;
  ~Campaign();

 private:
  // The trial next() gave and no run has answered yet, with what its record says.
  struct Pending {
    Trial trial;
    PlannedExtras extras;
  };

  void identify_baseline();
  RunRecord learn_from(RunRecord r);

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
  Vector3 baseline_M_axis_ = Vector3::Zero();

  uint32_t index_ = 0;         // the next run's
  std::size_t next_mode_ = 0;  // the next of config_.modes to start
  std::unique_ptr<ModeRun> running_;
  std::string running_mode_;
  uint32_t number_in_mode_ = 0;  // the running mode's trials so far
  std::optional<Pending> pending_;
};

// The accelerometer's noise seed of a run: the launch's seed, the run's mode and its number
// within that mode (1, 2, ...; the baseline's 0: the seed alone). A mode's runs draw the same
// noise whichever other modes the launch runs (docs/architecture.md "The chain of a trial").
uint64_t run_seed(uint64_t seed, const std::string& mode, uint32_t number_in_mode);

// SHA-256 of the samples as IEEE doubles, little-endian, ax ay az per tick.
std::string accel_digest(const std::vector<Vector3>& samples);

}  // namespace quell::campaign
