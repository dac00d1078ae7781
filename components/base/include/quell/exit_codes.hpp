// How every Quell command ends (docs/architecture.md "Commands and exit codes"): 0 success, 1 a
// failure during the run, 2 bad input (nothing started, nothing changed), 130 stopped by SIGINT
// or SIGTERM.
#pragma once

namespace quell {
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitStopped = 130;
}  // namespace quell
