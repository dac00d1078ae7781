// The one rule of how a shaper the chain runs is written, on its impulses' amplitudes and
// times. The Trial topic's validation (quell/lockstep/validate.hpp), shaper files and the
// shaped reference (quell/shaper/impulses.hpp's invalid_reason, so both deployments) apply it,
// and the campaign applies the topic's check to every trial a learner proposes: 1 to
// limits::kMaxImpulses impulses (or the design's own count), finite amplitudes within
// ±limits::kMaxImpulseAmplitude summing to 1 within limits::kImpulseSumTolerance, the first
// impulse at 0 (a delay ahead of a shaper is written as an empty first impulse), times finite,
// non-decreasing, at most limits::kMaxImpulseTime_s. In the base, below the shaper and the
// topics, so that both read it from one place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace quell {

struct ImpulseRule {
  std::size_t count = 0;      // the design's own number of impulses; 0: any
  bool non_negative = false;  // no negative impulse (MLIST's FIR)
  bool two_impulse = false;   // eq. 15's two-impulse form (ZV, IST, TVIST, LIST): A1 in [0.5, 1], T2 > 0
};

// Why impulses of `amplitude` at `time_s` (as many of each) break `rule`, naming the field as
// `at`.amplitude[k], `at`.time_s[k]; nullopt when they keep it.
std::optional<std::string> impulse_rule_reason(std::span<const double> amplitude, std::span<const double> time_s,
                                               std::string_view at, const ImpulseRule& rule = {});

// Every kind of shaper a trial carries, in idl/Common.idl's ShaperType order (the topics' edge
// checks it): the standard designs, IST, TVIST, the learners' and the user's own.
enum class ShaperType : int32_t {
  kNone,
  kZv,
  kZvd,
  kMzv,
  kEi,
  kEi2Hump,
  kEi3Hump,
  kIst,
  kTvist,
  kList,
  kMlist,
  kGiven
};
inline constexpr int32_t kShaperTypeCount = 12;

// The rule of a type's impulses: each design's own count (only MLIST's FIR and a user's shaper
// have any number), MLIST's FIR non-negative by its definition, the paper's two-impulse form for
// ZV, IST, TVIST and LIST (eq. 15, eq. 16, eq. 17, eq. 21).
ImpulseRule rule_of(ShaperType type);

// Why an axis's shaper of `type` (its impulses, design frequency and damping ratio) breaks the
// rule of a shaper, naming the fields after `at` (shaper[1].impulse_count, ...): what the Trial
// topic refuses and what the campaign checks before it proposes one.
std::optional<std::string> shaper_reason(ShaperType type, std::span<const double> amplitude,
                                         std::span<const double> time_s, double frequency_hz, double damping_ratio,
                                         const std::string& at);

}  // namespace quell
