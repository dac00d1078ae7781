// The accelerometer emulator's part in deploy/accel.toml.
#pragma once

#include <string>

#include "quell/accel/accelerometer.hpp"
#include "quell/config.hpp"

namespace quell::accel {

void read_accel_config(ConfigReader& reader, AccelParams& params);
// The defaults overridden by the file at `path`; an empty path: the built-in defaults.
AccelParams load_accel_config(const std::string& path);

}  // namespace quell::accel
