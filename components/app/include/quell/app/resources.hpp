// Where a command finds the launch's files and the other commands: in the build tree, the
// source tree's deploy/ folder and the build's own executables; installed (cmake --install,
// the .deb), from the command's own folder: PREFIX/share/quell, PREFIX/bin and, for the nodes,
// PREFIX/libexec/quell. Which one is decided by
// where the running executable lies, never by a search (docs/architecture.md "Install").
#pragma once

#include <string>

namespace quell::app {

// False when the running executable lies where the build tree it was built in puts executables
// (BUILD/deploy, BUILD/components, BUILD/tests); true anywhere else.
bool installed();

// A file of deploy/ (default.toml, report, cyclonedds-loopback.xml, security/make-credentials):
// SOURCE/deploy/NAME in the build tree, PREFIX/share/quell/NAME installed. Throws
// std::runtime_error naming the path when it is missing.
std::string deploy_file(const std::string& name);

// Another command (quell-report): BUILD_PATH in the build tree, INSTALLED_NAME beside the
// running executable installed. Throws when it is missing.
std::string command_file(const std::string& build_path, const std::string& installed_name);
// A node quell-launch starts (quell-plant, ...): BUILD_PATH (its target's file) in the build
// tree, its file name in PREFIX/libexec/quell installed. Throws when it is missing.
std::string node_file(const std::string& build_path);

}  // namespace quell::app
