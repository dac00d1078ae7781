#include "quell/accel/accelerometer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace quell::accel {

double GaussianSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Uniforms in (0, 1]: 53 random bits, never 0 (log(0) is not a number).
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(engine_() >> 11) * kScale;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Accelerometer::Accelerometer(AccelParams params, uint64_t seed, double dt_s)
    : params_(std::move(params)), noise_(seed) {
  if (!(dt_s > 0)) throw std::invalid_argument("accelerometer: dt must be positive");
  if (!(params_.noise_density_ug_rtHz >= 0)) throw std::invalid_argument("accelerometer: noise density must be >= 0");
  if (!(params_.lsb_m_s2 >= 0) || !(params_.range_m_s2 > 0)) throw std::invalid_argument("accelerometer: bad LSB or range");
  sigma_ = params_.noise_density_ug_rtHz * 1e-6 * kStandardGravity * std::sqrt(0.5 / dt_s);
}

uint64_t Accelerometer::trial_seed(uint64_t seed, uint32_t robot) {
  // splitmix64 of the pair: nearby seeds give unrelated streams.
  uint64_t z = seed ^ (static_cast<uint64_t>(robot) << 32 | 0x5175656cULL);
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Vector3 Accelerometer::measure(const Vector3& a_WTip_W, double theta1) {
  const Vector3 f_W = a_WTip_W + Vector3(0, 0, kStandardGravity);
  const double c = std::cos(theta1), s = std::sin(theta1);
  const Vector3 f_S(c * f_W[0] + s * f_W[1], -s * f_W[0] + c * f_W[1], f_W[2]);
  Vector3 y;
  for (int i = 0; i < 3; ++i) {
    double v = f_S[i] + params_.bias_m_s2[i] + sigma_ * noise_.next();
    v = std::clamp(v, -params_.range_m_s2, params_.range_m_s2);
    if (params_.lsb_m_s2 > 0) v = std::round(v / params_.lsb_m_s2) * params_.lsb_m_s2;
    y[i] = v;
  }
  return y;
}

}  // namespace quell::accel
