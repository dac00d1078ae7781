#include "quell/robot/stiffness.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace quell::robot {

double Stiffness::torque(double d) const {
  return k_high_Nm_rad * d - (k_high_Nm_rad - k_low_Nm_rad) * transition_rad * std::atan(d / transition_rad);
}

double Stiffness::stiffness(double d) const {
  const double u = d / transition_rad;
  return k_high_Nm_rad - (k_high_Nm_rad - k_low_Nm_rad) / (1.0 + u * u);
}

double Stiffness::energy(double d) const {
  const double c = transition_rad;
  const double u = d / c;
  return 0.5 * k_high_Nm_rad * d * d -
         (k_high_Nm_rad - k_low_Nm_rad) * c * (d * std::atan(u) - 0.5 * c * std::log1p(u * u));
}

double Stiffness::deflection_for(double torque_Nm) const {
  double d = torque_Nm / k_high_Nm_rad;
  for (int i = 0; i < 100; ++i) {
    const double step = (torque(d) - torque_Nm) / stiffness(d);
    d -= step;
    if (std::abs(step) <= 1e-15 * (1.0 + std::abs(d))) return d;
  }
  throw std::runtime_error("Stiffness::deflection_for: no convergence for torque " + std::to_string(torque_Nm));
}

double effective_stiffness(const Stiffness& spring, double a) {
  if (a <= 0) return spring.stiffness(0.0);
  // k_eff = (1/(π a)) ∫₀^{2π} τ(a sin φ) sin φ dφ, by the midpoint rule (smooth, periodic).
  constexpr int kSamples = 512;
  double sum = 0;
  for (int n = 0; n < kSamples; ++n) {
    const double phi = 2 * std::numbers::pi * (n + 0.5) / kSamples;
    sum += spring.torque(a * std::sin(phi)) * std::sin(phi);
  }
  return sum * (2 * std::numbers::pi / kSamples) / (std::numbers::pi * a);
}

}  // namespace quell::robot
