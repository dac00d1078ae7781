#include "direct.hpp"

#include <chrono>

#include "quell/accel/config.hpp"
#include "quell/plant/config.hpp"
#include "quell/plant/simulation.hpp"
#include "trial_shaper.hpp"

namespace quell::launcher {

ChainConfig load_chain(const std::string& plant_config, const servo::ServoParams& servo,
                       const std::string& accel_config) {
  ChainConfig chain;
  chain.plant = plant::load_plant_config(plant_config);
  chain.servo = servo;
  chain.accel = accel::load_accel_config(accel_config);
  return chain;
}

std::vector<Eigen::Vector3d> run_direct(const quell_Trial& trial, const ChainConfig& config, DirectTiming* timing,
                                        const std::function<void()>& poll) {
  using Clock = std::chrono::steady_clock;
  const auto trial_start = Clock::now();
  const auto robot = config.plant.robot.with_payload(trial.payload_kg);
  const Eigen::Vector3d start(trial.points_rad[0][0], trial.points_rad[0][1], trial.points_rad[0][2]);
  plant::PlantSimulation plant(robot, start, trial.dt_s, config.plant.tolerances);
  shaper::TrialShaper shaper(trial, config.plant.robot, config.servo);
  servo::Servo servo(config.servo, plant.model(), trial.dt_s);
  accel::Accelerometer sensor(config.accel, accel::Accelerometer::trial_seed(trial.seed, trial.robot), trial.dt_s);
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(trial.tick_count);
  std::optional<Eigen::Vector3d> previous_link;
  for (uint32_t n = 0; n < trial.tick_count; ++n) {
    if (poll && n % kPollTicks == 0) poll();
    const plant::PlantSample s = plant.sample();
    const motion::JointSample command = shaper.command(n, previous_link);
    const servo::ServoOutput torque = servo.update(command, s.motor_angle_rad, s.motor_rate_rad_s);
    samples.push_back(sensor.measure(s.a_WTip_W_m_s2, s.link_angle_rad[0]));
    previous_link = s.link_angle_rad;
    const auto step_start = timing != nullptr ? Clock::now() : Clock::time_point{};
    plant.step(torque.torque_Nm);
    if (timing != nullptr) timing->plant_s += std::chrono::duration<double>(Clock::now() - step_start).count();
  }
  if (timing != nullptr) {
    timing->total_s += std::chrono::duration<double>(Clock::now() - trial_start).count();
    timing->ticks += trial.tick_count;
  }
  return samples;
}

}  // namespace quell::launcher
