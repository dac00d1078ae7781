#include "quell/impulse_rule.hpp"

#include <cmath>

#include "quell/config.hpp"
#include "quell/limits.hpp"

namespace quell {

namespace {
// `field` = v is finite and in [lo, hi], or the reason it is not.
std::optional<std::string> outside(double v, double lo, double hi, const std::string& field, const char* unit) {
  if (std::isfinite(v) && v >= lo && v <= hi) return std::nullopt;
  if (!std::isfinite(v)) return field + " = " + number_text(v) + " is not finite";
  return field + " = " + number_text(v) + " is outside " + closed_range(lo, hi, unit);
}
}  // namespace

std::optional<std::string> impulse_rule_reason(std::span<const double> amplitude, std::span<const double> time_s,
                                               std::string_view at_view, const ImpulseRule& rule) {
  const std::string at(at_view);
  if (amplitude.size() != time_s.size())
    return at + " has " + std::to_string(amplitude.size()) + " amplitudes and " + std::to_string(time_s.size()) +
           " times: one time per amplitude";
  const auto max = static_cast<std::size_t>(limits::kMaxImpulses);
  if (amplitude.empty() || amplitude.size() > max)
    return at + " has " + std::to_string(amplitude.size()) + " impulses, outside [1, " + std::to_string(max) + "]";
  if (rule.count > 0 && amplitude.size() != rule.count)
    return at + " has " + std::to_string(amplitude.size()) + " impulses: its design has " + std::to_string(rule.count);
  double sum = 0;
  for (std::size_t k = 0; k < amplitude.size(); ++k) {
    const std::string index = "[" + std::to_string(k) + "]";
    if (auto r = outside(amplitude[k], -limits::kMaxImpulseAmplitude, limits::kMaxImpulseAmplitude,
                         at + ".amplitude" + index, ""))
      return r;
    if (auto r = outside(time_s[k], 0, limits::kMaxImpulseTime_s, at + ".time_s" + index, "s")) return r;
    if (k == 0 && time_s[0] != 0) return at + ".time_s[0] = " + number_text(time_s[0]) + ": the first impulse is at 0";
    if (k > 0 && time_s[k] < time_s[k - 1])
      return at + ".time_s" + index + " = " + number_text(time_s[k]) + " is before the impulse ahead of it";
    if (rule.non_negative && amplitude[k] < 0)
      return at + ".amplitude" + index + " = " + number_text(amplitude[k]) + ": MLIST's FIR has no negative impulse";
    sum += amplitude[k];
  }
  if (std::abs(sum - 1) > limits::kImpulseSumTolerance)
    return at + ": amplitudes sum to " + number_text(sum) + ", not 1 (the move would end elsewhere)";
  if (rule.two_impulse) {
    if (auto r = outside(amplitude[0], 0.5, 1, at + ".amplitude[0] (A1)", "")) return r;
    if (amplitude.size() == 2 && !(time_s[1] > 0))
      return at + ".time_s[1] (T2) = " + number_text(time_s[1]) + " must be > 0";
  }
  return std::nullopt;
}

ImpulseRule rule_of(ShaperType type) {
  switch (type) {
    case ShaperType::kZv:
    case ShaperType::kIst:
    case ShaperType::kTvist:
    case ShaperType::kList:
      return {.count = 2, .two_impulse = true};
    case ShaperType::kZvd:
    case ShaperType::kMzv:
    case ShaperType::kEi:
      return {.count = 3};
    case ShaperType::kEi2Hump:
      return {.count = 4};
    case ShaperType::kEi3Hump:
      return {.count = 5};
    case ShaperType::kMlist:
      return {.non_negative = true};
    default:
      return {};  // NONE (its impulses are not used), GIVEN
  }
}

std::optional<std::string> shaper_reason(ShaperType type, std::span<const double> amplitude,
                                         std::span<const double> time_s, double frequency_hz, double damping_ratio,
                                         const std::string& at) {
  const auto max = static_cast<std::size_t>(limits::kMaxImpulses);
  if (amplitude.empty() || amplitude.size() > max) {
    return at + ".impulse_count = " + std::to_string(amplitude.size()) + " is outside [1, " + std::to_string(max) + "]";
  }
  const ImpulseRule rule = rule_of(type);
  if (rule.count > 0 && amplitude.size() != rule.count) {
    return at + ".impulse_count = " + std::to_string(amplitude.size()) + ": a shaper of type " +
           std::to_string(static_cast<int32_t>(type)) + " has " + std::to_string(rule.count);
  }
  if (auto r = impulse_rule_reason(amplitude, time_s, at, rule)) return r;
  if (auto r = outside(frequency_hz, 0, limits::kMaxFrequency_Hz, at + ".frequency_hz", "Hz")) return r;
  return outside(damping_ratio, 0, 0.99, at + ".damping_ratio", "");
}

}  // namespace quell
