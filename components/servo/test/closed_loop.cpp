#include "closed_loop.hpp"

namespace quell::servo {

ClosedLoopRun run_closed_loop(const robot::RobotParams& robot, const ServoParams& servo_params,
                              const std::function<motion::JointSample(double)>& reference, uint32_t ticks,
                              double dt_s) {
  plant::PlantSimulation plant(robot, reference(0.0).position_rad, dt_s);
  Servo servo(servo_params, plant.model(), dt_s);
  ClosedLoopRun run;
  run.samples.reserve(ticks);
  for (uint32_t n = 0; n < ticks; ++n) {
    const plant::PlantSample s = plant.sample();
    const ServoOutput out = servo.update(reference(n * dt_s), s.motor_angle_rad, s.motor_rate_rad_s);
    run.samples.push_back(s);
    run.torques.push_back(out.torque_Nm);
    if (out.saturated.any()) ++run.saturated_ticks;
    plant.step(out.torque_Nm);
  }
  return run;
}

}  // namespace quell::servo
