#include "quell/campaign/campaign.hpp"

#include "quell/campaign/mode_run.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quell/analysis/frequency_map.hpp"
#include "quell/digest.hpp"
#include "quell/limits.hpp"
#include "quell/robot/model.hpp"

namespace quell::campaign {

using namespace learner;  // the core this campaign runs

namespace {
// θ3 tries its own shaper at the arm's upper mode (ListTrials) when θ3's baseline spectrum peaks
// again between 1.15 and 2 times its identified frequency, at least 20 % as high. Beyond twice,
// θ3's share of the lower mode is what counts: shaped at the upper one, it lets the lower mode
// ring more than without shaping (docs/learning.md "LIST", "The arm's upper mode").
constexpr double kUpperModeSeparation = 0.15;
constexpr double kUpperModeMaxRatio = 2.0;
constexpr double kUpperModeMinRelative = 0.2;

std::array<Shaper, 3> unshaped_axes() { return {Shaper{}, Shaper{}, Shaper{}}; }

// A fixed mode's one trial.
class FixedRun final : public ModeRun {
 public:
  explicit FixedRun(const std::array<Shaper, 3>& shapers) : shapers_(shapers) {}
  std::optional<PlannedTrial> plan() override {
    if (done_) return std::nullopt;
    return PlannedTrial{shapers_, {}};
  }
  void learn(const RunRecord&) override { done_ = true; }

 private:
  std::array<Shaper, 3> shapers_;
  bool done_ = false;
};

std::unique_ptr<ModeRun> fixed_run(const std::array<Shaper, 3>& shapers) { return std::make_unique<FixedRun>(shapers); }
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

ShaperRecord record_of(const Shaper& s) {
  ShaperRecord r;
  if (s.type == ShaperType::kTvist && !s.impulses.empty()) {
    const double a1 = s.impulses.front().amplitude;
    return {{a1, 1 - a1}, {0.0}};  // T2(t) varies: see the trial's design frequency
  }
  for (const auto& impulse : s.impulses) {
    r.A.push_back(impulse.amplitude);
    r.T.push_back(impulse.time_s);
  }
  return r;
}

Shaper shaper_of_record(ShaperType type, const ShaperRecord& record) {
  Shaper s{type, {}, 0, 0};
  // Only TVIST's record has fewer times than amplitudes: its later impulses at its first time.
  for (std::size_t k = 0; k < record.A.size(); ++k)
    s.impulses.push_back({record.A[k], k < record.T.size() ? record.T[k] : record.T.empty() ? 0.0 : record.T.front()});
  return s;
}

std::string MlistDelay::text() const {
  if (!seconds) return shaper::to_string(shaper);
  char b[40];
  // The shortest text that reads back as the same double (exact, as a fingerprint needs).
  const auto end = std::to_chars(b, b + sizeof b, *seconds).ptr;
  return {b, end};
}

namespace {
void check_modes(const std::vector<std::string>& modes) {
  for (const auto& mode : modes) {
    if (!is_mode(mode)) throw std::invalid_argument("unknown mode '" + mode + "'");
  }
}
}  // namespace

Campaign::Campaign(CampaignConfig config)
    : config_(std::move(config)),
      trajectory_(config_.trajectory),
      window_{trajectory_.duration(), config_.residual_window_s} {
  if (!(config_.dt_s > 0) || !(config_.residual_window_s > 0))
    throw std::invalid_argument("dt and the residual window must be positive");
  check_modes(config_.modes);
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
  check_modes(config_.modes);
  tick_count_ = machine.tick_count;
  jacobian_final_ = machine.jacobian_final;
  theta1_final_ = machine.theta1_final;
  moving_ = machine.moving;
}

Trial Campaign::make_trial(uint32_t index, const std::string& mode, uint32_t number_in_mode,
                           const std::array<Shaper, 3>& shapers) const {
  for (int i = 0; i < 3; ++i) {
    // The topic's own check, in every chain alike: a shaper the servo and the shaper node would
    // refuse is a defect of whatever proposed it, never run in one chain and refused in another.
    std::vector<double> A, T;
    for (const auto& impulse : shapers[i].impulses) {
      A.push_back(impulse.amplitude);
      T.push_back(impulse.time_s);
    }
    if (auto reason = shaper_reason(shapers[i].type, A, T, shapers[i].frequency_hz, shapers[i].damping_ratio,
                                    "shaper[" + std::to_string(i) + "]")) {
      throw std::logic_error("run " + std::to_string(index) + " (" + mode +
                             "): the proposed shaper breaks the rule of a shaper: " + *reason);
    }
  }
  Trial t;
  t.index = index;
  t.mode = mode;
  t.number_in_mode = number_in_mode;
  t.robot = config_.robot;
  t.seed = run_seed(config_.seed, mode, number_in_mode);
  t.dt_s = config_.dt_s;
  t.tick_count = tick_count_;
  t.payload_kg = config_.payload_kg;
  t.trajectory = config_.trajectory;
  t.shapers = shapers;
  t.window = window_;
  return t;
}

std::array<Shaper, 3> Campaign::design_shapers(const std::string& mode) const {
  std::array<Shaper, 3> out = unshaped_axes();
  if (mode == "none") return out;
  if (mode == "given") {
    // The user's own shaper, every axis as given (one impulse at 0: unshaped).
    if (!config_.given_shaper) throw std::logic_error("mode given without a shaper (the launch checks --shaper)");
    for (int i = 0; i < 3; ++i) out[i] = Shaper::of(ShaperType::kGiven, (*config_.given_shaper)[i]);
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
      // impulses[0] holds A1 (eq. 16); T2 is computed by the shaper from the map.
      out[i] = Shaper::of(ShaperType::kTvist, shaper::design(shaper::ShaperKind::kZv, f, zeta), f, zeta);
    } else if (mode == "ist") {
      out[i] =
          Shaper::of(ShaperType::kIst, shaper::design(shaper::ShaperKind::kZv, (*mean_f)[i], zeta), (*mean_f)[i], zeta);
    } else {
      const auto kind = shaper::parse_shaper_kind(mode);
      out[i] = Shaper::of(shaper_type_of(shaper::to_string(kind)), shaper::design(kind, f, zeta), f, zeta);
    }
  }
  return out;
}

RunRecord Campaign::measure_run(const Trial& trial, std::vector<Vector3> samples) {
  const uint32_t index = trial.index;
  if (samples.size() != trial.tick_count) {
    throw std::runtime_error("run " + std::to_string(index) + ": got " + std::to_string(samples.size()) +
                             " Acceleration samples, expected " + std::to_string(trial.tick_count));
  }
  RunRecord r;
  r.index = index;
  r.mode = trial.mode;
  r.trial = trial.index;
  r.shaper = trial.shapers;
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
    baseline_M_axis_ = r.M_axis;
  }
  r.samples = std::move(samples);
  return r;
}

void Campaign::identify_baseline() {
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
  settings.max_taps = std::min<std::size_t>(settings.max_taps, limits::kMaxImpulses);
  if (config_.mlist_delay.seconds) {
    settings.max_duration_s = *config_.mlist_delay.seconds;
  } else if (lowest) {
    settings.max_duration_s =
        shaper::design(config_.mlist_delay.shaper, lowest->natural_hz, lowest->damping_ratio).back().time_s;
  }
  return settings;
}

Campaign::Campaign(Campaign&&) noexcept = default;
Campaign& Campaign::operator=(Campaign&&) noexcept = default;
Campaign::~Campaign() = default;

std::optional<Trial> Campaign::next() {
  if (pending_) return pending_->trial;
  if (index_ == 0) {
    pending_.emplace().trial = make_trial(0, "none", 0, design_shapers("none"));
    return pending_->trial;
  }
  for (;;) {
    if (running_) {
      if (auto planned = running_->plan()) {
        Pending p;
        p.trial = make_trial(index_, running_mode_, number_in_mode_ + 1, planned->shapers);
        p.extras = std::move(planned->extras);
        pending_ = std::move(p);
        return pending_->trial;
      }
      running_.reset();
    }
    if (next_mode_ == config_.modes.size()) return std::nullopt;
    const std::string& mode = config_.modes[next_mode_];
    if (mode != "none") {  // the baseline is run 0
      const ModeInfo* info = find_mode(mode);
      running_ = info->learns() ? info->learner(*this) : fixed_run(design_shapers(mode));
      running_mode_ = mode;
      number_in_mode_ = 0;
    }
    ++next_mode_;  // only once it started: a mode that cannot start is asked for again
  }
}

RunRecord Campaign::learn_from(RunRecord r) {
  // Nothing changes until the run is taken: a refused one leaves the trial asked for.
  const PlannedExtras& extras = pending_->extras;
  if (r.index == 0) {
    identify_baseline();
  } else {
    if (extras.rule) {
      r.rule = extras.rule;
      r.clipped = extras.clipped;
    }
    if (extras.mlist) r.mlist = extras.mlist;
    running_->learn(r);
    ++number_in_mode_;
  }
  pending_.reset();
  ++index_;
  return r;
}

RunRecord Campaign::observe(std::vector<Vector3> samples) {
  if (!pending_) throw std::logic_error("observe() without a trial from next()");
  return learn_from(measure_run(pending_->trial, std::move(samples)));
}

RunRecord Campaign::replay(RunRecord stored) {
  if (!pending_) throw std::logic_error("replay() without a trial from next()");
  const Trial& trial = pending_->trial;
  if (trial.index == 0) throw std::logic_error("the baseline is observed, never replayed (phi needs its samples)");
  // The stored run must be the one this campaign would run now.
  bool same = stored.mode == trial.mode && stored.index == trial.index;
  for (int i = 0; i < 3 && same; ++i) same = record_of(stored.shaper[i]) == record_of(trial.shapers[i]);
  if (!same) {
    throw StoredRunRefused("run " + std::to_string(trial.index) + " (" + stored.mode +
                           ") is not the run this launch makes at that point: the configuration or the code changed");
  }
  return learn_from(std::move(stored));
}

}  // namespace quell::campaign
