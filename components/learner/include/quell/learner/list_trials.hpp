// LIST's trials over the three axes (docs/learning.md "LIST"): which axes learn as one problem,
// what each trial runs, and what each measured trial teaches. Pure: the campaign turns a plan
// into shapers and a Trial, and hands back what the run measured.
//
// - Problems: the swing alone; θ2 and θ3 as one (one shaper on both) when identified within
//   kSharedModeTolerance of each other, else each alone. Axes without an identified mode, or
//   held at IST, do not learn.
// - Step 1 (trial 1): A1, T2 from eq. 16 and eq. 17 at the identified ω, ζ (a problem's mean), or
//   the user's own start.
// - The arm's upper mode: where θ3's baseline rings clearly above its identified mode, trial 2
//   tries θ3 alone at that mode with θ2 held; θ2 and θ3 then learn apart unless M_arm grew
//   more than kArmSplitMaxGrowth times (measured results only, so a resume replays it).
// - The final trial (the budget's last, or once every problem converged) runs the best trial's
//   parameters.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "quell/learner/identify.hpp"
#include "quell/learner/list.hpp"

namespace quell::learner {

inline constexpr double kSharedModeTolerance = 0.1;  // θ2, θ3 identified this close: one mode
inline constexpr double kArmSplitMaxGrowth = 1.5;    // M_arm's growth the split may cost

struct ListTrialsConfig {
  uint32_t trials = 10;                                               // the budget, the final trial included
  std::array<bool, 3> fixed_ist{};                                    // axes held at conventional IST: not learned
  std::array<std::optional<double>, 3> initial_a1{}, initial_t2_s{};  // a user's own start
  ListSettings list;
};

// What one trial runs on an axis that learns.
struct ListAxisPlan {
  ShaperParameters params;
  UpdateRule rule = UpdateRule::kInitial;
  bool clipped = false;
};

struct ListPlan {
  std::array<std::optional<ListAxisPlan>, 3> axes;  // empty: the axis does not learn (held)
  bool final = false;                               // the best trial's parameters again
};

// What a LIST trial measured (RunRecord's measures).
struct ListObservation {
  double M = 0;
  Eigen::Vector3d M_axis = Eigen::Vector3d::Zero();
  double M_arm = 0;
  std::optional<Eigen::Vector3d> phi;
  std::array<bool, 3> phi_valid{};
};

class ListTrials {
 public:
  // `identified`: each axis's mode from the baseline; `elbow_upper_mode`: θ3's second peak;
  // `baseline_M_axis`: which phases a louder neighbour drowns (phases_drowned).
  ListTrials(const std::array<std::optional<IdentifiedMode>, 3>& identified,
             const std::optional<SpectralPeak>& elbow_upper_mode, const Eigen::Vector3d& baseline_M_axis,
             ListTrialsConfig config);

  // The next trial's plan; after the final trial has been observed, done().
  [[nodiscard]] ListPlan next() const;
  void observe(const ListObservation& measured);
  [[nodiscard]] bool done() const noexcept { return done_; }
  // The problems, each its axes (for tests and reports).
  [[nodiscard]] std::vector<std::vector<int>> problems() const;

 private:
  struct Problem {
    std::vector<int> axes;
    AxisLearner learner;
  };
  enum class ArmSplit { kNotTried, kTrying, kDecided };
  struct Best {
    double M;
    std::array<ShaperParameters, 3> params;
  };

  [[nodiscard]] bool is_final() const;
  [[nodiscard]] bool trying_split() const { return !is_final() && arm_split_ == ArmSplit::kTrying; }

  std::array<std::optional<IdentifiedMode>, 3> identified_;
  ListTrialsConfig config_;
  std::array<bool, 3> drowned_{};
  std::vector<Problem> problems_;
  std::size_t arm_ = 0;  // index of the θ2-θ3 problem, or problems_.size()
  ArmSplit arm_split_ = ArmSplit::kDecided;
  ShaperParameters elbow_start_{}, shoulder_start_{};
  double arm_M_grouped_ = 0;
  std::optional<Best> best_;
  uint32_t trial_ = 1;  // the next trial's number
  bool done_ = false;
};

}  // namespace quell::learner
