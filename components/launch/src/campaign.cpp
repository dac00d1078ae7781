#include "quell/launch/campaign.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quell/analysis/frequency_map.hpp"
#include "quell/digest.hpp"
#include "quell/learner/list_trials.hpp"
#include "quell/limits.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/validate.hpp"
#include "quell/robot/model.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::launch {

using namespace learner;  // the core this application runs

namespace {
// θ3 tries its own shaper at the arm's upper mode (ListTrials) when θ3's baseline spectrum peaks
// again between 1.15 and 2 times its identified frequency, at least 20 % as high. Beyond twice,
// θ3's share of the lower mode is what counts: shaped at the upper one, it lets the lower mode
// ring more than without shaping (docs/learning.md "LIST", "The arm's upper mode").
constexpr double kUpperModeSeparation = 0.15;
constexpr double kUpperModeMaxRatio = 2.0;
constexpr double kUpperModeMinRelative = 0.2;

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

Campaign::Campaign(CampaignConfig config, const MachineGeometry& machine)
    : config_(std::move(config)), trajectory_(config_.trajectory), window_(machine.window) {
  if (!(config_.dt_s > 0) || !(window_.length_s > 0)) throw std::invalid_argument("dt and the window must be positive");
  for (const auto& mode : config_.modes) {
    if (!is_mode(mode)) throw std::invalid_argument("unknown mode '" + mode + "'");
  }
  tick_count_ = machine.tick_count;
  jacobian_final_ = machine.jacobian_final;
  theta1_final_ = machine.theta1_final;
  moving_ = machine.moving;
}

uint64_t run_seed(uint64_t seed, const std::string& mode, uint32_t number_in_mode) {
  const uint64_t base = seed * 1000003ULL;
  if (number_in_mode == 0) return base;  // the baseline: the seed alone
  // FNV-1a of the mode's name (its name, not its place in a table, so that adding a mode
  // changes no other's noise), then splitmix64's finaliser of it and the run's number.
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : mode) h = (h ^ c) * 0x100000001b3ULL;
  uint64_t z = h + 0x9e3779b97f4a7c15ULL * number_in_mode;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return base ^ (z ^ (z >> 31));
}

quell_Trial Campaign::make_trial(uint32_t index, const std::string& mode, uint32_t number_in_mode,
                                 const std::array<quell_AxisShaper, 3>& shapers) const {
  quell_Trial t{};
  t.robot = config_.robot;
  t.number = index;
  t.run_index = index;
  lockstep::copy_text(t.mode, mode);
  t.seed = run_seed(config_.seed, mode, number_in_mode);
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
  for (int i = 0; i < 3; ++i) {
    // The topic's own check, in both deployments alike: a shaper the servo and the shaper node
    // would refuse is a defect of whatever proposed it, never run in one chain and refused in the other.
    if (auto reason = lockstep::invalid_reason(shapers[i], i)) {
      throw std::logic_error("run " + std::to_string(index) + " (" + mode +
                             "): the proposed shaper breaks the rule of a shaper: " + *reason);
    }
    t.shaper[i] = shapers[i];
  }
  t.residual_start_s = window_.start_s;
  t.residual_window_s = window_.length_s;
  return t;
}

static_assert(quell_MAX_IMPULSES == limits::kMaxImpulses, "one limit of a shaper's impulses");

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
                               {"3hump_ei", quell_SHAPER_EI_3HUMP, false, false},
                               {"given", quell_SHAPER_GIVEN, false, false}};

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
  return m && !m->learns && m->type != quell_SHAPER_NONE && m->type != quell_SHAPER_GIVEN;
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
  if (mode == "given") {
    // The user's own shaper, every axis as given (one impulse at 0: unshaped).
    if (!config_.given_shaper) throw std::logic_error("mode given without a shaper (finalise checks --shaper)");
    for (int i = 0; i < 3; ++i) out[i] = from_impulses(quell_SHAPER_GIVEN, (*config_.given_shaper)[i]);
    return out;
  }
  Vector3 anchor = Vector3::Zero();
  for (int i = 0; i < 3; ++i) {
    if (identified_[i]) anchor[i] = identified_[i]->natural_hz;
  }
  std::optional<Vector3> mean_f;
  if (mode == "ist") {
    // Conventional IST: ZV at the mean of the frequencies each axis sees over the move.
    const analysis::FrequencyMap map(config_.robot_params.with_payload(config_.payload_kg), config_.servo, config_.dt_s,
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
  const quell_Trial baseline = make_trial(0, "none", 0, design_shapers("none"));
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
  // The arm's upper mode, above θ3's identified one (ListTrials).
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
    const quell_Trial trial = make_trial(index, mode, 1, design_shapers(mode));
    runs.push_back(run_one(index, mode, trial, execute, history));
    on_run(runs.back(), replays(index, history));
    release_samples(runs.back());
    ++index;
  }
  return runs;
}

void Campaign::run_list(uint32_t& index, std::vector<RunRecord>& runs, const TrialExecutor& execute,
                        const RunObserver& on_run, const std::vector<RunRecord>& history) {
  // The axes LIST does not learn: unshaped, or held at conventional IST where the user asks
  // (only then is IST's frequency map built).
  std::array<quell_AxisShaper, 3> held = design_shapers("none");
  std::optional<std::array<quell_AxisShaper, 3>> ist;
  for (int i = 0; i < 3; ++i) {
    if (!config_.list_fixed_ist[i] || !identified_[i]) continue;
    if (!ist) ist = design_shapers("ist");
    held[i] = (*ist)[i];
  }
  ListTrials trials(identified_, elbow_upper_mode_, runs.front().M_axis,
                    ListTrialsConfig{config_.list_trials, config_.list_fixed_ist, config_.list_initial_a1,
                                     config_.list_initial_t2_s, config_.list});
  for (uint32_t number = 1; !trials.done(); ++number) {
    const ListPlan plan = trials.next();
    std::array<quell_AxisShaper, 3> shapers = held;
    std::array<UpdateRule, 3> rules{};
    std::array<bool, 3> clipped{};
    for (int i = 0; i < 3; ++i) {
      if (!plan.axes[i]) continue;
      const double A1 = plan.axes[i]->params.A1, T2 = plan.axes[i]->params.T2_s;
      shapers[i] = from_impulses(quell_SHAPER_LIST, {{A1, 0.0}, {1 - A1, T2}}, 0.5 / T2, identified_[i]->damping_ratio);
      rules[i] = plan.axes[i]->rule;
      clipped[i] = plan.axes[i]->clipped;
    }
    const quell_Trial trial = make_trial(index, "list", number, shapers);
    RunRecord r = run_one(index, "list", trial, execute, history);
    r.rule = rules;
    r.clipped = clipped;
    runs.push_back(r);
    on_run(runs.back(), replays(index, history));
    release_samples(runs.back());
    ++index;
    trials.observe({r.M, r.M_axis, r.M_arm, r.phi, r.phi_valid});
  }
}

std::string MlistDelay::text() const {
  if (!seconds) return shaper::to_string(shaper);
  char b[40];
  // The shortest text that reads back as the same double (exact, as a fingerprint needs).
  const auto end = std::to_chars(b, b + sizeof b, *seconds).ptr;
  return {b, end};
}

MlistSettings Campaign::mlist_settings() const {
  // By default the FIR shaper adds no more delay than 3-hump EI at the lowest identified mode,
  // the longest of the standard robust shapers a user would try; [mlist] max_delay names
  // another standard shaper or a number of seconds (with no mode identified and no seconds, the
  // settings' own duration: the learner needs no identified mode, only the residual).
  std::optional<IdentifiedMode> lowest;
  for (const auto& m : identified_) {
    if (m && (!lowest || m->natural_hz < lowest->natural_hz)) lowest = m;
  }
  MlistSettings settings = config_.mlist;
  settings.max_taps = std::min<std::size_t>(settings.max_taps, quell_MAX_IMPULSES);
  if (config_.mlist_delay.seconds) {
    settings.max_duration_s = *config_.mlist_delay.seconds;
  } else if (lowest) {
    settings.max_duration_s =
        shaper::design(config_.mlist_delay.shaper, lowest->natural_hz, lowest->damping_ratio).back().time_s;
  }
  return settings;
}

void Campaign::run_mlist(uint32_t& index, std::vector<RunRecord>& runs, const TrialExecutor& execute,
                         const RunObserver& on_run, const std::vector<RunRecord>& history) {
  std::vector<int> shaped;
  for (int i = 0; i < 3; ++i) {
    if (moving_[i]) shaped.push_back(i);
  }
  MlistLearner learner(baseline_nu_, config_.dt_s, window_, mlist_settings(), std::max<std::size_t>(shaped.size(), 1));
  if (config_.mlist_start) {
    // Each shaped axis starts from the file's shaper for it; an axis the file leaves unshaped
    // from the mean of the others.
    const shaper::ImpulseSequence unshaped{{1.0, 0.0}};
    std::vector<shaper::ImpulseSequence> start;
    bool any = false;
    for (const int i : shaped) {
      const auto& fir = (*config_.mlist_start)[static_cast<std::size_t>(i)];
      start.push_back(fir == unshaped ? shaper::ImpulseSequence{} : fir);
      any = any || fir != unshaped;
    }
    if (!any && !shaped.empty()) {
      // The file shapes only axes this launch holds still: every moving axis starts from the
      // mean of the file's shaped axes, on the grid.
      std::vector<double> mean(learner.tap_count(), 0.0);
      for (const auto& fir : *config_.mlist_start) {
        if (fir == unshaped) continue;
        const auto taps = learner.on_grid(fir, "the warm start");
        for (std::size_t k = 0; k < taps.size(); ++k) mean[k] += taps[k];
      }
      double sum = 0;
      for (const double v : mean) sum += v;
      for (double& v : mean) v /= sum;
      start.assign(shaped.size(), learner.impulses(mean));
    }
    if (!shaped.empty()) learner.start_from(start);
  }
  if (!config_.mlist_delay.seconds && !config_.mlist_start) {
    // The standard shaper that sets the delay budget, designed per axis as its own mode runs it,
    // tried after the fit (not after a warm start: docs/learning.md "The learning rule").
    // An axis with no identified mode takes the others' mean (as a warm start's unshaped axis).
    std::vector<shaper::ImpulseSequence> standard;
    bool any = false;
    for (const int i : shaped) {
      const auto& m = identified_[static_cast<std::size_t>(i)];
      standard.push_back(m ? shaper::design(config_.mlist_delay.shaper, m->natural_hz, m->damping_ratio)
                           : shaper::ImpulseSequence{});
      any = any || m.has_value();
    }
    if (any) learner.add_standard(standard);
  }
  for (uint32_t k = 1; k <= config_.mlist_trials; ++k) {
    // The last trial runs the best measured shaper (M_mlist is measured there); a budget of one
    // trial is the fit's (or the warm start's).
    const bool final = learner.trials() > 0 && (k == config_.mlist_trials || learner.converged());
    std::array<quell_AxisShaper, 3> shapers = design_shapers("none");
    for (std::size_t j = 0; j < shaped.size(); ++j) {
      const auto fir = learner.impulses(final ? learner.best_taps(j) : learner.next_taps(j));
      shapers[static_cast<std::size_t>(shaped[j])] = from_impulses(quell_SHAPER_MLIST, fir, 0, 0);
    }
    const quell_Trial trial = make_trial(index, "mlist", k, shapers);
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
