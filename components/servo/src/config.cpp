#include "quell/servo/config.hpp"

namespace quell::servo {

void read_servo_config(ConfigReader& r, ServoParams& p) {
  const char* axes[3] = {"axis.swing", "axis.arm2", "axis.arm3"};
  for (int i = 0; i < 3; ++i) {
    auto& g = p.axes[i];
    const std::string a = axes[i];
    r.positive(a + ".position_gain_1_s", g.position_gain_1_s, 1e4, "1/s");
    r.number(a + ".velocity_gain_Nms", g.velocity_gain_Nms, 0, 1e3, "N*m*s/rad");
    r.number(a + ".velocity_integral_Nm", g.velocity_integral_Nm, 0, 1e5, "N*m/rad");
    r.positive(a + ".torque_limit_Nm", g.torque_limit_Nm, 1e5, "N*m");
    r.number(a + ".velocity_feedforward", g.velocity_feedforward, 0, 1.5, "");
    r.number(a + ".acceleration_feedforward", g.acceleration_feedforward, 0, 1.5, "");
  }
  r.reject_unknown_keys();
}

ServoParams load_servo_config(const std::string& path) {
  ServoParams p = ServoParams::defaults();
  if (path.empty()) return p;
  ConfigReader reader(path);
  read_servo_config(reader, p);
  return p;
}

}  // namespace quell::servo
