// CVODE integration: energy conservation, accuracy at the default tolerances, and the
// softening swing's free vibration against its harmonic-balance frequency (against the
// linearised modes: components/analysis/test/modes_test.cpp).
#include "quell/plant/integrator.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "poses.hpp"
#include "vibration.hpp"

namespace quell::plant {
namespace {

using test::deg;

// The swing's closed-form frequency, which these tests hold the simulation against.
using robot::swing_frequency_motor_held;
using test::zero_crossing_frequency;

RobotParams undamped() {
  RobotParams p = RobotParams::defaults();
  for (auto& d : p.drives) d.motor_viscous_Nms = d.link_viscous_Nms = d.spring_damping_Nms = 0;
  return p;
}

Vector3 holding_torque(const RobotModel& model, const State& x) { return model.holding_torque(x); }

TEST(Integrator, ConservesEnergyWithoutDampingOrTorque) {
  const RobotModel model(undamped());
  State x = model.equilibrium(deg(0, 57, 36));
  x.segment<3>(9) << 0.4, -0.3, 0.5;  // link rates: a large free motion
  const Tolerances tight{.relative = 1e-11,
                         .motor_angle_rad = 1e-10,
                         .link_angle_rad = 1e-12,
                         .motor_rate_rad_s = 1e-8,
                         .link_rate_rad_s = 1e-10};
  Integrator integrator(model, x, tight);
  const double e0 = model.energy(x);
  double worst = 0;
  for (int n = 0; n < 10000; ++n) {  // 10 s at 1 kHz, torque zero
    integrator.advance(Vector3::Zero(), 1e-3);
    worst = std::max(worst, std::abs(model.energy(integrator.state()) - e0) / std::abs(e0));
  }
  std::printf("energy drift over 10 s: %.3g relative (E0 = %.1f J)\n", worst, e0);
  EXPECT_LT(worst, 1e-6);
}

TEST(Integrator, DefaultTolerancesAgainstATightReference) {
  const RobotModel model(RobotParams::defaults());
  const State x0 = model.equilibrium(deg(0, 90, 0));
  const Vector3 hold = holding_torque(model, x0);
  const Tolerances tight{.relative = 1e-12,
                         .motor_angle_rad = 1e-11,
                         .link_angle_rad = 1e-13,
                         .motor_rate_rad_s = 1e-9,
                         .link_rate_rad_s = 1e-11};
  Integrator reference(model, x0, tight);
  Integrator fast(model, x0);
  double worst_link_rad = 0, worst_accel = 0, peak_accel = 0;
  for (int n = 0; n < 2000; ++n) {
    // A torque pulse train on every axis: 0.2 s on, then free.
    const Vector3 tau = n < 200 ? Vector3(hold + Vector3(8.0, -6.0, 5.0)) : hold;
    reference.advance(tau, 1e-3);
    fast.advance(tau, 1e-3);
    worst_link_rad =
        std::max(worst_link_rad, (fast.state().segment<3>(3) - reference.state().segment<3>(3)).cwiseAbs().maxCoeff());
    worst_accel = std::max(
        worst_accel, (fast.derivative().segment<3>(9) - reference.derivative().segment<3>(9)).cwiseAbs().maxCoeff());
    peak_accel = std::max(peak_accel, reference.derivative().segment<3>(9).cwiseAbs().maxCoeff());
  }
  std::printf(
      "default vs tight tolerances over 2 s: link angle %.3g rad, link acceleration %.3g rad/s^2 "
      "(%.3g of its peak %.3g)\n",
      worst_link_rad, worst_accel, worst_accel / peak_accel, peak_accel);
  // The error bound of the default tolerances: 1e-7 rad on the link angles (1 % of a 1e-5 rad
  // vibration), and 0.1 % of the peak link acceleration (what the accelerometer sees).
  EXPECT_LT(worst_link_rad, 1e-7);
  EXPECT_LT(worst_accel, 1e-3 * peak_accel);
}

double measured_frequency(const std::vector<double>& signal, double dt) { return zero_crossing_frequency(signal, dt); }

// The harmonic drive softens at small deflection: the swing axis (no gravity preload) rings
// slower at a tenth of the amplitude. Measured on free vibration with the motor held.
TEST(Integrator, ResidualFrequencyDropsAtSmallerAmplitude) {
  RobotParams p = RobotParams::defaults();
  for (auto& d : p.drives) d.motor_inertia_kgm2 = 1e12;
  const RobotModel model(p);
  const Vector3 theta = deg(0, 57, 36);
  auto ring = [&](double amplitude_rad) {
    State x = model.equilibrium(theta);
    x[3] -= amplitude_rad;  // swing link displaced against its spring
    Integrator integrator(model, x);
    const Vector3 hold = holding_torque(model, model.equilibrium(theta));
    std::vector<double> swing;
    const double dt = 1e-3;
    for (int n = 0; n < 1500; ++n) {  // the first 1.5 s, as the residual window
      integrator.advance(hold, dt);
      swing.push_back(integrator.state()[3] - theta[0]);
    }
    return measured_frequency(swing, dt);
  };
  const double full = ring(2e-3), tenth = ring(2e-4);
  std::printf("swing residual frequency at 2 mrad: %.3f Hz, at 0.2 mrad: %.3f Hz\n", full, tenth);
  EXPECT_LT(tenth, 0.95 * full);
  EXPECT_NEAR(tenth, swing_frequency_motor_held(model, theta, 0.0), 0.1 * tenth);
}

// The hardening drive: deflected 2 mrad the swing rings faster than at small amplitude (the
// map itself: tests/bench/frequency_map.cpp).
TEST(Integrator, TheSwingRingsFasterDeflectedTwoMilliradiansThanAtSmallAmplitude) {
  const RobotModel model(RobotParams::defaults());
  for (const auto& q : {deg(0, 57, 36), deg(0, 90, 0), deg(0, 132, 14)})
    EXPECT_GT(swing_frequency_motor_held(model, q, 2e-3), 1.05 * swing_frequency_motor_held(model, q, 0))
        << q.transpose();
}

}  // namespace
}  // namespace quell::plant
