// Plant and servo composed directly (no DDS), tick by tick, following a reference: what the
// servo's tests measure, in the same order of operations as the distributed lockstep
// (sample the plant at t_n, compute τ_n, hold it over the tick).
#pragma once

#include <functional>
#include <vector>

#include "quell/plant/simulation.hpp"
#include "quell/servo/servo.hpp"

namespace quell::servo {

struct ClosedLoopRun {
  std::vector<plant::PlantSample> samples;  // one per tick
  std::vector<Vector3> torques;
  int saturated_ticks = 0;
};

// Runs `ticks` ticks of `reference(t)` from rest at `reference(0)`'s position.
ClosedLoopRun run_closed_loop(const robot::RobotParams& robot, const ServoParams& servo,
                              const std::function<motion::JointSample(double)>& reference, uint32_t ticks,
                              double dt_s = 1e-3);

}  // namespace quell::servo
