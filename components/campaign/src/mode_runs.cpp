// The learning modes of modes()' table: LIST (eq. 19, eq. 20 per axis, components/learner's
// ListTrials) and MLIST (its FIR learner, components/learner's MlistLearner), each started
// from the campaign's baseline.
#include <algorithm>
#include <stdexcept>

#include "quell/campaign/mode_run.hpp"
#include "quell/learner/list_trials.hpp"

namespace quell::campaign {

using namespace learner;

namespace {

const shaper::ImpulseSequence kUnshaped{{1.0, 0.0}};

class ListRun final : public ModeRun {
 public:
  explicit ListRun(const Campaign& c) : trials_(make_trials(c)), damping_(damping_of(c)) {
    // The axes LIST does not learn: unshaped, or held at conventional IST where the user asks
    // (only then is IST's frequency map built).
    std::optional<std::array<Shaper, 3>> ist;
    for (int i = 0; i < 3; ++i) {
      if (!c.config().list_fixed_ist[i] || !c.identified()[i]) continue;
      if (!ist) ist = c.design_shapers("ist");
      held_[i] = (*ist)[i];
    }
  }

  std::optional<PlannedTrial> plan() override {
    if (trials_.done()) return std::nullopt;
    const ListPlan plan = trials_.next();
    PlannedTrial p{held_, {}};
    p.extras.rule.emplace();
    for (int i = 0; i < 3; ++i) {
      if (!plan.axes[i]) continue;
      const double A1 = plan.axes[i]->params.A1, T2 = plan.axes[i]->params.T2_s;
      p.shapers[i] = Shaper::of(ShaperType::kList, {{A1, 0.0}, {1 - A1, T2}}, 0.5 / T2, damping_[i]);
      (*p.extras.rule)[i] = plan.axes[i]->rule;
      p.extras.clipped[i] = plan.axes[i]->clipped;
    }
    return p;
  }

  void learn(const RunRecord& r) override { trials_.observe({r.M, r.M_axis, r.M_arm, r.phi, r.phi_valid}); }

 private:
  static ListTrials make_trials(const Campaign& c) {
    const CampaignConfig& config = c.config();
    return ListTrials(c.identified(), c.elbow_upper_mode(), c.baseline_M_axis(),
                      ListTrialsConfig{config.list_trials, config.list_fixed_ist, config.list_initial_a1,
                                       config.list_initial_t2_s, config.list});
  }
  static std::array<double, 3> damping_of(const Campaign& c) {
    std::array<double, 3> zeta{};
    for (int i = 0; i < 3; ++i) zeta[i] = c.identified()[i] ? c.identified()[i]->damping_ratio : 0.0;
    return zeta;
  }

  ListTrials trials_;
  std::array<double, 3> damping_;
  std::array<Shaper, 3> held_{};
};

class MlistRun final : public ModeRun {
 public:
  explicit MlistRun(const Campaign& c)
      : shaped_(moving_axes(c)),
        learner_(make_learner(c, shaped_)),
        budget_(c.config().mlist_trials),
        tick_count_(c.tick_count()),
        dt_s_(c.config().dt_s) {}

  std::optional<PlannedTrial> plan() override {
    const uint32_t k = trials_ + 1;
    if (done_ || k > budget_) return std::nullopt;
    // The last trial runs the best measured shaper (M_mlist is measured there); a budget of one
    // trial is the fit's (or the warm start's).
    final_ = learner_.trials() > 0 && (k == budget_ || learner_.converged());
    PlannedTrial p;
    for (std::size_t j = 0; j < shaped_.size(); ++j) {
      const auto fir = learner_.impulses(final_ ? learner_.best_taps(j) : learner_.next_taps(j));
      p.shapers[static_cast<std::size_t>(shaped_[j])] = Shaper::of(ShaperType::kMlist, fir);
    }
    MlistRecord m;
    m.step = final_ ? MlistStep::kBest : learner_.step();
    m.predicted_M = final_ ? learner_.best_M() : learner_.predicted_M();
    if (!final_ && m.step == MlistStep::kStep) m.trust_radius = learner_.trust_radius();
    p.extras.mlist = m;
    return p;
  }

  void learn(const RunRecord& r) override {
    if (!final_ && r.samples.size() != tick_count_) {
      throw StoredRunRefused("MLIST run " + std::to_string(r.index) +
                             " is stored without its samples: its learner cannot be replayed");
    }
    ++trials_;
    if (final_) {
      done_ = true;  // the best one measured: MLIST is done
      return;
    }
    learner_.observe(residual_vibration(r.samples, dt_s_));
  }

 private:
  static std::vector<int> moving_axes(const Campaign& c) {
    std::vector<int> shaped;
    for (int i = 0; i < 3; ++i) {
      if (c.moving()[i]) shaped.push_back(i);
    }
    return shaped;
  }
  static MlistLearner make_learner(const Campaign& c, const std::vector<int>& shaped);

  std::vector<int> shaped_;  // the moving axes
  MlistLearner learner_;
  uint32_t budget_, tick_count_;
  double dt_s_;
  uint32_t trials_ = 0;
  bool final_ = false, done_ = false;
};

// MLIST's first trial: the fit, or the warm start's shapers; then the standard trial where it
// applies.
MlistLearner MlistRun::make_learner(const Campaign& c, const std::vector<int>& shaped) {
  const CampaignConfig& config = c.config();
  MlistLearner learner(c.baseline_nu(), config.dt_s, c.window(), c.mlist_settings(),
                       std::max<std::size_t>(shaped.size(), 1));
  if (config.mlist_start) {
    // Each shaped axis starts from the file's shaper for it; an axis the file leaves unshaped
    // from the mean of the others.
    std::vector<shaper::ImpulseSequence> start;
    bool any = false;
    for (const int i : shaped) {
      const auto& fir = (*config.mlist_start)[static_cast<std::size_t>(i)];
      start.push_back(fir == kUnshaped ? shaper::ImpulseSequence{} : fir);
      any = any || fir != kUnshaped;
    }
    if (!any && !shaped.empty()) {
      // The file shapes only axes this launch holds still: every moving axis starts from the
      // mean of the file's shaped axes, on the grid.
      std::vector<double> mean(learner.tap_count(), 0.0);
      for (const auto& fir : *config.mlist_start) {
        if (fir == kUnshaped) continue;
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
  if (!config.mlist_delay.seconds && !config.mlist_start) {
    // The standard shaper that sets the delay budget, designed per axis as its own mode runs it,
    // tried after the fit (not after a warm start: docs/learning.md "The learning rule").
    // An axis with no identified mode takes the others' mean (as a warm start's unshaped axis).
    std::vector<shaper::ImpulseSequence> standard;
    bool any = false;
    for (const int i : shaped) {
      const auto& m = c.identified()[static_cast<std::size_t>(i)];
      standard.push_back(m ? shaper::design(config.mlist_delay.shaper, m->natural_hz, m->damping_ratio)
                           : shaper::ImpulseSequence{});
      any = any || m.has_value();
    }
    if (any) learner.add_standard(standard);
  }
  return learner;
}

}  // namespace

std::unique_ptr<ModeRun> start_list(const Campaign& campaign) { return std::make_unique<ListRun>(campaign); }
std::unique_ptr<ModeRun> start_mlist(const Campaign& campaign) { return std::make_unique<MlistRun>(campaign); }

}  // namespace quell::campaign
