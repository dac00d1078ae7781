// The servo's closed loop with the flexible-joint plant: stable with margin everywhere, a
// residual mode that stays the structure's, the link on target when the command ends, and the
// step response's bandwidth and steady-state error.
#include "quell/servo/servo.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "closed_loop.hpp"
#include "quell/units.hpp"
#include "vibration.hpp"

namespace quell::servo {
namespace {

robot::RobotParams with_payload(double kg) { return robot::RobotParams::defaults().with_payload(kg); }

TEST(Servo, TorqueLimitAndAntiWindup) {
  const robot::RobotModel model(with_payload(0));
  Servo servo(ServoParams::defaults(), model, 1e-3);
  motion::JointSample far;
  far.position_rad = Vector3(0.5, 57 * kDeg, 36 * kDeg);  // 0.5 rad away on the swing axis
  const Vector3 motor = servo.motor_reference(Vector3(0, 57 * kDeg, 36 * kDeg));
  ServoOutput out{};
  for (int n = 0; n < 200; ++n) out = servo.update(far, motor, Vector3::Zero());
  EXPECT_DOUBLE_EQ(out.torque_Nm[0], ServoParams::defaults().axes[0].torque_limit_Nm);
  EXPECT_EQ(out.saturated[0], 1.0);
  EXPECT_EQ(servo.integrator()[0], 0.0) << "no wind-up while saturated";
  // Once the error reverses, the torque leaves the limit at once.
  motion::JointSample back;
  back.position_rad = Vector3(-0.5, 57 * kDeg, 36 * kDeg);
  out = servo.update(back, motor, Vector3::Zero());
  EXPECT_DOUBLE_EQ(out.torque_Nm[0], -ServoParams::defaults().axes[0].torque_limit_Nm);
}

TEST(Servo, HoldsTheEquilibriumWithGravityFeedforwardAlone) {
  const robot::RobotModel model(with_payload(120));
  Servo servo(ServoParams::defaults(), model, 1e-3);
  const Vector3 theta(0.1, 57 * kDeg, 36 * kDeg);
  motion::JointSample ref;
  ref.position_rad = theta;
  const robot::State rest = model.equilibrium(theta);
  const ServoOutput out = servo.update(ref, rest.segment<3>(0), Vector3::Zero());
  for (int i = 0; i < 3; ++i) {
    const auto& d = model.params().drives[i];
    const double hold = d.stiffness.torque(rest[i] / d.gear_ratio - theta[i]) / d.gear_ratio;
    EXPECT_NEAR(out.torque_Nm[i], hold, 1e-9) << "axis " << i;
  }
}

// The motor-held swing link, released at 57°/36° with 120 kg from `deflection`, ringing for
// 1.5 s: its frequency by zero crossings.
double motor_held_ring(double deflection_rad) {
  auto p = with_payload(120);
  p.drives[0].motor_inertia_kgm2 = 1e9;  // a motor that does not move
  const robot::RobotModel model(p);
  const Vector3 theta(0, 57 * kDeg, 36 * kDeg);
  const robot::State rest = model.equilibrium(theta);
  robot::State x = rest;
  x[3] -= deflection_rad;
  plant::Integrator integrator(model, x);
  Vector3 hold;
  for (int i = 0; i < 3; ++i) {
    const auto& d = p.drives[i];
    hold[i] = d.stiffness.torque(rest[i] / d.gear_ratio - rest[3 + i]) / d.gear_ratio;
  }
  std::vector<double> swing;
  for (int n = 0; n < 1500; ++n) {
    integrator.advance(hold, 1e-3);
    swing.push_back(integrator.state()[3] - theta[0]);
  }
  return test::zero_crossing_frequency(swing, 1e-3);
}

// The swing axis's residual vibration after a 60° move in 1 s under the servo rings within
// 10 % of the motor-held mode at the same amplitude: the servo holds the motor stiffly enough
// that what is left is the structure's vibration. (The spring is nonlinear, so frequencies
// are compared at equal amplitude; the servo's smoother motor leaves less deflection than a
// perfectly held motor does, docs/model.md "Servo".)
TEST(ServoClosedLoop, SwingResidualStaysTheMotorHeldMode) {
  const motion::Trajectory move({"swing-60", {Vector3(-30, 57, 36) * kDeg, Vector3(30, 57, 36) * kDeg}, {1.0}, 0.25});
  const auto run = run_closed_loop(
      with_payload(120), ServoParams::defaults(), [&](double t) { return move.at(t); }, 2500);
  std::vector<double> deflection;
  double peak = 0;
  for (std::size_t n = 1000; n < run.samples.size(); ++n) {
    const auto& s = run.samples[n];
    deflection.push_back(s.motor_angle_rad[0] / 120.0 - s.link_angle_rad[0]);
    peak = std::max(peak, std::abs(deflection.back()));
  }
  const double closed = test::zero_crossing_frequency(deflection, 1e-3);
  const double held = motor_held_ring(peak);
  std::printf("swing residual under the servo: %.3f Hz from %.2f mrad; motor held from the same deflection: %.3f Hz\n",
              closed, peak * 1e3, held);
  EXPECT_NEAR(closed, held, 0.1 * held);
  EXPECT_EQ(run.saturated_ticks, 0);
}

// When the commanded move ends the link is within 0.2° of its target on every axis: the
// servo's own transient is done and what remains is structural vibration, whose mean over
// the following second (when it has decayed a little) is what we compare.
TEST(ServoClosedLoop, LinkOnTargetWhenTheCommandEnds) {
  for (int number : {1, 2}) {
    const motion::Trajectory traj(motion::table3_trajectory(number));
    for (double payload : {0.0, 60.0, 120.0}) {
      const auto end = static_cast<uint32_t>(std::lround(traj.duration() / 1e-3));
      const auto run = run_closed_loop(
          with_payload(payload), ServoParams::defaults(), [&](double t) { return traj.at(t); }, end + 1000);
      Vector3 mean = Vector3::Zero();
      for (uint32_t n = end; n < end + 1000; ++n) mean += run.samples[n].link_angle_rad / 1000.0;
      const Vector3 at_end = run.samples[end].link_angle_rad - traj.spec().points_rad.back();
      const Vector3 error = mean - traj.spec().points_rad.back();
      std::printf(
          "trajectory %d, %3.0f kg: link error at the end %+.3f %+.3f %+.3f deg, its mean over 1 s %+.4f %+.4f %+.4f "
          "deg\n",
          number, payload, at_end[0] / kDeg, at_end[1] / kDeg, at_end[2] / kDeg, error[0] / kDeg, error[1] / kDeg,
          error[2] / kDeg);
      EXPECT_LT(error.cwiseAbs().maxCoeff(), 0.2 * kDeg) << "trajectory " << number << ", " << payload << " kg";
      EXPECT_EQ(run.saturated_ticks, 0) << "torque limits reached";
    }
  }
}

// A small step on each axis at a time (the link reference steps by 0.2°): rise time 10-90 %
// of the link, bandwidth ≈ 0.35 / t_r, and the steady-state error: the mean error over the
// last second of 6 s (the structure's own vibration averages out). The bounds are what
// docs/model.md "Servo" states: bandwidth 6 Hz (swing), 16 and 19 Hz (arm), each within 15 %,
// and a steady-state error under 0.001°.
TEST(ServoClosedLoop, StepResponseBandwidthAndSteadyStateError) {
  const Vector3 start(0, 57 * kDeg, 36 * kDeg);
  const double stated_hz[3] = {6.0, 16.0, 19.0};
  for (int axis = 0; axis < 3; ++axis) {
    Vector3 target = start;
    target[axis] += 0.2 * kDeg;
    const auto run = run_closed_loop(
        with_payload(120), ServoParams::defaults(),
        [&](double t) {
          motion::JointSample s;
          s.position_rad = t < 0.05 ? start : target;
          return s;
        },
        6050);
    double t10 = 0, t90 = 0;
    for (std::size_t n = 50; n < run.samples.size(); ++n) {
      const double progress = (run.samples[n].link_angle_rad[axis] - start[axis]) / (0.2 * kDeg);
      if (t10 == 0 && progress >= 0.1) t10 = static_cast<double>(n) * 1e-3;
      if (t90 == 0 && progress >= 0.9) t90 = static_cast<double>(n) * 1e-3;
    }
    double error = 0;
    for (std::size_t n = run.samples.size() - 1000; n < run.samples.size(); ++n) {
      error += (run.samples[n].link_angle_rad[axis] - target[axis]) / 1000.0;
    }
    std::printf("axis %d step: rise %.1f ms, bandwidth %.1f Hz, steady-state error %.2e deg\n", axis + 1,
                (t90 - t10) * 1e3, 0.35 / (t90 - t10), error / kDeg);
    ASSERT_GT(t90, t10) << "axis " << axis + 1 << " never rose through 10-90 %";
    EXPECT_NEAR(0.35 / (t90 - t10), stated_hz[axis], 0.15 * stated_hz[axis]) << "axis " << axis + 1;
    EXPECT_LT(std::abs(error), 0.001 * kDeg) << "axis " << axis + 1;
  }
}

}  // namespace
}  // namespace quell::servo
