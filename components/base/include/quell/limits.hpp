// The limits that several rooms check, one definition each (SI units): what a Trial, a launch
// file, a trajectory file and the command line may hold. The topic validation
// (quell/lockstep/validate.hpp) adds the ranges of the streams' samples.
#pragma once

#include <cstdint>

namespace quell::limits {
inline constexpr double kMaxPayload_kg = 200.0;                           // run.payload_kg, --payload, a Trial's
inline constexpr double kMinDt_s = 1e-4, kMaxDt_s = 0.01;                 // run.dt_s, a Trial's
inline constexpr int kMaxPoints = 8;                                      // a trajectory's points; the IDL's MAX_POINTS
inline constexpr double kMinSegment_s = 0.01, kMaxSegment_s = 60.0;       // a segment's duration
inline constexpr double kMinRampFraction = 0.01, kMaxRampFraction = 0.5;  // t_a / D of a segment
inline constexpr double kMaxImpulseTime_s = 10.0;                         // a shaper's last impulse
inline constexpr int64_t kMinTrials = 1, kMaxTrials = 1000;               // run.trials, --trials: a learner's budget
inline constexpr double kMinMlistDelay_s = 0.01, kMaxMlistDelay_s = 2.0;  // mlist.max_delay in seconds
inline constexpr double kMinWindow_s = 0.2, kMaxWindow_s = 10.0;          // run.residual_window_s, quell-learn --window
inline constexpr double kMaxFrequency_Hz = 1000.0;                        // a shaper's design frequency
inline constexpr int kMaxImpulses = 64;                                   // a shaper's impulses; the IDL's MAX_IMPULSES
inline constexpr double kMaxImpulseAmplitude = 2.0;   // |amplitude| of one impulse (negative ones allowed)
inline constexpr double kImpulseSumTolerance = 1e-9;  // |sum of amplitudes - 1|: the move ends where commanded
// The common options of every component's command line, and the launch file's dds.domain and
// dds.stall_timeout_ms.
inline constexpr uint32_t kMaxDomainId = 230;
inline constexpr int kMinStallTimeout_ms = 500, kMaxStallTimeout_ms = 600000;
inline constexpr int kMinReadyTimeout_ms = 1000, kMaxReadyTimeout_ms = 3600000;
inline constexpr double kMaxAcceleration_m_s2 = 2000.0;  // ~200 g, any accelerometer's range: a topic's, a recording's
}  // namespace quell::limits
