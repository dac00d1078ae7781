// A launch's campaign of trials (ARCHITECTURE.md): the unshaped baseline first (run 0: the
// identification and φ need it), then each requested mode. For every run it builds the Trial,
// has it executed (over DDS by the learner node, or in one process), and measures the
// residual vibration of the raw Acceleration samples it gets back.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "Trial.h"
#include "quell/learner/identify.hpp"
#include "quell/learner/measures.hpp"
#include "quell/plant/params.hpp"
#include "quell/servo/servo.hpp"
#include "quell/shaper/trajectory.hpp"

namespace quell::learner {

struct CampaignConfig {
  shaper::TrajectorySpec trajectory;
  std::string trajectory_label = "1";     // as given on the command line
  double payload_kg = 120;
  uint64_t seed = 1;
  uint32_t robot = 0;
  double dt_s = 1e-3;
  double residual_window_s = 1.5;         // t_f − t_i
  double record_after_window_s = 0.5;     // recorded past t_f
  std::vector<std::string> modes;         // after the baseline: ist, tvist, zv, ...
  plant::RobotParams robot_params = plant::RobotParams::defaults();
  servo::ServoParams servo = servo::ServoParams::defaults();  // for the frequency map
  std::string deployment = "processes";
};

struct AxisShaperRecord {
  std::string type;
  std::vector<double> A, T;
};

struct RunRecord {
  uint32_t index = 0;
  std::string mode;
  uint32_t trial = 0;
  std::array<AxisShaperRecord, 3> shaper;
  double residual_start_s = 0, residual_window_s = 0;
  double M = 0;
  Vector3 M_axis = Vector3::Zero();
  std::optional<Vector3> phi;             // null for the baseline
  std::string accel_sha256;
  std::vector<Vector3> samples;           // raw Acceleration, tick order
};

// Runs one Trial and returns its raw Acceleration samples in tick order (tick_count of them).
using TrialExecutor = std::function<std::vector<Vector3>(const quell_Trial&)>;

class Campaign {
 public:
  explicit Campaign(CampaignConfig config);

  // Runs the baseline and every mode; `on_run` sees each run as it completes.
  std::vector<RunRecord> run(const TrialExecutor& execute, const std::function<void(const RunRecord&)>& on_run);

  [[nodiscard]] const CampaignConfig& config() const noexcept { return config_; }
  // The modes identified from the baseline, per axis (nullopt: the axis does not move, or
  // showed no clear vibration).
  [[nodiscard]] const std::array<std::optional<IdentifiedMode>, 3>& identified() const noexcept { return identified_; }
  [[nodiscard]] const ResidualWindow& window() const noexcept { return window_; }
  [[nodiscard]] uint32_t tick_count() const noexcept { return tick_count_; }
  // The Trial of run `index` in mode `mode` with these shapers.
  [[nodiscard]] quell_Trial make_trial(uint32_t index, const std::string& mode, const std::array<quell_AxisShaper, 3>& shapers) const;

 private:
  std::array<quell_AxisShaper, 3> design_shapers(const std::string& mode) const;
  RunRecord measure_run(uint32_t index, const std::string& mode, const quell_Trial& trial, std::vector<Vector3> samples);

  CampaignConfig config_;
  shaper::Trajectory trajectory_;
  ResidualWindow window_;
  uint32_t tick_count_;
  Matrix3 jacobian_final_;
  double theta1_final_;
  std::array<bool, 3> moving_{};
  std::array<std::optional<IdentifiedMode>, 3> identified_;
  AxisVibration baseline_;
};

// "ist", "tvist", "list" and the shaper names are modes; anything else is refused.
bool is_mode(const std::string& name);

// SHA-256 of the samples as IEEE doubles, little-endian, ax ay az per tick.
std::string accel_digest(const std::vector<Vector3>& samples);

}  // namespace quell::learner
