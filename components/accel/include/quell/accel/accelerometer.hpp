// The tip accelerometer emulator: what a MEMS accelerometer bolted to the tip reads.
//
//   f_W = a_WTip_W − g_W,  g_W = (0, 0, −g)          specific force (gravity included)
//   f_S = R_z(θ1)ᵀ f_W                                 sensor frame S turns with the swing axis:
//                                                     x_S radial (out along the arm), y_S
//                                                     tangential, z_S up
//   y   = quantise(clamp(f_S + bias + n))             n white, σ = density · g · √(f_s / 2)
//
// One sample per control tick (f_s = 1/dt). The noise comes from a Mersenne twister seeded
// per trial and a Box–Muller transform written here: both are specified bit for bit, where
// std::normal_distribution is not, so a trial's samples are the same on every platform.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <random>

namespace quell::accel {

using Vector3 = Eigen::Vector3d;

inline constexpr double kStandardGravity = 9.80665;

struct AccelParams {
  double noise_density_ug_rtHz = 100.0;                 // a realistic MEMS part
  Vector3 bias_m_s2 = Vector3(0.05, -0.03, 0.08);      // per axis, constant
  double lsb_m_s2 = 32.0 * kStandardGravity / 65536.0;  // 16 bits over ±16 g
  double range_m_s2 = 16.0 * kStandardGravity;          // clips beyond ±range
};

// Standard normal deviates, reproducible bit for bit: mt19937_64 and Box–Muller.
class GaussianSource {
 public:
  explicit GaussianSource(uint64_t seed) : engine_(seed) {}
  double next();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

class Accelerometer {
 public:
  Accelerometer(AccelParams params, uint64_t seed, double dt_s);

  // One sample from the tip's acceleration in W (gravity excluded) and the swing angle.
  Vector3 measure(const Vector3& a_WTip_W, double theta1_rad);

  // The noise's standard deviation per sample [m/s²].
  [[nodiscard]] double noise_sigma() const noexcept { return sigma_; }
  // The seed of a trial's noise: one stream per (trial seed, robot).
  static uint64_t trial_seed(uint64_t seed, uint32_t robot);

 private:
  AccelParams params_;
  GaussianSource noise_;
  double sigma_;
};

}  // namespace quell::accel
