#include "quell/learner/campaign.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quell/digest.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/plant/model.hpp"
#include "quell/shaper/frequency_map.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::learner {

bool is_mode(const std::string& name) {
  if (name == "none" || name == "ist" || name == "tvist" || name == "list") return true;
  try {
    shaper::parse_shaper_kind(name);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

std::string accel_digest(const std::vector<Vector3>& samples) {
  Sha256 sha;
  for (const auto& s : samples) {
    sha.update(s[0]);
    sha.update(s[1]);
    sha.update(s[2]);
  }
  return sha.hex();
}

Campaign::Campaign(CampaignConfig config)
    : config_(std::move(config)), trajectory_(config_.trajectory), window_{trajectory_.duration(), config_.residual_window_s} {
  if (!(config_.dt_s > 0) || !(config_.residual_window_s > 0)) throw std::invalid_argument("dt and the residual window must be positive");
  for (const auto& mode : config_.modes) {
    if (!is_mode(mode)) throw std::invalid_argument("unknown mode '" + mode + "'");
  }
  const double record = trajectory_.duration() + config_.residual_window_s + config_.record_after_window_s;
  tick_count_ = static_cast<uint32_t>(std::ceil(record / config_.dt_s - 1e-9)) + 1;
  auto with_payload = config_.robot_params;
  with_payload.payload_kg = config_.payload_kg;
  const plant::RobotModel model(with_payload);
  const Vector3 final_pose = config_.trajectory.points_rad.back();
  jacobian_final_ = model.kinematics(final_pose, Vector3::Zero()).J;
  theta1_final_ = final_pose[0];
  for (int i = 0; i < 3; ++i) {
    for (const auto& p : config_.trajectory.points_rad) {
      if (std::abs(p[i] - config_.trajectory.points_rad.front()[i]) > 1e-9) moving_[i] = true;
    }
  }
}

quell_Trial Campaign::make_trial(uint32_t index, const std::string& mode, const std::array<quell_AxisShaper, 3>& shapers) const {
  quell_Trial t{};
  t.robot = config_.robot;
  t.number = index;
  t.run_index = index;
  lockstep::copy_text(t.mode, mode);
  t.seed = config_.seed * 1000003ULL + index;  // every run its own noise, all fixed by the seed
  t.dt_s = config_.dt_s;
  t.tick_count = tick_count_;
  t.payload_kg = config_.payload_kg;
  const auto& points = config_.trajectory.points_rad;
  t.point_count = static_cast<uint8_t>(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int i = 0; i < 3; ++i) t.points_rad[k][i] = points[k][i];
  }
  for (std::size_t k = 0; k < config_.trajectory.durations_s.size(); ++k) t.durations_s[k] = config_.trajectory.durations_s[k];
  t.ramp_fraction = config_.trajectory.ramp_fraction;
  for (int i = 0; i < 3; ++i) t.shaper[i] = shapers[i];
  t.residual_start_s = window_.start_s;
  t.residual_window_s = window_.length_s;
  return t;
}

namespace {
quell_AxisShaper from_impulses(quell_ShaperType type, const shaper::ImpulseSequence& seq, double f, double zeta) {
  quell_AxisShaper a{};
  a.type = type;
  a.impulse_count = static_cast<uint8_t>(seq.size());
  for (std::size_t k = 0; k < seq.size(); ++k) {
    a.amplitude[k] = seq[k].amplitude;
    a.time_s[k] = seq[k].time_s;
  }
  a.frequency_hz = f;
  a.damping_ratio = zeta;
  return a;
}

quell_ShaperType idl_type(shaper::ShaperKind kind) {
  switch (kind) {
    case shaper::ShaperKind::kNone: return quell_SHAPER_NONE;
    case shaper::ShaperKind::kZv: return quell_SHAPER_ZV;
    case shaper::ShaperKind::kZvd: return quell_SHAPER_ZVD;
    case shaper::ShaperKind::kMzv: return quell_SHAPER_MZV;
    case shaper::ShaperKind::kEi: return quell_SHAPER_EI;
    case shaper::ShaperKind::kEi2Hump: return quell_SHAPER_EI_2HUMP;
    case shaper::ShaperKind::kEi3Hump: return quell_SHAPER_EI_3HUMP;
  }
  return quell_SHAPER_NONE;
}

const char* type_name(quell_ShaperType t) {
  switch (t) {
    case quell_SHAPER_NONE: return "none";
    case quell_SHAPER_ZV: return "zv";
    case quell_SHAPER_ZVD: return "zvd";
    case quell_SHAPER_MZV: return "mzv";
    case quell_SHAPER_EI: return "ei";
    case quell_SHAPER_EI_2HUMP: return "2hump_ei";
    case quell_SHAPER_EI_3HUMP: return "3hump_ei";
    case quell_SHAPER_IST: return "ist";
    case quell_SHAPER_TVIST: return "tvist";
    case quell_SHAPER_LIST: return "list";
  }
  return "?";
}
}  // namespace

std::array<quell_AxisShaper, 3> Campaign::design_shapers(const std::string& mode) const {
  std::array<quell_AxisShaper, 3> out{};
  for (auto& a : out) a = from_impulses(quell_SHAPER_NONE, {{1.0, 0.0}}, 0, 0);
  if (mode == "none") return out;
  if (mode == "list") throw std::invalid_argument("mode 'list' (the learner of issue #5) is not available yet");
  Vector3 anchor = Vector3::Zero();
  for (int i = 0; i < 3; ++i) {
    if (identified_[i]) anchor[i] = identified_[i]->natural_hz;
  }
  std::optional<Vector3> mean_f;
  if (mode == "ist") {
    // Conventional IST: ZV at the mean of the frequencies each axis sees over the move.
    auto robot = config_.robot_params;
    robot.payload_kg = config_.payload_kg;
    const shaper::FrequencyMap map(robot, config_.servo, config_.dt_s, config_.trajectory.points_rad, anchor);
    Vector3 sum = Vector3::Zero();
    int n = 0;
    for (double t = 0; t <= trajectory_.duration() + 1e-12; t += config_.dt_s, ++n) sum += map.frequency_hz(trajectory_.at(t).position_rad);
    mean_f = sum / n;
  }
  for (int i = 0; i < 3; ++i) {
    if (!identified_[i]) continue;
    const double f = identified_[i]->natural_hz, zeta = identified_[i]->damping_ratio;
    if (mode == "tvist") {
      quell_AxisShaper a = from_impulses(quell_SHAPER_TVIST, shaper::design(shaper::ShaperKind::kZv, f, zeta), f, zeta);
      out[i] = a;  // amplitude[0] = A1 (eq. 16); T2 is computed by the shaper from the map
    } else if (mode == "ist") {
      out[i] = from_impulses(quell_SHAPER_IST, shaper::design(shaper::ShaperKind::kZv, (*mean_f)[i], zeta), (*mean_f)[i], zeta);
    } else {
      const auto kind = shaper::parse_shaper_kind(mode);
      out[i] = from_impulses(idl_type(kind), shaper::design(kind, f, zeta), f, zeta);
    }
  }
  return out;
}

RunRecord Campaign::measure_run(uint32_t index, const std::string& mode, const quell_Trial& trial, std::vector<Vector3> samples) {
  if (samples.size() != trial.tick_count) {
    throw std::runtime_error("run " + std::to_string(index) + ": got " + std::to_string(samples.size()) +
                             " Acceleration samples, expected " + std::to_string(trial.tick_count));
  }
  RunRecord r;
  r.index = index;
  r.mode = mode;
  r.trial = trial.number;
  for (int i = 0; i < 3; ++i) {
    const auto& a = trial.shaper[i];
    r.shaper[i].type = type_name(a.type);
    if (a.type == quell_SHAPER_TVIST) {
      r.shaper[i].A = {a.amplitude[0], 1 - a.amplitude[0]};
      r.shaper[i].T = {0.0};  // T2(t) varies: see the Trial's design frequency
    } else {
      for (int k = 0; k < a.impulse_count; ++k) {
        r.shaper[i].A.push_back(a.amplitude[k]);
        r.shaper[i].T.push_back(a.time_s[k]);
      }
    }
  }
  r.residual_start_s = window_.start_s;
  r.residual_window_s = window_.length_s;
  r.accel_sha256 = accel_digest(samples);
  const Signals nu = residual_vibration(samples, config_.dt_s);
  const Measures m = measure(nu, jacobian_final_, theta1_final_, config_.dt_s, window_);
  r.M = m.M;
  r.M_axis = m.M_axis;
  if (index > 0) {
    const AxisVibration axes = split_by_axis(nu, jacobian_final_, theta1_final_);
    Vector3 phi = Vector3::Zero();
    for (int i = 0; i < 3; ++i) {
      if (identified_[i]) {
        phi[i] = phase_against(axes.joint_accel[i], baseline_.joint_accel[i], 2 * std::numbers::pi * identified_[i]->frequency_hz,
                               config_.dt_s, window_);
      }
    }
    r.phi = phi;
  } else {
    baseline_ = split_by_axis(nu, jacobian_final_, theta1_final_);
  }
  r.samples = std::move(samples);
  return r;
}

std::vector<RunRecord> Campaign::run(const TrialExecutor& execute, const std::function<void(const RunRecord&)>& on_run) {
  std::vector<RunRecord> runs;
  const quell_Trial baseline = make_trial(0, "none", design_shapers("none"));
  runs.push_back(measure_run(0, "none", baseline, execute(baseline)));
  for (int i = 0; i < 3; ++i) {
    identified_[i].reset();
    if (!moving_[i]) continue;
    try {
      identified_[i] = identify_mode(baseline_.joint_accel[i], config_.dt_s, window_);
    } catch (const std::runtime_error&) {
      // No clear vibration on this axis: it stays unshaped.
    }
  }
  on_run(runs.back());
  uint32_t index = 1;
  for (const auto& mode : config_.modes) {
    if (mode == "none") continue;
    const quell_Trial trial = make_trial(index, mode, design_shapers(mode));
    runs.push_back(measure_run(index, mode, trial, execute(trial)));
    on_run(runs.back());
    ++index;
  }
  return runs;
}

}  // namespace quell::learner
