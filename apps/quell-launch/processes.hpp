// --deployment processes: the five component processes on loopback, supervised. The
// learner's output is the launch's; the others log to DIR/logs/. When any process fails, the
// others are stopped, the failing one is named with the end of its log, and the launch exits 1.
#pragma once

#include <string>

#include "quell/app/launch_config.hpp"

namespace quell::launcher {

int run_processes(const app::LaunchConfig& config);
// What a launch stopped by a signal says, in either deployment: the run under way (the runs
// learning.db holds) and how to continue.
std::string stopped_text(int signal_number, const std::string& out_dir);

}  // namespace quell::launcher
