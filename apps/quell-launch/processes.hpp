// --deployment processes: the five component processes on loopback, supervised. The
// learner's output is the launch's; the others log to DIR/logs/. When any process fails, the
// others are stopped, the failing one is named with the end of its log, and the launch exits 1.
#pragma once

#include "quell/app/launch_config.hpp"

namespace quell::launcher {

int run_processes(const app::LaunchConfig& config);

}  // namespace quell::launcher
