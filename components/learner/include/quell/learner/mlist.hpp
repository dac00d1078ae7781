// MLIST, multi-mode learning input shaping: a non-negative FIR shaper on every moving axis's
// reference, shared by the axes (or, after the standard trial, the shared part plus each axis's
// offset), learned from one trial to the next from the measured residual vibration alone
// (docs/learning.md "MLIST").
//
//   u_i(t) = Σ_k a_k r_i(t − k Δ),   a_k ≥ 0,  Σ_k a_k = 1,  (K − 1) Δ ≤ D    (eq. 15, K impulses)
//
// One shaper on every axis's command delays the whole motion by the same convex combination of
// delays, so for the robot linearised about its path the tip's residual of a shaped run is the
// same combination of delayed copies of the unshaped run's:
//   ν_a(t) = Σ_k a_k ν_0(t − k Δ)
// whatever the modes and however the axes couple. M (eq. 18) of that prediction is a convex
// function of a, so the baseline's recording alone gives the best shaper of the family (trial
// 1). Where the robot is not linear (a softening drive rings lower at a smaller amplitude, the
// pose moves the modes), the measured trials correct the prediction. After each trial the
// learner re-estimates g, the unshaped response the trials imply (every shaped trial's FIR
// applied to g should give what that trial measured; g stays near the baseline's where they say
// nothing), keeps the best measured trial (a_b, ν_b) and predicts about it
//   ν(a) ≈ ν_b + L (a − a_b)
// with L g's delayed copies, and steps to the minimum of that prediction's M within a trust
// region around a_b. A trial that does not lower M shrinks the region and the next step starts
// again from a_b (the paper's Fig. 6: an improper step is redone, never built upon).
//
// A pure function of its construction and the sequence of observed residuals (resume replays
// them).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "quell/learner/measures.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::learner {

struct MlistSettings {
  double tap_spacing_s = 0.005;        // Δ: the impulses' time grid
  double max_duration_s = 0.35;        // D: the last impulse's latest time (the campaign sets it)
  std::size_t max_taps = 64;           // impulses at most (Δ grows to fit D); the campaign caps it at the IDL's
  double first_radius = 0.5;           // the trust region after trial 1, × ‖a_1 − a_unshaped‖
  double min_radius = 1e-3;            // a smaller region ends the learning
  double improvement = 0.01;           // a predicted gain below this (relative) ends the learning...
  double agreement = 0.25;             // ...after a trial measured within this (relative) of its prediction
  double prior_weight = 0.01;          // λ: the baseline's weight against the shaped trials' in g
  int cg_iterations = 300;             // conjugate-gradient iterations of g's normal equations
  std::size_t remembered_trials = 16;  // g from the latest this many trials (memory and time stay bounded)
  double standard_within = 1.5;        // the standard trial runs if the model guesses it within this × the first's M
  bool operator==(const MlistSettings&) const = default;
};

// How an MLIST trial's shaper was found.
enum class MlistStep { kFit, kStart, kStandard, kStep, kBest };
const char* mlist_step_name(MlistStep step);
MlistStep parse_mlist_step(const std::string& name);  // throws std::invalid_argument

class MlistLearner {
 public:
  // `baseline_nu`: the unshaped run's ν (measures.hpp) over the whole record; M over `window`;
  // `axes`: how many axes it shapes (their FIRs differ only after a standard trial, below).
  MlistLearner(const Signals& baseline_nu, double dt_s, const ResidualWindow& window, MlistSettings settings = {},
               std::size_t axes = 1);

  // The next trial's amplitudes, one per tap (tap k at k × tap_spacing()), summing to 1: the
  // part every axis shares; axis i's own FIR is next_taps(i) (the same on every axis unless
  // the trial is of a standard shaper's family).
  [[nodiscard]] const std::vector<double>& next() const noexcept { return next_; }
  [[nodiscard]] std::vector<double> next_taps(std::size_t axis) const { return taps_of(next_, next_t_, axis); }
  [[nodiscard]] std::vector<double> best_taps(std::size_t axis) const { return taps_of(best_a_, best_t_, axis); }
  // How much of the axes' offsets the next trial carries (0: one shared FIR; 1: the standard's).
  [[nodiscard]] double next_offset_share() const noexcept { return next_t_; }
  [[nodiscard]] MlistStep step() const noexcept { return step_; }
  // M (eq. 18) that the model predicts for next().
  [[nodiscard]] double predicted_M() const noexcept { return predicted_M_; }
  [[nodiscard]] double trust_radius() const noexcept { return radius_; }
  // No step is predicted to gain more than `improvement`, or the trust region has collapsed,
  // and the latest trial's measured M came within `agreement` of its prediction.
  [[nodiscard]] bool converged() const noexcept { return converged_; }

  [[nodiscard]] double tap_spacing_s() const noexcept { return static_cast<double>(spacing_ticks_) * dt_; }
  [[nodiscard]] std::size_t tap_count() const noexcept { return taps_; }
  // The impulses of amplitudes `a` (one per tap, as next() and best() give them): tap 0, at 0,
  // whatever it carries (a shaper's first impulse is at 0), then the taps that carry any.
  [[nodiscard]] shaper::ImpulseSequence impulses(const std::vector<double>& a) const;

  // A warm start: the first trial runs `fir` (a shaper learned before, for another payload or a
  // similar move) in place of the fit. Its impulses are put on this learner's grid, each split
  // between the two taps around its time (keeping its amplitude and its mean time), one later
  // than the last tap on the last. Only before the first trial; `fir` must keep the rule of a
  // shaper, non-negative (std::invalid_argument, nothing changed, otherwise).
  void start_from(const shaper::ImpulseSequence& fir);
  // The same, one shaper per shaped axis (a launch's shaper.toml whose axes differ); an empty
  // one takes the others' mean. FIRs that differ are their mean plus each axis's offset from it,
  // as a standard trial's are (below).
  void start_from(const std::vector<shaper::ImpulseSequence>& per_axis);
  // The amplitudes on this learner's grid of a non-negative shaper, as start_from puts it there
  // (std::invalid_argument naming `what` when it breaks the rule of a shaper).
  [[nodiscard]] std::vector<double> on_grid(const shaper::ImpulseSequence& fir, const char* what) const;

  // A standard shaper designed per axis (one sequence per shaped axis, each at that axis's mode):
  // the trial after the fit runs it, put on the grid as start_from does, where the model guesses
  // it within `standard_within` of the fit's M. Its FIRs are their mean plus each axis's offset
  // from it; from then on every trial's FIRs are a + t o_i, and the steps learn both the shared
  // part a and the offsets' share t (0: one shared FIR, as the fit; 1: the standard's), which
  // the delayed copies of g and what the standard trial measured predict (docs/learning.md "The
  // learning rule"). Only before the first trial; not after a warm start.
  void add_standard(const std::vector<shaper::ImpulseSequence>& per_axis);

  // The measured ν (whole record, as long as the baseline's, finite) of a trial run with
  // next(); computes the next proposal. Returns that trial's M. A record that is not the
  // baseline's length or not finite is refused (std::invalid_argument) and changes nothing.
  double observe(const Signals& nu);

  [[nodiscard]] const std::vector<double>& best() const noexcept { return best_a_; }
  [[nodiscard]] double best_M() const noexcept { return best_M_; }
  [[nodiscard]] std::size_t trials() const noexcept { return trials_; }

  // M of a window vector (3 components per sample, tick order) with the trapezoidal weights.
  [[nodiscard]] double M_of(const Eigen::VectorXd& e) const;
  // The window vector of a whole-record ν.
  [[nodiscard]] Eigen::VectorXd window_of(const Signals& nu) const;

 private:
  // Minimises the model's M about (a_ref_, e_ref_) within `radius` (infinite: no region).
  // `t` is set to the offsets' share of the minimum.
  std::vector<double> minimise(double radius, double& predicted, double& t) const;
  // Makes the pending standard trial the next one, if the model's guess for it is within
  // `standard_within` of the first trial's measured M; drops it otherwise.
  bool propose_standard(double first_M);
  void propose();
  // Per-axis FIRs (an empty one: the others' mean) as their mean and each axis's offset from it
  // (no offsets when they are one FIR); `scale` the offsets' rms norm over the axes.
  struct Split {
    std::vector<double> mean;
    std::vector<std::vector<double>> offsets;
    double scale = 1;
  };
  [[nodiscard]] Split split_axes(const std::vector<shaper::ImpulseSequence>& per_axis, const char* what) const;
  // Axis `axis`'s FIR of shared part `a` with the offsets' share `t`.
  [[nodiscard]] std::vector<double> taps_of(const std::vector<double>& a, double t, std::size_t axis) const;
  // Re-estimates g from the baseline and every observed trial, and L from g.
  void refit_response();
  void build_L();

  double dt_;
  MlistSettings settings_;
  std::size_t axes_ = 1;
  // Axis i's FIR is a + t o_i (o_i summing to 0; none: one shared FIR). The trial at t = 1 (the
  // standard trial, or a warm start per axis) is the anchor: r, ∂ν/∂t, is what it measured
  // beyond its shared part's response through g.
  std::vector<std::vector<double>> offsets_;
  double offset_scale_ = 1;  // the offsets' rms norm: τ = t × it is t in the trust region's metric
  bool anchored_ = false;
  std::vector<double> anchor_a_;
  Signals anchor_nu_;
  Eigen::VectorXd r_;
  std::optional<Split> standard_;  // the pending standard trial
  std::vector<double> observed_t_;
  double next_t_ = 0, ref_t_ = 0, best_t_ = 0;
  std::size_t first_ = 0, rows_ = 0;  // window samples [first_, first_ + rows_)
  std::size_t spacing_ticks_ = 1, taps_ = 1;
  Eigen::VectorXd weights_;  // trapezoidal weights per window sample
  Eigen::MatrixXd L_;        // 3 rows_ × taps_: ∂ν/∂a, g's delayed copies
  Signals baseline_nu_, g_;  // the measured unshaped ν, and g: the unshaped response the trials imply
  std::vector<std::vector<double>> observed_a_;  // every trial's amplitudes and ν
  std::vector<Signals> observed_nu_;
  double smoothing_ = 0;  // ε of the smoothed norm √(‖e‖² + ε²)

  Eigen::VectorXd a_ref_, e_ref_;  // the best measured trial (the baseline at first)
  double M_ref_ = 0;
  std::vector<double> next_, best_a_;
  double best_M_ = 0, predicted_M_ = 0, radius_ = 0;
  MlistStep step_ = MlistStep::kFit;
  bool converged_ = false;
  bool agreed_ = false;  // the latest trial's M came within `agreement` of its prediction
  std::size_t trials_ = 0;
};

}  // namespace quell::learner
