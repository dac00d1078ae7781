// CVODE integration: energy conservation, accuracy at the default tolerances, and free
// vibration against the linearised model (the frequency map).
#include "quell/plant/integrator.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "poses.hpp"
#include "quell/robot/analysis.hpp"

namespace quell::plant {
namespace {

// The model's linearisation, which these tests hold the simulation against.
using robot::Mode;
using robot::modes_at;
using robot::Motors;
using robot::swing_frequency_motor_held;
using robot::zero_crossing_frequency;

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

// Excites one linear mode (its shape, small enough to stay linear) and measures the
// frequency of the free vibration.
double simulated_mode_frequency(const RobotModel& model, const Vector3& theta, const Mode& mode, int watch_state) {
  State x = model.equilibrium(theta);
  const Vector3 hold = holding_torque(model, x);
  Eigen::Matrix<double, 12, 1> shape = mode.shape.real();
  shape /= shape.segment<3>(3).cwiseAbs().maxCoeff() + shape.segment<3>(0).cwiseAbs().maxCoeff() / 200.0;
  x += 2e-6 * shape;  // ~2 µrad: well inside the springs' linear range
  Integrator integrator(model, x);
  const double dt = 2e-4;
  std::vector<double> signal;
  const State x_eq = model.equilibrium(theta);
  for (int n = 0; n < static_cast<int>(2.0 / dt); ++n) {
    integrator.advance(hold, dt);
    signal.push_back(integrator.state()[watch_state] - x_eq[watch_state]);
  }
  return measured_frequency(signal, dt);
}

// Held motors are simulated as motors of enormous inertia.
void check_modes(const RobotModel& model, const Vector3& theta, Motors motors, std::size_t expected) {
  const auto modes = modes_at(model, theta, motors);
  ASSERT_EQ(modes.size(), expected);
  {
    {
      for (std::size_t m = 0; m < modes.size(); ++m) {
        const auto& shape = modes[m].shape;
        int watch = 3;
        for (int i = 3; i < 6; ++i)
          if (std::abs(shape[i]) > std::abs(shape[watch])) watch = i;
        const double f_sim = simulated_mode_frequency(model, theta, modes[m], watch);
        EXPECT_NEAR(f_sim, modes[m].frequency_hz, 0.02 * modes[m].frequency_hz)
            << "payload " << model.params().payload_kg << " mode " << m << " motors "
            << (motors == Motors::kHeld ? "held" : "free");
      }
    }
  }
}

TEST(Integrator, FreeVibrationMatchesTheLinearisedModes) {
  for (const double payload : {0.0, 60.0, 120.0}) {
    RobotParams p = RobotParams::defaults();
    p.payload_kg = payload;
    RobotParams held = p;
    for (auto& d : held.drives) d.motor_inertia_kgm2 = 1e12;
    for (const Vector3& theta : {deg(0, 57, 36), deg(0, 90, 0), deg(0, 26, 0)}) {
      check_modes(RobotModel(p), theta, Motors::kFree, 3);
      check_modes(RobotModel(held), theta, Motors::kHeld, 3);
    }
  }
}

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

// The swing mode (motor held, small amplitude) varies with θ2, θ3 and payload exactly as
// eq. 8's M22 does: f² M22 = k_low / 4π² everywhere.
TEST(Integrator, SwingFrequencyFollowsEquationEight) {
  const double k_low = RobotParams::defaults().drives[0].stiffness.k_low_Nm_rad;
  for (const double payload : {0.0, 60.0, 120.0}) {
    RobotParams p = RobotParams::defaults();
    p.payload_kg = payload;
    const RobotModel model(p);
    for (const auto& [t2, t3] :
         std::vector<std::pair<double, double>>{{90, 0}, {57, 36}, {26, 0}, {132, 14}, {70, -20}}) {
      const Vector3 theta = deg(0, t2, t3);
      const auto modes = modes_at(model, theta, Motors::kHeld);
      const auto swing = std::max_element(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
        return std::abs(a.shape[3]) / a.shape.norm() < std::abs(b.shape[3]) / b.shape.norm();
      });
      const double omega_undamped =
          2 * std::numbers::pi * swing->frequency_hz / std::sqrt(1 - std::pow(swing->damping_ratio, 2));
      EXPECT_NEAR(omega_undamped * omega_undamped * model.inertia(theta)(0, 0), k_low, 0.01 * k_low)
          << "payload " << payload << " at " << t2 << "/" << t3;
    }
  }
}

}  // namespace
}  // namespace quell::plant
