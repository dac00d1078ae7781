// Strict TOML configuration files: every key a component reads is declared with its range and
// unit; a key nobody reads, a wrong type, a value out of range or not finite is a ConfigError
// naming the file, line, key and allowed range. (toml++ parses; this adds the schema.)
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace quell {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The text of messages about values, one style everywhere: a number in six significant digits,
// "[min, max] unit" for an allowed range, a field without the spaces and tabs around it.
std::string number_text(double v);
std::string closed_range(double min, double max, std::string_view unit);
std::string_view trim(std::string_view s);
// " (did you mean NAME?)" for the known name nearest a misspelt one (the same but for case, or
// at most two letters changed, added, dropped or swapped, one in a name under five letters),
// else "".
std::string did_you_mean(std::string_view name, const std::vector<std::string>& known);

class ConfigReader {
 public:
  // Parses `path`; a missing file or a syntax error is a ConfigError.
  explicit ConfigReader(const std::string& path);
  // Parses TOML text (tests; `name` stands for the file in messages).
  ConfigReader(std::string_view text, std::string name);
  ~ConfigReader();

  // `--set KEY=VALUE`: sets the dotted KEY as if the file held it (tables made as needed), before
  // any key is read. VALUE is TOML (0.002, true, "text", [1, 2]); what TOML does not read is
  // taken as text (run.mode=none,zv). A message about such a key names "--set KEY=VALUE" in
  // place of the file and line; a KEY that is no key path, or runs through a value, is refused.
  void set(std::string_view assignment);
  ConfigReader(const ConfigReader&) = delete;
  ConfigReader& operator=(const ConfigReader&) = delete;

  // If the dotted `key` is present, checks it and stores it into `value`; otherwise leaves
  // `value` (the default) alone. Integers are accepted for real numbers.
  void number(std::string_view key, double& value, double min, double max, std::string_view unit);
  // As number(), but the value must be above `min`, not equal to it.
  void positive(std::string_view key, double& value, double max, std::string_view unit);
  void integer(std::string_view key, int64_t& value, int64_t min, int64_t max);
  void text(std::string_view key, std::string& value, std::size_t max_length);
  void boolean(std::string_view key, bool& value);
  // An array of numbers, each in [min, max], with a count in [min_count, max_count]; a single
  // number is accepted as an array of one when min_count is 1.
  void numbers(std::string_view key, std::vector<double>& values, std::size_t min_count, std::size_t max_count,
               double min, double max, std::string_view unit);
  // An array of rows of exactly `columns` numbers each.
  void number_rows(std::string_view key, std::vector<std::vector<double>>& rows, std::size_t min_rows,
                   std::size_t max_rows, std::size_t columns, double min, double max, std::string_view unit);
  [[nodiscard]] bool has(std::string_view key) const;
  // The key is present and holds a string (a key that takes a name or a number reads it as one).
  [[nodiscard]] bool holds_text(std::string_view key) const;
  // Where a present key was given, as messages name it: "FILE:LINE", or its "--set KEY=VALUE".
  [[nodiscard]] std::string origin(std::string_view key) const;

  // Throws ConfigError for the first key present in the file that no call above asked for,
  // with the nearest key asked for when it looks misspelt.
  void reject_unknown_keys() const;
  // A key that must be present: absent, "FILE: KEY is missing (WHAT)", and, when the file holds
  // an unknown key that looks like it misspelt, says where and which.
  void require(std::string_view key, std::string_view what);

  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  std::optional<std::pair<double, const toml::node*>> read_number(std::string_view key, const std::string& range);

  std::string name_;
  std::unique_ptr<toml::table> table_;
  std::set<std::string> known_;
};

}  // namespace quell
