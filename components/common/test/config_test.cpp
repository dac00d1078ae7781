#include "quell/config.hpp"

#include <gtest/gtest.h>

namespace quell {
namespace {

std::string error_of(std::string_view text, void (*read)(ConfigReader&)) {
  try {
    ConfigReader reader(text, "plant.toml");
    read(reader);
    reader.reject_unknown_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

void read_gear(ConfigReader& r) {
  double gear = 100;
  r.positive("drive.swing.gear_ratio", gear, 1000, "");
  double mass = 1;
  r.number("payload_kg", mass, 0, 500, "kg");
}

TEST(Config, ReadsDeclaredKeysAndKeepsDefaults) {
  ConfigReader r("payload_kg = 60\n[drive.swing]\ngear_ratio = 120.5\n", "x.toml");
  double gear = 100, mass = 1, absent = 7;
  r.positive("drive.swing.gear_ratio", gear, 1000, "");
  r.number("payload_kg", mass, 0, 500, "kg");
  r.number("drive.arm2.gear_ratio", absent, 0, 10, "");
  EXPECT_NO_THROW(r.reject_unknown_keys());
  EXPECT_EQ(gear, 120.5);
  EXPECT_EQ(mass, 60.0) << "an integer is a number";
  EXPECT_EQ(absent, 7.0) << "absent keys keep their default";
}

TEST(Config, ClearErrorsNameTheLineTheKeyAndTheRange) {
  EXPECT_EQ(error_of("payload_kg = -5\n", read_gear),
            "plant.toml:1: payload_kg = -5 is out of range: allowed [0, 500] kg");
  EXPECT_EQ(error_of("\n[drive.swing]\ngear_ratio = 0\n", read_gear),
            "plant.toml:3: drive.swing.gear_ratio = 0 is out of range: allowed (0, 1000]");
  EXPECT_EQ(error_of("payload_kg = \"heavy\"\n", read_gear),
            "plant.toml:1: payload_kg must be a number in [0, 500] kg");
  EXPECT_EQ(error_of("payload_kg = nan\n", read_gear), "plant.toml:1: payload_kg = nan is out of range: allowed [0, 500] kg");
  EXPECT_EQ(error_of("[drive.swing]\ngear_ratoi = 3\n", read_gear), "plant.toml:2: unknown key 'drive.swing.gear_ratoi'");
  EXPECT_NE(error_of("payload_kg = = 3\n", read_gear).find("plant.toml:1: "), std::string::npos);
}

TEST(Config, AMissingFileIsAConfigError) {
  EXPECT_THROW(ConfigReader("/nonexistent/quell.toml"), ConfigError);
}

}  // namespace
}  // namespace quell
