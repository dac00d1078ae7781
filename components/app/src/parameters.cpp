#include "quell/app/parameters.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include "quell/app/launch_config.hpp"
#include "quell/limits.hpp"

namespace quell::app {

using namespace campaign;

namespace {

// A field of the launch by its member path (&LaunchConfig::campaign, &CampaignConfig::dt_s): a fold of .* over it.
template <auto... Path>
auto& field(LaunchConfig& c) {
  return (c.*....*Path);
}
template <auto... Path>
const auto& field(const LaunchConfig& c) {
  return (c.*....*Path);
}

// Readers by type, into the field of their path.
template <auto... Path>
void read_text(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  r.text(p.key, field<Path...>(c), static_cast<std::size_t>(p.max));
}
template <auto... Path>
void read_number(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  r.number(p.key, field<Path...>(c), p.min, p.max, p.unit);
}
template <auto... Path>
void read_integer(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  auto& target = field<Path...>(c);
  int64_t value = static_cast<int64_t>(target);
  r.integer(p.key, value, static_cast<int64_t>(p.min), p.max >= 9.2e18 ? INT64_MAX : static_cast<int64_t>(p.max));
  target = static_cast<std::remove_reference_t<decltype(target)>>(value);
}
template <auto... Path>
void read_boolean(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  r.boolean(p.key, field<Path...>(c));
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
template <auto... Path>
void read_initial(ConfigReader& r, const Parameter& p, LaunchConfig& c) {
  read_per_axis(r, p, field<Path...>(c));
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
  return {b, std::to_chars(b, b + sizeof b, v).ptr};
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
// Seconds as a number, a shaper's name as text.
std::string delay_of(const MlistDelay& d) { return d.seconds ? d.text() : toml_text(d.text()); }

// Writers by type, from the field of their path.
template <auto... Path>
std::string write_text(const LaunchConfig& c) {
  return toml_text(field<Path...>(c));
}
template <auto... Path>
std::string write_number(const LaunchConfig& c) {
  return shortest(field<Path...>(c));
}
template <auto... Path>
std::string write_integer(const LaunchConfig& c) {
  return std::to_string(field<Path...>(c));
}
template <auto... Path>
std::string write_boolean(const LaunchConfig& c) {
  return toml_bool(field<Path...>(c));
}

// A row of each plain type: its field's path once, its reader and writer from it.
template <auto... Path>
constexpr Parameter text_row(std::string_view key, double max_length, std::string_view flag, std::string_view def,
                             std::string_view help) {
  return {key, ParameterType::kText, "", 0, max_length, flag, def, help, read_text<Path...>, write_text<Path...>};
}
template <auto... Path>
constexpr Parameter number_row(std::string_view key, std::string_view unit, double min, double max,
                               std::string_view flag, std::string_view def, std::string_view help) {
  return {key, ParameterType::kNumber, unit, min, max, flag, def, help, read_number<Path...>, write_number<Path...>};
}
template <auto... Path>
constexpr Parameter integer_row(std::string_view key, std::string_view unit, double min, double max,
                                std::string_view flag, std::string_view def, std::string_view help) {
  return {key, ParameterType::kInteger, unit, min, max, flag, def, help, read_integer<Path...>, write_integer<Path...>};
}
template <auto... Path>
constexpr Parameter boolean_row(std::string_view key, std::string_view flag, std::string_view def,
                                std::string_view help) {
  return {key, ParameterType::kBoolean, "", 0, 0, flag, def, help, read_boolean<Path...>, write_boolean<Path...>};
}

constexpr auto kCampaign = &LaunchConfig::campaign;

constexpr double kPath = 4096;  // a path's longest text

const Parameter kParameters[] = {
    text_row<kCampaign, &CampaignConfig::trajectory_label>("run.trajectory", kPath, "--trajectory", "\"1\"",
                                                           "1 or 2 (the paper's Table 3), or a trajectory file"),
    number_row<kCampaign, &CampaignConfig::payload_kg>("run.payload_kg", "kg", 0, limits::kMaxPayload_kg, "--payload",
                                                       "120.0", "payload at the tip (the robot is rated for 120)"),
    integer_row<kCampaign, &CampaignConfig::seed>("run.seed", "", 0, 9223372036854775807.0, "--seed", "1",
                                                  "fixes every random source (the accelerometer's noise)"),
    text_row<&LaunchConfig::mode>("run.mode", 256, "--mode", "\"all\"",
                                  "all, or a comma list of modes (the baseline none always runs first)"),
    text_row<kCampaign, &CampaignConfig::deployment>(
        "run.deployment", 16, "--deployment", "\"processes\"",
        "processes (five on loopback), single (one process, no DDS), netns (three network namespaces; root)"),
    integer_row<&LaunchConfig::list_trials>(
        "run.trials", "", static_cast<double>(limits::kMinTrials), static_cast<double>(limits::kMaxTrials), "--trials",
        "10", "LIST's and MLIST's trial budget each, the final trial on the best shaper included"),
    number_row<kCampaign, &CampaignConfig::dt_s>("run.dt_s", "s", limits::kMinDt_s, limits::kMaxDt_s, "", "0.001",
                                                 "control period"),
    number_row<kCampaign, &CampaignConfig::residual_window_s>(
        "run.residual_window_s", "s", limits::kMinWindow_s, limits::kMaxWindow_s, "", "1.5",
        "t_f - t_i; t_i is the end of the unshaped reference motion"),
    text_row<&LaunchConfig::out_dir>(
        "run.out", kPath, "--out", "\"../out\"",
        "output folder (the key's value relative to the launch file, the flag's to the working directory)"),
    text_row<&LaunchConfig::external_list>(
        "run.external", 256, "--external", "\"\"",
        "processes deployment: components played from outside, not started (plant, servo, shaper, accel)"),
    text_row<&LaunchConfig::shaper_file>("run.shaper", kPath, "--shaper", "\"\"",
                                         "a shaper file (shaper.toml) run as mode given, after the other modes"),
    integer_row<&LaunchConfig::domain>("dds.domain", "", 0, limits::kMaxDomainId, "", "0", "DDS domain id"),
    integer_row<kCampaign, &CampaignConfig::robot>("dds.robot", "", 0, 1000000, "", "0", "the topics' key"),
    boolean_row<&LaunchConfig::secure>("dds.secure", "--secure", "false",
                                       "DDS Security (docs/security.md); not with single"),
    integer_row<&LaunchConfig::stall_timeout_ms>("dds.stall_timeout_ms", "ms", limits::kMinStallTimeout_ms,
                                                 limits::kMaxStallTimeout_ms, "", "1000",
                                                 "a peer silent this long has stalled or died"),
    text_row<&LaunchConfig::plant_config>("files.plant", kPath, "", "\"plant.toml\"",
                                          "the robot model's parameters, relative to the file"),
    text_row<&LaunchConfig::servo_config>("files.servo", kPath, "", "\"servo.toml\"", "the servo's gains"),
    text_row<&LaunchConfig::accel_config>("files.accel", kPath, "", "\"accel.toml\"", "the accelerometer emulator"),
    {"list.fixed_ist_axes", ParameterType::kNumbers, "", 1, 3, "", "[]",
     "axes (1-3) held at conventional IST while the others learn", read_fixed_ist,
     [](const LaunchConfig& c) { return fixed_axes(c.campaign.list_fixed_ist); }},
    {"list.initial_a1", ParameterType::kNumbers, "", 0.5, 1.0, "", "",
     "a user's own Step 1 instead of eq. 16: A1 for every axis, or one per axis",
     read_initial<kCampaign, &CampaignConfig::list_initial_a1>,
     [](const LaunchConfig& c) { return per_axis(c.campaign.list_initial_a1); }},
    {"list.initial_t2_s", ParameterType::kNumbers, "s", 0.001, 10.0, "", "",
     "and instead of eq. 17: T2, for every axis or one per axis",
     read_initial<kCampaign, &CampaignConfig::list_initial_t2_s>,
     [](const LaunchConfig& c) { return per_axis(c.campaign.list_initial_t2_s); }},
    number_row<kCampaign, &CampaignConfig::list, &ListSettings::improvement>(
        "list.improvement", "", 0, 0.5, "", "0.03",
        "LIST has converged when a T2 and an A1 phase improve M_axis less (relative)"),
    number_row<kCampaign, &CampaignConfig::list, &ListSettings::t2_band>(
        "list.t2_band", "", 0.05, 0.9, "", "0.4", "T2 stays within (1 +- band) x its eq. 17 value"),
    {"mlist.max_delay", ParameterType::kShaperOrSeconds, "s", limits::kMinMlistDelay_s, limits::kMaxMlistDelay_s, "",
     "\"3hump_ei\"",
     "the delay MLIST's shaper may add: a standard shaper (its duration at the lowest identified mode) or seconds",
     read_mlist_delay, [](const LaunchConfig& c) { return delay_of(c.campaign.mlist_delay); }},
    text_row<&LaunchConfig::mlist_start_file>(
        "mlist.start", kPath, "--mlist-start", "\"\"",
        "MLIST's warm start: a shaper file whose FIRs its first trial runs instead of the fit"),
    boolean_row<&LaunchConfig::plots>("report.plots", "--plots", "true",
                                      "draw the report (PNG plots, report.md) after the launch"),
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
