#include "quell/learner/list.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace quell::learner {

namespace {
constexpr std::pair<UpdateRule, const char*> kRuleNames[] = {{UpdateRule::kNone, "none"},
                                                             {UpdateRule::kInitial, "initial"},
                                                             {UpdateRule::kProbe, "probe"},
                                                             {UpdateRule::kSecant, "secant"},
                                                             {UpdateRule::kWeightedAverage, "weighted_average"},
                                                             {UpdateRule::kRetryAverage, "retry_average"},
                                                             {UpdateRule::kBest, "best"},
                                                             {UpdateRule::kRetrySecant, "retry_secant"}};
}  // namespace

const char* rule_name(UpdateRule rule) {
  for (const auto& [r, name] : kRuleNames) {
    if (r == rule) return name;
  }
  return "none";
}

UpdateRule parse_rule(const std::string& name) {
  for (const auto& [r, n] : kRuleNames) {
    if (name == n) return r;
  }
  throw std::invalid_argument("unknown update rule '" + name + "'");
}

std::optional<double> secant_update(double p_previous, double M_previous, double p_last, double M_last) {
  const double denominator = M_previous - M_last;
  if (denominator == 0 || !std::isfinite(denominator)) return std::nullopt;
  return M_previous / denominator * (p_last - p_previous) + p_previous;  // eq. 19
}

double weighted_average_update(double p_previous, double M_previous, double p_last, double M_last) {
  if (M_previous + M_last <= 0) return 0.5 * (p_previous + p_last);
  return (M_previous * p_last + M_last * p_previous) / (M_previous + M_last);  // eq. 20
}

AxisLearner::AxisLearner(ShaperParameters initial, ListSettings settings)
    : settings_(settings), t2_initial_(initial.T2_s), next_(initial), best_(initial) {
  if (!(initial.T2_s > 0) || !std::isfinite(initial.T2_s))
    throw std::invalid_argument("LIST: the initial T2 must be positive");
  if (!(initial.A1 >= settings_.a1_min && initial.A1 <= settings_.a1_max)) {
    throw std::invalid_argument("LIST: the initial A1 must be in [" + std::to_string(settings_.a1_min) + ", " +
                                std::to_string(settings_.a1_max) + "]");
  }
}

double AxisLearner::value_of(const ShaperParameters& s) const {
  return phase_ == LearnedParameter::kT2 ? s.T2_s : s.A1;
}

std::optional<int> AxisLearner::side_of(const std::optional<double>& phi) const {
  if (!phi || phase_misled_) return std::nullopt;
  // Table 2: T2 > T2n ⇔ φ > 0; at T2 ≈ T2n, A1 > A1n ⇔ φ ≈ 0 (cos φ > 0), A1 < A1n ⇔ φ ≈ π.
  if (phase_ == LearnedParameter::kT2) return *phi > 0 ? 1 : -1;
  return std::cos(*phi) > 0 ? 1 : -1;
}

AxisLearner::Band AxisLearner::band() const {
  if (phase_ == LearnedParameter::kT2) {
    return {(1 - settings_.t2_band) * t2_initial_, (1 + settings_.t2_band) * t2_initial_,
            settings_.t2_resolution * t2_initial_};
  }
  return {settings_.a1_min, settings_.a1_max, settings_.a1_resolution};
}

void AxisLearner::propose(double p, UpdateRule rule) {
  const bool t2 = phase_ == LearnedParameter::kT2;
  const Band b = band();
  const double last = points_.back().p;
  double bounded = std::isfinite(p) ? std::clamp(p, b.lo, b.hi) : (t2 ? t2_initial_ : next_.A1);
  if (points_.size() >= 2 && rule != UpdateRule::kProbe) {
    // Trust region: M has a floor the V model lacks (other modes, noise, the delayed command's
    // tail in the window), so eq. 19 overshoots where M is nearly flat. A step may be at most
    // twice the phase's last one.
    const double reach = 2 * std::abs(points_.back().p - points_[points_.size() - 2].p);
    bounded = std::clamp(bounded, last - reach, last + reach);
  }
  if (std::abs(bounded - last) < b.resolution) {
    end_phase();  // the rules have nowhere left to go in this parameter
    return;
  }
  clipped_ = bounded != p;
  rule_ = rule;
  next_ = best_;
  (t2 ? next_.T2_s : next_.A1) = bounded;  // the other parameter stays at its best
}

void AxisLearner::start_phase(LearnedParameter phase) {
  phase_ = phase;
  phase_trials_ = 0;
  phase_misled_ = false;
  best_M_at_phase_start_ = best_M_;
  points_ = {Point{value_of(best_), best_M_, best_phi_}};
  const bool t2 = phase == LearnedParameter::kT2;
  const Band b = band();
  double slope = t2 ? slope_t2_ : slope_a1_;
  // Before A1 has a slope of its own, the two-impulse model (section 3.1) relates it to T2's:
  // |∂C/∂A1| ≈ 2 and |∂C/∂T2| ≈ A2 ω_d ≈ π / (2 T2), so slope_A1 ≈ slope_T2 · 4 T2 / π.
  if (!t2 && slope == 0 && slope_t2_ > 0) slope = slope_t2_ * 4 * best_.T2_s / std::numbers::pi;
  double step = t2 ? settings_.t2_probe * t2_initial_ : settings_.a1_probe;
  if (slope > 0) step = std::clamp(best_M_ / slope, 2 * b.resolution, step);
  const auto side = side_of(best_phi_);
  // No trustworthy phase: the residual vibration of a softening drive rings slower than the
  // unshaped one, so T2 is first tried longer; A1 first smaller.
  const int direction = side ? -*side : (t2 ? 1 : -1);
  const double from = points_.front().p;
  double p = from + direction * step;
  if (p < b.lo || p > b.hi) p = from - direction * step;  // against a bound: the other way
  propose(p, UpdateRule::kProbe);
}

void AxisLearner::end_phase() {
  // The V's slope for the next phase of this parameter: the steepest pair of this phase.
  double slope = 0;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double dp = std::abs(points_[i].p - points_[i - 1].p);
    if (dp > 0) slope = std::max(slope, std::abs(points_[i].M - points_[i - 1].M) / dp);
  }
  if (slope > 0) (phase_ == LearnedParameter::kT2 ? slope_t2_ : slope_a1_) = slope;
  const double gain = best_M_at_phase_start_ > 0 ? (best_M_at_phase_start_ - best_M_) / best_M_at_phase_start_ : 0;
  phase_gains_.push_back(gain);
  const std::size_t n = phase_gains_.size();
  if (n >= 2 && phase_gains_[n - 1] + phase_gains_[n - 2] < settings_.improvement) {
    converged_ = true;
    next_ = best_;
    rule_ = UpdateRule::kNone;  // held on the best parameters
    clipped_ = false;
    return;
  }
  start_phase(phase_ == LearnedParameter::kT2 ? LearnedParameter::kA1 : LearnedParameter::kT2);
}

void AxisLearner::observe(const AxisObservation& result) {
  ++observations_;
  if (!std::isfinite(result.M_axis) || result.M_axis < 0)
    throw std::invalid_argument("LIST: M_axis must be finite and >= 0");
  const Point point{value_of(next_), result.M_axis, result.phi};
  if (observations_ == 1 || result.M_axis < best_M_) {
    best_ = next_;
    best_M_ = result.M_axis;
    best_phi_ = result.phi;
  }
  if (converged_) return;  // held: further trials only confirm
  if (observations_ == 1) {
    start_phase(LearnedParameter::kT2);  // Step 2 first: A1 fixed, T2 varied
    return;
  }
  ++phase_trials_;
  const int max_trials = settings_.max_phase_trials;
  const bool from_pair = rule_ == UpdateRule::kSecant || rule_ == UpdateRule::kWeightedAverage;
  if (from_pair && points_.size() >= 2 && point.M >= points_.back().M) {
    // Fig. 6: eq. 19 made M grow, so the two trials straddle the optimum after all: the step is
    // redone with eq. 20 from the same two trials, and this one is dropped from the pair. The
    // mirror case (φ said "straddling", eq. 20 made M grow) is redone with eq. 19.
    const bool was_secant = rule_ == UpdateRule::kSecant;
    phase_misled_ = true;  // φ (or the same-side assumption) was wrong: trial and error from here
    if (phase_trials_ >= max_trials) {
      end_phase();
      return;
    }
    const Point& a = points_[points_.size() - 2];
    const Point& b = points_.back();
    if (was_secant) {
      propose(weighted_average_update(a.p, a.M, b.p, b.M), UpdateRule::kRetryAverage);
    } else if (const auto p = secant_update(a.p, a.M, b.p, b.M)) {
      propose(*p, UpdateRule::kRetrySecant);
    } else {
      end_phase();
    }
    return;
  }
  points_.push_back(point);
  if (phase_trials_ >= max_trials) {
    end_phase();
    return;
  }
  const Point& a = points_[points_.size() - 2];
  const Point& b = points_.back();
  const auto side_a = side_of(a.phi), side_b = side_of(b.phi);
  if (side_a && side_b && *side_a != *side_b) {
    propose(weighted_average_update(a.p, a.M, b.p, b.M), UpdateRule::kWeightedAverage);
    return;
  }
  // Same side by φ, or no trustworthy φ: assume the same side (the trial-and-error rule).
  if (const auto p = secant_update(a.p, a.M, b.p, b.M)) {
    propose(*p, UpdateRule::kSecant);
  } else {
    propose(weighted_average_update(a.p, a.M, b.p, b.M), UpdateRule::kWeightedAverage);
  }
}

std::array<bool, 3> phases_drowned(const std::array<std::optional<IdentifiedMode>, 3>& identified,
                                   const Eigen::Vector3d& baseline_M_axis) {
  std::array<bool, 3> drowned{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // Across problems only: the swing against the arm's joints (θ2, θ3 share their mode).
      if ((i == 0) == (j == 0) || !identified[i] || !identified[j]) continue;
      const bool near =
          std::abs(identified[j]->frequency_hz / identified[i]->frequency_hz - 1) <= kPhaseFrequencyTolerance;
      if (near && baseline_M_axis[j] > baseline_M_axis[i]) drowned[i] = true;
    }
  }
  return drowned;
}

}  // namespace quell::learner
