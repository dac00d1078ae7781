#include "quell/plant/config.hpp"

#include <gtest/gtest.h>

namespace quell::plant {
namespace {

TEST(PlantConfig, TheShippedFileIsTheCompiledInDefaults) {
  const PlantConfig file = load_plant_config(QUELL_PLANT_TOML);
  const PlantConfig defaults;
  const auto& a = file.robot;
  const auto& b = defaults.robot;
  EXPECT_EQ(a.gravity_m_s2, b.gravity_m_s2);
  EXPECT_EQ(a.links.l_gd_m, b.links.l_gd_m);
  EXPECT_EQ(a.links.J_a_kgm2, b.links.J_a_kgm2);
  EXPECT_EQ(a.links.J_d_kgm2, b.links.J_d_kgm2);
  for (int i = 0; i < 3; ++i) {
    const auto &x = a.drives[i], &y = b.drives[i];
    EXPECT_EQ(x.motor_inertia_kgm2, y.motor_inertia_kgm2) << i;
    EXPECT_EQ(x.gear_ratio, y.gear_ratio) << i;
    EXPECT_EQ(x.motor_viscous_Nms, y.motor_viscous_Nms) << i;
    EXPECT_EQ(x.link_viscous_Nms, y.link_viscous_Nms) << i;
    EXPECT_EQ(x.spring_damping_Nms, y.spring_damping_Nms) << i;
    EXPECT_EQ(x.stiffness.k_low_Nm_rad, y.stiffness.k_low_Nm_rad) << i;
    EXPECT_EQ(x.stiffness.k_high_Nm_rad, y.stiffness.k_high_Nm_rad) << i;
    EXPECT_EQ(x.stiffness.transition_rad, y.stiffness.transition_rad) << i;
  }
  EXPECT_EQ(file.tolerances.relative, defaults.tolerances.relative);
  EXPECT_EQ(file.tolerances.link_angle_rad, defaults.tolerances.link_angle_rad);
}

std::string error_of(std::string_view text) {
  try {
    ConfigReader reader(text, "plant.toml");
    PlantConfig config;
    read_plant_config(reader, config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlantConfig, RefusesBadValuesWithTheKeyAndRange) {
  EXPECT_EQ(error_of("[drive.swing]\ngear_ratio = -3\n"),
            "plant.toml:2: drive.swing.gear_ratio = -3 is out of range: allowed (0, 10000]");
  EXPECT_EQ(
      error_of("[drive.arm2]\nk_low_Nm_rad = 2e6\n"),
      "plant.toml: drive.arm2.k_high_Nm_rad must be at least drive.arm2.k_low_Nm_rad (the drive stiffens under load)");
  EXPECT_EQ(error_of("[links]\nl_b_m = 2.0\n"),
            "plant.toml: links.l_d_m must exceed links.l_b_m (the tip is l_d - l_b in front of the elbow)");
  EXPECT_EQ(error_of("payload_kg = 120\n"), "plant.toml:1: unknown key 'payload_kg'");
  EXPECT_EQ(error_of("[integrator]\nrelative_tolerance = 0\n"),
            "plant.toml:2: integrator.relative_tolerance = 0 is out of range: allowed (0, 0.01]");
}

TEST(PlantConfig, AnEmptyPathIsTheBuiltInDefaults) {
  const PlantConfig none = load_plant_config("");
  EXPECT_EQ(none.robot.drives[0].stiffness.k_low_Nm_rad, RobotParams::defaults().drives[0].stiffness.k_low_Nm_rad);
  EXPECT_EQ(none.tolerances.relative, Tolerances{}.relative);
}

TEST(PlantConfig, OverridesOnlyWhatItNames) {
  ConfigReader reader("[drive.swing]\nk_low_Nm_rad = 3e5\n", "x.toml");
  PlantConfig config;
  read_plant_config(reader, config);
  EXPECT_EQ(config.robot.drives[0].stiffness.k_low_Nm_rad, 3e5);
  EXPECT_EQ(config.robot.drives[0].stiffness.k_high_Nm_rad, RobotParams::defaults().drives[0].stiffness.k_high_Nm_rad);
}

}  // namespace
}  // namespace quell::plant
