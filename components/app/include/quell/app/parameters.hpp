// The launch's parameters, one table (docs/architecture.md "The launch: flags and
// deploy/default.toml"): each key of the launch file with its type, unit, range, default and
// meaning, and the flag that overrides it. The launch file's reader (and --set, which writes
// into the same keys), the flags' help and the docs' table are made from it; deploy/default.toml
// holds every default it names (tested).
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "quell/config.hpp"

namespace quell::app {

struct LaunchConfig;

enum class ParameterType { kText, kNumber, kInteger, kBoolean, kNumbers, kShaperOrSeconds };

struct Parameter {
  std::string_view key;  // run.payload_kg
  ParameterType type;
  std::string_view unit;          // "kg", "s", "ms"; "" for none
  double min, max;                // its range (a list's values; text: max is its longest length)
  std::string_view flag;          // the flag that overrides it ("" for none)
  std::string_view default_text;  // as deploy/default.toml writes it ("" where it writes none)
  std::string_view help;          // what it sets
  // Reads the key, when the file (or --set) holds it, into the launch.
  void (*read)(ConfigReader& reader, const Parameter& p, LaunchConfig& config);
  // The launch's value as the file writes it (TOML); "" where it holds none (the key unset).
  std::string (*write)(const LaunchConfig& config);
};

// Every parameter, in the order the launch file's reader reads them (its first bad key is the
// one refused).
std::span<const Parameter> parameters();
// The parameter of `key` (std::logic_error for one that is none: a bug).
const Parameter& parameter(std::string_view key);
// Its range as the help and the docs write it: "0-200 kg", "1-1000"; "" for text and booleans.
std::string range_text(const Parameter& p);
// The launch as a launch file (what --print-config prints, and --config reads back to the same
// launch): every parameter under its table, paths absolute.
std::string launch_file_text(const LaunchConfig& config);
// The docs' table of the parameters (docs/architecture.md holds it verbatim; tested).
std::string parameters_markdown();

}  // namespace quell::app
