// Every command's command line: parsed by CLI11 with --version, a bad one named on stderr.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace quell {
// Parses the command line: nullopt when the program goes on, else the exit code (help or the
// version printed: 0; a bad command line, named on stderr after `program`: kExitBadInput).
std::optional<int> parse_command_line(const std::string& program, CLI::App& app, int argc, char** argv);
}  // namespace quell
