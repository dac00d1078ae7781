// One launch from start to end, whoever executes its trials (the learner node over DDS, or the
// single-process chain): the campaign asked for each trial and told its samples, learning.db
// (created, or continued on --resume), runs/NNN-MODE.csv and a line per run as each completes,
// summary.json, the final table.
#pragma once

#include <functional>

#include "quell/app/launch_config.hpp"
#include "quell/campaign/campaign.hpp"

namespace quell::app {

// Runs one Trial and returns its raw Acceleration samples in tick order (tick_count of them).
using TrialExecutor = std::function<std::vector<campaign::Vector3>(const campaign::Trial&)>;

// `published` sees every run once it is stored (the node publishes TrialResult from it). A
// resumed launch executes the baseline again (it must give the stored digest) and replays the
// other stored runs, each checked against the trial the campaign asks for, then goes on.
std::vector<campaign::RunRecord> run_launch(const LaunchConfig& config, campaign::Campaign& campaign,
                                            const TrialExecutor& execute,
                                            const std::function<void(const campaign::RunRecord&)>& published = {});

}  // namespace quell::app
