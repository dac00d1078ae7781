#include "quell/app/parameters.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "quell/app/launch_config.hpp"
#include "quell/limits.hpp"

namespace quell::app {

using namespace campaign;

namespace {

// Readers by type: into a field of the launch.
template <auto Field>
void read_text(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  r.text(p.key, c.*Field, static_cast<std::size_t>(p.max));
}
void read_number_into(ConfigReader& r, const Parameter& p, double& v) { r.number(p.key, v, p.min, p.max, p.unit); }
template <class Target>
void read_integer_into(ConfigReader& r, const Parameter& p, Target& v) {
  int64_t value = static_cast<int64_t>(v);
  r.integer(p.key, value, static_cast<int64_t>(p.min), p.max >= 9.2e18 ? INT64_MAX : static_cast<int64_t>(p.max));
  v = static_cast<Target>(value);
}

void read_trajectory(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  r.text(p.key, c.campaign.trajectory_label, static_cast<std::size_t>(p.max));
}
void read_payload(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  read_number_into(r, p, c.campaign.payload_kg);
}
void read_seed(ConfigReader& r, const Parameter& p, LaunchConfig& c) { read_integer_into(r, p, c.campaign.seed); }
void read_deployment(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  r.text(p.key, c.campaign.deployment, static_cast<std::size_t>(p.max));
}
void read_trials(ConfigReader& r, const Parameter& p, LaunchConfig& c) { read_integer_into(r, p, c.list_trials); }
void read_dt(ConfigReader& r, const Parameter& p, LaunchConfig& c) { read_number_into(r, p, c.campaign.dt_s); }
void read_window(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  read_number_into(r, p, c.campaign.residual_window_s);
}
void read_domain(ConfigReader& r, const Parameter& p, LaunchConfig& c) { read_integer_into(r, p, c.domain); }
void read_robot(ConfigReader& r, const Parameter& p, LaunchConfig& c) { read_integer_into(r, p, c.campaign.robot); }
void read_secure(ConfigReader& r, const Parameter& p, LaunchConfig& c) { r.boolean(p.key, c.secure); }
void read_stall(ConfigReader& r, const Parameter& p, LaunchConfig& c) { read_integer_into(r, p, c.stall_timeout_ms); }
void read_plots(ConfigReader& r, const Parameter& p, LaunchConfig& c) { r.boolean(p.key, c.plots); }
void read_improvement(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  read_number_into(r, p, c.campaign.list.improvement);
}
void read_t2_band(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  read_number_into(r, p, c.campaign.list.t2_band);
}

void read_fixed_ist(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  std::vector<double> fixed;
  r.numbers(p.key, fixed, 0, 3, p.min, p.max, p.unit);
  for (double axis : fixed) {
    if (axis != std::floor(axis))
      throw ConfigError(r.name() + ": " + std::string(p.key) + ": axis numbers are 1, 2 or 3, got " +
                        std::to_string(axis));
    c.campaign.list_fixed_ist[static_cast<std::size_t>(axis) - 1] = true;
  }
}

// A user's own Step 1: one value for every axis, or one per axis.
void read_per_axis(ConfigReader& r, const Parameter& p, std::array<std::optional<double>, 3>& target) {
  std::vector<double> v;
  r.numbers(p.key, v, 1, 3, p.min, p.max, p.unit);
  if (v.size() == 2)
    throw ConfigError(r.name() + ": " + std::string(p.key) + ": one value for every axis, or one per axis (3)");
  for (std::size_t i = 0; i < v.size() && !v.empty(); ++i) target[i] = v[i];
  if (v.size() == 1) target[1] = target[2] = v[0];
}
void read_initial_a1(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  read_per_axis(r, p, c.campaign.list_initial_a1);
}
void read_initial_t2(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  read_per_axis(r, p, c.campaign.list_initial_t2_s);
}

// [mlist] max_delay: a standard shaper's name (its duration at the lowest identified mode) or
// seconds, as a number or as text (--set over the file's text value gives text).
void read_mlist_delay(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  MlistDelay& delay = c.campaign.mlist_delay;
  const std::string range = closed_range(p.min, p.max, p.unit);
  std::string names;
  for (auto kind : shaper::shaper_kinds()) {
    if (kind != shaper::ShaperKind::kNone) names += std::string(names.empty() ? "" : ", ") + shaper::to_string(kind);
  }
  if (!r.holds_text(p.key)) {
    double seconds = 0;
    const bool given = r.has(p.key);
    r.number(p.key, seconds, p.min, p.max, p.unit);
    if (given) delay.seconds = seconds;
    return;
  }
  std::string text;
  r.text(p.key, text, 64);
  for (auto kind : shaper::shaper_kinds()) {
    if (kind != shaper::ShaperKind::kNone && text == shaper::to_string(kind)) {
      delay.shaper = kind;
      return;
    }
  }
  double seconds = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seconds);
  if (error != std::errc() || end != text.data() + text.size())
    throw ConfigError(r.origin(p.key) + ": " + std::string(p.key) + " = \"" + text + "\": a standard shaper (" + names +
                      ": its duration at the lowest identified mode) or seconds " + range);
  if (!std::isfinite(seconds) || seconds < p.min || seconds > p.max)
    throw ConfigError(r.origin(p.key) + ": " + std::string(p.key) + " = " + text + " s is out of range: allowed " +
                      range);
  delay.seconds = seconds;
}

// Values as TOML writes them: text quoted (escaped), numbers exact (the shortest text that reads
// back the same), lists in brackets.
std::string toml_text(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", ch);
      out += b;
      continue;
    }
    out += ch;
  }
  return out + "\"";
}
std::string shortest(double v) {
  char b[40];
  const auto end = std::to_chars(b, b + sizeof b, v).ptr;
  std::string text(b, end);
  // A whole number stays a float for TOML (120.0): the key reads numbers, integers too.
  return text;
}
std::string toml_bool(bool v) { return v ? "true" : "false"; }
std::string per_axis(const std::array<std::optional<double>, 3>& v) {
  if (!v[0] && !v[1] && !v[2]) return "";
  std::string out = "[";
  for (int i = 0; i < 3; ++i) out += (i ? ", " : "") + shortest(v[i].value_or(0));
  return out + "]";
}
std::string fixed_axes(const std::array<bool, 3>& fixed) {
  std::string out = "[";
  for (int i = 0; i < 3; ++i) {
    if (fixed[i]) out += (out.size() > 1 ? ", " : "") + std::to_string(i + 1);
  }
  return out + "]";
}
std::string delay_of(const MlistDelay& d) {
  return d.seconds ? shortest(*d.seconds) : toml_text(shaper::to_string(d.shaper));
}

constexpr double kPath = 4096;  // a path's longest text

const Parameter kParameters[] = {
    {"run.trajectory", ParameterType::kText, "", 0, kPath, "--trajectory", "\"1\"",
     "1 or 2 (the paper's Table 3), or a trajectory file", read_trajectory,
     [](const LaunchConfig& c) { return toml_text(c.campaign.trajectory_label); }},
    {"run.payload_kg", ParameterType::kNumber, "kg", 0, limits::kMaxPayload_kg, "--payload", "120.0",
     "payload at the tip (the robot is rated for 120)", read_payload,
     [](const LaunchConfig& c) { return shortest(c.campaign.payload_kg); }},
    {"run.seed", ParameterType::kInteger, "", 0, 9223372036854775807.0, "--seed", "1",
     "fixes every random source (the accelerometer's noise)", read_seed,
     [](const LaunchConfig& c) { return std::to_string(c.campaign.seed); }},
    {"run.mode", ParameterType::kText, "", 0, 256, "--mode", "\"all\"",
     "all, or a comma list of modes (the baseline none always runs first)", read_text<&LaunchConfig::mode>,
     [](const LaunchConfig& c) { return toml_text(c.mode); }},
    {"run.deployment", ParameterType::kText, "", 0, 16, "--deployment", "\"processes\"",
     "processes (five on loopback), single (one process, no DDS), netns (three network namespaces; root)",
     read_deployment, [](const LaunchConfig& c) { return toml_text(c.campaign.deployment); }},
    {"run.trials", ParameterType::kInteger, "", static_cast<double>(limits::kMinTrials),
     static_cast<double>(limits::kMaxTrials), "--trials", "10",
     "LIST's and MLIST's trial budget each, the final trial on the best shaper included", read_trials,
     [](const LaunchConfig& c) { return std::to_string(c.list_trials); }},
    {"run.dt_s", ParameterType::kNumber, "s", limits::kMinDt_s, limits::kMaxDt_s, "", "0.001", "control period",
     read_dt, [](const LaunchConfig& c) { return shortest(c.campaign.dt_s); }},
    {"run.residual_window_s", ParameterType::kNumber, "s", limits::kMinWindow_s, limits::kMaxWindow_s, "", "1.5",
     "t_f - t_i; t_i is the end of the unshaped reference motion", read_window,
     [](const LaunchConfig& c) { return shortest(c.campaign.residual_window_s); }},
    {"run.out", ParameterType::kText, "", 0, kPath, "--out", "\"../out\"",
     "output folder (the key's value relative to the launch file, the flag's to the working directory)",
     read_text<&LaunchConfig::out_dir>, [](const LaunchConfig& c) { return toml_text(c.out_dir); }},
    {"run.external", ParameterType::kText, "", 0, 256, "--external", "\"\"",
     "processes deployment: components played from outside, not started (plant, servo, shaper, accel)",
     read_text<&LaunchConfig::external_list>, [](const LaunchConfig& c) { return toml_text(c.external_list); }},
    {"run.shaper", ParameterType::kText, "", 0, kPath, "--shaper", "\"\"",
     "a shaper file (shaper.toml) run as mode given, after the other modes", read_text<&LaunchConfig::shaper_file>,
     [](const LaunchConfig& c) { return toml_text(c.shaper_file); }},
    {"dds.domain", ParameterType::kInteger, "", 0, limits::kMaxDomainId, "", "0", "DDS domain id", read_domain,
     [](const LaunchConfig& c) { return std::to_string(c.domain); }},
    {"dds.robot", ParameterType::kInteger, "", 0, 1000000, "", "0", "the topics' key", read_robot,
     [](const LaunchConfig& c) { return std::to_string(c.campaign.robot); }},
    {"dds.secure", ParameterType::kBoolean, "", 0, 0, "--secure", "false",
     "DDS Security (docs/security.md); not with single", read_secure,
     [](const LaunchConfig& c) { return toml_bool(c.secure); }},
    {"dds.stall_timeout_ms", ParameterType::kInteger, "ms", limits::kMinStallTimeout_ms, limits::kMaxStallTimeout_ms,
     "", "1000", "a peer silent this long has stalled or died", read_stall,
     [](const LaunchConfig& c) { return std::to_string(c.stall_timeout_ms); }},
    {"files.plant", ParameterType::kText, "", 0, kPath, "", "\"plant.toml\"",
     "the robot model's parameters, relative to the file", read_text<&LaunchConfig::plant_config>,
     [](const LaunchConfig& c) { return toml_text(c.plant_config); }},
    {"files.servo", ParameterType::kText, "", 0, kPath, "", "\"servo.toml\"", "the servo's gains",
     read_text<&LaunchConfig::servo_config>, [](const LaunchConfig& c) { return toml_text(c.servo_config); }},
    {"files.accel", ParameterType::kText, "", 0, kPath, "", "\"accel.toml\"", "the accelerometer emulator",
     read_text<&LaunchConfig::accel_config>, [](const LaunchConfig& c) { return toml_text(c.accel_config); }},
    {"list.fixed_ist_axes", ParameterType::kNumbers, "", 1, 3, "", "[]",
     "axes (1-3) held at conventional IST while the others learn", read_fixed_ist,
     [](const LaunchConfig& c) { return fixed_axes(c.campaign.list_fixed_ist); }},
    {"list.initial_a1", ParameterType::kNumbers, "", 0.5, 1.0, "", "",
     "a user's own Step 1 instead of eq. 16: A1 for every axis, or one per axis", read_initial_a1,
     [](const LaunchConfig& c) { return per_axis(c.campaign.list_initial_a1); }},
    {"list.initial_t2_s", ParameterType::kNumbers, "s", 0.001, 10.0, "", "",
     "and instead of eq. 17: T2, for every axis or one per axis", read_initial_t2,
     [](const LaunchConfig& c) { return per_axis(c.campaign.list_initial_t2_s); }},
    {"list.improvement", ParameterType::kNumber, "", 0, 0.5, "", "0.03",
     "LIST has converged when a T2 and an A1 phase improve M_axis less (relative)", read_improvement,
     [](const LaunchConfig& c) { return shortest(c.campaign.list.improvement); }},
    {"list.t2_band", ParameterType::kNumber, "", 0.05, 0.9, "", "0.4", "T2 stays within (1 +- band) x its eq. 17 value",
     read_t2_band, [](const LaunchConfig& c) { return shortest(c.campaign.list.t2_band); }},
    {"mlist.max_delay", ParameterType::kShaperOrSeconds, "s", limits::kMinMlistDelay_s, limits::kMaxMlistDelay_s, "",
     "\"3hump_ei\"",
     "the delay MLIST's shaper may add: a standard shaper (its duration at the lowest identified mode) or seconds",
     read_mlist_delay, [](const LaunchConfig& c) { return delay_of(c.campaign.mlist_delay); }},
    {"mlist.start", ParameterType::kText, "", 0, kPath, "--mlist-start", "\"\"",
     "MLIST's warm start: a shaper file whose FIRs its first trial runs instead of the fit",
     read_text<&LaunchConfig::mlist_start_file>, [](const LaunchConfig& c) { return toml_text(c.mlist_start_file); }},
    {"report.plots", ParameterType::kBoolean, "", 0, 0, "--plots", "true",
     "draw the report (PNG plots, report.md) after the launch", read_plots,
     [](const LaunchConfig& c) { return toml_bool(c.plots); }},
};

std::string number_or_integer(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<int64_t>(v));
  if (v >= 9.2e18) return "2^63 - 1";
  return number_text(v);
}

const char* type_name(ParameterType t) {
  switch (t) {
    case ParameterType::kText:
      return "text";
    case ParameterType::kNumber:
      return "number";
    case ParameterType::kInteger:
      return "integer";
    case ParameterType::kBoolean:
      return "boolean";
    case ParameterType::kNumbers:
      return "numbers";
    case ParameterType::kShaperOrSeconds:
      return "shaper or number";
  }
  return "?";
}

}  // namespace

std::span<const Parameter> parameters() { return kParameters; }

const Parameter& parameter(std::string_view key) {
  for (const auto& p : kParameters) {
    if (p.key == key) return p;
  }
  throw std::logic_error("no launch parameter " + std::string(key));
}

std::string range_text(const Parameter& p) {
  switch (p.type) {
    case ParameterType::kText:
    case ParameterType::kBoolean:
      return "";
    case ParameterType::kInteger:
      return number_or_integer(p.min) + "-" + number_or_integer(p.max) +
             (p.unit.empty() ? "" : " " + std::string(p.unit));
    default:
      return number_or_integer(p.min) + "-" + number_or_integer(p.max) +
             (p.unit.empty() ? "" : " " + std::string(p.unit));
  }
}

std::string launch_file_text(const LaunchConfig& config) {
  std::string out;
  std::string_view section;
  for (const auto& p : kParameters) {
    const auto dot = p.key.find('.');
    if (p.key.substr(0, dot) != section) {
      section = p.key.substr(0, dot);
      out += (out.empty() ? "" : "\n") + std::string("[") + std::string(section) + "]\n";
    }
    const std::string value = p.write(config);
    const std::string leaf(p.key.substr(dot + 1));
    out += value.empty() ? "# " + leaf + " is not set\n" : leaf + " = " + value + "\n";
  }
  return out;
}

std::string parameters_markdown() {
  std::string out = "| key | flag | type | range | default | what it sets |\n|---|---|---|---|---|---|\n";
  for (const auto& p : kParameters) {
    const auto code = [](std::string_view s) { return s.empty() ? std::string() : "`" + std::string(s) + "`"; };
    out += "| " + code(p.key) + " | " + code(p.flag) + " | " + type_name(p.type) + " | " + range_text(p) + " | " +
           code(p.default_text) + " | " + std::string(p.help) + " |\n";
  }
  return out;
}

}  // namespace quell::app
