// The report (deploy/report: PNG plots and report.md) drawn into a finished launch's folder.
#pragma once

#include <string>

namespace quell::launcher {

// Runs deploy/report on `out_dir` and waits for it. Returns its exit code (0 drawn), or names
// why it could not be started or how it ended on stderr and returns 1.
int draw_report(const std::string& out_dir);

}  // namespace quell::launcher
