// Command-line numbers read as a user means them. CLI11 converts integers with base 0
// (strtoll): "010" is read as octal 8 and "0x10" as 16, and a value past the type's range
// saturates (2^63 becomes INT64_MAX) without an error; its strtold reads "0x10" as 16.0. Each
// would silently run something other than what was typed.
#pragma once

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <type_traits>

namespace quell {

// A transform for an integer option of type T: decimal digits only (a leading '-' where T is
// signed), within T's range; the text is passed on without leading zeros, so that CLI11's own
// conversion reads the same value.
template <typename T>
CLI::Validator decimal() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if constexpr (std::is_unsigned_v<T>) {
          if (!text.empty() && text.front() == '-') return "'" + text + "' must not be negative";
        }
        T value{};
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value, 10);
        if (error == std::errc::result_out_of_range) return "'" + text + "' is out of range";
        if (text.empty() || error != std::errc() || stop != end) return "'" + text + "' is not a decimal integer";
        text = std::to_string(value);
        return {};
      },
      "");  // no description: CLI11 would append it to the option's type in --help
}

// A transform for a floating-point option: a finite decimal number (digits, point, exponent),
// no hex, no nan or inf (CLI::Range lets a NaN through: both its comparisons are false). Its
// range is the option's own check.
inline CLI::Validator decimal_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value{};
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value, std::chars_format::general);
        if (error == std::errc::result_out_of_range) return "'" + text + "' is out of range";
        if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value))
          return "'" + text + "' is not a finite decimal number";
        return {};
      },
      "");  // no description: CLI11 would append it to the option's type in --help
}

}  // namespace quell
