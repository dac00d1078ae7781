#include "quell/learner/list_trials.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "quell/shaper/impulses.hpp"

namespace quell::learner {

ListTrials::ListTrials(const std::array<std::optional<IdentifiedMode>, 3>& identified,
                       const std::optional<SpectralPeak>& elbow_upper_mode, const Eigen::Vector3d& baseline_M_axis,
                       ListTrialsConfig config)
    : identified_(identified),
      config_(config),
      drowned_(phases_drowned(identified, baseline_M_axis)),
      done_(config.trials == 0) {
  auto initial = [&](const std::vector<int>& axes) {
    // Step 1: A1, T2 from eq. 16 and eq. 17 at the identified ω, ζ (their mean over a problem).
    double f = 0, zeta = 0;
    for (int i : axes) {
      f += identified_[i]->natural_hz / static_cast<double>(axes.size());
      zeta += identified_[i]->damping_ratio / static_cast<double>(axes.size());
    }
    const auto zv = shaper::design(shaper::ShaperKind::kZv, f, zeta);
    // A user's own starting point wins (the problem's first axis's, as both axes share one).
    return ShaperParameters{config_.initial_a1[axes[0]].value_or(zv[0].amplitude),
                            config_.initial_t2_s[axes[0]].value_or(zv[1].time_s)};
  };
  auto learns = [&](int i) { return identified_[i].has_value() && !config_.fixed_ist[i]; };
  if (learns(0)) problems_.push_back({{0}, AxisLearner(initial({0}), config_.list)});
  if (learns(1) && learns(2) &&
      std::abs(identified_[1]->natural_hz / identified_[2]->natural_hz - 1) <= kSharedModeTolerance) {
    problems_.push_back({{1, 2}, AxisLearner(initial({1, 2}), config_.list)});
  } else {
    for (int i : {1, 2}) {
      if (learns(i)) problems_.push_back({{i}, AxisLearner(initial({i}), config_.list)});
    }
  }
  arm_ = static_cast<std::size_t>(
      std::find_if(problems_.begin(), problems_.end(), [](const Problem& p) { return p.axes.size() == 2; }) -
      problems_.begin());
  // A user's own starting point for the arm is kept as given.
  const bool user_start =
      config_.initial_a1[1] || config_.initial_a1[2] || config_.initial_t2_s[1] || config_.initial_t2_s[2];
  const bool try_split = arm_ < problems_.size() && elbow_upper_mode && !user_start;
  arm_split_ = try_split ? ArmSplit::kNotTried : ArmSplit::kDecided;
  if (try_split) {
    // θ3 at the upper mode: its peak as the damped frequency, θ3's ζ.
    const double zeta = identified_[2]->damping_ratio;
    const auto zv =
        shaper::design(shaper::ShaperKind::kZv, elbow_upper_mode->frequency_hz / std::sqrt(1 - zeta * zeta), zeta);
    elbow_start_ = {zv[0].amplitude, zv[1].time_s};
    shoulder_start_ = problems_[arm_].learner.next();
  }
}

bool ListTrials::is_final() const {
  bool all_converged = true;
  for (const auto& p : problems_) all_converged = all_converged && p.learner.converged();
  return best_ && (trial_ == config_.trials || all_converged);
}

ListPlan ListTrials::next() const {
  if (done_) throw std::logic_error("LIST's trials are over");
  ListPlan plan;
  plan.final = is_final();
  const bool splitting = trying_split();
  for (std::size_t n = 0; n < problems_.size(); ++n) {
    for (int i : problems_[n].axes) {
      ListAxisPlan a;
      const AxisLearner& learner = problems_[n].learner;
      if (plan.final) {
        a.params = best_->params[i];
        a.rule = UpdateRule::kBest;
      } else if (splitting && n == arm_) {
        a.params = i == 2 ? elbow_start_ : shoulder_start_;
        a.rule = UpdateRule::kInitial;
      } else {
        a.params = learner.next();
        a.rule = learner.rule();
        a.clipped = learner.clipped();
      }
      plan.axes[i] = a;
    }
  }
  return plan;
}

void ListTrials::observe(const ListObservation& r) {
  const ListPlan plan = next();
  if (plan.final) {
    done_ = true;
    return;
  }
  const bool splitting = trying_split();
  auto phi_of = [&](int i) {
    return r.phi && r.phi_valid[i] && !drowned_[i] ? std::optional<double>((*r.phi)[i]) : std::nullopt;
  };
  for (std::size_t n = 0; n < problems_.size(); ++n) {
    if (splitting && n == arm_) continue;  // decided below
    // A single axis's measure is its M_axis; the arm problem's is M_arm, the tip vibration of
    // both joints together. Its phase is that of the axis that vibrates most, where trustworthy.
    Problem& p = problems_[n];
    int loudest = p.axes.front();
    for (int i : p.axes) {
      if (r.M_axis[i] > r.M_axis[loudest]) loudest = i;
    }
    p.learner.observe({p.axes.size() == 2 ? r.M_arm : r.M_axis[loudest], phi_of(loudest)});
  }
  if (arm_split_ == ArmSplit::kNotTried) {  // Step 1's trial: the split is tried next
    arm_split_ = ArmSplit::kTrying;
    arm_M_grouped_ = r.M_arm;
  } else if (splitting) {
    arm_split_ = ArmSplit::kDecided;
    if (r.M_arm <= kArmSplitMaxGrowth * arm_M_grouped_) {
      // Two problems from this trial on. θ3's φ is against the baseline's lower mode,
      // meaningless at the upper one: its phases go by trial and error.
      problems_[arm_].axes = {1};
      problems_[arm_].learner = AxisLearner(shoulder_start_, config_.list);
      problems_[arm_].learner.observe({r.M_axis[1], phi_of(1)});
      problems_.push_back({{2}, AxisLearner(elbow_start_, config_.list)});
      problems_.back().learner.observe({r.M_axis[2], std::nullopt});
    }  // else the problem goes on from its Step 1, this trial spent
  }
  std::array<ShaperParameters, 3> params{};
  for (int i = 0; i < 3; ++i) {
    if (plan.axes[i]) params[i] = plan.axes[i]->params;
  }
  if (!best_ || r.M < best_->M) best_ = Best{r.M, params};
  if (++trial_ > config_.trials) done_ = true;
}

std::vector<std::vector<int>> ListTrials::problems() const {
  std::vector<std::vector<int>> out;
  for (const auto& p : problems_) out.push_back(p.axes);
  return out;
}

}  // namespace quell::learner
