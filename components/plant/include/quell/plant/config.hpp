// The plant's configuration file (deploy/plant.toml): every parameter of the robot model and
// the integrator, with units in the key names and ranges checked (quell/config.hpp).
#pragma once

#include <string>

#include "quell/config.hpp"
#include "quell/plant/integrator.hpp"
#include "quell/plant/robot.hpp"

namespace quell::plant {

struct PlantConfig {
  RobotParams robot = RobotParams::defaults();
  Tolerances tolerances;
};

// Reads every plant key `reader` has into `config` (absent keys keep their values), checks the
// relations between keys, and rejects unknown keys.
void read_plant_config(ConfigReader& reader, PlantConfig& config);

// The defaults overridden by the file at `path`; an empty path: the built-in defaults.
PlantConfig load_plant_config(const std::string& path);

}  // namespace quell::plant
