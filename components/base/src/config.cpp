#include "quell/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>

namespace quell {

namespace {

constexpr std::string_view kSetOrigin = "--set ";

std::string where(const std::string& name, const toml::node& node) {
  const auto& source = node.source();
  // A value from the command line: its assignment, not the file's line.
  if (source.path && source.path->starts_with(kSetOrigin)) return *source.path;
  return name + ":" + std::to_string(source.begin.line);
}

bool bare_key(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

void collect_leaves(const toml::table& table, const std::string& prefix,
                    std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      collect_leaves(*sub, path, out);
    } else {
      out.emplace_back(path, &node);
    }
  }
}

}  // namespace

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

namespace {
// Optimal string alignment distance (a swap of two neighbours counts one), on lower-cased text.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}
}  // namespace

std::string did_you_mean(std::string_view name, const std::vector<std::string>& known) {
  const std::size_t allowed = name.size() >= 5 ? 2 : 1;
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_distance) {
      best = k;
      best_distance = d;
    }
  }
  return best.empty() || best == name ? std::string() : " (did you mean " + best + "?)";
}

std::string closed_range(double min, double max, std::string_view unit) {
  return "[" + number_text(min) + ", " + number_text(max) + "]" + (unit.empty() ? "" : " " + std::string(unit));
}

ConfigReader::ConfigReader(const std::string& path) : name_(path) {
  // Why a file cannot be read, in the system's words (toml++ says only that it could not).
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw ConfigError(path + ": is a folder, not a file");
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    throw ConfigError(path + ": cannot be read: " + std::strerror(errno));
  }
  try {
    table_ = std::make_unique<toml::table>(toml::parse_file(path));
  } catch (const toml::parse_error& e) {
    const auto& source = e.source();
    throw ConfigError(path + ":" + std::to_string(source.begin.line) + ": " + std::string(e.description()));
  }
}

ConfigReader::ConfigReader(std::string_view text, std::string name) : name_(std::move(name)) {
  try {
    table_ = std::make_unique<toml::table>(toml::parse(text, name_));
  } catch (const toml::parse_error& e) {
    throw ConfigError(name_ + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

ConfigReader::~ConfigReader() = default;

// The number at `key`, or nullopt when absent; `range` is for the type error's text.
std::optional<std::pair<double, const toml::node*>> ConfigReader::read_number(std::string_view key,
                                                                              const std::string& range) {
  known_.insert(std::string(key));
  const toml::node* node = table_->at_path(key).node();
  if (node == nullptr) return std::nullopt;
  if (const auto* f = node->as_floating_point()) return std::pair{f->get(), node};
  if (const auto* i = node->as_integer()) return std::pair{static_cast<double>(i->get()), node};
  throw ConfigError(where(name_, *node) + ": " + std::string(key) + " must be a number in " + range);
}

void ConfigReader::number(std::string_view key, double& value, double min, double max, std::string_view unit) {
  const std::string range = closed_range(min, max, unit);
  const auto found = read_number(key, range);
  if (!found) return;
  const auto [v, node] = *found;
  if (!std::isfinite(v) || v < min || v > max) {
    throw ConfigError(where(name_, *node) + ": " + std::string(key) + " = " + number_text(v) +
                      " is out of range: allowed " + range);
  }
  value = v;
}

void ConfigReader::positive(std::string_view key, double& value, double max, std::string_view unit) {
  const std::string range = "(0, " + number_text(max) + "]" + (unit.empty() ? "" : " " + std::string(unit));
  const auto found = read_number(key, range);
  if (!found) return;
  const auto [v, node] = *found;
  if (!std::isfinite(v) || !(v > 0) || v > max) {
    throw ConfigError(where(name_, *node) + ": " + std::string(key) + " = " + number_text(v) +
                      " is out of range: allowed " + range);
  }
  value = v;
}

void ConfigReader::integer(std::string_view key, int64_t& value, int64_t min, int64_t max) {
  known_.insert(std::string(key));
  const toml::node* node = table_->at_path(key).node();
  if (node == nullptr) return;
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const auto* i = node->as_integer();
  if (i == nullptr)
    throw ConfigError(where(name_, *node) + ": " + std::string(key) + " must be an integer in " + range);
  if (i->get() < min || i->get() > max) {
    throw ConfigError(where(name_, *node) + ": " + std::string(key) + " = " + std::to_string(i->get()) +
                      " is out of range: allowed " + range);
  }
  value = i->get();
}

void ConfigReader::text(std::string_view key, std::string& value, std::size_t max_length) {
  known_.insert(std::string(key));
  const toml::node* node = table_->at_path(key).node();
  if (node == nullptr) return;
  const auto* str = node->as_string();
  if (str == nullptr) throw ConfigError(where(name_, *node) + ": " + std::string(key) + " must be a string");
  if (str->get().size() > max_length) {
    throw ConfigError(where(name_, *node) + ": " + std::string(key) + " is longer than " + std::to_string(max_length) +
                      " characters");
  }
  value = str->get();
}

void ConfigReader::boolean(std::string_view key, bool& value) {
  known_.insert(std::string(key));
  const toml::node* node = table_->at_path(key).node();
  if (node == nullptr) return;
  const auto* b = node->as_boolean();
  if (b == nullptr) throw ConfigError(where(name_, *node) + ": " + std::string(key) + " must be true or false");
  value = b->get();
}

namespace {
double element(const toml::node& node, const std::string& name, const std::string& what, double min, double max,
               const std::string& range) {
  double v = 0;
  if (const auto* f = node.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    throw ConfigError(where(name, node) + ": " + what + " must be a number in " + range);
  }
  if (!std::isfinite(v) || v < min || v > max) {
    throw ConfigError(where(name, node) + ": " + what + " = " + number_text(v) + " is out of range: allowed " + range);
  }
  return v;
}
std::string count_text(std::size_t lo, std::size_t hi) {
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
}
}  // namespace

void ConfigReader::numbers(std::string_view key, std::vector<double>& values, std::size_t min_count,
                           std::size_t max_count, double min, double max, std::string_view unit) {
  known_.insert(std::string(key));
  const toml::node* node = table_->at_path(key).node();
  if (node == nullptr) return;
  const std::string range = closed_range(min, max, unit);
  const std::string k(key);
  std::vector<double> out;
  if (const auto* array = node->as_array()) {
    for (std::size_t i = 0; i < array->size(); ++i) {
      out.push_back(element(*array->get(i), name_, k + "[" + std::to_string(i) + "]", min, max, range));
    }
  } else if (min_count == 1) {
    out.push_back(element(*node, name_, k, min, max, range));
  } else {
    throw ConfigError(where(name_, *node) + ": " + k + " must be an array of " + count_text(min_count, max_count) +
                      " numbers");
  }
  if (out.size() < min_count || out.size() > max_count) {
    throw ConfigError(where(name_, *node) + ": " + k + " must have " + count_text(min_count, max_count) +
                      " entries, got " + std::to_string(out.size()));
  }
  values = std::move(out);
}

void ConfigReader::number_rows(std::string_view key, std::vector<std::vector<double>>& rows, std::size_t min_rows,
                               std::size_t max_rows, std::size_t columns, double min, double max,
                               std::string_view unit) {
  known_.insert(std::string(key));
  const toml::node* node = table_->at_path(key).node();
  if (node == nullptr) return;
  const std::string range = closed_range(min, max, unit);
  const std::string k(key);
  const auto* array = node->as_array();
  if (array == nullptr) {
    throw ConfigError(where(name_, *node) + ": " + k + " must be an array of rows of " + std::to_string(columns) +
                      " numbers");
  }
  std::vector<std::vector<double>> out;
  for (std::size_t r = 0; r < array->size(); ++r) {
    const toml::node& row_node = *array->get(r);
    const auto* row = row_node.as_array();
    if (row == nullptr || row->size() != columns) {
      throw ConfigError(where(name_, row_node) + ": " + k + "[" + std::to_string(r) + "] must be a row of " +
                        std::to_string(columns) + " numbers");
    }
    std::vector<double> values;
    for (std::size_t c = 0; c < columns; ++c) {
      values.push_back(
          element(*row->get(c), name_, k + "[" + std::to_string(r) + "][" + std::to_string(c) + "]", min, max, range));
    }
    out.push_back(std::move(values));
  }
  if (out.size() < min_rows || out.size() > max_rows) {
    throw ConfigError(where(name_, *node) + ": " + k + " must have " + count_text(min_rows, max_rows) + " rows, got " +
                      std::to_string(out.size()));
  }
  rows = std::move(out);
}

bool ConfigReader::has(std::string_view key) const { return table_->at_path(key).node() != nullptr; }

std::string ConfigReader::origin(std::string_view key) const {
  const toml::node* node = table_->at_path(key).node();
  return node != nullptr ? where(name_, *node) : name_;
}

bool ConfigReader::holds_text(std::string_view key) const {
  const toml::node* node = table_->at_path(key).node();
  return node != nullptr && node->is_string();
}

void ConfigReader::set(std::string_view assignment) {
  const std::string origin = std::string(kSetOrigin) + std::string(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) throw ConfigError(origin + ": expected KEY=VALUE (e.g. run.dt_s=0.002)");
  const std::string_view key = trim(assignment.substr(0, eq)), value = trim(assignment.substr(eq + 1));
  std::vector<std::string_view> parts;
  for (std::string_view rest = key;;) {
    const auto dot = rest.find('.');
    parts.push_back(rest.substr(0, dot));
    if (dot == std::string_view::npos) break;
    rest.remove_prefix(dot + 1);
  }
  for (const auto part : parts) {
    if (!bare_key(part))
      throw ConfigError(origin + ": '" + std::string(key) + "' is no key (letters, digits, _ and - between dots)");
  }
  // The value as TOML, else as text (a literal string, which holds anything but ' and newlines).
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + std::string(value), origin);
  } catch (const toml::parse_error&) {
    if (value.find('\'') != std::string_view::npos || value.find('\n') != std::string_view::npos)
      throw ConfigError(origin + ": the value is neither TOML nor plain text (quote it as a TOML string)");
    parsed = toml::parse("v = '" + std::string(value) + "'", origin);
  }
  toml::table* table = table_.get();
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* next = table->get(parts[i]);
    if (next == nullptr) next = &table->insert(parts[i], toml::table{}).first->second;
    table = next->as_table();
    if (table == nullptr) throw ConfigError(origin + ": " + std::string(parts[i]) + " is a value, not a table");
  }
  const toml::node* old = table->get(parts.back());
  if (old != nullptr && old->is_table())
    throw ConfigError(origin + ": " + std::string(key) + " is a table, not a value");
  // A key the file holds as text takes the value as text: run.trajectory=2 is the trajectory
  // "2", not the integer 2 (which the reader would refuse as the wrong type).
  if (old != nullptr && old->is_string() && !parsed.get("v")->is_string() &&
      value.find('\'') == std::string_view::npos && value.find('\n') == std::string_view::npos) {
    parsed = toml::parse("v = '" + std::string(value) + "'", origin);
  }
  table->insert_or_assign(parts.back(), std::move(*parsed.get("v")));
}

void ConfigReader::reject_unknown_keys() const {
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  collect_leaves(*table_, "", leaves);
  for (const auto& [path, node] : leaves) {
    if (!known_.contains(path)) {
      throw ConfigError(where(name_, *node) + ": unknown key '" + path + "'" +
                        did_you_mean(path, {known_.begin(), known_.end()}));
    }
  }
}

void ConfigReader::require(std::string_view key, std::string_view what) {
  known_.insert(std::string(key));
  if (has(key)) return;
  std::string message = name_ + ": " + std::string(key) + " is missing (" + std::string(what) + ")";
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  collect_leaves(*table_, "", leaves);
  for (const auto& [path, node] : leaves) {
    if (!known_.contains(path) && !did_you_mean(path, {std::string(key)}).empty()) {
      message += "; line " + std::to_string(node->source().begin.line) + " has '" + path + "': did you mean " +
                 std::string(key) + "?";
      break;
    }
  }
  throw ConfigError(message);
}

}  // namespace quell
