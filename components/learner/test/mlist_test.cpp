// MLIST's learner on synthetic machines whose answers are known: a rest-to-rest move shaped by
// the learner's FIR drives damped modes (linear, coupled across sensor axes, or softening),
// integrated here with RK4; the learner sees only the resulting tip acceleration.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "quell/learner/mlist.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::learner {
namespace mlist_test {

constexpr double kDt = 1e-3;
constexpr double kMove = 0.8;    // s: the unshaped move ends here (t_i)
constexpr double kRecord = 3.0;  // s
const ResidualWindow kWindow{kMove, 1.5};
// The share of the move's own acceleration the sensor sees (on axis 0): the delayed move's tail
// inside the window is the price of a shaper's delay, here as small against the modes as on
// the robot, whose tip barely accelerates at the end of a move.
constexpr double kRigidGain = 0.02;

// One mode: ẍ + 2ζω ẋ + ω² (1 − softening x²) x = −gain r̈_input(t), seen by the sensor on `axis`
// as ẍ + r̈ (the move itself is on axis 0). `input` picks which of the two joint moves drives it.
struct Mode {
  double f_hz, zeta, gain;
  int axis;
  int input = 0;
  double softening = 0;  // [1/unit²]: the spring softens with the deflection
};

// The two joints' unshaped accelerations: joint 0 a cycloid over the whole move, joint 1 a
// shorter one ending with it (so the two excite at different instants of the move).
double joint_accel(int joint, double t) {
  const double T = joint == 0 ? kMove : 0.5 * kMove, start = kMove - T;
  if (t < start || t > kMove) return 0;
  return 2 * std::numbers::pi / (T * T) * std::sin(2 * std::numbers::pi * (t - start) / T);
}

// The sensor's signal when joint j's command is shaped by impulses `firs[j]`.
Signals run(const std::vector<Mode>& modes, const std::array<shaper::ImpulseSequence, 2>& firs, double noise = 0,
            unsigned seed = 1) {
  const auto n = static_cast<std::size_t>(kRecord / kDt) + 1;
  Signals nu;
  for (auto& axis : nu) axis.assign(n, 0.0);
  auto shaped = [&](int joint, double t) {
    double sum = 0;
    for (const auto& imp : firs[static_cast<std::size_t>(joint)])
      sum += imp.amplitude * joint_accel(joint, t - imp.time_s);
    return sum;
  };
  for (std::size_t k = 0; k < n; ++k) nu[0][k] = kRigidGain * shaped(0, static_cast<double>(k) * kDt);
  for (const auto& m : modes) {
    const double w = 2 * std::numbers::pi * m.f_hz;
    auto accel = [&](double t, double x, double v) {
      return -2 * m.zeta * w * v - w * w * (1 - m.softening * x * x) * x - m.gain * shaped(m.input, t);
    };
    double x = 0, v = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * kDt;
      nu[static_cast<std::size_t>(m.axis)][k] += accel(t, x, v);
      // RK4 over one tick.
      const double h = kDt;
      const double k1x = v, k1v = accel(t, x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = accel(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = accel(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = accel(t + h, x + h * k3x, v + h * k3v);
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  if (noise > 0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0, noise);
    for (auto& axis : nu) {
      for (double& s : axis) s += gauss(rng);
    }
  }
  return nu;
}

// The same, every joint's command shaped by `fir`.
Signals run(const std::vector<Mode>& modes, const shaper::ImpulseSequence& fir, double noise = 0, unsigned seed = 1) {
  return run(modes, std::array<shaper::ImpulseSequence, 2>{fir, fir}, noise, seed);
}

shaper::ImpulseSequence fir_of(const MlistLearner& learner, const std::vector<double>& a) {
  return learner.impulses(a);
}

double M_of(const MlistLearner& learner, const Signals& nu) { return learner.M_of(learner.window_of(nu)); }

// A shaper of `kind` designed at `f_hz`, ζ, on every joint.
double M_fixed(const MlistLearner& learner, const std::vector<Mode>& modes, shaper::ShaperKind kind, double f_hz,
               double zeta) {
  return M_of(learner, run(modes, shaper::design(kind, f_hz, zeta)));
}

struct Learned {
  std::vector<double> M;  // per trial
  double first_predicted = 0;
};

Learned learn(MlistLearner& learner, const std::vector<Mode>& modes, int trials, double noise = 0) {
  Learned out;
  out.first_predicted = learner.predicted_M();
  for (int k = 0; k < trials && !(k > 0 && learner.converged()); ++k) {
    out.M.push_back(learner.observe(run(modes, fir_of(learner, learner.next()), noise, 100 + k)));
  }
  return out;
}

// ‖a − b‖: the length of a step in the amplitudes.
double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(sum);
}

MlistSettings settings(double duration_s) {
  MlistSettings s;
  s.max_duration_s = duration_s;
  return s;
}

TEST(Mlist, TheFirIsNonNegativeSumsToOneAndEndsWithinItsDuration) {
  const std::vector<Mode> modes{{4.0, 0.05, 1.0, 1}};
  const Signals baseline = run(modes, {{1.0, 0.0}});
  MlistLearner learner(baseline, kDt, kWindow, settings(0.3));
  const auto& a = learner.next();
  ASSERT_EQ(a.size(), learner.tap_count());
  double sum = 0;
  for (double v : a) {
    EXPECT_GE(v, 0);
    sum += v;
  }
  EXPECT_NEAR(sum, 1, 1e-12);
  EXPECT_LE(static_cast<double>(a.size() - 1) * learner.tap_spacing_s(), 0.3 + 1e-12);
  EXPECT_EQ(learner.step(), MlistStep::kFit);
}

// The delayed-copy prediction is exact for a linear machine: the fit's predicted M is what the
// shaped trial measures, and two close modes (5.0 and 5.5 Hz, one with little damping) that a
// shaper designed at one frequency leaves ringing are cancelled together.
TEST(Mlist, TwoCloseModesAreCancelledTogetherAsPredicted) {
  const std::vector<Mode> modes{{5.0, 0.02, 1.0, 1}, {5.5, 0.05, 0.8, 1}, {5.5, 0.05, 0.5, 2}};
  const Signals baseline = run(modes, {{1.0, 0.0}});
  const double duration = shaper::design(shaper::ShaperKind::kEi3Hump, 5.0, 0.02).back().time_s;
  MlistLearner learner(baseline, kDt, kWindow, settings(duration));
  const double M_none = learner.best_M();
  const double predicted = learner.predicted_M();
  const double M1 = learner.observe(run(modes, fir_of(learner, learner.next())));
  EXPECT_NEAR(M1, predicted, 1e-9 * M_none) << "the prediction of a linear machine is exact";
  const double M_zvd = M_fixed(learner, modes, shaper::ShaperKind::kZvd, 5.25, 0.03);
  const double M_ei3 = M_fixed(learner, modes, shaper::ShaperKind::kEi3Hump, 5.0, 0.02);
  // The product's targets (docs/learning.md "MLIST"), met by the fit alone on a linear machine.
  EXPECT_LT(M1, 0.7 * std::min(M_zvd, M_ei3)) << "M_none " << M_none << ", ZVD " << M_zvd << ", 3-hump EI " << M_ei3;
  EXPECT_LT(M1, 0.15 * M_none);
}

// A mode that only another joint's motion excites (joint 1 drives the 7 Hz mode seen on the
// sensor's z axis, and joint 0 excites it too, through coupling): one FIR on every command
// cancels both modes on both sensor axes.
TEST(Mlist, AModeExcitedThroughAnotherAxisIsCancelledByTheSharedShaper) {
  const std::vector<Mode> modes{{3.5, 0.04, 1.0, 1, 0}, {7.0, 0.03, 1.5, 2, 1}, {7.0, 0.03, -0.6, 2, 0}};
  const Signals baseline = run(modes, {{1.0, 0.0}});
  const double duration = shaper::design(shaper::ShaperKind::kEi3Hump, 3.5, 0.04).back().time_s;
  MlistLearner learner(baseline, kDt, kWindow, settings(duration));
  const double M_none = learner.best_M();
  const Signals shaped = run(modes, fir_of(learner, learner.next()));
  const double M1 = learner.observe(shaped);
  EXPECT_LT(M1, 0.03 * M_none);
  // Each sensor axis's vibration is cut, not one traded for the other.
  for (std::size_t axis : {1U, 2U}) {
    double before = 0, after = 0;
    for (auto k = static_cast<std::size_t>(kMove / kDt); k < baseline[axis].size() - 500; ++k) {
      before += std::abs(baseline[axis][k]);
      after += std::abs(shaped[axis][k]);
    }
    EXPECT_LT(after, 0.05 * before) << "sensor axis " << axis;
  }
  // Shaping only at the joint-0 mode's frequency (as a per-axis design would) leaves the 7 Hz one.
  EXPECT_LT(M1, 0.3 * M_fixed(learner, modes, shaper::ShaperKind::kZvd, 3.5, 0.04));
}

// A softening mode rings lower at the smaller amplitude a shaped run leaves, so the baseline's
// prediction is optimistic; the learner's later trials lower M below the first trial's, safely.
TEST(Mlist, ASofteningModeIsLearnedBeyondItsFirstTrialWithoutEverGettingWorse) {
  // The spring loses ~12 % of its stiffness at the baseline's deflection.
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1, 0, 1.0e3}, {9.0, 0.04, 0.3, 2, 1, 0}};
  const Signals baseline = run(modes, {{1.0, 0.0}}, 1e-4);
  const double duration = shaper::design(shaper::ShaperKind::kEi3Hump, 5.0, 0.03).back().time_s;
  MlistLearner learner(baseline, kDt, kWindow, settings(duration));
  const double M_none = learner.best_M();
  const Learned l = learn(learner, modes, 9, 1e-4);
  ASSERT_GE(l.M.size(), 2U);
  const double first = l.M.front();
  EXPECT_GT(first, 1.2 * l.first_predicted) << "the softening spring makes the fit optimistic";
  EXPECT_LT(learner.best_M(), 0.8 * first) << "learning goes beyond the fit";
  for (double M : l.M) EXPECT_LE(M, 1.5 * first);
  EXPECT_LT(learner.best_M(), 0.15 * M_none);
  const double M_ei3 = M_fixed(learner, modes, shaper::ShaperKind::kEi3Hump, 5.0, 0.03);
  EXPECT_LT(learner.best_M(), 0.7 * M_ei3);
}

TEST(Mlist, TheSameObservationsGiveTheSameShapersBitForBit) {
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1, 0, 1.0e3}};
  const Signals baseline = run(modes, {{1.0, 0.0}}, 1e-4);
  MlistLearner a(baseline, kDt, kWindow, settings(0.4)), b(baseline, kDt, kWindow, settings(0.4));
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(a.next(), b.next());
    const Signals nu = run(modes, fir_of(a, a.next()), 1e-4, 7 + k);
    EXPECT_EQ(a.observe(nu), b.observe(nu));
  }
  EXPECT_EQ(a.next(), b.next());
  EXPECT_EQ(a.trust_radius(), b.trust_radius());
}

TEST(Mlist, BadInputIsRefusedByNameAndChangesNothing) {
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1}};
  const Signals baseline = run(modes, {{1.0, 0.0}});
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message([&] { MlistLearner(baseline, kDt, kWindow, settings(0)); }),
            "MLIST: dt and the tap spacing must be positive, the duration a tick at least, two taps");
  EXPECT_NE(message([&] {
              MlistLearner(baseline, kDt, {kMove, 10.0}, settings(0.3));
            }).find("is not inside"),
            std::string::npos);
  Signals uneven = baseline;
  uneven[2].pop_back();
  EXPECT_EQ(message([&] { MlistLearner(uneven, kDt, kWindow, settings(0.3)); }),
            "MLIST: the baseline's three axes differ in length");
  MlistSettings no_prior = settings(0.3);
  no_prior.prior_weight = 0;
  EXPECT_EQ(message([&] { MlistLearner(baseline, kDt, kWindow, no_prior); }),
            "MLIST: the prior weight, iterations, remembered trials, radii and the standard trial's bound must be "
            "positive, the improvement and agreement not negative");
  MlistSettings contrary = settings(0.3);
  contrary.agreement = -0.1;
  EXPECT_THROW(MlistLearner(baseline, kDt, kWindow, contrary), std::invalid_argument);
  MlistSettings no_memory = settings(0.3);
  no_memory.remembered_trials = 0;
  EXPECT_EQ(message([&] { MlistLearner(baseline, kDt, kWindow, no_memory); }),
            "MLIST: the prior weight, iterations, remembered trials, radii and the standard trial's bound must be "
            "positive, the improvement and agreement not negative");

  MlistLearner learner(baseline, kDt, kWindow, settings(0.3));
  const auto before = learner.next();
  Signals short_run = baseline;  // past the window, but shorter than the baseline's record
  for (auto& axis : short_run) axis.resize(axis.size() - 10);
  EXPECT_NE(message([&] { learner.observe(short_run); }).find("the baseline's 3001"), std::string::npos);
  Signals one_short = baseline;
  one_short[1].pop_back();
  EXPECT_NE(message([&] { learner.observe(one_short); }).find("samples on an axis"), std::string::npos);
  Signals not_finite = baseline;
  not_finite[0][100] = std::nan("");
  EXPECT_EQ(message([&] { learner.observe(not_finite); }), "MLIST: a run's residual vibration is not finite");
  EXPECT_EQ(learner.trials(), 0U) << "a refused run is not counted";
  EXPECT_EQ(learner.next(), before);
  EXPECT_EQ(parse_mlist_step(mlist_step_name(MlistStep::kStep)), MlistStep::kStep);
  EXPECT_THROW(parse_mlist_step("secant"), std::invalid_argument);
}

// A long budget: g is estimated from the latest trials only, and every proposal stays a valid FIR.
TEST(Mlist, ALongBudgetKeepsLearningFromTheLatestTrials) {
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1, 0, 1.0e3}};
  const Signals baseline = run(modes, {{1.0, 0.0}}, 1e-4);
  MlistSettings s = settings(0.2);
  s.remembered_trials = 3;
  MlistLearner learner(baseline, kDt, kWindow, s);
  double first = 0;
  for (int k = 0; k < 6; ++k) {
    const double M = learner.observe(run(modes, fir_of(learner, learner.next()), 1e-4, 30 + k));
    if (k == 0) first = M;
    double sum = 0;
    for (double a : learner.next()) {
      ASSERT_GE(a, 0);
      sum += a;
    }
    EXPECT_NEAR(sum, 1, 1e-12);
  }
  EXPECT_EQ(learner.trials(), 6U);
  EXPECT_LE(learner.best_M(), first);
}

// A baseline with no vibration at all: nothing to learn, and nothing undefined on the way.
TEST(Mlist, ASilentBaselineLeavesTheCommandUnshaped) {
  Signals silent;
  for (auto& axis : silent) axis.assign(static_cast<std::size_t>(kRecord / kDt) + 1, 0.0);
  MlistLearner learner(silent, kDt, kWindow, settings(0.3));
  std::vector<double> unshaped(learner.tap_count(), 0.0);
  unshaped[0] = 1;
  EXPECT_EQ(learner.predicted_M(), 0);
  EXPECT_EQ(learner.next(), unshaped);
  learner.observe(silent);
  EXPECT_TRUE(learner.converged());
  EXPECT_EQ(learner.best_M(), 0);
  EXPECT_EQ(learner.best(), unshaped);
  EXPECT_EQ(learner.next(), unshaped);
}

// A FIR whose first taps carry nothing (a delay ahead of it, as the model sometimes chooses)
// still starts with tap 0 at 0, empty: the rule's first impulse, and the FIR as chosen.
TEST(Mlist, AFirWhoseFirstTapsAreEmptyStartsWithAnEmptyImpulseAtZero) {
  const Signals baseline = run({{4.0, 0.05, 1.0, 1}}, {{1.0, 0.0}});
  const MlistLearner learner(baseline, kDt, kWindow, settings(0.3));
  std::vector<double> a(learner.tap_count(), 0.0);
  a[3] = 0.25, a[7] = 0.75;
  const auto fir = learner.impulses(a);
  ASSERT_EQ(fir.size(), 3u);
  EXPECT_EQ(fir[0].amplitude, 0.0);
  EXPECT_EQ(fir[0].time_s, 0.0);
  EXPECT_DOUBLE_EQ(fir[1].time_s, 3 * learner.tap_spacing_s());
  EXPECT_EQ(shaper::invalid_reason(fir, "mlist", {.non_negative = true}), std::nullopt);
  // Dropping the empty tap is what the rule refuses.
  EXPECT_EQ(shaper::invalid_reason({fir[1], fir[2]}, "mlist", {.non_negative = true}).value_or(""),
            "mlist.time_s[0] = 0.015: the first impulse is at 0");
}

// Every shaper the learner proposes keeps the rule of a shaper the chain runs
// (quell/impulse_rule.hpp: the Trial topic's own check of an MLIST FIR: at most 64
// impulses, non-negative, summing to 1, the first at 0, times rising within 10 s), on seeded
// random machines: one to three modes of 1.5-12 Hz, lightly to well damped, softening or not,
// with noise.
TEST(Mlist, EveryProposalOnRandomMachinesKeepsTheRuleOfAShaper) {
  std::mt19937_64 rng(20261224);
  auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const shaper::ImpulseRule rule{.non_negative = true};
  int proposals = 0;
  for (int machine = 0; machine < 40; ++machine) {
    std::vector<Mode> modes;
    const int count = 1 + static_cast<int>(rng() % 3);
    const double duration = uniform(0.1, 0.4);
    for (int m = 0; m < count; ++m) {
      Mode mode{uniform(1.5, 12), uniform(0.003, 0.1), uniform(0.2, 2), static_cast<int>(rng() % 3),
                static_cast<int>(rng() % 2)};
      // Softening by up to 20 % at a bound on the deflection these moves give a linear mode of
      // this frequency and gain (120 gain/ω²): never a spring that gives way.
      const double w2 = std::pow(2 * std::numbers::pi * mode.f_hz, 2), deflection = 120 * mode.gain / w2;
      if (rng() % 3 == 0) mode.softening = uniform(0, 0.2) / (deflection * deflection);
      modes.push_back(mode);
    }
    const Signals baseline = run(modes, {{1.0, 0.0}}, 1e-3, 7);
    MlistLearner learner(baseline, kDt, kWindow, settings(duration));
    const std::string name = "machine " + std::to_string(machine);
    for (int k = 0; k < 5; ++k) {
      const auto fir = learner.impulses(learner.next());
      EXPECT_EQ(shaper::invalid_reason(fir, "mlist", rule), std::nullopt) << name << ", trial " << k + 1;
      ++proposals;
      if (k > 0 && learner.converged()) break;
      learner.observe(run(modes, fir, 1e-3, 100 + static_cast<unsigned>(k)));
    }
    EXPECT_EQ(shaper::invalid_reason(learner.impulses(learner.best()), "mlist", rule), std::nullopt) << name;
  }
  EXPECT_GE(proposals, 80);
}

// The learner ends before its budget only after a trial whose measured M came within 25 % of
// its prediction. Trials measured far worse than predicted (the baseline's record given back
// for each) collapse the trust region below its minimum, which alone once ended the learning;
// it goes on until a trial bears the model out.
TEST(Mlist, ItEndsEarlyOnlyAfterATrialThatBoreItsModelOut) {
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1, 0, 1.0e3}, {9.0, 0.04, 0.3, 2, 1, 0}};
  const Signals baseline = run(modes, {{1.0, 0.0}}, 1e-4);
  const double duration = shaper::design(shaper::ShaperKind::kEi3Hump, 5.0, 0.03).back().time_s;
  MlistLearner learner(baseline, kDt, kWindow, settings(duration));
  learner.observe(run(modes, learner.impulses(learner.next()), 1e-4, 100));
  const MlistSettings defaults;
  int contradicted = 0;
  while (learner.trust_radius() >= defaults.min_radius) {
    ASSERT_LT(contradicted, 20) << "the region must collapse";
    ASSERT_FALSE(learner.converged());
    learner.observe(baseline);
    ++contradicted;
  }
  EXPECT_GE(contradicted, 2);
  EXPECT_FALSE(learner.converged()) << "the region collapsed after a trial the model did not predict";
  // A trial close to the best, which the model predicts: now the learning may end.
  const double predicted = learner.predicted_M();
  const double M = learner.observe(run(modes, learner.impulses(learner.next()), 1e-4, 100));
  ASSERT_LE(std::abs(M - predicted), defaults.agreement * predicted);
  EXPECT_TRUE(learner.converged());
}

// A step that makes M much worse than the model said shrinks the region to where the parabola
// through the reference, the model's slope and the measured M has its minimum: a tenth of the
// step when the measured rise dwarfs the predicted fall, half of it (the classic rule) at most.
TEST(Mlist, AStepFarWorseThanPredictedShrinksTheRegionMoreThanHalf) {
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1, 0, 1.0e3}, {9.0, 0.04, 0.3, 2, 1, 0}};
  const Signals baseline = run(modes, {{1.0, 0.0}}, 1e-4);
  const double duration = shaper::design(shaper::ShaperKind::kEi3Hump, 5.0, 0.03).back().time_s;
  MlistLearner learner(baseline, kDt, kWindow, settings(duration));
  learner.observe(run(modes, learner.impulses(learner.next()), 1e-4, 100));
  ASSERT_EQ(learner.step(), MlistStep::kStep);
  const std::vector<double> best = learner.best(), step = learner.next();
  const double length = distance(step, best);
  ASSERT_GT(length, 0);
  const double M_best = learner.best_M(), predicted = learner.predicted_M();
  ASSERT_LT(predicted, M_best);
  // The step's trial measured as the baseline (far worse than the model said): the parabola's
  // minimum lies below a tenth of the step, so the region is a tenth of it.
  learner.observe(baseline);
  EXPECT_NEAR(learner.trust_radius(), 0.1 * length, 1e-9 * length);
  EXPECT_EQ(learner.best(), best) << "a worse trial never becomes the reference";
}

// The parabola's minimum inside the clamp: a step measured worse than the best by 2/3 of the
// fall the model predicted has its minimum at 0.3 of the step (−s / (2 (δ − s)) with s the
// predicted change and δ the measured rise), and the region becomes 0.3 of the step.
TEST(Mlist, AStepALittleWorseShrinksTheRegionToTheParabolasMinimum) {
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1, 0, 1.0e3}, {9.0, 0.04, 0.3, 2, 1, 0}};
  const Signals baseline = run(modes, {{1.0, 0.0}}, 1e-4);
  const double duration = shaper::design(shaper::ShaperKind::kEi3Hump, 5.0, 0.03).back().time_s;
  MlistLearner learner(baseline, kDt, kWindow, settings(duration));
  const Signals first = run(modes, learner.impulses(learner.next()), 1e-4, 100);
  const double M1 = learner.observe(first);
  ASSERT_EQ(learner.best_M(), M1);
  const std::vector<double> best = learner.best(), step = learner.next();
  const double length = distance(step, best);
  const double slope = learner.predicted_M() - M1;
  ASSERT_LT(slope, 0);
  // M is homogeneous: the first trial's record scaled gives any M wanted.
  const double rise = -2.0 / 3.0 * slope;
  Signals worse = first;
  for (auto& axis : worse) {
    for (double& v : axis) v *= (M1 + rise) / M1;
  }
  const double M = learner.observe(worse);
  ASSERT_NEAR(M, M1 + rise, 1e-12 * M1);
  EXPECT_NEAR(learner.trust_radius(), 0.3 * length, 1e-9 * length);
}

// A warm start: the first trial is the given FIR on the learner's grid. Impulses on the grid
// stay as they are, one between two taps is split between them (keeping its amplitude and its
// mean time), one past the last tap lands on it; the model's prediction is of that FIR; bad
// starts are refused and change nothing.
TEST(Mlist, AWarmStartRunsTheGivenFirOnTheGrid) {
  const std::vector<Mode> modes{{5.0, 0.03, 1.0, 1}};
  const Signals baseline = run(modes, {{1.0, 0.0}});
  MlistLearner learner(baseline, kDt, kWindow, settings(0.1));
  const double d = learner.tap_spacing_s();
  ASSERT_EQ(d, 0.005);
  const std::vector<double> fit = learner.next();
  EXPECT_THROW(learner.start_from({{0.6, 0.0}, {-0.1, 0.01}, {0.5, 0.02}}), std::invalid_argument);
  EXPECT_THROW(learner.start_from({{0.6, 0.0}, {0.3, 0.01}}), std::invalid_argument);
  EXPECT_THROW(learner.start_from(shaper::ImpulseSequence{}), std::invalid_argument);
  EXPECT_EQ(learner.next(), fit) << "a refused start changes nothing";
  EXPECT_EQ(learner.step(), MlistStep::kFit);
  learner.start_from({{0.5, 0.0}, {0.2, 0.0125}, {0.3, 0.5}});
  EXPECT_EQ(learner.step(), MlistStep::kStart);
  const auto& a = learner.next();
  ASSERT_EQ(a.size(), learner.tap_count());
  EXPECT_DOUBLE_EQ(a[0], 0.5);
  EXPECT_DOUBLE_EQ(a[2], 0.1);  // 12.5 ms: half at 10 ms, half at 15 ms
  EXPECT_DOUBLE_EQ(a[3], 0.1);
  EXPECT_DOUBLE_EQ(a.back(), 0.3) << "past the budget: on the last tap";
  double sum = 0, mean = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    sum += a[k];
    mean += a[k] * static_cast<double>(k) * d;
  }
  EXPECT_NEAR(sum, 1, 1e-15);
  EXPECT_NEAR(mean, 0.2 * 0.0125 + 0.3 * 0.1, 1e-15);
  const double predicted = learner.predicted_M();
  const double M = learner.observe(run(modes, learner.impulses(a)));
  EXPECT_NEAR(M, predicted, 1e-9 * M) << "the prediction is the start's, exact on a linear machine";
  EXPECT_THROW(learner.start_from({{1.0, 0.0}}), std::invalid_argument) << "only before the first trial";
  EXPECT_EQ(learner.step(), MlistStep::kStep);
}

// Two joints each driving its own mode: the standard trial (ZV per joint at its own mode) runs
// after the fit, each joint its own FIR. From then on every FIR is a + t o_i, and on this linear
// machine the model of a step (g's copies for a, what the standard measured beyond its shared
// part for t) predicts what it measures, per-axis FIRs and all.
struct StandardRun {
  double M_fit = 0, M_standard = 0, best_M = 0;
  bool between = false;  // a step's t strictly between 0 and 1
  double first_t = -1;   // the first step's
  int steps = 0;
};

// The fit, the standard trial (ZV per joint, each designed 10 % off its mode: a standard that
// leaves something to learn) and up to `steps` steps on two joints each driving its own mode;
// `noise` on every record. On the noiseless machine each step's prediction is checked against
// its measurement, and every FIR against a + t o_i.
StandardRun run_standard(double noise, int max_steps) {
  const std::vector<Mode> modes{{2.0, 0.02, 1.0, 1, 0}, {5.0, 0.08, 1.0, 2, 1}};
  const Signals baseline = run(modes, {{1.0, 0.0}}, noise, 1);
  MlistSettings wide = settings(0.3);
  wide.standard_within = 1e9;  // run it whatever the model guesses
  wide.improvement = 0;        // and step on however little the model predicts
  wide.min_radius = 1e-12;
  MlistLearner learner(baseline, kDt, kWindow, wide, 2);
  const std::vector<shaper::ImpulseSequence> zv{shaper::design(shaper::ShaperKind::kZv, 2.2, 0.02),
                                                shaper::design(shaper::ShaperKind::kZv, 4.5, 0.08)};
  EXPECT_THROW(learner.add_standard({zv[0]}), std::invalid_argument) << "one shaper per shaped axis";
  learner.add_standard(zv);
  StandardRun out;
  EXPECT_EQ(learner.step(), MlistStep::kFit);
  EXPECT_EQ(learner.next_taps(0), learner.next_taps(1)) << "the fit is one FIR on both";
  out.M_fit = learner.observe(run(modes, learner.impulses(learner.next()), noise, 2));
  EXPECT_EQ(learner.step(), MlistStep::kStandard);
  EXPECT_EQ(learner.next_offset_share(), 1.0);
  const auto s0 = learner.next_taps(0), s1 = learner.next_taps(1);
  EXPECT_NE(s0, s1);
  EXPECT_NEAR(learner.impulses(s0).back().time_s, 0.5 / 2.2, 0.0051) << "ZV at 2.2 Hz, within a tap";
  EXPECT_NEAR(learner.impulses(s1).back().time_s, 0.5 / 4.5, 0.0051) << "ZV at 4.5 Hz, within a tap";
  out.M_standard = learner.observe(run(modes, {learner.impulses(s0), learner.impulses(s1)}, noise, 3));
  EXPECT_THROW((void)learner.next_taps(2), std::out_of_range);
  for (; out.steps < max_steps && !learner.converged(); ++out.steps) {
    EXPECT_EQ(learner.step(), MlistStep::kStep);
    const double t = learner.next_offset_share();
    EXPECT_GE(t, 0);
    EXPECT_LE(t, 1);
    out.between = out.between || (t > 0 && t < 1);
    if (out.steps == 0) out.first_t = t;
    const auto a0 = learner.next_taps(0), a1 = learner.next_taps(1);
    double sum0 = 0, sum1 = 0;
    for (std::size_t j = 0; j < a0.size(); ++j) {
      EXPECT_GE(a0[j], 0);
      EXPECT_GE(a1[j], 0);
      sum0 += a0[j];
      sum1 += a1[j];
      // Where neither FIR was floored, the axes differ by t × the standard's difference.
      if (a0[j] > 1e-5 && a1[j] > 1e-5) {
        EXPECT_NEAR(a0[j] - a1[j], t * (s0[j] - s1[j]), 1e-5) << "tap " << j << ", t " << t;
      }
    }
    EXPECT_NEAR(sum0, 1, 1e-12);
    EXPECT_NEAR(sum1, 1, 1e-12);
    const double predicted = learner.predicted_M();
    const double M = learner.observe(run(modes, {learner.impulses(a0), learner.impulses(a1)}, noise, 10 + out.steps));
    if (noise == 0) {
      EXPECT_NEAR(M, predicted, 0.02 * M) << "step " << out.steps << ", t " << t;
    }
  }
  out.best_M = learner.best_M();
  return out;
}

// From the standard trial on, every FIR is a + t o_i: on this linear machine the model of a
// step (g's copies for a, what the standard measured beyond its shared part for t) predicts what
// it measures, and the steps find a share between the fit's and the standard's that beats both.
TEST(Mlist, AStandardTrialGivesEachAxisItsOwnShaperAndTheStepsLearnFromIt) {
  const StandardRun r = run_standard(0, 4);
  EXPECT_GE(r.steps, 1);
  EXPECT_TRUE(r.between) << "no step learned the offsets' share";
  EXPECT_LT(r.best_M, 0.9 * std::min(r.M_fit, r.M_standard));
}

// The same with sensor noise on every record: the first step already learns the share, as
// without noise (SLSQP, stopped short on its tolerance, starts again from where it stopped).
TEST(Mlist, AStandardTrialsShareIsLearnedThroughNoise) {
  const StandardRun quiet = run_standard(0, 1), noisy = run_standard(0.01, 1);
  EXPECT_GT(quiet.first_t, 0.1);
  EXPECT_NEAR(noisy.first_t, quiet.first_t, 0.1);
  EXPECT_LT(noisy.best_M, 0.9 * std::min(noisy.M_fit, noisy.M_standard));
}

// The standard trial runs only where the shared model guesses it within `standard_within` of the
// first trial's M (the safety bound of a trial against the first); otherwise the first step
// follows the fit, as with no standard at all.
TEST(Mlist, AStandardTrialTheModelGuessesFarWorseThanTheFirstIsNotRun) {
  const std::vector<Mode> modes{{2.0, 0.02, 1.0, 1, 0}, {5.0, 0.02, 1.0, 2, 1}};
  const Signals baseline = run(modes, {{1.0, 0.0}});
  MlistSettings narrow = settings(0.3);
  narrow.standard_within = 1e-9;
  MlistLearner with(baseline, kDt, kWindow, narrow, 2), without(baseline, kDt, kWindow, narrow, 2);
  with.add_standard(
      {shaper::design(shaper::ShaperKind::kZv, 2.0, 0.02), shaper::design(shaper::ShaperKind::kZv, 5.0, 0.02)});
  const Signals fit = run(modes, with.impulses(with.next()));
  with.observe(fit);
  without.observe(fit);
  EXPECT_EQ(with.step(), MlistStep::kStep);
  EXPECT_EQ(with.next(), without.next());
  // Every axis unshaped is no standard trial either.
  MlistLearner idle(baseline, kDt, kWindow, settings(0.3), 2);
  idle.add_standard({{{1.0, 0.0}}, {{1.0, 0.0}}});
  idle.observe(fit);
  EXPECT_EQ(idle.step(), MlistStep::kStep);
}

// A warm start per axis: axes that differ keep their own FIRs; an axis given none takes the
// others' mean (with one other: its FIR, one shared shaper).
TEST(Mlist, AWarmStartPerAxisKeepsEachAxisShaper) {
  const std::vector<Mode> modes{{2.0, 0.02, 1.0, 1, 0}, {5.0, 0.02, 1.0, 2, 1}};
  const Signals baseline = run(modes, {{1.0, 0.0}});
  const shaper::ImpulseSequence a{{0.5, 0.0}, {0.5, 0.25}}, b{{0.5, 0.0}, {0.5, 0.1}};
  MlistLearner apart(baseline, kDt, kWindow, settings(0.3), 2);
  apart.start_from(std::vector<shaper::ImpulseSequence>{a, b});
  EXPECT_EQ(apart.step(), MlistStep::kStart);
  EXPECT_EQ(apart.impulses(apart.next_taps(0)), a);
  EXPECT_EQ(apart.impulses(apart.next_taps(1)), b);
  MlistLearner one(baseline, kDt, kWindow, settings(0.3), 2);
  one.start_from(std::vector<shaper::ImpulseSequence>{a, {}});
  EXPECT_EQ(one.next_taps(0), one.next_taps(1));
  EXPECT_EQ(one.impulses(one.next()), a);
  MlistLearner none(baseline, kDt, kWindow, settings(0.3), 2);
  EXPECT_THROW(none.start_from(std::vector<shaper::ImpulseSequence>{{}, {}}), std::invalid_argument);
  EXPECT_THROW(none.start_from(std::vector<shaper::ImpulseSequence>{a}), std::invalid_argument);
  EXPECT_EQ(none.step(), MlistStep::kFit) << "a refused start changes nothing";
}

}  // namespace mlist_test
}  // namespace quell::learner
