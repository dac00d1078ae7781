// The run's noise seed (campaign.hpp run_seed): the baseline's the seed's alone, as it always
// was; every other run's its mode's and its number's, so that no two runs of a launch draw the
// same noise and a mode's runs do not move when other modes are added.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "quell/campaign/campaign.hpp"
#include "quell/campaign/mode_run.hpp"

namespace quell::campaign {
namespace {

TEST(RunSeed, TheBaselinesIsTheSeedsAloneAndEveryOtherRunHasItsOwn) {
  EXPECT_EQ(run_seed(1, "none", 0), 1000003u);
  EXPECT_EQ(run_seed(7, "none", 0), 7u * 1000003u);
  std::set<uint64_t> seen;
  for (uint64_t seed : {0ull, 1ull, 2ull, 9223372036854775807ull}) {
    seen.insert(run_seed(seed, "none", 0));
    for (const auto& mode : modes()) {
      for (uint32_t n = 1; n <= 50; ++n) seen.insert(run_seed(seed, mode.name, n));
    }
  }
  EXPECT_EQ(seen.size(), 4u * (1 + 50 * modes().size()));
  // A mode's seeds are the same whatever the launch holds: the function has no other input.
  EXPECT_EQ(run_seed(5, "mlist", 3), run_seed(5, "mlist", 3));
  EXPECT_NE(run_seed(5, "mlist", 3), run_seed(6, "mlist", 3));
}

// A sensor's record of a machine that rings at 6 Hz after its move ends at 1 s, its amplitude
// scaled: the baseline (1) and the runs after it (less).
std::vector<Vector3> ringing(uint32_t ticks, double dt_s, double amplitude) {
  std::vector<Vector3> samples;
  for (uint32_t n = 0; n < ticks; ++n) {
    const double t = n * dt_s, after = std::max(0.0, t - 1.0);
    const double ring = amplitude * std::exp(-0.3 * after) * std::sin(2 * std::numbers::pi * 6 * after);
    samples.emplace_back(ring, 0.5 * ring, 9.81);
  }
  return samples;
}

// A campaign on a machine of the user's (quell-learn's): 1 s of move, 1.5 s of window.
Campaign machine(std::vector<std::string> modes, uint32_t trials = 4) {
  CampaignConfig c;
  const Vector3 rest(0, std::numbers::pi / 2, 0);
  c.trajectory = {"machine", {rest, rest}, {1.0}, 0.25};
  c.modes = std::move(modes);
  c.list_trials = c.mlist_trials = trials;
  MachineGeometry g;
  g.window = {1.0, 1.5};
  g.tick_count = 3001;
  return Campaign(c, g);
}

// Asked, the campaign gives one trial until it is told its run; the baseline first, then each
// mode in order, each trial's number within its mode and its seed run_seed's; then nothing.
TEST(Campaign, AsksForOneTrialAtATimeUntilItIsToldAndEndsAfterItsModes) {
  Campaign c = machine({"zv", "ei"});
  EXPECT_THROW(c.observe({}), std::logic_error) << "told before it asked";
  auto first = c.next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->index, 0u);
  EXPECT_EQ(first->mode, "none");
  EXPECT_EQ(first->tick_count, 3001u);
  EXPECT_EQ(c.next()->seed, first->seed) << "asked again: the same trial";
  const RunRecord baseline = c.observe(ringing(3001, 1e-3, 1.0));
  EXPECT_GT(baseline.M, 0);
  EXPECT_EQ(baseline.accel_sha256, accel_digest(ringing(3001, 1e-3, 1.0)));
  std::vector<std::string> seen;
  while (const auto trial = c.next()) {
    EXPECT_EQ(trial->index, seen.size() + 1);
    EXPECT_EQ(trial->number_in_mode, 1u);
    EXPECT_EQ(trial->seed, run_seed(1, trial->mode, 1));
    seen.push_back(trial->mode);
    const RunRecord r = c.observe(ringing(3001, 1e-3, 0.5));
    EXPECT_EQ(r.mode, trial->mode);
    EXPECT_NEAR(r.M, 0.5 * baseline.M, 1e-9 * baseline.M) << "M is linear in the ringing";
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"zv", "ei"}));
  EXPECT_FALSE(c.next()) << "and stays done";
  EXPECT_THROW(c.observe(ringing(3001, 1e-3, 0.5)), std::logic_error);
}

// A learning mode runs its budget, the last trial its best shaper; a run too short is refused.
TEST(Campaign, MlistOnAMachineRunsItsBudgetToItsBestShaper) {
  Campaign c = machine({"mlist"}, 3);
  c.next();
  EXPECT_THROW(c.observe(ringing(100, 1e-3, 1.0)), std::runtime_error) << "100 samples of 3001";
  c.observe(ringing(3001, 1e-3, 1.0));
  EXPECT_TRUE(c.identified()[0]) << "6 Hz on the sensor's x";
  std::vector<RunRecord> runs;
  for (double a = 0.6; const auto trial = c.next(); a *= 0.8) {
    for (const auto& s : trial->shapers) EXPECT_EQ(s.type, ShaperType::kMlist);
    runs.push_back(c.observe(ringing(3001, 1e-3, a)));
  }
  ASSERT_EQ(runs.size(), 3u);
  ASSERT_TRUE(runs.back().mlist);
  EXPECT_EQ(runs.back().mlist->step, MlistStep::kBest);
  EXPECT_EQ(runs.front().mlist->step, MlistStep::kFit);
}

// A stored run stands for the trial asked for only when it is that trial's run.
TEST(Campaign, AReplayedRunMustBeTheRunOfTheTrialAskedFor) {
  Campaign c = machine({"zv"});
  c.next();
  EXPECT_THROW(c.replay({}), std::logic_error) << "the baseline is always observed";
  c.observe(ringing(3001, 1e-3, 1.0));
  const Trial zv = *c.next();
  RunRecord stored;
  stored.index = zv.index;
  stored.mode = "zv";
  stored.shaper = zv.shapers;
  stored.shaper[0].impulses[0].amplitude += 1e-3;
  try {
    c.replay(stored);
    ADD_FAILURE() << "another shaper's run was replayed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is not the run this launch makes"), std::string::npos) << e.what();
  }
  stored.shaper = zv.shapers;
  stored.M = 0.125;
  EXPECT_EQ(c.replay(stored).M, 0.125);
  EXPECT_FALSE(c.next());
}

// A shaper that breaks the rule of a shaper is never proposed: the campaign refuses to make its
// trial, as the topics would refuse it (quell/impulse_rule.hpp).
TEST(Campaign, ATrialOfABrokenShaperIsNotMade) {
  Campaign c = machine({});
  std::array<Shaper, 3> shapers{};
  shapers[1] = Shaper::of(ShaperType::kMlist, {{1.2, 0.0}, {-0.2, 0.01}});
  try {
    (void)c.make_trial(4, "mlist", 2, shapers);
    ADD_FAILURE() << "a negative FIR impulse";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("shaper[1].amplitude[1]"), std::string::npos) << e.what();
  }
}

// The table of modes: names unique, every shaper type carried by a mode and named after the
// first that carries it (a learning mode may carry a standard type: its trials' shapers are of
// it), the learning modes those with a learner, `all` the table's selection.
TEST(Modes, OneTableNamesEveryModeAndItsShaperType) {
  std::set<std::string> names;
  std::set<ShaperType> types;
  for (const auto& m : modes()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_EQ(find_mode(m.name), &m);
    if (!types.insert(m.type).second) continue;
    EXPECT_EQ(shaper_type_of(m.name), m.type);
    EXPECT_STREQ(shaper_type_name(m.type), m.name);
  }
  EXPECT_EQ(types.size(), static_cast<std::size_t>(kShaperTypeCount)) << "every shaper type has its mode";
  EXPECT_TRUE(find_mode("list")->learns());
  EXPECT_TRUE(find_mode("mlist")->learns());
  EXPECT_FALSE(find_mode("zv")->learns());
  EXPECT_EQ(find_mode("ZV"), nullptr);
  EXPECT_EQ(all_modes(), (std::vector<std::string>{"none", "ist", "tvist", "list", "mlist"}));
  EXPECT_TRUE(learning_mode_list().starts_with("list, mlist") || learning_mode_list() == "list or mlist")
      << learning_mode_list();
  for (auto kind : shaper::shaper_kinds()) {
    const std::string name = shaper::to_string(kind);
    EXPECT_EQ(is_fixed_mode(name), kind != shaper::ShaperKind::kNone) << name;
  }
  for (const char* name : {"none", "list", "mlist", "all", "ZV", "", "given"})
    EXPECT_FALSE(is_fixed_mode(name)) << name;
  EXPECT_TRUE(is_fixed_mode("ist"));
  EXPECT_TRUE(is_fixed_mode("tvist"));
}

// Every standard design passes the rule of its type at frequencies and damping across the range,
// and its own impulses one short do not.
TEST(Modes, EveryDesignKeepsTheRuleOfItsType) {
  for (auto kind : shaper::shaper_kinds()) {
    if (kind == shaper::ShaperKind::kNone) continue;
    const ShaperType type = shaper_type_of(shaper::to_string(kind));
    for (double hz : {0.5, 5.0, 40.0}) {
      for (double zeta : {0.0, 0.05, 0.3}) {
        auto impulses = shaper::design(kind, hz, zeta);
        std::vector<double> A, T;
        for (const auto& i : impulses) {
          A.push_back(i.amplitude);
          T.push_back(i.time_s);
        }
        const std::string name = std::string(shaper::to_string(kind)) + " at " + std::to_string(hz) + " Hz";
        EXPECT_EQ(shaper_reason(type, A, T, hz, zeta, "s").value_or(""), "") << name;
        A[A.size() - 2] += A.back();
        A.pop_back();
        T.pop_back();
        EXPECT_NE(shaper_reason(type, A, T, hz, zeta, "s").value_or(""), "") << name;
      }
    }
  }
}

}  // namespace
}  // namespace quell::campaign
