// A file written whole or not at all: into PATH.tmp, then renamed into place, so that a reader
// never sees half of it (summary.json, shaper.toml, runs/*.csv, logs/launch.json, quell-learn's
// answer). A write that fails throws std::runtime_error naming the file and the cause in the
// system's words ("No space left on device"), and leaves no temporary file behind.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace quell::app {

void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);
void write_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace quell::app
