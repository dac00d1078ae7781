// One launch from start to end, whoever executes its trials (the learner node over DDS, or the
// single-process deployment): the campaign, learning.db (created, or continued on --resume),
// runs/NNN-MODE.csv and a line per run as each completes, summary.json, the final table.
#pragma once

#include <functional>

#include "quell/launch/campaign.hpp"
#include "quell/launch/launch_config.hpp"

namespace quell::launch {

// `published` sees every run once it is stored (the node publishes TrialResult from it).
std::vector<RunRecord> run_launch(const LaunchConfig& config, Campaign& campaign, const TrialExecutor& execute,
                                  const std::function<void(const RunRecord&)>& published = {});

}  // namespace quell::launch
