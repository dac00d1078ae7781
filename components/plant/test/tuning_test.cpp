// The calibration target: at trajectory 1's final pose (θ2 = 57°, θ3 = 36°) with
// 120 kg, the swing axis's mode with the motor held is 3.5 ± 0.3 Hz at the amplitude a 1 s
// move leaves. "Motor held": the motor follows the move exactly (an enormous motor inertia
// driven by the reference acceleration), so only the link and its spring ring.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <utility>

#include "quell/plant/integrator.hpp"
#include "quell/units.hpp"
#include "vibration.hpp"

namespace quell::plant {
namespace {

using test::zero_crossing_frequency;

// Trapezoidal velocity move of `distance` in `duration`, accelerating for `ramp` at each end.
double trapezoid_acceleration(double t, double distance, double duration, double ramp) {
  const double a = distance / (ramp * (duration - ramp));
  if (t < ramp) return a;
  if (t < duration - ramp) return 0.0;
  if (t < duration) return -a;
  return 0.0;
}

struct Residual {
  double frequency_hz;
  double amplitude_rad;
};

Residual swing_move_residual(const RobotParams& base, double distance_rad) {
  RobotParams p = base;
  constexpr double kHeldInertia = 1e9;
  p.drives[0].motor_inertia_kgm2 = kHeldInertia;
  const RobotModel model(p);
  const Eigen::Vector3d start(-distance_rad / 2, 57 * kDeg, 36 * kDeg);
  State x = model.equilibrium(start);
  Vector3 hold;
  for (int i = 0; i < 3; ++i) {
    const auto& d = p.drives[i];
    hold[i] = d.stiffness.torque(x[i] / d.gear_ratio - x[3 + i]) / d.gear_ratio;
  }
  Integrator integrator(model, x);
  const double dt = 1e-3, r = p.drives[0].gear_ratio;
  std::vector<double> deflection;
  double amplitude = 0;
  for (int n = 0; n < 2500; ++n) {
    const double t = n * dt;
    Vector3 tau = hold;
    tau[0] = kHeldInertia * r * trapezoid_acceleration(t, distance_rad, 1.0, 0.25);
    integrator.advance(tau, dt);
    if (t >= 1.0) {  // the residual window [1.0, 2.5) s
      const State& s = integrator.state();
      deflection.push_back(s[0] / r - s[3]);
      amplitude = std::max(amplitude, std::abs(deflection.back()));
    }
  }
  const double f = zero_crossing_frequency(deflection, dt);
  return {f, amplitude};
}

// What docs/model.md "Plant model" states: a 60° move rings at 3.5 Hz with ~13 mrad of
// deflection; 30° at 2.5 Hz and 90° at 4.5 Hz (the hardening drive rings faster the harder it
// is deflected).
TEST(Tuning, SwingModeAfterAOneSecondMoveIsThreeAndAHalfHertz) {
  const RobotParams p = RobotParams::defaults();
  const std::pair<double, double> stated[] = {{30.0, 2.5}, {60.0, 3.5}, {90.0, 4.5}};  // degrees, Hz
  for (const auto& [degrees, hz] : stated) {
    const Residual r = swing_move_residual(p, degrees * kDeg);
    std::printf("swing move of %.0f deg in 1 s: residual %.3f Hz, peak deflection %.3g rad\n", degrees, r.frequency_hz,
                r.amplitude_rad);
    EXPECT_NEAR(r.frequency_hz, hz, 0.1) << degrees << " deg";
  }
  EXPECT_NEAR(swing_move_residual(p, 60 * kDeg).amplitude_rad, 0.013, 0.002) << "~13 mrad";
}

}  // namespace
}  // namespace quell::plant
