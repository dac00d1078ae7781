// LIST's update rules and axis learner on synthetic measures: the exact V of the rules' own
// model, and the residual vibration of a damped oscillator under a two-impulse shaper (the
// paper's section 3.1 analysis), with and without phase, with noise, and with a misleading φ.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "quell/learner/list.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::learner {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ListRules, SecantLandsOnTheOptimumOfAVFromOneSide) {
  const double p_star = 0.0931, c = 7.0;
  auto M = [&](double p) { return c * std::abs(p - p_star); };
  for (auto [a, b] : {std::pair{0.12, 0.105}, std::pair{0.06, 0.08}, std::pair{0.08, 0.06}}) {
    const auto next = secant_update(a, M(a), b, M(b));
    ASSERT_TRUE(next);
    EXPECT_NEAR(*next, p_star, 1e-12) << a << " " << b;
  }
  EXPECT_FALSE(secant_update(0.1, 1.0, 0.2, 1.0));  // flat: no root
}

TEST(ListRules, WeightedAverageLandsOnTheOptimumOfAVAcrossIt) {
  const double p_star = 0.81, c = 3.0;
  auto M = [&](double p) { return c * std::abs(p - p_star); };
  for (auto [a, b] : {std::pair{0.7, 0.95}, std::pair{0.99, 0.52}}) {
    EXPECT_NEAR(weighted_average_update(a, M(a), b, M(b)), p_star, 1e-12);
  }
}

// Residual vibration of a mode (ω_n, ζ) after u = A1 δ(t) + (1 − A1) δ(t − T2): the impulse
// response e^{−σt} sin(ω_d t) times C = A1 + (1 − A1) e^{σ T2} e^{−i ω_d T2}, so M ∝ |C| and
// φ = arg C against the unshaped response (C = 1).
struct Oscillator {
  double f_n, zeta;
  [[nodiscard]] std::complex<double> coefficient(const ShaperParameters& s) const {
    const double wn = 2 * kPi * f_n, sigma = zeta * wn, wd = wn * std::sqrt(1 - zeta * zeta);
    return s.A1 + (1 - s.A1) * std::exp(sigma * s.T2_s) * std::exp(std::complex<double>(0, -wd * s.T2_s));
  }
  [[nodiscard]] ShaperParameters optimum() const {
    const auto zv = shaper::design(shaper::ShaperKind::kZv, f_n, zeta);
    return {zv[0].amplitude, zv[1].time_s};
  }
};

TEST(ListRules, Table2PhaseSignsOfTheOscillator) {
  const Oscillator osc{3.5, 0.05};
  const ShaperParameters n = osc.optimum();
  auto phi = [&](double dA, double dT) { return std::arg(osc.coefficient({n.A1 + dA, n.T2_s + dT})); };
  EXPECT_GT(phi(0, 0.01), 0);
  EXPECT_LT(phi(0, 0.01), kPi / 2);
  EXPECT_LT(phi(0, -0.01), 0);
  EXPECT_GT(phi(0, -0.01), -kPi / 2);
  EXPECT_NEAR(phi(0.05, 0), 0, 1e-9);
  EXPECT_NEAR(std::abs(phi(-0.05, 0)), kPi, 1e-9);
  EXPECT_GT(phi(-0.05, 0.01), 0);
  EXPECT_LT(phi(-0.05, -0.01), 0);
}

struct LearningRun {
  std::vector<double> M;
  std::vector<UpdateRule> rules;
  AxisLearner learner;
};

// Learns on the oscillator from eq. 16 and eq. 17 at a wrong frequency; `phase` says whether φ is given,
// `noise` adds a floor and jitter to M, `mislead` flips φ on that trial (1-based).
LearningRun learn(const Oscillator& osc, double identified_hz, bool phase, double noise, int trials, int mislead = 0) {
  const auto zv = shaper::design(shaper::ShaperKind::kZv, identified_hz, osc.zeta);
  LearningRun run{{}, {}, AxisLearner({zv[0].amplitude, zv[1].time_s})};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> jitter(0, 1);
  for (int k = 1; k <= trials; ++k) {
    const auto c = osc.coefficient(run.learner.next());
    double M = std::abs(c) + noise * (1 + 0.3 * jitter(rng));
    std::optional<double> phi;
    if (phase) phi = std::arg(c) * (k == mislead ? -1 : 1);
    run.rules.push_back(run.learner.rule());
    run.M.push_back(M);
    run.learner.observe({M, phi});
  }
  return run;
}

TEST(AxisLearner, ConvergesWithPhaseFromAFifteenPercentFrequencyError) {
  const Oscillator osc{3.5, 0.04};
  const LearningRun run = learn(osc, 3.5 * 1.15, true, 0, 10);
  EXPECT_EQ(run.rules.front(), UpdateRule::kInitial);
  EXPECT_EQ(run.rules[1], UpdateRule::kProbe);
  EXPECT_LT(run.learner.best_M(), 0.05 * run.M.front());
  EXPECT_NEAR(run.learner.best().T2_s, osc.optimum().T2_s, 0.02 * osc.optimum().T2_s);
}

TEST(AxisLearner, ConvergesByTrialAndErrorWithoutPhase) {
  for (double error : {0.85, 1.15, 1.25}) {
    const Oscillator osc{5.0, 0.06};
    const LearningRun run = learn(osc, 5.0 * error, false, 0, 10);
    EXPECT_LT(run.learner.best_M(), 0.1 * run.M.front()) << "frequency error " << error;
  }
}

TEST(AxisLearner, ConvergesWithNoiseAndNeverLeavesItsBand) {
  const Oscillator osc{3.5, 0.05};
  const LearningRun run = learn(osc, 3.0, true, 0.01, 10);
  EXPECT_LT(run.learner.best_M(), 0.2 * run.M.front());
  const double t2_0 = shaper::design(shaper::ShaperKind::kZv, 3.0, 0.05)[1].time_s;
  EXPECT_GE(run.learner.best().A1, 0.5);
  EXPECT_LE(run.learner.best().A1, 1.0);
  EXPECT_LE(std::abs(run.learner.best().T2_s / t2_0 - 1), 0.4 + 1e-12);
}

TEST(AxisLearner, TrialAndErrorRecoversFromAMisleadingPhase) {
  // The paper's 3rd iteration (Fig. 12): φ read on the wrong side sends a step the wrong way,
  // M grows, and eq. 20 from the same two trials puts the learner back on course.
  const Oscillator osc{3.5, 0.05};
  const LearningRun run = learn(osc, 3.5 * 1.2, true, 0, 10, 2);
  bool retried = false;
  for (auto r : run.rules) retried |= r == UpdateRule::kRetryAverage || r == UpdateRule::kWeightedAverage;
  EXPECT_TRUE(retried);
  EXPECT_LT(run.learner.best_M(), 0.1 * run.M.front());
}

TEST(AxisLearner, ClipsAnUpdateThatLeavesItsTrustRegionOrBand) {
  AxisLearner l({0.6, 0.1});
  l.observe({1.0, std::nullopt});  // probe: T2 6 % longer
  EXPECT_NEAR(l.next().T2_s, 0.106, 1e-12);
  l.observe({0.999, std::nullopt});  // nearly flat: eq. 19 jumps far, the step is held to twice the last
  EXPECT_EQ(l.rule(), UpdateRule::kSecant);
  EXPECT_TRUE(l.clipped());
  EXPECT_NEAR(l.next().T2_s, 0.118, 1e-12);
  ListSettings narrow;
  narrow.t2_band = 0.1;
  AxisLearner b({0.6, 0.1}, narrow);
  b.observe({1.0, std::nullopt});
  b.observe({0.999, std::nullopt});
  EXPECT_TRUE(b.clipped());
  EXPECT_NEAR(b.next().T2_s, 0.11, 1e-12);  // the band's edge
}

TEST(AxisLearner, HoldsTheBestOnceConverged) {
  const Oscillator osc{3.5, 0.05};
  const LearningRun run = learn(osc, 3.5, true, 0.002, 30);
  EXPECT_TRUE(run.learner.converged());
  EXPECT_EQ(run.learner.rule(), UpdateRule::kNone);
  EXPECT_EQ(run.learner.next().T2_s, run.learner.best().T2_s);
}

TEST(AxisLearner, RefusesImpossibleStartsAndMeasures) {
  EXPECT_THROW(AxisLearner({0.4, 0.1}), std::invalid_argument);
  EXPECT_THROW(AxisLearner({0.6, 0.0}), std::invalid_argument);
  AxisLearner l({0.6, 0.1});
  EXPECT_THROW(l.observe({std::nan(""), std::nullopt}), std::invalid_argument);
}

TEST(ListRules, RuleNamesRoundTrip) {
  for (auto r : {UpdateRule::kNone, UpdateRule::kInitial, UpdateRule::kProbe, UpdateRule::kSecant,
                 UpdateRule::kWeightedAverage, UpdateRule::kRetryAverage, UpdateRule::kBest}) {
    EXPECT_EQ(parse_rule(rule_name(r)), r);
  }
  EXPECT_THROW(parse_rule("magic"), std::invalid_argument);
}

TEST(ListPhase, ALouderNeighbourOfAnotherProblemDrownsAnAxissPhase) {
  auto mode = [](double hz) {
    IdentifiedMode m;
    m.frequency_hz = hz;
    return std::optional<IdentifiedMode>(m);
  };
  // Trajectory 2 at 60 kg: the swing beside the louder arm.
  const auto near = phases_drowned({mode(6.7), mode(6.4), mode(6.4)}, Vector3(0.73, 1.74, 1.58));
  EXPECT_TRUE(near[0]);
  EXPECT_FALSE(near[1]) << "the arm is the louder one";
  EXPECT_FALSE(near[2]);
  // Far apart (more than 15 %), or the swing the louder: nothing is drowned.
  for (const auto& d : {phases_drowned({mode(8.0), mode(6.4), mode(6.4)}, Vector3(0.73, 1.74, 1.58)),
                        phases_drowned({mode(6.7), mode(6.4), mode(6.4)}, Vector3(2.0, 1.74, 1.58))}) {
    EXPECT_FALSE(d[0]);
  }
  // θ2 and θ3 are one problem: their shared mode does not drown either; a still swing drowns nothing.
  const auto arm_only = phases_drowned({std::nullopt, mode(6.3), mode(6.3)}, Vector3(0.0, 0.3, 0.4));
  EXPECT_FALSE(arm_only[1]);
  EXPECT_FALSE(arm_only[2]);
}

}  // namespace
}  // namespace quell::learner
