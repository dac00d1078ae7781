#include "quell/servo/config.hpp"

#include <gtest/gtest.h>

namespace quell::servo {
namespace {

TEST(ServoConfig, TheShippedFileIsTheCompiledInDefaults) {
  const ServoParams file = load_servo_config(QUELL_SERVO_TOML);
  const ServoParams defaults = ServoParams::defaults();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(file.axes[i].position_gain_1_s, defaults.axes[i].position_gain_1_s) << i;
    EXPECT_EQ(file.axes[i].velocity_gain_Nms, defaults.axes[i].velocity_gain_Nms) << i;
    EXPECT_EQ(file.axes[i].velocity_integral_Nm, defaults.axes[i].velocity_integral_Nm) << i;
    EXPECT_EQ(file.axes[i].torque_limit_Nm, defaults.axes[i].torque_limit_Nm) << i;
    EXPECT_EQ(file.axes[i].velocity_feedforward, defaults.axes[i].velocity_feedforward) << i;
    EXPECT_EQ(file.axes[i].acceleration_feedforward, defaults.axes[i].acceleration_feedforward) << i;
  }
}

TEST(ServoConfig, AnEmptyPathIsTheBuiltInDefaults) {
  const ServoParams none = load_servo_config("");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(none.axes[i].position_gain_1_s, ServoParams::defaults().axes[i].position_gain_1_s) << i;
    EXPECT_EQ(none.axes[i].velocity_gain_Nms, ServoParams::defaults().axes[i].velocity_gain_Nms) << i;
  }
}

TEST(ServoConfig, RefusesBadGains) {
  auto error = [](std::string_view text) {
    try {
      ConfigReader reader(text, "servo.toml");
      ServoParams p = ServoParams::defaults();
      read_servo_config(reader, p);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("[axis.swing]\ntorque_limit_Nm = 0\n"),
            "servo.toml:2: axis.swing.torque_limit_Nm = 0 is out of range: allowed (0, 100000] N*m");
  EXPECT_EQ(error("[axis.arm2]\nkp = 3\n"), "servo.toml:2: unknown key 'axis.arm2.kp'");
}

}  // namespace
}  // namespace quell::servo
