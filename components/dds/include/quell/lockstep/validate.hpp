// Validators of topic samples as they arrive from outside the process: every floating-point
// field finite and within a physical range no Quell robot can leave (so that a NaN, a
// corrupted or a hostile sample never reaches the physics), and a Trial whose parameters a
// component could run. Deeper checks that need a component's own model (joint and speed
// limits of a trajectory, the frequency map) stay with that component.
#pragma once

#include <optional>
#include <string>

#include "quell/dds/topics.hpp"
#include "quell/limits.hpp"

namespace quell::lockstep {

// Ranges of the checks (SI units). Generous on purpose: they refuse what is impossible, not
// what is unusual.
namespace limits {
using namespace ::quell::limits;                    // the Trial's limits, shared with the launch and trajectory files
inline constexpr double kMaxTime_s = 1e5;           // ~28 h: no trial is longer
inline constexpr double kMaxLinkAngle_rad = 100.0;  // ~16 turns: no joint of a robot arm
inline constexpr double kMaxLinkRate_rad_s = 1e3;
inline constexpr double kMaxMotorAngle_rad = 1e5;   // link angle times a gear ratio (< 1000)
inline constexpr double kMaxMotorRate_rad_s = 1e4;  // ~100 krpm
inline constexpr double kMaxAngularAccel_rad_s2 = 1e7;
inline constexpr double kMaxTorque_Nm = 1e4;     // motor side (Quell's servo limits at 150)
inline constexpr double kMaxPosition_m = 100.0;  // tip position, world frame
inline constexpr double kMaxTrialDuration_s = kMaxTime_s;
}  // namespace limits

// Why a sample must not be used, or nullopt when it may; the reason names the field and the
// allowed range.
std::optional<std::string> invalid_reason(const quell_JointTorque& s);
std::optional<std::string> invalid_reason(const quell_JointCommand& s);
std::optional<std::string> invalid_reason(const quell_PlantState& s);
std::optional<std::string> invalid_reason(const quell_Acceleration& s);
// A Trial any component could run: period, length and payload in range, 1..8 finite points
// with positive segment durations, a ramp fraction in (0, 0.5], per axis a known shaper type
// whose impulses keep the rule of quell/impulse_rule.hpp (its type's count, the first at 0,
// summing to 1; LIST and IST: A1 in [0.5, 1], T2 > 0), and a residual window inside the trial.
std::optional<std::string> invalid_reason(const quell_Trial& s);
// One axis's shaper of a Trial (`axis` 0-2 names it shaper[axis]): the Trial's check of it, the
// rule of quell/impulse_rule.hpp with its IDL type's count and form.
std::optional<std::string> invalid_reason(const quell_AxisShaper& a, int axis);

// A valid Trial that holds `pose_rad` (one point) unshaped for `tick_count` ticks, its whole
// length the residual window: what tests and tools publish to drive a plant and servo alone.
quell_Trial hold_trial(uint32_t robot, uint32_t number, uint32_t tick_count, double dt_s,
                       const double (&pose_rad)[3] = {0, 0, 0});

}  // namespace quell::lockstep
