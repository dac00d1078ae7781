// The servo's closed loop, linearised: stable with margin at every pose and payload, and its
// swing mode the motor-held one.
#include "quell/analysis/closed_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "quell/motion/trajectory.hpp"
#include "quell/units.hpp"

namespace quell::analysis {
namespace {

using robot::Vector3;

robot::RobotParams with_payload(double kg) { return robot::RobotParams::defaults().with_payload(kg); }

// Every configuration of a grid over the joint ranges (the parallelogram's limits kept), at
// 0, 60 and 120 kg: stable, every oscillatory pole damped ≥ 1 %, and still stable with every
// loop gain ×1.5 and ×0.67 (gain margin).
TEST(ServoClosedLoop, StableWithMarginEverywhere) {
  const auto params = servo::ServoParams::defaults();
  const auto limits = motion::JointLimits::defaults();
  int checked = 0;
  double worst_zeta = 1, worst_radius = 0;
  for (double payload : {0.0, 60.0, 120.0}) {
    const robot::RobotModel model(with_payload(payload));
    for (double t2 = 0; t2 <= 150; t2 += 15) {
      for (double t3 = -60; t3 <= 75; t3 += 15) {
        const double fold = (t2 - t3) * kDeg;
        if (fold < limits.min_parallelogram_rad || fold > limits.max_parallelogram_rad) continue;
        const Vector3 theta(0, t2 * kDeg, t3 * kDeg);
        const auto poles = closed_loop_poles(params, model, theta, 1e-3);
        worst_radius = std::max(worst_radius, spectral_radius(poles));
        for (const auto& p : poles) {
          if (p.frequency_hz > 0.1) worst_zeta = std::min(worst_zeta, p.damping_ratio);
        }
        EXPECT_LT(spectral_radius(poles), 1.0) << payload << " kg at " << t2 << "/" << t3;
        EXPECT_LT(spectral_radius(closed_loop_poles(params, model, theta, 1e-3, 1.5)), 1.0) << "gain x1.5";
        EXPECT_LT(spectral_radius(closed_loop_poles(params, model, theta, 1e-3, 0.67)), 1.0) << "gain x0.67";
        ++checked;
      }
    }
  }
  std::printf("closed loop over %d configurations: spectral radius <= %.5f, oscillatory poles damped >= %.3f\n",
              checked, worst_radius, worst_zeta);
  EXPECT_GE(worst_zeta, 0.01);
  EXPECT_GT(checked, 150);
}

// Linearised, at every pose and payload: the closed loop's swing mode within 10 % of the
// motor-held swing mode.
TEST(ServoClosedLoop, LinearSwingModeWithinTenPercentOfMotorHeld) {
  for (double payload : {0.0, 60.0, 120.0}) {
    const robot::RobotModel model(with_payload(payload));
    for (auto [t2, t3] : std::vector<std::pair<double, double>>{{90, 0}, {57, 36}, {26, 0}, {132, 14}, {70, -20}}) {
      const Vector3 theta(0, t2 * kDeg, t3 * kDeg);
      const double held = robot::swing_frequency_motor_held(model, theta, 0.0);
      double closed = 0;
      for (const auto& p : closed_loop_poles(servo::ServoParams::defaults(), model, theta, 1e-3)) {
        if (p.swing_share > 0.9 && p.frequency_hz > 0.5) {
          closed = p.frequency_hz;
          break;
        }
      }
      EXPECT_NEAR(closed, held, 0.1 * held) << payload << " kg at " << t2 << "/" << t3;
    }
  }
}

}  // namespace
}  // namespace quell::analysis
