// The report (deploy/report: PNG plots and report.md) drawn into a finished launch's folder.
#pragma once

#include <string>

namespace quell::launcher {

// The report command: deploy/report in the build tree, quell-report installed. Throws when it
// is missing.
std::string report_script();

// draw_report's answer when a SIGINT or SIGTERM to the launcher stopped the report.
inline constexpr int kReportStopped = -1;

// Runs it on `out_dir` and waits for it. Returns its exit code (0 drawn), or names
// why it could not be started or how it ended on stderr and returns 1; kReportStopped when the
// launcher was signalled meanwhile (the signal is passed on to the report).
int draw_report(const std::string& out_dir);

}  // namespace quell::launcher
