// One mode's trials as the campaign runs them (campaign.cpp): a fixed shaper's single trial,
// and the learning modes of modes()' table (LIST's ListTrials, MLIST's MlistLearner), each
// started from the baseline and asked for its trials one at a time. A learning mode is one
// ModeRun, its start function and its row in modes.cpp's table.
#pragma once

#include <array>
#include <memory>
#include <optional>

#include "quell/campaign/campaign.hpp"

namespace quell::campaign {

// A trial a mode asks for: each axis's shaper, and what its record says of how it was found.
struct PlannedTrial {
  std::array<Shaper, 3> shapers;
  PlannedExtras extras;
};

class ModeRun {
 public:
  virtual ~ModeRun() = default;
  // The mode's next trial, or nothing when it has run them all.
  virtual std::optional<PlannedTrial> plan() = 0;
  // The run of the trial plan() gave, measured (its samples included): what the mode learns.
  virtual void learn(const RunRecord& run) = 0;
};

// The learning modes of modes()' table.
std::unique_ptr<ModeRun> start_list(const Campaign& campaign);
std::unique_ptr<ModeRun> start_mlist(const Campaign& campaign);

}  // namespace quell::campaign
