#include "quell/shaper/shaper_file.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include "quell/config.hpp"
#include "quell/limits.hpp"
#include "quell/motion/trajectory.hpp"

namespace quell::shaper {

namespace {

ShaperFile read(ConfigReader& r) {
  ShaperFile f;
  r.text("mode", f.mode, 64);
  double m = -1, ratio = -1;
  r.number("M_m_s", m, 0, 1e6, "m/s");
  r.number("M_over_M_none", ratio, 0, 1e6, "");
  if (r.has("M_m_s")) f.M_m_s = m;
  if (r.has("M_over_M_none")) f.M_over_M_none = ratio;
  const auto max = static_cast<std::size_t>(limits::kMaxImpulses);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string axis = motion::kAxisNames[i];
    const std::string a_key = axis + ".amplitude", t_key = axis + ".time_s";
    if (!r.has(a_key) || !r.has(t_key))
      throw ConfigError(r.name() + ": [" + axis + "] needs amplitude and time_s (one impulse 1 at 0: unshaped)");
    std::vector<double> a, t;
    r.numbers(a_key, a, 1, max, -limits::kMaxImpulseAmplitude, limits::kMaxImpulseAmplitude, "");
    r.numbers(t_key, t, 1, max, 0, limits::kMaxImpulseTime_s, "s");
    if (a.size() != t.size()) {
      throw ConfigError(r.name() + ": " + a_key + " has " + std::to_string(a.size()) + " entries and " + t_key + " " +
                        std::to_string(t.size()) + ": one time per amplitude");
    }
    for (std::size_t k = 0; k < a.size(); ++k) f.axes[i].push_back({a[k], t[k]});
    if (auto reason = invalid_reason(f.axes[i], axis)) throw ConfigError(r.name() + ": " + *reason);
  }
  r.reject_unknown_keys();
  return f;
}

std::string exact(double v) {
  char b[32];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

std::string array_text(const ImpulseSequence& seq, bool times) {
  std::string out = "[";
  for (std::size_t k = 0; k < seq.size(); ++k) {
    out += (k ? ", " : "") + exact(times ? seq[k].time_s : seq[k].amplitude);
  }
  return out + "]";
}

}  // namespace

ShaperFile read_shaper_file(const std::string& path) {
  ConfigReader r(path);
  return read(r);
}

ShaperFile parse_shaper_file(std::string_view text, const std::string& name) {
  ConfigReader r(text, name);
  return read(r);
}

std::string shaper_file_text(const ShaperFile& f) {
  std::string out =
      "# A shaper per axis, as quell-launch --shaper and a controller read it (docs/architecture.md\n"
      "# \"shaper.toml\"): each axis's command u(t) = sum_k amplitude[k] r(t - time_s[k]).\n";
  if (!f.mode.empty()) out += "mode = \"" + f.mode + "\"\n";
  if (f.M_m_s) out += "M_m_s = " + exact(*f.M_m_s) + "\n";
  if (f.M_over_M_none) out += "M_over_M_none = " + exact(*f.M_over_M_none) + "\n";
  for (std::size_t i = 0; i < 3; ++i) {
    out += std::string("\n[") + motion::kAxisNames[i] + "]\n";
    out += "amplitude = " + array_text(f.axes[i], false) + "\n";
    out += "time_s = " + array_text(f.axes[i], true) + "\n";
  }
  return out;
}

}  // namespace quell::shaper
