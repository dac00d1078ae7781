// Input shapers as impulse sequences (paper eq. 15): u(t) = Σ A_i r(t − T_i), Σ A_i = 1.
//
// ZV is the paper's two-impulse shaper, eq. 16 and eq. 17. The others are the robust shapers of the
// input-shaping literature (Singer & Seering 1990; Singhose et al. 1994, 1996), with their
// usual closed-form damping corrections: ZV and ZVD are exact for any ζ; MZV, EI, 2-hump and
// 3-hump EI are exact at ζ = 0 and close for the few-percent damping here. EI shapers are
// designed for a 5 % vibration tolerance by default.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "quell/impulse_rule.hpp"

namespace quell::shaper {

struct Impulse {
  double amplitude;  // A_i [1]
  double time_s;     // T_i [s]
  friend bool operator==(const Impulse&, const Impulse&) = default;
};
using ImpulseSequence = std::vector<Impulse>;

enum class ShaperKind { kNone, kZv, kZvd, kMzv, kEi, kEi2Hump, kEi3Hump };

// The sequence of `kind` for a mode of natural frequency `frequency_hz` and damping ratio ζ.
ImpulseSequence design(ShaperKind kind, double frequency_hz, double damping_ratio, double vibration_tolerance = 0.05);

// The paper's LIST/IST parameterisation: A1 at 0, A2 = 1 − A1 at T2.
ImpulseSequence two_impulse(double a1, double t2_s);

// Residual vibration ratio V(ω, ζ) of a sequence applied to a mode (ω [rad/s], ζ): the
// amplitude of the vibration left after the last impulse relative to an unshaped impulse's:
//   V = e^{−ζ ω T_N} √(C² + S²),  C = Σ A_i e^{ζ ω T_i} cos(ω_d T_i),  S = … sin(ω_d T_i).
double residual_vibration(const ImpulseSequence& impulses, double omega_rad_s, double damping_ratio);

// The rule of a shaper (quell/impulse_rule.hpp) on a sequence: why `seq` breaks `rule`, naming
// the field as `at`.amplitude[k], `at`.time_s[k]; nullopt when it keeps it.
using ImpulseRule = ::quell::ImpulseRule;
std::optional<std::string> invalid_reason(const ImpulseSequence& seq, std::string_view at,
                                          const ImpulseRule& rule = {});

// Parses a name to_string gives (one of shaper_kinds()); throws std::invalid_argument otherwise.
ShaperKind parse_shaper_kind(const std::string& name);
const char* to_string(ShaperKind kind) noexcept;
// Every kind, in the enum's order.
std::span<const ShaperKind> shaper_kinds() noexcept;

}  // namespace quell::shaper
