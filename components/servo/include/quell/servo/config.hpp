// The servo's gains in deploy/servo.toml (units in the key names; quell/config.hpp checks).
#pragma once

#include <string>

#include "quell/config.hpp"
#include "quell/servo/servo.hpp"

namespace quell::servo {

void read_servo_config(ConfigReader& reader, ServoParams& params);
// The defaults overridden by the file at `path`; an empty path: the built-in defaults.
ServoParams load_servo_config(const std::string& path);

}  // namespace quell::servo
