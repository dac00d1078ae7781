#include "quell/learner/mlist.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace quell::learner {

namespace {
constexpr std::pair<MlistStep, const char*> kStepNames[] = {{MlistStep::kFit, "fit"},
                                                            {MlistStep::kStart, "start"},
                                                            {MlistStep::kStandard, "standard"},
                                                            {MlistStep::kStep, "step"},
                                                            {MlistStep::kBest, "best"}};

// Amplitudes below this are dropped (and the rest renormalised): the shaper node sums only the
// impulses that matter, and SLSQP leaves bound-active taps at rounding-level values.
constexpr double kTapFloor = 1e-6;

// Drops the amplitudes below the floor (and caps them at 1); returns the sum of those kept.
double drop_below_floor(std::vector<double>& a) {
  double sum = 0;
  for (double& v : a) {
    v = v < kTapFloor ? 0.0 : std::min(v, 1.0);
    sum += v;
  }
  return sum;
}

// The model's M, smoothed, and its gradient, for NLopt.
struct Objective {
  const Eigen::MatrixXd* L;
  const Eigen::VectorXd* c;  // e(a) = c + L a
  const Eigen::VectorXd* weights;
  double smoothing;
  mutable Eigen::VectorXd e, g;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  const auto& o = *static_cast<const Objective*>(data);
  const Eigen::Map<const Eigen::VectorXd> a(x, n);
  o.e.noalias() = *o.c + *o.L * a;
  const auto rows = static_cast<Eigen::Index>(o.weights->size());
  double f = 0;
  if (grad) o.g.resize(o.e.size());
  for (Eigen::Index r = 0; r < rows; ++r) {
    const auto er = o.e.segment<3>(3 * r);
    const double norm = std::sqrt(er.squaredNorm() + o.smoothing * o.smoothing);
    f += (*o.weights)[r] * norm;
    if (grad) o.g.segment<3>(3 * r) = ((*o.weights)[r] / norm) * er;
  }
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n).noalias() = o.L->transpose() * o.g;
  return f;
}

// Σ_k a_k = 1 over the taps (`data`: how many; the variables after them, the offsets' scale,
// are not amplitudes).
double unit_sum(unsigned n, const double* x, double* grad, void* data) {
  const auto taps = data ? *static_cast<const unsigned*>(data) : n;
  double s = -1;
  for (unsigned k = 0; k < n; ++k) {
    if (k < taps) s += x[k];
    if (grad) grad[k] = k < taps ? 1 : 0;
  }
  return s;
}

// Every axis's FIR a + t o_i non-negative: −(a_k + (τ / scale) o_ik) ≤ 0 for each axis i and
// tap k, with x = (a, τ).
struct Offsets {
  const std::vector<std::vector<double>>* o;
  double scale;
};

void non_negative(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& d = *static_cast<const Offsets*>(data);
  const unsigned taps = n - 1;
  const double t = x[taps] / d.scale;
  for (unsigned i = 0, row = 0; i < d.o->size(); ++i) {
    for (unsigned k = 0; k < taps; ++k, ++row) {
      if (row >= m) return;
      const double o = (*d.o)[i][k];
      result[row] = -(x[k] + t * o);
      if (grad) {
        double* g = grad + static_cast<std::size_t>(row) * n;
        std::fill(g, g + n, 0.0);
        g[k] = -1;
        g[taps] = -o / d.scale;
      }
    }
  }
}

struct Region {
  const Eigen::VectorXd* centre;
  double radius;
};

double inside_region(unsigned n, const double* x, double* grad, void* data) {
  const auto& region = *static_cast<const Region*>(data);
  double s = -region.radius * region.radius;
  for (unsigned k = 0; k < n; ++k) {
    const double d = x[k] - (*region.centre)[k];
    s += d * d;
    if (grad) grad[k] = 2 * d;
  }
  return s;
}

// An NLopt object freed on every path.
struct Optimiser {
  nlopt_opt opt;
  explicit Optimiser(unsigned n) : opt(nlopt_create(NLOPT_LD_SLSQP, n)) {
    if (!opt) throw std::runtime_error("MLIST: NLopt could not create its SLSQP optimiser");
  }
  ~Optimiser() { nlopt_destroy(opt); }
  Optimiser(const Optimiser&) = delete;
  Optimiser& operator=(const Optimiser&) = delete;
};

// SLSQP on `o` from `x_ref` (clamped into the bounds): Σ of the taps = 1, within `radius` of
// x_ref (infinite: no region), and with `offsets` every axis's FIR non-negative (x's last entry
// the offsets' scaled share), started again from where it stopped while that gains. The
// reference itself where no better point is found.
std::vector<double> solve(Objective& o, const Eigen::VectorXd& x_ref, double radius, const std::vector<double>& lower,
                          const std::vector<double>& upper, const Offsets* offsets) {
  const auto n = static_cast<unsigned>(x_ref.size());
  const unsigned taps = offsets ? n - 1 : n;
  Region region{&x_ref, radius};
  Optimiser opt(n);
  std::vector<double> tolerances(offsets ? offsets->o->size() * taps : 0, 1e-12);
  const bool set_up =
      nlopt_set_lower_bounds(opt.opt, lower.data()) > 0 && nlopt_set_upper_bounds(opt.opt, upper.data()) > 0 &&
      nlopt_set_min_objective(opt.opt, objective, &o) > 0 &&
      nlopt_add_equality_constraint(opt.opt, unit_sum, const_cast<unsigned*>(&taps), 1e-12) > 0 &&
      (!std::isfinite(radius) || nlopt_add_inequality_constraint(opt.opt, inside_region, &region, 1e-12) > 0) &&
      (!offsets || nlopt_add_inequality_mconstraint(opt.opt, static_cast<unsigned>(tolerances.size()), non_negative,
                                                    const_cast<Offsets*>(offsets), tolerances.data()) > 0) &&
      nlopt_set_ftol_rel(opt.opt, 1e-10) > 0 && nlopt_set_xtol_rel(opt.opt, 1e-8) > 0 &&
      nlopt_set_maxeval(opt.opt, 3000) > 0;
  if (!set_up) throw std::runtime_error("MLIST: NLopt refused the problem's set-up");
  // The start within the bounds (rounding can leave the reference an ulp outside them, which
  // NLopt refuses).
  std::vector<double> x(n);
  for (unsigned k = 0; k < n; ++k) x[k] = std::clamp(x_ref[static_cast<Eigen::Index>(k)], lower[k], upper[k]);
  double f = 0;
  nlopt_result result = nlopt_optimize(opt.opt, x.data(), &f);
  // With the offsets SLSQP often stops on its tolerance well short of the minimum (the share τ
  // and the taps are scaled very differently): it starts again from where it stopped while
  // that still gains, a few times at most.
  for (int again = 0; offsets && result > 0 && again < 5; ++again) {
    std::vector<double> y = x;
    double g = 0;
    const nlopt_result next = nlopt_optimize(opt.opt, y.data(), &g);
    if (next < 0 || !(g < f - 1e-9 * std::abs(f))) break;
    x = std::move(y);
    f = g;
    result = next;
  }
  if (result == NLOPT_INVALID_ARGS) throw std::logic_error("MLIST: NLopt refused its arguments");
  if (result < 0 && result != NLOPT_ROUNDOFF_LIMITED) {
    // No better point found: stay at the reference.
    x.assign(x_ref.data(), x_ref.data() + x_ref.size());
  }
  return x;
}
}  // namespace

const char* mlist_step_name(MlistStep step) {
  for (const auto& [s, name] : kStepNames) {
    if (s == step) return name;
  }
  return "fit";
}

MlistStep parse_mlist_step(const std::string& name) {
  for (const auto& [s, n] : kStepNames) {
    if (name == n) return s;
  }
  throw std::invalid_argument("unknown MLIST step '" + name + "'");
}

MlistLearner::MlistLearner(const Signals& baseline_nu, double dt_s, const ResidualWindow& window,
                           MlistSettings settings, std::size_t axes)
    : dt_(dt_s), settings_(settings), axes_(axes) {
  if (axes < 1 || axes > 3) throw std::invalid_argument("MLIST: it shapes one to three axes");
  if (!(dt_s > 0) || !(settings_.tap_spacing_s > 0) || !(settings_.max_duration_s >= dt_s) || settings_.max_taps < 2)
    throw std::invalid_argument(
        "MLIST: dt and the tap spacing must be positive, the duration a tick at least, two taps");
  if (!(settings_.prior_weight > 0) || settings_.cg_iterations < 1 || settings_.remembered_trials < 1 ||
      !(settings_.first_radius > 0) || !(settings_.min_radius > 0) || !(settings_.improvement >= 0) ||
      !(settings_.agreement >= 0) || !(settings_.standard_within > 0))
    throw std::invalid_argument(
        "MLIST: the prior weight, iterations, remembered trials, radii and the standard trial's bound must be "
        "positive, the improvement and agreement not negative");
  const std::size_t size = baseline_nu[0].size();
  const auto [first, last] = window_samples(size, dt_s, window);
  first_ = first;
  rows_ = last - first + 1;
  // Δ a whole number of ticks (the delayed copies are the recorded samples themselves), at most
  // D, grown until D fits in max_taps impulses.
  const auto duration_ticks = static_cast<std::size_t>(std::floor(settings_.max_duration_s / dt_s + 1e-9));
  spacing_ticks_ =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(settings_.tap_spacing_s / dt_s)), 1, duration_ticks);
  while (duration_ticks / spacing_ticks_ + 1 > settings_.max_taps) ++spacing_ticks_;
  taps_ = duration_ticks / spacing_ticks_ + 1;

  weights_ = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(rows_), dt_s);
  weights_[0] = weights_[static_cast<Eigen::Index>(rows_ - 1)] = 0.5 * dt_s;
  for (const auto& axis : baseline_nu) {
    if (axis.size() != size) throw std::invalid_argument("MLIST: the baseline's three axes differ in length");
  }
  baseline_nu_ = g_ = baseline_nu;
  (void)window_of(baseline_nu);  // refuses a non-finite baseline
  build_L();
  a_ref_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(taps_));
  a_ref_[0] = 1;
  e_ref_ = L_.col(0);
  M_ref_ = best_M_ = M_of(e_ref_);
  best_a_.assign(a_ref_.data(), a_ref_.data() + a_ref_.size());
  // ε: a thousandth of the baseline's mean ‖ν‖ over the window, so that the smoothed norm is
  // M's own wherever the residual is above the sensor's noise (and never 0: a silent baseline
  // would make the gradient 0/0).
  smoothing_ = std::max(1e-3 * M_ref_ / std::max(window.length_s, dt_s), 1e-12);
  radius_ = std::numeric_limits<double>::infinity();
  propose();
}

void MlistLearner::build_L() {
  L_.resize(static_cast<Eigen::Index>(3 * rows_), static_cast<Eigen::Index>(taps_));
  for (std::size_t k = 0; k < taps_; ++k) {
    for (std::size_t r = 0; r < rows_; ++r) {
      const std::size_t n = first_ + r;
      const std::size_t delay = k * spacing_ticks_;
      for (std::size_t c = 0; c < 3; ++c) {
        // Before the record starts the robot was at rest: no vibration.
        L_(static_cast<Eigen::Index>(3 * r + c), static_cast<Eigen::Index>(k)) = n >= delay ? g_[c][n - delay] : 0.0;
      }
    }
  }
  if (anchored_) {
    // ∂ν/∂t: what the standard trial measured beyond its shared part's response through g.
    const Eigen::Map<const Eigen::VectorXd> a(anchor_a_.data(), static_cast<Eigen::Index>(taps_));
    r_ = window_of(anchor_nu_) - L_ * a;
  }
}

namespace {
// y = C x: the FIR `a` (tap k at k × spacing samples) applied to x, causal, x = 0 before 0.
void convolve(const std::vector<double>& a, std::size_t spacing, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const auto n = x.size();
  y.setZero(n);
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] == 0) continue;
    const auto d = static_cast<Eigen::Index>(k * spacing);
    if (d >= n) break;
    y.tail(n - d) += a[k] * x.head(n - d);
  }
}
// x = Cᵀ y.
void correlate(const std::vector<double>& a, std::size_t spacing, const Eigen::VectorXd& y, Eigen::VectorXd& x) {
  const auto n = y.size();
  x.setZero(n);
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] == 0) continue;
    const auto d = static_cast<Eigen::Index>(k * spacing);
    if (d >= n) break;
    x.head(n - d) += a[k] * y.tail(n - d);
  }
}
}  // namespace

void MlistLearner::refit_response() {
  // g minimises Σ_k ‖C(a_k) g − ν_k‖² + λ ‖g − ν_0‖², per sensor axis: the unshaped response
  // that, shaped by each trial's FIR, gives what that trial measured, kept near the baseline's
  // where the trials say nothing (at frequencies their shapers cancel). Conjugate gradients on
  // the normal equations (C's are convolutions: no matrix is formed).
  const double lambda = settings_.prior_weight;
  for (std::size_t c = 0; c < 3; ++c) {
    const auto n = static_cast<Eigen::Index>(baseline_nu_[c].size());
    const Eigen::Map<const Eigen::VectorXd> nu0(baseline_nu_[c].data(), n);
    // A shared trial's FIR applied to g gives its ν. A trial with the offsets at t gives
    // ν_k = C(a_k) g + t r with r = ν_s − C(a_s) g (the standard trial's, at t = 1), so
    // ν_k − t ν_s = C(a_k − t a_s) g: the axes' offsets, whose share of g is unknown, cancel.
    std::vector<std::vector<double>> firs;
    Eigen::VectorXd b = lambda * nu0, tmp(n), y(n);
    for (std::size_t k = 0; k < observed_a_.size(); ++k) {
      const double t = observed_t_[k];
      const Eigen::Map<const Eigen::VectorXd> nuk(observed_nu_[k][c].data(), n);
      if (t == 0) {
        firs.push_back(observed_a_[k]);
        y = nuk;
      } else {
        if (!anchored_ || (t == 1 && observed_a_[k] == anchor_a_)) continue;
        std::vector<double> d = observed_a_[k];
        for (std::size_t j = 0; j < d.size(); ++j) d[j] -= t * anchor_a_[j];
        firs.push_back(std::move(d));
        y = nuk - t * Eigen::Map<const Eigen::VectorXd>(anchor_nu_[c].data(), n);
      }
      correlate(firs.back(), spacing_ticks_, y, tmp);
      b += tmp;
    }
    auto apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
      out = lambda * x;
      for (const auto& a : firs) {
        convolve(a, spacing_ticks_, x, y);
        correlate(a, spacing_ticks_, y, tmp);
        out += tmp;
      }
    };
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(g_[c].data(), n);
    Eigen::VectorXd r(n), p(n), Ap(n);
    apply(x, Ap);
    r = b - Ap;
    p = r;
    double rr = r.squaredNorm();
    const double stop = 1e-20 * b.squaredNorm();
    for (int it = 0; it < settings_.cg_iterations && rr > stop; ++it) {
      apply(p, Ap);
      const double alpha = rr / p.dot(Ap);
      x += alpha * p;
      r -= alpha * Ap;
      const double rr_next = r.squaredNorm();
      p = r + (rr_next / rr) * p;
      rr = rr_next;
    }
    g_[c].assign(x.data(), x.data() + n);
  }
  build_L();
}

shaper::ImpulseSequence MlistLearner::impulses(const std::vector<double>& a) const {
  shaper::ImpulseSequence out;
  // Tap 0 is always the first impulse, at 0, as every shaper's is (quell/impulse_rule.hpp),
  // even when it carries nothing: the FIR the model chose then starts with a delay, and it runs
  // as chosen (docs/learning.md "The shaper").
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (k == 0 || a[k] > 0) out.push_back({a[k], static_cast<double>(k * spacing_ticks_) * dt_});
  }
  return out;
}

double MlistLearner::M_of(const Eigen::VectorXd& e) const {
  double M = 0;
  for (Eigen::Index r = 0; r < static_cast<Eigen::Index>(rows_); ++r) M += weights_[r] * e.segment<3>(3 * r).norm();
  return M;
}

Eigen::VectorXd MlistLearner::window_of(const Signals& nu) const {
  // Every record as long as the baseline's: g is estimated over the whole record.
  const std::size_t size = baseline_nu_[0].size();
  for (const auto& axis : nu) {
    if (axis.size() != size || axis.size() < first_ + rows_) {
      throw std::invalid_argument("MLIST: a run's record has " + std::to_string(axis.size()) +
                                  " samples on an axis, the baseline's " + std::to_string(size));
    }
  }
  Eigen::VectorXd e(static_cast<Eigen::Index>(3 * rows_));
  for (std::size_t r = 0; r < rows_; ++r) {
    for (std::size_t c = 0; c < 3; ++c) e[static_cast<Eigen::Index>(3 * r + c)] = nu[c][first_ + r];
  }
  for (const auto& axis : nu) {
    for (double v : axis) {
      if (!std::isfinite(v)) throw std::invalid_argument("MLIST: a run's residual vibration is not finite");
    }
  }
  return e;
}

std::vector<double> MlistLearner::minimise(double radius, double& predicted, double& t) const {
  // x = (a) for one shared FIR, (a, τ) with the offsets: τ = t × offset_scale_, so that a step
  // in τ changes each axis's FIR by about as much as one of that length in a.
  const bool offsets = !offsets_.empty() && anchored_;
  const auto taps = static_cast<unsigned>(taps_);
  const unsigned n = taps + (offsets ? 1U : 0U);
  Eigen::MatrixXd L_ext;
  if (offsets) {
    L_ext.resize(L_.rows(), static_cast<Eigen::Index>(n));
    L_ext.leftCols(static_cast<Eigen::Index>(taps)) = L_;
    L_ext.col(static_cast<Eigen::Index>(taps)) = r_ / offset_scale_;
  }
  const Eigen::MatrixXd& L = offsets ? L_ext : L_;
  Eigen::VectorXd x_ref(static_cast<Eigen::Index>(n));
  x_ref.head(static_cast<Eigen::Index>(taps)) = a_ref_;
  if (offsets) x_ref[static_cast<Eigen::Index>(taps)] = ref_t_ * offset_scale_;
  const Eigen::VectorXd c = e_ref_ - L * x_ref;
  Objective o{&L, &c, &weights_, smoothing_, {}, {}};
  std::vector<double> lower(n, 0.0), upper(n, 1.0);
  if (offsets) upper[taps] = offset_scale_;
  const Offsets offset_data{&offsets_, offset_scale_};
  std::vector<double> x = solve(o, x_ref, radius, lower, upper, offsets ? &offset_data : nullptr);
  // SLSQP may stop a little outside the region (an evaluation limit, rounding): pulled back
  // towards the reference onto the region's boundary, x stays a convex combination of two
  // feasible points. Then, for one shared FIR, the impulses below the floor are dropped and the
  // rest renormalised (which can leave x outside the region by at most the floor's share); with
  // the offsets each axis's FIR is floored and renormalised when it is made (taps_of).
  Eigen::Map<Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(n));
  if (std::isfinite(radius)) {
    const double distance = (xv - x_ref).norm();
    if (distance > radius) xv = x_ref + (radius / distance) * (xv - x_ref);
  }
  if (!offsets) {
    double sum = drop_below_floor(x);
    if (!(sum > 0)) {
      x.assign(x_ref.data(), x_ref.data() + x_ref.size());
      sum = 1;
    }
    for (double& v : x) v /= sum;
    t = 0;
  } else {
    for (unsigned k = 0; k < n; ++k) x[k] = std::clamp(x[k], lower[k], upper[k]);
    // A share within rounding of none or all is that: one shared FIR exactly (the same bits on
    // every axis), or the standard's offsets.
    t = x[taps] / offset_scale_;
    if (t < 1e-9) t = 0;
    if (t > 1 - 1e-9) t = 1;
    x[taps] = t * offset_scale_;
  }
  predicted = M_of(c + L * xv);
  x.resize(taps);
  return x;
}

void MlistLearner::propose() {
  double predicted = 0;
  next_ = minimise(radius_, predicted, next_t_);
  predicted_M_ = predicted;
  step_ = trials_ == 0 ? MlistStep::kFit : MlistStep::kStep;
  // It ends early only on a model its latest trial bore out, one whose measured M came within
  // `agreement` of its prediction: a contradicted model's "no gain left" says little.
  converged_ =
      trials_ > 0 && agreed_ && (M_ref_ - predicted < settings_.improvement * M_ref_ || radius_ < settings_.min_radius);
}

void MlistLearner::start_from(const shaper::ImpulseSequence& fir) {
  start_from(std::vector<shaper::ImpulseSequence>(axes_, fir));
}

void MlistLearner::start_from(const std::vector<shaper::ImpulseSequence>& per_axis) {
  if (trials_ > 0) throw std::invalid_argument("MLIST: a warm start is its first trial; this learner has observed one");
  auto split = split_axes(per_axis, "the warm start");
  next_ = std::move(split.mean);
  offsets_ = std::move(split.offsets);
  offset_scale_ = split.scale;
  next_t_ = offsets_.empty() ? 0 : 1;
  standard_.reset();  // the standard trial follows the fit only
  const Eigen::Map<const Eigen::VectorXd> av(next_.data(), static_cast<Eigen::Index>(taps_));
  predicted_M_ = M_of(L_ * av);
  step_ = MlistStep::kStart;
}

std::vector<double> MlistLearner::on_grid(const shaper::ImpulseSequence& fir, const char* what) const {
  // The rule of a shaper, non-negative as MLIST's family is.
  if (const auto why = shaper::invalid_reason(fir, what, shaper::ImpulseRule{.non_negative = true}))
    throw std::invalid_argument("MLIST: " + *why);
  std::vector<double> a(taps_, 0.0);
  const double spacing = tap_spacing_s();
  for (const auto& imp : fir) {
    const double x = imp.time_s / spacing;
    if (x >= static_cast<double>(taps_ - 1)) {  // at or past the last tap (and no cast of a huge x)
      a[taps_ - 1] += imp.amplitude;
      continue;
    }
    const auto k = static_cast<std::size_t>(std::floor(x));
    const double f = x - static_cast<double>(k);
    a[k] += (1 - f) * imp.amplitude;
    a[k + 1] += f * imp.amplitude;
  }
  const double kept = drop_below_floor(a);
  if (!(kept > 0))
    throw std::invalid_argument(std::string("MLIST: ") + what + "'s impulses are all below the tap floor");
  for (double& v : a) v /= kept;
  return a;
}

MlistLearner::Split MlistLearner::split_axes(const std::vector<shaper::ImpulseSequence>& per_axis,
                                             const char* what) const {
  if (per_axis.size() != axes_)
    throw std::invalid_argument(std::string("MLIST: ") + what + " for " + std::to_string(per_axis.size()) +
                                " axes, the learner shapes " + std::to_string(axes_));
  std::vector<std::vector<double>> firs(axes_);
  std::vector<double> mean(taps_, 0.0);
  std::size_t given = 0;
  for (std::size_t i = 0; i < axes_; ++i) {
    if (per_axis[i].empty()) continue;
    firs[i] = on_grid(per_axis[i], what);
    ++given;
  }
  if (given == 0) throw std::invalid_argument(std::string("MLIST: ") + what + " gives no axis a shaper");
  for (const auto& f : firs) {
    for (std::size_t k = 0; k < f.size(); ++k) mean[k] += f[k] / static_cast<double>(given);
  }
  for (auto& f : firs) {
    if (f.empty()) f = mean;  // an axis given nothing takes the others' mean
  }
  Split out;
  bool shared = true;
  for (const auto& f : firs) shared = shared && f == firs.front();
  if (shared) {  // one FIR on every axis
    out.mean = firs.front();
    return out;
  }
  // The mean over every axis is the shared part; each axis keeps its offset from it.
  std::fill(mean.begin(), mean.end(), 0.0);
  for (const auto& f : firs) {
    for (std::size_t k = 0; k < taps_; ++k) mean[k] += f[k] / static_cast<double>(axes_);
  }
  double squares = 0;
  for (const auto& f : firs) {
    std::vector<double> o(taps_);
    for (std::size_t k = 0; k < taps_; ++k) {
      o[k] = f[k] - mean[k];
      squares += o[k] * o[k];
    }
    out.offsets.push_back(std::move(o));
  }
  out.mean = std::move(mean);
  out.scale = std::sqrt(squares / static_cast<double>(axes_));
  return out;
}

void MlistLearner::add_standard(const std::vector<shaper::ImpulseSequence>& per_axis) {
  if (trials_ > 0) throw std::invalid_argument("MLIST: a standard trial is set before the first trial");
  if (step_ == MlistStep::kStart) return;  // the standard trial follows the fit only
  Split split = split_axes(per_axis, "the standard shaper");
  if (split.mean.front() == 1.0) return;  // every axis unshaped: nothing to try
  standard_ = std::move(split);
}

std::vector<double> MlistLearner::taps_of(const std::vector<double>& a, double t, std::size_t axis) const {
  if (axis >= axes_) throw std::out_of_range("MLIST: no axis " + std::to_string(axis));
  if (offsets_.empty()) return a;
  std::vector<double> fir = a;
  if (t == 0) {  // one shared FIR: floored as one, the same bits on every axis
    const double sum = drop_below_floor(fir);
    for (double& v : fir) v /= sum;
    return fir;
  }
  for (std::size_t k = 0; k < fir.size(); ++k) fir[k] += t * offsets_[axis][k];
  const double sum = drop_below_floor(fir);
  for (double& v : fir) v /= sum;
  return fir;
}

bool MlistLearner::propose_standard(double first_M) {
  Split standard = std::move(*standard_);
  standard_.reset();
  const Eigen::Map<const Eigen::VectorXd> a(standard.mean.data(), static_cast<Eigen::Index>(taps_));
  // The shared model's guess for the axes' mean FIR (each axis's own share of g is unknown so
  // far): a standard shaper guessed beyond the safety bound of a trial against the first is not run.
  const double guess = M_of(L_ * a);
  if (!(guess <= settings_.standard_within * first_M)) return false;
  next_ = std::move(standard.mean);
  offsets_ = std::move(standard.offsets);
  offset_scale_ = standard.scale;
  next_t_ = offsets_.empty() ? 0 : 1;
  predicted_M_ = guess;
  step_ = MlistStep::kStandard;
  converged_ = false;
  return true;
}

double MlistLearner::observe(const Signals& nu) {
  const Eigen::VectorXd e = window_of(nu);
  const double M = M_of(e);
  const Eigen::Map<const Eigen::VectorXd> a(next_.data(), static_cast<Eigen::Index>(taps_));
  const double dt = (next_t_ - ref_t_) * offset_scale_;
  const double step_length = std::sqrt((a - a_ref_).squaredNorm() + dt * dt);
  if (!offsets_.empty() && !anchored_) {  // the standard trial (or a warm start per axis): t = 1
    anchor_a_ = next_;
    anchor_nu_ = nu;
    anchored_ = true;
  }
  observed_a_.push_back(next_);
  observed_nu_.push_back(nu);
  observed_t_.push_back(next_t_);
  if (observed_a_.size() > settings_.remembered_trials) {
    observed_a_.erase(observed_a_.begin());
    observed_nu_.erase(observed_nu_.begin());
    observed_t_.erase(observed_t_.begin());
  }
  // A standard trial's prediction is a guess no step relies on: it neither bears the model out nor contradicts it.
  if (step_ != MlistStep::kStandard) agreed_ = std::abs(M - predicted_M_) <= settings_.agreement * predicted_M_;
  const double predicted_gain = M_ref_ - predicted_M_;
  const double ratio = predicted_gain > 0 ? (M_ref_ - M) / predicted_gain : -1;
  const bool first = trials_ == 0;
  // A standard trial is no step: it changes no region.
  const bool step = !first && step_ != MlistStep::kStandard;
  ++trials_;
  if (M < M_ref_) {
    a_ref_ = a;
    e_ref_ = e;
    M_ref_ = M;
    best_a_ = next_;
    best_M_ = M;
    ref_t_ = best_t_ = next_t_;
    // The classic trust-region rule, on how well the model predicted the gain: a good
    // prediction sets the region to twice the step at least (it grows when the step went
    // beyond half of it), a poor one to half the step.
    if (step && predicted_gain > 0)
      radius_ = ratio > 0.75 ? std::max(radius_, 2 * step_length) : ratio < 0.25 ? 0.5 * step_length : radius_;
  } else if (step) {
    // The step made M worse: the region shrinks to where a parabola through M_ref, the model's
    // change over the step (its slope) and the measured M has its minimum, between a tenth and
    // half of the step; a strongly curved M needs far shorter steps than halving finds in time.
    double shrink = 0.5;
    const double slope = predicted_M_ - M_ref_;
    const double curvature = M - M_ref_ - slope;
    if (slope < 0 && curvature > 0) shrink = std::clamp(-slope / (2 * curvature), 0.1, 0.5);
    radius_ = shrink * step_length;
  }
  refit_response();
  if (first) {
    Eigen::VectorXd unshaped = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(taps_));
    unshaped[0] = 1;
    // In the metric of the steps: a per-axis warm start is at τ = offset_scale_.
    const double tau = next_t_ * offset_scale_;
    radius_ = settings_.first_radius * std::sqrt((a - unshaped).squaredNorm() + tau * tau);
    if (standard_ && step_ == MlistStep::kFit && propose_standard(M)) return M;
  }
  propose();
  return M;
}

}  // namespace quell::learner
