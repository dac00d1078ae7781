#include "quell/shaper/shaped_reference.hpp"

#include <gtest/gtest.h>

#include <string>

#include <numbers>

namespace quell::shaper {
namespace {

TEST(ShapedReference, IsTheWeightedSumOfDelayedReferences) {
  const motion::Trajectory traj(motion::table3_trajectory(1));
  const auto zv = design(ShaperKind::kZv, 3.5, 0.03);
  const ShapedReference shaped(traj, {ImpulseSequence{{1.0, 0.0}}, zv, zv});
  EXPECT_NEAR(shaped.end_time(), 1.0 + zv[1].time_s, 1e-15);
  for (double t : {0.0, 0.1, 0.3, 0.77, 1.05, 1.2}) {
    const motion::JointSample s = shaped.at(t);
    const double expected =
        zv[0].amplitude * traj.at(t).position_rad[1] + zv[1].amplitude * traj.at(t - zv[1].time_s).position_rad[1];
    EXPECT_DOUBLE_EQ(s.position_rad[1], expected) << t;
    EXPECT_DOUBLE_EQ(s.position_rad[0], traj.at(t).position_rad[0]) << "an unshaped axis is the reference";
  }
  // Unity gain: it ends where the trajectory ends.
  EXPECT_TRUE(shaped.at(5.0).position_rad.isApprox(traj.at(5.0).position_rad));
}

TEST(ShapedReference, TimeVaryingWithConstantDelayIsTheFixedShaper) {
  const motion::Trajectory traj(motion::table3_trajectory(2));
  const auto two = two_impulse(0.52, 0.14);
  const ShapedReference shaped(traj, {two, two, two});
  for (double t : {0.05, 0.5, 1.1, 1.8}) {
    const motion::JointSample a = shaped.at(t);
    const motion::JointSample b = shaped.at_time_varying(t, Vector3::Constant(0.52), Vector3::Constant(0.14));
    EXPECT_NEAR((a.position_rad - b.position_rad).norm(), 0.0, 1e-15);
    EXPECT_NEAR((a.velocity_rad_s - b.velocity_rad_s).norm(), 0.0, 1e-15);
  }
}

// The rule of a shaper (impulses.hpp), so that neither deployment runs what the other refuses:
// each refusal names the axis and the impulse; an empty first impulse at 0 (a delay) is kept.
TEST(ShapedReference, RefusesWhatTheRuleOfAShaperRefusesNamingTheAxis) {
  const motion::Trajectory traj(motion::table3_trajectory(1));
  const ImpulseSequence unshaped{{1.0, 0.0}};
  auto refusal = [&](const ImpulseSequence& theta2) {
    try {
      (void)ShapedReference(traj, {unshaped, theta2, unshaped});
      return std::string();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
  };
  EXPECT_EQ(refusal({{0.5, 0.0}}), "theta2: amplitudes sum to 0.5, not 1 (the move would end elsewhere)");
  EXPECT_EQ(refusal({{0.5, 0.01}, {0.5, 0.1}}), "theta2.time_s[0] = 0.01: the first impulse is at 0");
  EXPECT_EQ(refusal({{3.0, 0.0}, {-2.0, 0.1}}), "theta2.amplitude[0] = 3 is outside [-2, 2]");
  EXPECT_EQ(refusal({{0.5, 0.0}, {0.5, -0.1}}), "theta2.time_s[1] = -0.1 is outside [0, 10] s");
  EXPECT_EQ(refusal(ImpulseSequence(65, {1.0 / 65, 0.0})), "theta2 has 65 impulses, outside [1, 64]");
  EXPECT_EQ(refusal({}), "theta2 has 0 impulses, outside [1, 64]");
  EXPECT_EQ(refusal({{0.0, 0.0}, {0.5, 0.05}, {0.5, 0.1}}), "");
}

}  // namespace
}  // namespace quell::shaper
