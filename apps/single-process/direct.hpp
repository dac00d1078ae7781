// --deployment single: the same component libraries composed in one process, in the
// distributed lockstep's order of operations, so that every sample equals the five-process
// run's bit for bit (tick n: PlantState(n); JointCommand(n) from PlantState(n−1); JointTorque(n)
// from both; Acceleration(n) from PlantState(n); the plant integrates over the tick).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "Trial.h"
#include "quell/accel/accelerometer.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/servo.hpp"

namespace quell::launcher {

struct ChainConfig {
  plant::PlantConfig plant;
  servo::ServoParams servo = servo::ServoParams::defaults();
  accel::AccelParams accel;
};

// The chain of a launch: the plant and accelerometer files read (they throw on a bad one), the
// servo's gains as resolved.
ChainConfig load_chain(const std::string& plant_config, const servo::ServoParams& servo,
                       const std::string& accel_config);

// Where a trial's wall time went, for tests/bench (quell_chain_bench): the plant's share is
// the floor of a lockstep tick's computing, on the very trials a launch runs.
struct DirectTiming {
  double plant_s = 0;  // inside PlantSimulation::step (CVODE)
  double total_s = 0;  // the whole trial, construction included
  uint64_t ticks = 0;
};

// `poll` (when given) is called every kPollTicks ticks: it may throw to abandon the trial (a
// signal's stop).
inline constexpr uint32_t kPollTicks = 256;
std::vector<Eigen::Vector3d> run_direct(const quell_Trial& trial, const ChainConfig& config,
                                        DirectTiming* timing = nullptr, const std::function<void()>& poll = {});

}  // namespace quell::launcher
