#include "quell/accel/config.hpp"

#include <gtest/gtest.h>

namespace quell::accel {
namespace {

TEST(AccelConfig, TheShippedFileIsTheCompiledInDefaults) {
  const AccelParams file = load_accel_config(QUELL_ACCEL_TOML);
  const AccelParams defaults;
  EXPECT_EQ(file.noise_density_ug_rtHz, defaults.noise_density_ug_rtHz);
  EXPECT_EQ(file.bias_m_s2, defaults.bias_m_s2);
  EXPECT_NEAR(file.lsb_m_s2, defaults.lsb_m_s2, 1e-15);
  EXPECT_NEAR(file.range_m_s2, defaults.range_m_s2, 1e-9);
}

TEST(AccelConfig, AnEmptyPathIsTheBuiltInDefaults) {
  const AccelParams none = load_accel_config("");
  EXPECT_EQ(none.noise_density_ug_rtHz, AccelParams{}.noise_density_ug_rtHz);
  EXPECT_EQ(none.bias_m_s2, AccelParams{}.bias_m_s2);
}

TEST(AccelConfig, RefusesBadValues) {
  ConfigReader reader("[sensor]\nbias_m_s2 = [0.1, 0.2]\n", "accel.toml");
  AccelParams p;
  try {
    read_accel_config(reader, p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "accel.toml:2: sensor.bias_m_s2 must have 3 entries, got 2");
  }
}

}  // namespace
}  // namespace quell::accel
