// LIST's trials over the axes (list_trials.hpp) on made-up measures: which axes learn as one
// problem, Step 1 from eq. 16 and eq. 17, the arm's split tried and kept or undone, the final
// trial on the best parameters, and the budget.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "quell/learner/list_trials.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::learner {
namespace {

IdentifiedMode mode(double natural_hz, double zeta = 0.05) {
  return {natural_hz * std::sqrt(1 - zeta * zeta), natural_hz, zeta, 1.0, 6};
}

ListObservation measured(double M, double M_arm, Eigen::Vector3d M_axis = Eigen::Vector3d(0.1, 0.2, 0.2)) {
  return {M, M_axis, M_arm, std::nullopt, {}};
}

TEST(ListTrials, TheArmsJointsAtOneFrequencyAreOneProblemAndTheSwingItsOwn) {
  const ListTrials shared({mode(3.0), mode(6.0), mode(6.3)}, std::nullopt, Eigen::Vector3d(1, 1, 1), {});
  EXPECT_EQ(shared.problems(), (std::vector<std::vector<int>>{{0}, {1, 2}}));
  const ListTrials apart({mode(3.0), mode(6.0), mode(7.0)}, std::nullopt, Eigen::Vector3d(1, 1, 1), {});
  EXPECT_EQ(apart.problems(), (std::vector<std::vector<int>>{{0}, {1}, {2}}));
  // Not identified, or held at IST: not learned, and the plan leaves the axis empty.
  ListTrialsConfig held;
  held.fixed_ist = {true, false, false};
  const ListTrials some({std::nullopt, mode(6.0), mode(6.3)}, std::nullopt, Eigen::Vector3d(1, 1, 1), {});
  EXPECT_EQ(some.problems(), (std::vector<std::vector<int>>{{1, 2}}));
  EXPECT_FALSE(some.next().axes[0]);
  const ListTrials ist({mode(3.0), mode(6.0), mode(6.3)}, std::nullopt, Eigen::Vector3d(1, 1, 1), held);
  EXPECT_EQ(ist.problems(), (std::vector<std::vector<int>>{{1, 2}}));
}

TEST(ListTrials, StepOneIsEquationsSixteenAndSeventeenAtTheProblemsMeanMode) {
  const ListTrials t({mode(3.0, 0.04), mode(6.0, 0.05), mode(6.4, 0.07)}, std::nullopt, Eigen::Vector3d(1, 1, 1), {});
  const ListPlan plan = t.next();
  EXPECT_FALSE(plan.final);
  const auto swing = shaper::design(shaper::ShaperKind::kZv, 3.0, 0.04);
  EXPECT_DOUBLE_EQ(plan.axes[0]->params.A1, swing[0].amplitude);
  EXPECT_DOUBLE_EQ(plan.axes[0]->params.T2_s, swing[1].time_s);
  const auto arm = shaper::design(shaper::ShaperKind::kZv, 6.2, 0.06);
  for (int i : {1, 2}) {
    EXPECT_NEAR(plan.axes[i]->params.A1, arm[0].amplitude, 1e-12);
    EXPECT_NEAR(plan.axes[i]->params.T2_s, arm[1].time_s, 1e-12);
    EXPECT_EQ(plan.axes[i]->rule, UpdateRule::kInitial);
  }
  // A user's own start wins.
  ListTrialsConfig own;
  own.initial_a1[0] = 0.8;
  own.initial_t2_s[0] = 0.2;
  const ListPlan mine =
      ListTrials({mode(3.0), mode(6.0), mode(6.4)}, std::nullopt, Eigen::Vector3d(1, 1, 1), own).next();
  EXPECT_EQ(mine.axes[0]->params.A1, 0.8);
  EXPECT_EQ(mine.axes[0]->params.T2_s, 0.2);
}

TEST(ListTrials, TheArmSplitIsKeptWhenMArmStaysWithinItsGrowthAndUndoneBeyond) {
  const SpectralPeak upper{11.0, 0.5};
  for (const double growth : {1.2, 2.0}) {
    SCOPED_TRACE(growth);
    ListTrials t({mode(3.0), mode(6.0), mode(6.3)}, upper, Eigen::Vector3d(1, 1, 1), {});
    const ListPlan step1 = t.next();
    t.observe(measured(1.0, 0.5));
    // Trial 2: θ3 alone at the upper mode (ZV at it, θ3's ζ), θ2 held at the arm's Step 1.
    const ListPlan split = t.next();
    const double zeta = 0.05;
    const auto elbow = shaper::design(shaper::ShaperKind::kZv, 11.0 / std::sqrt(1 - zeta * zeta), zeta);
    EXPECT_NEAR(split.axes[2]->params.T2_s, elbow[1].time_s, 1e-12);
    EXPECT_DOUBLE_EQ(split.axes[1]->params.T2_s, step1.axes[1]->params.T2_s);
    t.observe(measured(1.0, 0.5 * growth));
    if (growth <= kArmSplitMaxGrowth) {
      EXPECT_EQ(t.problems(), (std::vector<std::vector<int>>{{0}, {1}, {2}}));
    } else {
      EXPECT_EQ(t.problems(), (std::vector<std::vector<int>>{{0}, {1, 2}}));
    }
  }
  // A user's own start for the arm: no split tried.
  ListTrialsConfig own;
  own.initial_t2_s[2] = 0.1;
  ListTrials kept({mode(3.0), mode(6.0), mode(6.3)}, upper, Eigen::Vector3d(1, 1, 1), own);
  kept.observe(measured(1.0, 0.5));
  const ListPlan after = kept.next();
  EXPECT_EQ(after.axes[2]->params.T2_s, after.axes[1]->params.T2_s) << "θ3 goes on with θ2: no split";
  EXPECT_EQ(after.axes[2]->params.A1, after.axes[1]->params.A1);
}

TEST(ListTrials, TheLastTrialOfTheBudgetRunsTheBestParametersAndThenItIsDone) {
  ListTrialsConfig four;
  four.trials = 4;
  ListTrials t({mode(3.0), std::nullopt, std::nullopt}, std::nullopt, Eigen::Vector3d(1, 1, 1), four);
  std::optional<ShaperParameters> best;
  // The best is the lowest M (the tip's), not the lowest of the axis's own M_axis (what it learns from).
  const double Ms[] = {0.8, 0.5, 0.7}, M_swing[] = {0.3, 0.9, 0.2};
  for (int n = 0; n < 3; ++n) {
    const ListPlan plan = t.next();
    ASSERT_FALSE(plan.final);
    if (n == 1) best = plan.axes[0]->params;
    t.observe(measured(Ms[n], 0, Eigen::Vector3d(M_swing[n], 0, 0)));
  }
  const ListPlan last = t.next();
  EXPECT_TRUE(last.final);
  EXPECT_EQ(last.axes[0]->rule, UpdateRule::kBest);
  EXPECT_EQ(last.axes[0]->params.A1, best->A1);
  EXPECT_EQ(last.axes[0]->params.T2_s, best->T2_s);
  t.observe(measured(0.5, 0));
  EXPECT_TRUE(t.done());
  EXPECT_THROW((void)t.next(), std::logic_error);
  // A budget of one: Step 1 only; of none: nothing.
  ListTrialsConfig one;
  one.trials = 1;
  ListTrials single({mode(3.0), std::nullopt, std::nullopt}, std::nullopt, Eigen::Vector3d(1, 1, 1), one);
  EXPECT_FALSE(single.next().final);
  single.observe(measured(0.8, 0));
  EXPECT_TRUE(single.done());
  one.trials = 0;
  EXPECT_TRUE(ListTrials({mode(3.0), std::nullopt, std::nullopt}, std::nullopt, Eigen::Vector3d(1, 1, 1), one).done());
}

TEST(ListTrials, ADrownedAxisLearnsWithoutItsPhase) {
  // The arm's lower mode (6.2 Hz) louder than the swing's at 6.0 Hz: the swing's φ is not used,
  // so a φ that would send its T2 step one way changes nothing.
  const Eigen::Vector3d baseline(0.2, 1.0, 1.0);
  auto second = [&](std::optional<Eigen::Vector3d> phi) {
    ListTrials t({mode(6.0), mode(6.2), mode(6.3)}, std::nullopt, baseline, {});
    ListObservation r = measured(1.0, 0.5);
    r.phi = phi;
    r.phi_valid = {true, true, true};
    t.observe(r);
    return t.next().axes[0]->params.T2_s;
  };
  EXPECT_EQ(second(Eigen::Vector3d(0.5, 0, 0)), second(Eigen::Vector3d(-0.5, 0, 0)));
  // Not drowned (the swing louder): φ's sign decides the step.
  auto loud = [&](double phi) {
    ListTrials t({mode(6.0), mode(6.2), mode(6.3)}, std::nullopt, Eigen::Vector3d(2.0, 1.0, 1.0), {});
    ListObservation r = measured(1.0, 0.5);
    r.phi = Eigen::Vector3d(phi, 0, 0);
    r.phi_valid = {true, true, true};
    t.observe(r);
    return t.next().axes[0]->params.T2_s;
  };
  EXPECT_NE(loud(0.5), loud(-0.5));
}

// Every two-impulse shaper LIST proposes keeps the rule of the Trial topic's LIST shaper
// (quell/impulse_rule.hpp: A1 at 0 in [0.5, 1], 1 - A1 at T2 > 0), whatever the measures
// say: seeded random modes and measured M, φ valid or not, over whole budgets.
TEST(ListTrials, EveryProposalOnRandomMeasuresKeepsTheRuleOfAShaper) {
  std::mt19937_64 rng(20261224);
  auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const shaper::ImpulseRule rule{.count = 2, .two_impulse = true};
  int proposals = 0;
  for (int launch = 0; launch < 200; ++launch) {
    std::array<std::optional<IdentifiedMode>, 3> modes;
    for (auto& m : modes) {
      if (rng() % 4 != 0) m = mode(uniform(1, 20), uniform(0.005, 0.3));
    }
    ListTrialsConfig config;
    config.trials = 2 + static_cast<uint32_t>(rng() % 12);
    ListTrials trials(modes, std::nullopt, Eigen::Vector3d(uniform(0.1, 2), uniform(0.1, 2), uniform(0.1, 2)), config);
    while (!trials.done()) {
      const ListPlan plan = trials.next();
      for (int i = 0; i < 3; ++i) {
        if (!plan.axes[i]) continue;
        const auto& p = plan.axes[i]->params;
        EXPECT_EQ(shaper::invalid_reason(shaper::two_impulse(p.A1, p.T2_s), "list", rule), std::nullopt)
            << "launch " << launch << ", axis " << i;
        ++proposals;
      }
      const Eigen::Vector3d M_axis(uniform(0, 3), uniform(0, 3), uniform(0, 3));
      std::optional<Eigen::Vector3d> phi;
      if (rng() % 2) phi = Eigen::Vector3d(uniform(-4, 4), uniform(-4, 4), uniform(-4, 4));
      trials.observe({M_axis.sum(), M_axis, uniform(0, 3), phi, {rng() % 2 == 0, rng() % 2 == 0, rng() % 2 == 0}});
    }
  }
  EXPECT_GE(proposals, 500);
}

}  // namespace
}  // namespace quell::learner
