#include "quell/motion/trajectory.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

#include "process.hpp"
#include "quell/config.hpp"
#include "quell/units.hpp"

namespace quell::motion {
namespace {

// Integrating the sampled acceleration and velocity reproduces the position: the profile is
// consistent, continuous in position and velocity.
void expect_consistent(const Trajectory& traj) {
  const double dt = 1e-5;
  JointSample prev = traj.at(0);
  Vector3 x = prev.position_rad, v = prev.velocity_rad_s;
  for (double t = dt; t <= traj.duration() + 0.1; t += dt) {
    const JointSample s = traj.at(t);
    v += 0.5 * (prev.acceleration_rad_s2 + s.acceleration_rad_s2) * dt;
    x += 0.5 * (prev.velocity_rad_s + s.velocity_rad_s) * dt;
    ASSERT_LT((v - s.velocity_rad_s).cwiseAbs().maxCoeff(), 1e-3) << "t=" << t;
    ASSERT_LT((x - s.position_rad).cwiseAbs().maxCoeff(), 1e-6) << "t=" << t;
    prev = s;
  }
}

TEST(Trajectory, TableThreeTrajectoryOneIsASynchronisedTrapezoid) {
  const Trajectory traj(table3_trajectory(1));
  EXPECT_DOUBLE_EQ(traj.duration(), 1.0);
  EXPECT_TRUE(traj.at(0).position_rad.isApprox(Vector3(0, 90, 0) * kDeg));
  EXPECT_TRUE(traj.at(1.0).position_rad.isApprox(Vector3(0, 57, 36) * kDeg));
  EXPECT_EQ(traj.at(2.0).velocity_rad_s, Vector3::Zero());
  // Cruise velocity Δ / (D − t_a), for 0.25 < t < 0.75, on both moving axes at once.
  const JointSample mid = traj.at(0.5);
  EXPECT_NEAR(mid.velocity_rad_s[1], -33 * kDeg / 0.75, 1e-12);
  EXPECT_NEAR(mid.velocity_rad_s[2], 36 * kDeg / 0.75, 1e-12);
  EXPECT_EQ(mid.velocity_rad_s[0], 0.0) << "trajectory 1 does not move the swing axis";
  EXPECT_NEAR(traj.at(0.1).acceleration_rad_s2[1], -33 * kDeg / (0.25 * 0.75), 1e-9);
  expect_consistent(traj);
}

TEST(Trajectory, ViaPointsArePassedWithoutStopping) {
  const Trajectory traj(table3_trajectory(2));
  EXPECT_DOUBLE_EQ(traj.duration(), 1.75);
  const JointSample via = traj.at(1.0);
  EXPECT_TRUE(via.position_rad.isApprox(Vector3(0, 90, 0) * kDeg, 1e-12)) << "exactly through the via point";
  EXPECT_LT(via.velocity_rad_s[0], -0.5) << "θ1 keeps moving through the via point";
  EXPECT_GT(via.velocity_rad_s[1], 0.5) << "θ2 keeps moving through the via point";
  EXPECT_EQ(via.velocity_rad_s[2], 0.0) << "θ3 stands still, then moves: it stops at the via point";
  EXPECT_TRUE(traj.at(1.75).position_rad.isApprox(Vector3(-45, 132, 14) * kDeg));
  expect_consistent(traj);
}

TEST(Trajectory, LimitsAreCheckedWithAClearError) {
  auto error = [](TrajectorySpec spec) {
    try {
      Trajectory t(std::move(spec));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  TrajectorySpec fast{"fast", {Vector3(-60, 57, 36) * kDeg, Vector3(60, 57, 36) * kDeg}, {0.5}, 0.25};
  EXPECT_EQ(error(fast), "segment 0: theta1 needs 320 deg/s, above its limit of 150 deg/s: lengthen durations_s[0]");
  TrajectorySpec far{"far", {Vector3(0, 57, 36) * kDeg, Vector3(200, 57, 36) * kDeg}, {3.0}, 0.25};
  EXPECT_EQ(error(far), "point 1: theta1 = 200 deg is outside its range [-180, 180] deg");
  TrajectorySpec folded{"folded", {Vector3(0, 57, 36) * kDeg, Vector3(0, 40, 36) * kDeg}, {3.0}, 0.25};
  EXPECT_EQ(error(folded), "point 1: theta2 - theta3 = 4 deg is outside the parallelogram's range [10, 170] deg");
  TrajectorySpec zero{"zero", {Vector3(0, 57, 36) * kDeg, Vector3(10, 57, 36) * kDeg}, {0.0}, 0.25};
  EXPECT_EQ(error(zero), "durations_s[0] must be positive, got 0.000000");
  TrajectorySpec count{"count", {Vector3(0, 57, 36) * kDeg, Vector3(10, 57, 36) * kDeg}, {1.0, 1.0}, 0.25};
  EXPECT_EQ(error(count), "durations_s needs one entry per segment: 1 for 2 points, got 2");
}

std::string write(const std::string& text) {
  const std::string path = quell::test::test_dir() + "/trajectory.toml";
  std::ofstream(path) << text;
  return path;
}

TEST(TrajectoryFile, TheArchitectureExampleLoads) {
  JointLimits limits = JointLimits::defaults();
  const auto spec = load_trajectory_file(write("name = \"swing-60\"\n"
                                               "points_deg = [[-30.0, 57.0, 36.0], [30.0, 57.0, 36.0]]\n"
                                               "durations_s = [1.0]\n"),
                                         limits);
  EXPECT_EQ(spec.name, "swing-60");
  ASSERT_EQ(spec.points_rad.size(), 2u);
  EXPECT_NEAR(spec.points_rad[0][0], -30 * kDeg, 1e-15);
  EXPECT_EQ(spec.durations_s, std::vector<double>{1.0});
}

TEST(TrajectoryFile, BadFilesAreRefusedNamingTheProblem) {
  auto error = [](const std::string& text) {
    JointLimits limits = JointLimits::defaults();
    try {
      load_trajectory_file(write(text), limits);
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      return what.substr(what.find("trajectory.toml"));
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("points_deg = [[0, 57, 36], [10, 57, 36]]\n"),
            "trajectory.toml: durations_s is missing (one duration per segment, seconds)");
  EXPECT_EQ(error("points_deg = [[0, 57, 36], [10, 57, 36]]\ndurations_s = [1]\nspeed = 3\n"),
            "trajectory.toml:3: unknown key 'speed'");
  EXPECT_EQ(error("points_deg = [[0, 57, 36], [10, 57, 36]]\nduration_s = [1]\n"),
            "trajectory.toml: durations_s is missing (one duration per segment, seconds); line 2 has 'duration_s': did "
            "you mean durations_s?");
  EXPECT_EQ(error("points_deg = [[0, 57, 36], [90, 57, 36]]\ndurations_s = [1]\n[limits]\nmax_speed_deg_s = 60\n"),
            "trajectory.toml: segment 0: theta1 needs 120 deg/s, above its limit of 60 deg/s: lengthen durations_s[0]");
  EXPECT_EQ(error("points_deg = [[0, 57, 36], [10, 57, nan]]\ndurations_s = [1]\n"),
            "trajectory.toml:1: points_deg[1][2] = nan is out of range: allowed [-360, 360] deg");
}

}  // namespace
}  // namespace quell::motion
