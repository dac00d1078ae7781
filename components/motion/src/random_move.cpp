#include "quell/motion/random_move.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "quell/units.hpp"

namespace quell::motion {

namespace {

class Draws {
 public:
  explicit Draws(uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  uint64_t below(uint64_t n) { return rng_() % n; }

 private:
  std::mt19937_64 rng_;
};

// v on a grid of 1/`per_unit` (tenths, hundredths) as the nearest double to the decimal a file
// writes: the division is correctly rounded, as the file's parse is.
double on_grid(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }

// The largest displacement a rest-to-rest segment of `duration_s` makes within an axis's speed
// and acceleration limits (the profile of trajectory.hpp: v = Δ / (D (1 − r)), a = v / (r D)),
// with a margin for the via points' velocities, which Trajectory's own check has the last word on.
double reach_rad(double duration_s, double ramp_fraction, double max_speed, double max_accel) {
  const double r = ramp_fraction;
  return 0.9 * std::min(max_speed * duration_s * (1 - r), max_accel * r * (1 - r) * duration_s * duration_s);
}

}  // namespace

RandomMove random_move(uint64_t seed, const JointLimits& limits) {
  Draws draw(seed);
  constexpr int kAttempts = 10000;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    RandomMove move;
    move.spec.name = "random-" + std::to_string(seed);
    const auto segments = static_cast<std::size_t>(1 + draw.below(3));
    std::array<int, 3> order{0, 1, 2};
    for (int i = 2; i > 0; --i)
      std::swap(order[static_cast<std::size_t>(i)], order[draw.below(static_cast<uint64_t>(i) + 1)]);
    const auto moving_count = static_cast<std::size_t>(1 + draw.below(3));
    for (std::size_t k = 0; k < moving_count; ++k) move.moving[static_cast<std::size_t>(order[k])] = true;
    for (std::size_t j = 0; j < segments; ++j) move.spec.durations_s.push_back(on_grid(draw.uniform(0.5, 2.0), 100));
    Vector3 deg;
    for (int i = 0; i < 3; ++i) deg[i] = on_grid(draw.uniform(limits.min_rad[i], limits.max_rad[i]) / kDeg, 10);
    std::vector<Vector3> points_deg{deg};
    for (std::size_t j = 0; j < segments; ++j) {
      for (int i = 0; i < 3; ++i) {
        if (!move.moving[static_cast<std::size_t>(i)]) continue;
        const double reach = reach_rad(move.spec.durations_s[j], move.spec.ramp_fraction, limits.max_speed_rad_s[i],
                                       limits.max_acceleration_rad_s2[i]) /
                             kDeg;
        const double lo = std::ceil(10 * std::max(limits.min_rad[i] / kDeg, deg[i] - reach)) / 10;
        const double hi = std::floor(10 * std::min(limits.max_rad[i] / kDeg, deg[i] + reach)) / 10;
        deg[i] = std::clamp(on_grid(draw.uniform(lo, hi), 10), lo, hi);
      }
      points_deg.push_back(deg);
    }
    // The file's own conversion (trajectory_file.cpp), so that a file of this move is this move.
    for (const auto& p : points_deg) move.spec.points_rad.push_back(Vector3(p[0], p[1], p[2]) * kDeg);
    move.payload_kg = on_grid(draw.uniform(0, 120), 10);
    move.noise_seed = 1 + draw.below(1000000);
    // A moving axis moves at least 2° somewhere along the path (else nothing a shaper sees); the
    // parallelogram's range and the via points' limits are Trajectory's checks.
    bool moves = true;
    for (int i = 0; i < 3; ++i) {
      if (!move.moving[static_cast<std::size_t>(i)]) continue;
      double lo = points_deg.front()[i], hi = lo;
      for (const auto& p : points_deg) lo = std::min(lo, p[i]), hi = std::max(hi, p[i]);
      moves = moves && hi - lo >= 2.0;
    }
    if (!moves) continue;
    try {
      (void)Trajectory(move.spec, limits);
      return move;
    } catch (const std::invalid_argument&) {
      // Outside the parallelogram's range or a via point's limit: draw again.
    }
  }
  throw std::runtime_error("random_move: no move within the limits after " + std::to_string(kAttempts) + " draws");
}

}  // namespace quell::motion
