// --deployment processes: the five component processes on loopback, supervised.
#pragma once

#include "quell/learner/launch_config.hpp"

namespace quell::launch {

// Starts plant, servo, shaper, accel and learner; returns the exit code of the launch.
int run_processes(const learner::LaunchConfig& config, const char* argv0);

}  // namespace quell::launch
