#include <algorithm>
#include <charconv>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "quell/config.hpp"
#include "quell/limits.hpp"
#include "quell/motion/trajectory.hpp"
#include "quell/units.hpp"

namespace quell::motion {

namespace {

Vector3 per_axis(const std::vector<double>& values) {
  return values.size() == 1 ? Vector3::Constant(values[0]) : Vector3(values[0], values[1], values[2]);
}
}  // namespace

TrajectorySpec load_trajectory_file(const std::string& path, JointLimits& limits) {
  ConfigReader r(path);
  TrajectorySpec spec;
  spec.name = "custom";
  r.text("name", spec.name, 31);
  r.require("points_deg", "a list of [θ1, θ2, θ3] in degrees");
  r.require("durations_s", "one duration per segment, seconds");
  std::vector<std::vector<double>> points;
  r.number_rows("points_deg", points, 2, static_cast<std::size_t>(limits::kMaxPoints), 3, -360, 360, "deg");
  r.numbers("durations_s", spec.durations_s, 1, static_cast<std::size_t>(limits::kMaxPoints - 1), limits::kMinSegment_s,
            limits::kMaxSegment_s, "s");
  r.number("ramp_fraction", spec.ramp_fraction, limits::kMinRampFraction, limits::kMaxRampFraction, "");
  std::vector<double> speed{limits.max_speed_rad_s[0] / kDeg};
  std::vector<double> accel{limits.max_acceleration_rad_s2[0] / kDeg};
  const bool has_speed = r.has("limits.max_speed_deg_s"), has_accel = r.has("limits.max_acceleration_deg_s2");
  r.numbers("limits.max_speed_deg_s", speed, 1, 3, 1, 1000, "deg/s");
  r.numbers("limits.max_acceleration_deg_s2", accel, 1, 3, 1, 100000, "deg/s^2");
  if (speed.size() == 2 || accel.size() == 2) throw ConfigError(path + ": a limit is one number or one per axis (3)");
  r.reject_unknown_keys();
  if (has_speed) limits.max_speed_rad_s = per_axis(speed) * kDeg;
  if (has_accel) limits.max_acceleration_rad_s2 = per_axis(accel) * kDeg;
  for (const auto& p : points) spec.points_rad.push_back(Vector3(p[0], p[1], p[2]) * kDeg);
  try {
    (void)Trajectory(spec, limits);  // the checks of the profile itself
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return spec;
}

std::string trajectory_file_text(const TrajectorySpec& spec) {
  auto number = [](double v, const char* format) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return std::string(b);
  };
  // The reader's own limit and a name needing no escapes: what is written reads back as it is.
  if (spec.name.size() > 31 || std::any_of(spec.name.begin(), spec.name.end(), [](char c) {
        return c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20;
      }))
    throw std::invalid_argument("a trajectory file's name has at most 31 characters, no quote, backslash or control");
  std::string out = "name = \"" + spec.name + "\"\npoints_deg = [";
  for (std::size_t k = 0; k < spec.points_rad.size(); ++k) {
    out += k ? ", [" : "[";
    for (int i = 0; i < 3; ++i) out += (i ? ", " : "") + number(spec.points_rad[k][i] / kDeg, "%.1f");
    out += "]";
  }
  out += "]\ndurations_s = [";
  for (std::size_t j = 0; j < spec.durations_s.size(); ++j)
    out += (j ? ", " : "") + number(spec.durations_s[j], "%.2f");
  char ramp[32];  // the shortest text that reads back to the same double
  out += "]\nramp_fraction = " + std::string(ramp, std::to_chars(ramp, ramp + sizeof ramp, spec.ramp_fraction).ptr) +
         "\n";
  return out;
}

}  // namespace quell::motion
