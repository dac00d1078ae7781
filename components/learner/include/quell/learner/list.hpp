// LIST, the learning input shaping technique (paper section 3.2): a two-impulse shaper per axis,
//   u(t) = A1 r(t) + (1 − A1) r(t − T2)                                        (eq. 15)
// whose A1 and T2 are tuned from one trial to the next from the measured residual vibration
// alone. Each moving axis is its own SISO problem (the paper's decoupling), learned from its
// own M_axis and φ_axis:
//   Step 1  A1, T2 from eq. 16 and eq. 17 (ω, ζ identified from the unshaped run);
//   Step 2  A1 fixed, T2 varied until M is minimal;  Step 3  T2 fixed at its best, A1 varied;
//   Step 4  steps 2 and 3 alternate until M stops improving.
// Each new value comes from the previous two trials of the phase:
//   same side of the optimum  p_{k+1} = M_{k−1} (p_k − p_{k−1}) / (M_{k−1} − M_k) + p_{k−1}   (eq. 19)
//   straddling it             p_{k+1} = (M_{k−1} p_k + M_k p_{k−1}) / (M_{k−1} + M_k)         (eq. 20)
// The side is read from φ through Table 2 when both trials' phases are trustworthy: T2 > T2n
// gives φ > 0 (phase lead), T2 < T2n φ < 0; at T2 ≈ T2n, A1 > A1n gives φ ≈ 0 and A1 < A1n
// φ ≈ π, so cos φ > 0 reads "A1 above". Otherwise the trial-and-error rule (Fig. 6): assume
// eq. 19; if M grew, redo the step with eq. 20 from the same two trials. Symmetrically, when φ
// said "straddling" and eq. 20 made M grow, the step is redone with eq. 19; either way φ has
// misled, and the rest of the phase goes by trial and error alone.
//
// Choices where the paper is silent (docs/learning.md "LIST"):
// - A phase's first trial after its starting point is a probe in the direction φ points to
//   (T2 shorter when φ > 0; A1 smaller when cos φ > 0), else longer T2 / smaller A1. Its size is
//   the distance to the optimum the V model gives, best M / slope, with the slope of this
//   parameter's previous phase (A1's first from T2's through the two-impulse model); a fixed
//   step (t2_probe, a1_probe) at most, and at first.
// - A phase ends after `max_phase_trials` trials or when the next step would be smaller than the
//   resolution; the next phase starts from the best point found so far. Learning has converged
//   when a T2 phase and the A1 phase after it (or the other way round) together improved the
//   axis's best M_axis by less than `improvement` (relative).
// - Guards: A1 in [0.5, 1]; T2 within (1 ± t2_band) of its initial value; and a trust region:
//   a step at most twice the phase's previous step (the measured M has a floor that the V model
//   of eq. 19 and eq. 20 lacks, so eq. 19 overshoots where M is flat). An update outside is clipped,
//   and recorded as clipped.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "quell/learner/identify.hpp"

namespace quell::learner {

// Which rule produced a parameter (the IDL's UpdateRule).
enum class UpdateRule { kNone, kInitial, kProbe, kSecant, kWeightedAverage, kRetryAverage, kBest, kRetrySecant };
const char* rule_name(UpdateRule rule);
UpdateRule parse_rule(const std::string& name);  // throws std::invalid_argument

// eq. 19: the secant through (p_{k−1}, M_{k−1}), (p_k, M_k) continued to M = 0. Empty when
// M_{k−1} = M_k (the secant is flat: no root).
std::optional<double> secant_update(double p_previous, double M_previous, double p_last, double M_last);
// eq. 20: the average of the two weighted by the other's M.
double weighted_average_update(double p_previous, double M_previous, double p_last, double M_last);

struct ListSettings {
  double a1_min = 0.5, a1_max = 1.0;
  double t2_band = 0.4;          // T2 stays within (1 ± band) × its initial value
  double t2_probe = 0.06;        // a T2 phase's first step, relative to T2
  double a1_probe = 0.05;        // an A1 phase's first step
  double t2_resolution = 0.002;  // relative: a smaller T2 step ends the phase
  double a1_resolution = 0.002;
  int max_phase_trials = 3;   // trials per phase after its starting point
  double improvement = 0.03;  // a phase pair improving the best M_axis less has converged
  bool operator==(const ListSettings&) const = default;
};

// What one trial measured for one axis.
struct AxisObservation {
  double M_axis = 0;
  std::optional<double> phi;  // φ_axis where trustworthy, else empty
};

struct ShaperParameters {
  double A1 = 0.5, T2_s = 0;
};

enum class LearnedParameter { kT2, kA1 };

// One axis's learner: proposes the parameters of the next trial from the results of the past.
// A pure function of its construction and the sequence of observations (resume replays them).
class AxisLearner {
 public:
  AxisLearner(ShaperParameters initial, ListSettings settings = {});

  // The parameters of the next trial and how they were found.
  [[nodiscard]] const ShaperParameters& next() const noexcept { return next_; }
  [[nodiscard]] UpdateRule rule() const noexcept { return rule_; }
  [[nodiscard]] bool clipped() const noexcept { return clipped_; }
  [[nodiscard]] bool converged() const noexcept { return converged_; }

  // The result of a trial run with next(); computes the next proposal.
  void observe(const AxisObservation& result);

  [[nodiscard]] const ShaperParameters& best() const noexcept { return best_; }
  [[nodiscard]] double best_M() const noexcept { return best_M_; }

 private:
  struct Point {
    double p, M;
    std::optional<double> phi;
  };
  struct Band {
    double lo, hi, resolution;  // where the learned parameter may go; a smaller step ends the phase
  };
  [[nodiscard]] Band band() const;  // of the parameter being learned
  [[nodiscard]] double value_of(const ShaperParameters& s) const;
  [[nodiscard]] std::optional<int> side_of(const std::optional<double>& phi) const;  // +1 above p*, −1 below
  void propose(double p, UpdateRule rule);
  void start_phase(LearnedParameter phase);
  void end_phase();

  ListSettings settings_;
  double t2_initial_;
  ShaperParameters next_;
  UpdateRule rule_ = UpdateRule::kInitial;
  bool clipped_ = false, converged_ = false;
  LearnedParameter phase_ = LearnedParameter::kT2;
  std::vector<Point> points_;  // this phase's trials in order (a failed secant step is dropped)
  int phase_trials_ = 0;
  ShaperParameters best_;
  double best_M_ = 0;
  std::optional<double> best_phi_;
  double best_M_at_phase_start_ = 0;
  std::vector<double> phase_gains_;     // relative improvement of best M per ended phase
  bool phase_misled_ = false;           // φ sent a step the wrong way in this phase
  double slope_t2_ = 0, slope_a1_ = 0;  // |dM/dp| seen in the last phase of each parameter
  int observations_ = 0;
};

// How near an axis's identified frequency a vibration must be for φ at that frequency to mean
// something: a run's residual peak (else φ is not used) or another problem's mode (below).
inline constexpr double kPhaseFrequencyTolerance = 0.15;

// Which axes' φ a louder neighbour drowns: another problem's axis (the swing against θ2, θ3)
// identified within kPhaseFrequencyTolerance of the axis's frequency, with a larger M_axis in
// the baseline. The axis's joint-space vibration then carries the neighbour's mode at its own
// frequency, and φ reads the mixture (trajectory 2's swing beside the arm's lower mode:
// docs/learning.md "LIST"): its LIST phases go by trial and error.
std::array<bool, 3> phases_drowned(const std::array<std::optional<IdentifiedMode>, 3>& identified,
                                   const Eigen::Vector3d& baseline_M_axis);

}  // namespace quell::learner
