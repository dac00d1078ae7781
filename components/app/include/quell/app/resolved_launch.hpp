// The resolved launch as the launcher hands it to the learner node, once (docs/architecture.md
// "The launch: flags and deploy/default.toml"): every field of the LaunchConfig, the campaign's
// configuration with the robot's and the servo's parameters as their files gave them, its
// description, fingerprint and flags. The learner reads it and resolves nothing again.
#pragma once

#include <string>

#include "quell/app/launch_config.hpp"

namespace quell::app {

// The file's "format": another one (an older Quell's) is refused. 2: impulse lists as {A, T}.
inline constexpr const char* kResolvedLaunchFormat = "quell resolved launch 2";

// The launch's JSON text (every double exact).
std::string resolved_launch_text(const LaunchConfig& config);
// Reads it back, equal to what was written; a file that is not one is a ConfigError naming it.
LaunchConfig read_resolved_launch(const std::string& path);
// Writes it to `path` through a temporary file renamed into place.
void write_resolved_launch(const std::string& path, const LaunchConfig& config);

}  // namespace quell::app
