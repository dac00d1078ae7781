// TVIST's frequency map: anchored at the identified frequencies at the final pose, and smooth
// along a trajectory (a jump in T2(t) while an axis moves fast would be a jump of the command).
#include <gtest/gtest.h>

#include "quell/analysis/frequency_map.hpp"
#include "quell/motion/trajectory.hpp"

namespace quell::analysis {
namespace {

TEST(FrequencyMap, AnchoredAtTheFinalPoseAndSmoothAlongTrajectoryTwo) {
  auto robot = robot::RobotParams::defaults();
  robot.payload_kg = 120;
  const motion::Trajectory traj(motion::table3_trajectory(2));
  const auto& pts = traj.spec().points_rad;
  const Vector3 anchor(5.85, 5.70, 5.87);
  const FrequencyMap map(robot, servo::ServoParams::defaults(), 1e-3, pts.back(), anchor, 0.45, 2.31, 0, 0.25);
  EXPECT_TRUE(map.frequency_hz(pts.back()).isApprox(anchor, 1e-9));
  Vector3 previous = map.frequency_hz(traj.at(0).position_rad);
  for (double t = 0.05; t <= traj.duration() + 1e-9; t += 0.05) {
    const Vector3 q = traj.at(t).position_rad;
    const Vector3 f = map.frequency_hz(q);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(f[i], 0.5) << "axis " << i + 1 << " at t = " << t << " s";
      EXPECT_LT(std::abs(f[i] / previous[i] - 1), 0.1)
          << "axis " << i + 1 << " at t = " << t << " s, θ = " << q.transpose() << " rad, f = " << f.transpose()
          << " Hz";
    }
    previous = f;
  }
  // The swing inertia grows as the arm stretches out: the swing mode is slowest at the start.
  EXPECT_LT(map.frequency_hz(pts.front())[0], 0.5 * anchor[0]);
}

}  // namespace
}  // namespace quell::analysis
