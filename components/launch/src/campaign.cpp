#include "quell/launch/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quell/digest.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/robot/model.hpp"
#include "quell/shaper/frequency_map.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::launch {

using namespace learner;  // the core this application runs

namespace {
constexpr double kSharedModeTolerance = 0.1;  // θ2, θ3 identified this close: one mode
// θ3 tries its own shaper at the arm's upper mode (run_list) when θ3's baseline spectrum peaks
// again between 1.15 and 2 times its identified frequency, at least 20 % as high. Beyond twice,
// θ3's share of the lower mode is what counts: shaped at the upper one, it lets the lower mode
// ring more than without shaping (docs/learning.md "LIST", "The arm's upper mode").
constexpr double kUpperModeSeparation = 0.15;
constexpr double kUpperModeMaxRatio = 2.0;
constexpr double kUpperModeMinRelative = 0.2;
constexpr double kArmSplitMaxGrowth = 1.5;  // see run_list

// Run `index` of a resumed launch is stored: it is replayed, not executed (the baseline, run 0,
// is always executed: φ needs its signals).
bool replays(uint32_t index, const std::vector<RunRecord>& history) { return index > 0 && index < history.size(); }

// Once `on_run` has seen a run (its CSV is written), only the baseline's samples are needed
// again (φ against it): a long launch keeps its memory flat (docs/performance.md).
void release_samples(RunRecord& run) {
  if (run.index > 0) std::vector<Vector3>().swap(run.samples);
}
}  // namespace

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
    : config_(std::move(config)),
      trajectory_(config_.trajectory),
      window_{trajectory_.duration(), config_.residual_window_s} {
  if (!(config_.dt_s > 0) || !(config_.residual_window_s > 0))
    throw std::invalid_argument("dt and the residual window must be positive");
  for (const auto& mode : config_.modes) {
    if (!is_mode(mode)) throw std::invalid_argument("unknown mode '" + mode + "'");
  }
  const double record = trajectory_.duration() + config_.residual_window_s + config_.record_after_window_s;
  tick_count_ = static_cast<uint32_t>(std::ceil(record / config_.dt_s - 1e-9)) + 1;
  const robot::RobotModel model(config_.robot_params.with_payload(config_.payload_kg));
  const Vector3 final_pose = config_.trajectory.points_rad.back();
  jacobian_final_ = model.kinematics(final_pose, Vector3::Zero()).J;
  theta1_final_ = final_pose[0];
  for (int i = 0; i < 3; ++i) {
    for (const auto& p : config_.trajectory.points_rad) {
      if (std::abs(p[i] - config_.trajectory.points_rad.front()[i]) > 1e-9) moving_[i] = true;
    }
  }
}

quell_Trial Campaign::make_trial(uint32_t index, const std::string& mode,
                                 const std::array<quell_AxisShaper, 3>& shapers) const {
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
  for (std::size_t k = 0; k < config_.trajectory.durations_s.size(); ++k)
    t.durations_s[k] = config_.trajectory.durations_s[k];
  t.ramp_fraction = config_.trajectory.ramp_fraction;
  for (int i = 0; i < 3; ++i) t.shaper[i] = shapers[i];
  t.residual_start_s = window_.start_s;
  t.residual_window_s = window_.length_s;
  return t;
}

quell_AxisShaper from_impulses(quell_ShaperType type, const shaper::ImpulseSequence& seq, double f, double zeta) {
  if (seq.empty() || seq.size() > quell_MAX_IMPULSES)
    throw std::logic_error("a shaper of " + std::to_string(seq.size()) + " impulses does not fit a Trial");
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

namespace {

// The kind's IDL type, through the one name table (a fixed shaper's mode is its kind's name).
quell_ShaperType idl_type(shaper::ShaperKind kind) { return shaper_type_of(shaper::to_string(kind)); }

constexpr ModeInfo kModes[] = {{"none", quell_SHAPER_NONE, false, true},
                               {"ist", quell_SHAPER_IST, false, true},
                               {"tvist", quell_SHAPER_TVIST, false, true},
                               {"list", quell_SHAPER_LIST, true, true},
                               {"mlist", quell_SHAPER_MLIST, true, true},
                               {"zv", quell_SHAPER_ZV, false, false},
                               {"zvd", quell_SHAPER_ZVD, false, false},
                               {"mzv", quell_SHAPER_MZV, false, false},
                               {"ei", quell_SHAPER_EI, false, false},
                               {"2hump_ei", quell_SHAPER_EI_2HUMP, false, false},
                               {"3hump_ei", quell_SHAPER_EI_3HUMP, false, false}};

const ModeInfo* find_mode(const std::string& name) {
  for (const auto& m : kModes) {
    if (name == m.name) return &m;
  }
  return nullptr;
}
}  // namespace

std::span<const ModeInfo> modes() { return kModes; }

std::string mode_list() {
  std::string out;
  for (const auto& m : kModes) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

std::vector<std::string> all_modes() {
  std::vector<std::string> out;
  for (const auto& m : kModes) {
    if (m.in_all) out.emplace_back(m.name);
  }
  return out;
}

bool is_fixed_mode(const std::string& name) {
  const ModeInfo* m = find_mode(name);
  return m && !m->learns && m->type != quell_SHAPER_NONE;
}

bool is_mode(const std::string& name) { return find_mode(name) != nullptr; }

const char* shaper_type_name(quell_ShaperType type) {
  for (const auto& m : kModes) {
    if (m.type == type) return m.name;
  }
  return "?";
}

quell_ShaperType shaper_type_of(const std::string& name) {
  const ModeInfo* m = find_mode(name);
  return m ? m->type : quell_SHAPER_NONE;
}

RunRecord describe_shapers(uint32_t index, const std::string& mode, const quell_Trial& trial) {
  RunRecord r;
  r.index = index;
  r.mode = mode;
  r.trial = trial.number;
  for (int i = 0; i < 3; ++i) {
    const auto& a = trial.shaper[i];
    r.shaper[i].type = shaper_type_name(a.type);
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
  return r;
}

std::array<quell_AxisShaper, 3> Campaign::design_shapers(const std::string& mode) const {
  std::array<quell_AxisShaper, 3> out{};
  for (auto& a : out) a = from_impulses(quell_SHAPER_NONE, {{1.0, 0.0}}, 0, 0);
  if (mode == "none") return out;
  Vector3 anchor = Vector3::Zero();
  for (int i = 0; i < 3; ++i) {
    if (identified_[i]) anchor[i] = identified_[i]->natural_hz;
  }
  std::optional<Vector3> mean_f;
  if (mode == "ist") {
    // Conventional IST: ZV at the mean of the frequencies each axis sees over the move.
    const shaper::FrequencyMap map(config_.robot_params.with_payload(config_.payload_kg), config_.servo, config_.dt_s,
                                   config_.trajectory.points_rad, anchor);
    Vector3 sum = Vector3::Zero();
    int n = 0;
    for (double t = 0; t <= trajectory_.duration() + 1e-12; t += config_.dt_s, ++n)
      sum += map.frequency_hz(trajectory_.at(t).position_rad);
    mean_f = sum / n;
  }
  for (int i = 0; i < 3; ++i) {
    if (!identified_[i]) continue;
    const double f = identified_[i]->natural_hz, zeta = identified_[i]->damping_ratio;
    if (mode == "tvist") {
      quell_AxisShaper a = from_impulses(quell_SHAPER_TVIST, shaper::design(shaper::ShaperKind::kZv, f, zeta), f, zeta);
      out[i] = a;  // amplitude[0] = A1 (eq. 16); T2 is computed by the shaper from the map
    } else if (mode == "ist") {
      out[i] = from_impulses(quell_SHAPER_IST, shaper::design(shaper::ShaperKind::kZv, (*mean_f)[i], zeta),
                             (*mean_f)[i], zeta);
    } else {
      const auto kind = shaper::parse_shaper_kind(mode);
      out[i] = from_impulses(idl_type(kind), shaper::design(kind, f, zeta), f, zeta);
    }
  }
  return out;
}

RunRecord Campaign::measure_run(uint32_t index, const std::string& mode, const quell_Trial& trial,
                                std::vector<Vector3> samples) {
  if (samples.size() != trial.tick_count) {
    throw std::runtime_error("run " + std::to_string(index) + ": got " + std::to_string(samples.size()) +
                             " Acceleration samples, expected " + std::to_string(trial.tick_count));
  }
  RunRecord r = describe_shapers(index, mode, trial);
  r.residual_start_s = window_.start_s;
  r.residual_window_s = window_.length_s;
  r.accel_sha256 = accel_digest(samples);
  const Signals nu = residual_vibration(samples, config_.dt_s);
  const Measures m = measure(nu, jacobian_final_, theta1_final_, config_.dt_s, window_);
  r.M = m.M;
  r.M_axis = m.M_axis;
  r.M_arm = m.M_arm;
  const std::vector<double> norm = norm_of(nu);
  const auto [first, last] = window_samples(norm.size(), config_.dt_s, window_);
  if (index == 0) {
    baseline_peak_ = *std::max_element(norm.begin() + static_cast<std::ptrdiff_t>(first),
                                       norm.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  }
  std::size_t settled = norm.size();
  while (settled > first && norm[settled - 1] < 0.05 * baseline_peak_) --settled;
  r.settling_s = static_cast<double>(std::max(settled, first) - first) * config_.dt_s;
  if (index > 0) {
    const AxisVibration axes = split_by_axis(nu, jacobian_final_, theta1_final_);
    Vector3 phi = Vector3::Zero();
    for (int i = 0; i < 3; ++i) {
      if (!identified_[i]) continue;
      const double f = identified_[i]->frequency_hz;
      phi[i] =
          phase_against(axes.joint_accel[i], baseline_.joint_accel[i], 2 * std::numbers::pi * f, config_.dt_s, window_);
      // φ compares two vibrations at one frequency: it means something only when this run's
      // residual still rings near it (the paper's caveat for a softening drive).
      try {
        r.peak_hz[i] = peak_frequency(axes.joint_accel[i], config_.dt_s, window_);
        r.phi_valid[i] = std::abs(r.peak_hz[i] / f - 1) <= kPhaseFrequencyTolerance;
      } catch (const std::runtime_error&) {
        r.phi_valid[i] = false;  // no peak at all: nothing rings
      }
    }
    r.phi = phi;
  } else {
    baseline_ = split_by_axis(nu, jacobian_final_, theta1_final_);
    baseline_nu_ = nu;
  }
  r.samples = std::move(samples);
  return r;
}

RunRecord Campaign::run_one(uint32_t index, const std::string& mode, const quell_Trial& trial,
                            const TrialExecutor& execute, const std::vector<RunRecord>& history) {
  if (replays(index, history)) {
    // Resumed: the stored run must be the one this launch would run now.
    RunRecord stored = history[index];
    bool same = stored.mode == mode && stored.index == index;
    const RunRecord planned = describe_shapers(index, mode, trial);
    for (int i = 0; i < 3 && same; ++i)
      same = stored.shaper[i].A == planned.shaper[i].A && stored.shaper[i].T == planned.shaper[i].T;
    if (!same) {
      throw std::runtime_error(
          "learning.db: run " + std::to_string(index) + " (" + stored.mode +
          ") is not the run this launch makes at that point: the configuration or the code changed");
    }
    return stored;
  }
  RunRecord r = measure_run(index, mode, trial, execute(trial));
  if (index == 0 && !history.empty() && history[0].accel_sha256 != r.accel_sha256) {
    throw std::runtime_error("learning.db: the baseline no longer gives the stored digest (" +
                             history[0].accel_sha256.substr(0, 16) + "..., now " + r.accel_sha256.substr(0, 16) +
                             "...): the plant, servo or accelerometer changed since the interrupted launch");
  }
  return r;
}

std::vector<RunRecord> Campaign::run(const TrialExecutor& execute, const RunObserver& on_run,
                                     const std::vector<RunRecord>& history) {
  std::vector<RunRecord> runs;
  const quell_Trial baseline = make_trial(0, "none", design_shapers("none"));
  runs.push_back(run_one(0, "none", baseline, execute, history));
  for (int i = 0; i < 3; ++i) {
    identified_[i].reset();
    if (!moving_[i]) continue;
    try {
      identified_[i] = identify_mode(baseline_.joint_accel[i], config_.dt_s, window_);
    } catch (const std::runtime_error&) {
      // No clear vibration on this axis: it stays unshaped.
    }
  }
  // The arm's upper mode, above θ3's identified one (run_list).
  elbow_upper_mode_.reset();
  if (identified_[1] && identified_[2]) {
    const double f3 = identified_[2]->frequency_hz;
    const auto upper = other_peak(baseline_.joint_accel[2], config_.dt_s, window_, f3, (1 + kUpperModeSeparation) * f3,
                                  kUpperModeMaxRatio * f3);
    if (upper && upper->relative >= kUpperModeMinRelative) elbow_upper_mode_ = upper;
  }
  on_run(runs.back(), false);
  uint32_t index = 1;
  for (const auto& mode : config_.modes) {
    if (mode == "none") continue;
    if (mode == "list") {
      run_list(index, runs, execute, on_run, history);
      continue;
    }
    if (mode == "mlist") {
      run_mlist(index, runs, execute, on_run, history);
      continue;
    }
    const quell_Trial trial = make_trial(index, mode, design_shapers(mode));
    runs.push_back(run_one(index, mode, trial, execute, history));
    on_run(runs.back(), replays(index, history));
    release_samples(runs.back());
    ++index;
  }
  return runs;
}

void Campaign::run_list(uint32_t& index, std::vector<RunRecord>& runs, const TrialExecutor& execute,
                        const RunObserver& on_run, const std::vector<RunRecord>& history) {
  // The SISO problems LIST learns: each moving axis with an identified mode, except that θ2 and
  // θ3 are one problem when they ring at one frequency. The parallelogram arm is a planar 2-DOF
  // linkage: its low mode moves both joints (joint-space M_axis of both see it), and only one
  // shaper on both commands cancels it; tuned apart, each axis's step disturbs the other's
  // measure. The swing moves across the arm's plane (M12 = M13 = 0) and stays its own problem.
  struct Group {
    std::vector<int> axes;
    AxisLearner learner;
  };
  // The axes LIST does not learn: unshaped, or held at conventional IST where the user asks
  // (only then is IST's frequency map built).
  std::array<quell_AxisShaper, 3> held = design_shapers("none");
  std::optional<std::array<quell_AxisShaper, 3>> ist;
  for (int i = 0; i < 3; ++i) {
    if (!config_.list_fixed_ist[i] || !identified_[i]) continue;
    if (!ist) ist = design_shapers("ist");
    held[i] = (*ist)[i];
  }
  std::vector<Group> groups;
  auto initial = [&](const std::vector<int>& axes) {
    // Step 1: A1, T2 from eq. 16 and eq. 17 at the identified ω, ζ (their mean over a group).
    double f = 0, zeta = 0;
    for (int i : axes) {
      f += identified_[i]->natural_hz / static_cast<double>(axes.size());
      zeta += identified_[i]->damping_ratio / static_cast<double>(axes.size());
    }
    const auto zv = shaper::design(shaper::ShaperKind::kZv, f, zeta);
    // A user's own starting point wins (the group's first axis's, as both axes share one).
    return ShaperParameters{config_.list_initial_a1[axes[0]].value_or(zv[0].amplitude),
                            config_.list_initial_t2_s[axes[0]].value_or(zv[1].time_s)};
  };
  auto learns = [&](int i) { return identified_[i].has_value() && !config_.list_fixed_ist[i]; };
  if (learns(0)) groups.push_back({{0}, AxisLearner(initial({0}), config_.list)});
  if (learns(1) && learns(2) &&
      std::abs(identified_[1]->natural_hz / identified_[2]->natural_hz - 1) <= kSharedModeTolerance) {
    groups.push_back({{1, 2}, AxisLearner(initial({1, 2}), config_.list)});
  } else {
    for (int i : {1, 2}) {
      if (learns(i)) groups.push_back({{i}, AxisLearner(initial({i}), config_.list)});
    }
  }
  // The arm's upper mode. One shaper on θ2 and θ3 cancels the lower mode both ring at; where
  // the upper mode rings clearly too (trajectory 2), it stays. The elbow moves most in it
  // (θ2/θ3 amplitude 0.4-0.7 there, 1.4-1.7 in the lower mode), so the trial after Step 1
  // shapes θ3 from eq. 16 and eq. 17 at that mode (its peak as the damped frequency, θ3's ζ) with θ2
  // held, while the other problems go on. θ2 and θ3 then learn apart (θ2's A1 also takes up the
  // lower mode θ3 no longer cancels) unless M_arm grew more than kArmSplitMaxGrowth
  // times: out of step, the two joints can excite the lower mode more than no shaping at all
  // (docs/learning.md "LIST"). The check uses stored results only, so a resume replays it.
  enum class ArmSplit { kNotTried, kTrying, kDecided };
  const auto arm = static_cast<std::size_t>(
      std::find_if(groups.begin(), groups.end(), [](const Group& g) { return g.axes.size() == 2; }) - groups.begin());
  // A user's own starting point for the arm is kept as given.
  const bool user_start = config_.list_initial_a1[1] || config_.list_initial_a1[2] || config_.list_initial_t2_s[1] ||
                          config_.list_initial_t2_s[2];
  const bool try_split = arm < groups.size() && elbow_upper_mode_ && !user_start;
  ArmSplit arm_split = try_split ? ArmSplit::kNotTried : ArmSplit::kDecided;
  ShaperParameters elbow_start{}, shoulder_start{};
  double arm_M_grouped = 0;
  if (try_split) {
    const double zeta = identified_[2]->damping_ratio;
    const auto zv =
        shaper::design(shaper::ShaperKind::kZv, elbow_upper_mode_->frequency_hz / std::sqrt(1 - zeta * zeta), zeta);
    elbow_start = {zv[0].amplitude, zv[1].time_s};
    shoulder_start = groups[arm].learner.next();
  }
  const std::array<bool, 3> drowned = phases_drowned(identified_, runs.front().M_axis);
  struct Best {
    double M;
    std::array<ShaperParameters, 3> params;
  };
  std::optional<Best> best;
  for (uint32_t k = 1; k <= config_.list_trials; ++k) {
    bool all_converged = true;
    for (const auto& g : groups) all_converged = all_converged && g.learner.converged();
    // The last trial runs on the best trial's parameters (M_list is measured there).
    const bool final = best && (k == config_.list_trials || all_converged);
    const bool trying_split = !final && arm_split == ArmSplit::kTrying;
    std::array<quell_AxisShaper, 3> shapers = held;
    std::array<UpdateRule, 3> rules{};
    std::array<bool, 3> clipped{};
    std::array<ShaperParameters, 3> params{};
    for (std::size_t n = 0; n < groups.size(); ++n) {
      for (int i : groups[n].axes) {
        const AxisLearner& learner = groups[n].learner;
        if (final) {
          params[i] = best->params[i];
          rules[i] = UpdateRule::kBest;
        } else if (trying_split && n == arm) {
          params[i] = i == 2 ? elbow_start : shoulder_start;
          rules[i] = UpdateRule::kInitial;
        } else {
          params[i] = learner.next();
          rules[i] = learner.rule();
          clipped[i] = learner.clipped();
        }
        const double A1 = params[i].A1, T2 = params[i].T2_s;
        shapers[i] =
            from_impulses(quell_SHAPER_LIST, {{A1, 0.0}, {1 - A1, T2}}, 0.5 / T2, identified_[i]->damping_ratio);
      }
    }
    const quell_Trial trial = make_trial(index, "list", shapers);
    RunRecord r = run_one(index, "list", trial, execute, history);
    r.rule = rules;
    r.clipped = clipped;
    runs.push_back(r);
    on_run(runs.back(), replays(index, history));
    release_samples(runs.back());
    ++index;
    if (final) return;
    auto phi_of = [&](int i) {
      return r.phi && r.phi_valid[i] && !drowned[i] ? std::optional<double>((*r.phi)[i]) : std::nullopt;
    };
    for (std::size_t n = 0; n < groups.size(); ++n) {
      if (trying_split && n == arm) continue;  // decided below
      // A single axis's measure is its M_axis; the arm group's is M_arm, the tip vibration of
      // both joints together. Its phase is that of the axis that vibrates most, where trustworthy.
      Group& g = groups[n];
      int loudest = g.axes.front();
      for (int i : g.axes) {
        if (r.M_axis[i] > r.M_axis[loudest]) loudest = i;
      }
      g.learner.observe({g.axes.size() == 2 ? r.M_arm : r.M_axis[loudest], phi_of(loudest)});
    }
    if (arm_split == ArmSplit::kNotTried) {  // Step 1's trial: the split is tried next
      arm_split = ArmSplit::kTrying;
      arm_M_grouped = r.M_arm;
    } else if (trying_split) {
      arm_split = ArmSplit::kDecided;
      if (r.M_arm <= kArmSplitMaxGrowth * arm_M_grouped) {
        // Two problems from this trial on. θ3's φ is against the baseline's lower mode,
        // meaningless at the upper one: its phases go by trial and error.
        groups[arm].axes = {1};
        groups[arm].learner = AxisLearner(shoulder_start, config_.list);
        groups[arm].learner.observe({r.M_axis[1], phi_of(1)});
        groups.push_back({{2}, AxisLearner(elbow_start, config_.list)});
        groups.back().learner.observe({r.M_axis[2], std::nullopt});
      }  // else the group goes on from its Step 1, this trial spent
    }
    if (!best || r.M < best->M) best = Best{r.M, params};
  }
}

MlistSettings Campaign::mlist_settings() const {
  // The FIR shaper adds no more delay than 3-hump EI at the lowest identified mode, the longest
  // of the standard robust shapers a user would try (with no mode identified, the settings'
  // own duration: the learner needs no identified mode, only the residual).
  std::optional<IdentifiedMode> lowest;
  for (const auto& m : identified_) {
    if (m && (!lowest || m->natural_hz < lowest->natural_hz)) lowest = m;
  }
  MlistSettings settings = config_.mlist;
  settings.max_taps = std::min<std::size_t>(settings.max_taps, quell_MAX_IMPULSES);
  if (lowest) {
    settings.max_duration_s =
        shaper::design(shaper::ShaperKind::kEi3Hump, lowest->natural_hz, lowest->damping_ratio).back().time_s;
  }
  return settings;
}

void Campaign::run_mlist(uint32_t& index, std::vector<RunRecord>& runs, const TrialExecutor& execute,
                         const RunObserver& on_run, const std::vector<RunRecord>& history) {
  MlistLearner learner(baseline_nu_, config_.dt_s, window_, mlist_settings());
  for (uint32_t k = 1; k <= config_.mlist_trials; ++k) {
    // The last trial runs the best measured shaper (M_mlist is measured there); a budget of one
    // trial is the fit's.
    const bool final = learner.trials() > 0 && (k == config_.mlist_trials || learner.converged());
    const shaper::ImpulseSequence fir = learner.impulses(final ? learner.best() : learner.next());
    std::array<quell_AxisShaper, 3> shapers = design_shapers("none");
    for (int i = 0; i < 3; ++i) {
      if (moving_[i]) shapers[i] = from_impulses(quell_SHAPER_MLIST, fir, 0, 0);
    }
    const quell_Trial trial = make_trial(index, "mlist", shapers);
    RunRecord r = run_one(index, "mlist", trial, execute, history);
    MlistRecord m;
    m.step = final ? MlistStep::kBest : learner.step();
    m.predicted_M = final ? learner.best_M() : learner.predicted_M();
    if (!final && m.step == MlistStep::kStep) m.trust_radius = learner.trust_radius();
    r.mlist = m;
    if (!final) {
      if (r.samples.size() != tick_count_) {
        throw std::runtime_error("learning.db: MLIST run " + std::to_string(index) +
                                 " is stored without its samples: its learner cannot be replayed");
      }
      learner.observe(residual_vibration(r.samples, config_.dt_s));
    }
    runs.push_back(std::move(r));
    on_run(runs.back(), replays(index, history));
    release_samples(runs.back());
    ++index;
    if (final) return;
  }
}

}  // namespace quell::launch
