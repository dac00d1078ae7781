// --deployment single: the same component libraries composed in one process, in the
// distributed lockstep's order of operations, so that every sample equals the five-process
// run's bit for bit (tick n: PlantState(n); JointCommand(n) from PlantState(n−1); JointTorque(n)
// from both; Acceleration(n) from PlantState(n); the plant integrates over the tick).
#pragma once

#include <vector>

#include "Trial.h"
#include "quell/accel/accelerometer.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/servo.hpp"

namespace quell::launch {

struct ChainConfig {
  plant::PlantConfig plant;
  servo::ServoParams servo = servo::ServoParams::defaults();
  accel::AccelParams accel;
};

std::vector<Eigen::Vector3d> run_direct(const quell_Trial& trial, const ChainConfig& config);

}  // namespace quell::launch
