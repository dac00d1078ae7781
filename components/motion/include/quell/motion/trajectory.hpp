// Reference trajectories in joint space (paper section 4.1): synchronised moves with
// trapezoidal velocity profiles, through via points without stopping.
//
// Segment j goes from point j to point j+1 in durations[j]. Every axis starts and ends a
// segment together; its velocity ramps linearly for ramp_fraction·D at each end of the segment
// and is constant in between, so acceleration is piecewise constant and velocity continuous.
// At a via point an axis keeps moving with the via velocity
//   v_via = (v̄_j + v̄_{j+1}) / 2 if both segments' mean velocities have the same sign, else 0
// and passes exactly through the point at exactly its time. The cruise velocity of a segment
// follows from its displacement: Δ = v_c (D − t_a) + (v_start + v_end) t_a / 2.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

namespace quell::motion {

// The three axes' names, [θ1, θ2, θ3], wherever a file or a message names an axis (summary.json,
// shaper.toml, trajectory files' errors).
inline constexpr std::array<const char*, 3> kAxisNames{"theta1", "theta2", "theta3"};

using Vector3 = Eigen::Vector3d;

struct JointSample {
  Vector3 position_rad = Vector3::Zero();
  Vector3 velocity_rad_s = Vector3::Zero();
  Vector3 acceleration_rad_s2 = Vector3::Zero();
};

// Limits a trajectory is checked against; defaults for the paper's heavy-payload robot.
struct JointLimits {
  Vector3 min_rad, max_rad;      // joint ranges
  double min_parallelogram_rad;  // θ2 − θ3: the linkage must not fold flat
  double max_parallelogram_rad;
  Vector3 max_speed_rad_s;
  Vector3 max_acceleration_rad_s2;
  static JointLimits defaults();
};

struct TrajectorySpec {
  std::string name;
  std::vector<Vector3> points_rad;  // at least two
  std::vector<double> durations_s;  // one per segment
  double ramp_fraction = 0.25;      // t_a / D of every segment, in (0, 0.5]
  bool operator==(const TrajectorySpec&) const = default;
};

class Trajectory {
 public:
  // Builds the profile; throws std::invalid_argument naming what is wrong (too few points,
  // non-positive durations, a limit exceeded: which axis, where, by how much).
  Trajectory(TrajectorySpec spec, const JointLimits& limits = JointLimits::defaults());

  // Position, velocity, acceleration at t [s]; before 0 the first point, after the end the
  // last, at rest.
  [[nodiscard]] JointSample at(double t) const;
  [[nodiscard]] double duration() const noexcept { return end_time_; }
  [[nodiscard]] const TrajectorySpec& spec() const noexcept { return spec_; }
  // Velocity of each axis at each point (rest at the ends).
  [[nodiscard]] const std::vector<Vector3>& point_velocities() const noexcept { return point_velocities_; }

 private:
  TrajectorySpec spec_;
  std::vector<double> start_times_;
  std::vector<Vector3> point_velocities_;
  std::vector<Vector3> cruise_velocities_;
  double end_time_ = 0;
};

// The paper's Table 3 trajectories. 1: θ2 90°→57°, θ3 0°→36° in 1.0 s (the swing axis does
// not move). 2: (58.6°, 26°, 0°) → via (0°, 90°, 0°) → (−45°, 132°, 14°); the paper gives no
// durations: 1.0 s and 0.75 s (docs/architecture.md "The chain of a trial").
TrajectorySpec table3_trajectory(int number);

// A user's trajectory file (docs/architecture.md "Trajectory files"): name, points_deg, durations_s, and the
// optional ramp_fraction and [limits] (max_speed_deg_s, max_acceleration_deg_s2, each a
// number or a list of 3). Errors name the file, line and key.
TrajectorySpec load_trajectory_file(const std::string& path, JointLimits& limits);
// `spec` as a trajectory file (name, points_deg, durations_s, ramp_fraction) that
// load_trajectory_file reads back to the same spec bit for bit when its points are on a 0.1°
// grid and its durations on a 10 ms grid (as random_move.hpp's are). It writes no [limits]: the
// file is checked against the defaults. A name the reader would refuse (over 31 characters, a
// quote, a backslash, a control character) throws std::invalid_argument.
std::string trajectory_file_text(const TrajectorySpec& spec);

}  // namespace quell::motion
