// A command line parsed as a program's main would parse it, for tests of its options.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace quell::test {

// Parses `args` (the program's name not included) with `app`: CLI11's error message, or ""
// when they parse.
inline std::string parse_command_line(CLI::App& app, std::vector<std::string> args) {
  args.insert(args.begin(), "program");
  std::vector<char*> argv;
  argv.reserve(args.size());
  for (auto& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace quell::test
