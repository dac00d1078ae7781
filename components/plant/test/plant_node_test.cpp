// quell-plant in lockstep with a torque source over DDS gives the same states, bit for bit,
// as the library called directly.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <regex>

#include "plant_drive.hpp"
#include "process.hpp"

namespace quell::plant {
namespace {

using namespace std::chrono_literals;

std::string reference_digest(double payload_kg, const Vector3& start_deg, uint32_t ticks) {
  auto params = RobotParams::defaults();
  params.payload_kg = payload_kg;
  // Degrees to radians exactly as the driver does it, (deg·π)/180: deg·(π/180) rounds differently.
  Vector3 start;
  for (int i = 0; i < 3; ++i) start[i] = start_deg[i] * std::numbers::pi / 180.0;
  PlantSimulation simulation(params, start, 1e-3);
  Sha256 sha;
  for (uint32_t n = 0; n < ticks; ++n) {
    const PlantSample s = simulation.sample();
    quell_PlantState m{};
    m.tick = n;
    m.time_s = s.time_s;
    for (int i = 0; i < 3; ++i) {
      m.motor_angle_rad[i] = s.motor_angle_rad[i];
      m.motor_rate_rad_s[i] = s.motor_rate_rad_s[i];
      m.link_angle_rad[i] = s.link_angle_rad[i];
      m.link_rate_rad_s[i] = s.link_rate_rad_s[i];
      m.link_accel_rad_s2[i] = s.link_accel_rad_s2[i];
      m.p_WTip_W_m[i] = s.p_WTip_W_m[i];
      m.a_WTip_W_m_s2[i] = s.a_WTip_W_m_s2[i];
    }
    test::hash(sha, m);
    simulation.step(test::drive_torque(simulation.holding_torque(), m));
  }
  return sha.hex();
}

TEST(PlantNode, OverDdsBitIdenticalToTheLibrary) {
  const auto iso = quell::test::isolate_dds();
  const std::string dir = quell::test::test_dir();
  const std::string domain = std::to_string(iso.domain);
  for (const auto& [payload, start] :
       std::vector<std::pair<double, Vector3>>{{120.0, {0, 57, 36}}, {0.0, {58.6, 26, 0}}}) {
    const std::string start_text =
        std::to_string(start[0]) + "," + std::to_string(start[1]) + "," + std::to_string(start[2]);
    quell::test::Child coordinator({quell::test::built_program("plant_driver"), "coordinator", "--domain", domain,
                                    "--ticks", "3000", "--payload", std::to_string(payload), "--start-deg", start_text},
                                   {}, dir + "/coordinator.log");
    quell::test::Child plant({quell::test::built_program("quell-plant"), "--domain", domain}, {}, dir + "/plant.log");
    quell::test::Child servo({quell::test::built_program("plant_driver"), "servo", "--domain", domain}, {},
                             dir + "/servo.log");
    ASSERT_EQ(coordinator.wait_for(120s), 0) << coordinator.log() << plant.log() << servo.log();
    EXPECT_EQ(plant.wait_for(10s), 0) << plant.log();
    EXPECT_EQ(servo.wait_for(10s), 0) << servo.log();
    std::smatch m;
    const std::string log = coordinator.log();
    ASSERT_TRUE(std::regex_search(log, m, std::regex("servo digest ([0-9a-f]{64})"))) << log;
    EXPECT_EQ(m[1].str(), reference_digest(payload, start, 3000)) << "payload " << payload;
  }
}

TEST(PlantNode, AnImpossibleTrialIsRefusedWithItsReason) {
  const auto iso = quell::test::isolate_dds();
  const std::string dir = quell::test::test_dir();
  const std::string domain = std::to_string(iso.domain);
  quell::test::Child coordinator(
      {quell::test::built_program("plant_driver"), "coordinator", "--domain", domain, "--payload", "-5"}, {},
      dir + "/coordinator.log");
  // Every component checks a Trial as it arrives (quell/lockstep/validate.hpp): the plant or
  // the servo refuses it first, and the coordinator fails naming it. One that comes up after
  // the coordinator has left hears from nobody and gives up after its ready timeout.
  quell::test::Child plant(
      {quell::test::built_program("quell-plant"), "--domain", domain, "--ready-timeout-ms", "5000"}, {},
      dir + "/plant.log");
  quell::test::Child servo(
      {quell::test::built_program("plant_driver"), "servo", "--domain", domain, "--ready-timeout-ms", "5000"}, {},
      dir + "/servo.log");
  const std::string reason = "Trial 0 from learner rejected: payload_kg = -5 is outside [0, 200] kg";
  EXPECT_EQ(coordinator.wait_for(30s), 1) << coordinator.log();
  EXPECT_NE(coordinator.log().find(reason), std::string::npos) << coordinator.log();
  EXPECT_EQ(plant.wait_for(30s), 1) << plant.log();
  EXPECT_TRUE(servo.wait_for(10s).has_value());
  EXPECT_TRUE(plant.log().find(reason) != std::string::npos || servo.log().find(reason) != std::string::npos)
      << plant.log() << servo.log();
}

TEST(PlantNode, ABadConfigurationIsRefusedBeforeAnythingStarts) {
  const auto iso = quell::test::isolate_dds();
  const std::string dir = quell::test::test_dir();
  {
    std::ofstream bad(dir + "/plant.toml");
    bad << "[drive.swing]\ngear_ratio = 0\n";
  }
  quell::test::Child plant({quell::test::built_program("quell-plant"), "--domain", std::to_string(iso.domain),
                            "--config", dir + "/plant.toml"},
                           {}, dir + "/plant.log");
  EXPECT_EQ(plant.wait_for(10s), 2) << plant.log();
  EXPECT_NE(plant.log().find("plant.toml:2: drive.swing.gear_ratio = 0 is out of range: allowed (0, 10000]"),
            std::string::npos)
      << plant.log();
  quell::test::Child missing({quell::test::built_program("quell-plant"), "--config", dir + "/absent.toml"}, {},
                             dir + "/missing.log");
  EXPECT_EQ(missing.wait_for(10s), 2) << missing.log();
}

}  // namespace
}  // namespace quell::plant
