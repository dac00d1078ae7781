// Nonlinear harmonic-drive stiffness: a smooth, softening-at-small-deflection spring.
//
// A harmonic drive's torque-deflection curve is stiff under load and soft near zero torque
// (the classic three-slope curve). We use the smooth (C-infinity) blend
//
//   k(δ)  = k_high - (k_high - k_low) / (1 + (δ/δ_c)²)                    stiffness [N·m/rad]
//   τ(δ)  = k_high δ - (k_high - k_low) δ_c atan(δ/δ_c)                   torque    [N·m]
//   U(δ)  = ½ k_high δ² - (k_high - k_low) δ_c (δ atan(δ/δ_c) - ½ δ_c ln(1 + (δ/δ_c)²))
//
// so k(0) = k_low, k → k_high for |δ| ≫ δ_c, and U' = τ, τ' = k exactly. δ is the link-side
// deflection θ_r = θ_m / r - θ (the paper's eq. 1 to eq. 6, in which this replaces K_T θ_r by τ(θ_r)).
// The swing axis carries no gravity preload, so its small residual vibration sits on the soft
// part: its frequency drops as the amplitude decays (paper section 4.1).
#pragma once

namespace quell::robot {

struct Stiffness {
  double k_low_Nm_rad = 0;    // stiffness at zero deflection
  double k_high_Nm_rad = 0;   // stiffness under load
  double transition_rad = 0;  // δ_c: deflection where the curve blends from low to high

  [[nodiscard]] double torque(double deflection_rad) const;
  [[nodiscard]] double stiffness(double deflection_rad) const;
  [[nodiscard]] double energy(double deflection_rad) const;
  // The deflection that carries `torque_Nm` (τ is strictly increasing: Newton's method).
  [[nodiscard]] double deflection_for(double torque_Nm) const;

  bool operator==(const Stiffness&) const = default;
};

// Effective stiffness of a spring vibrating as δ = a sin(ωt): the first harmonic of τ(δ)
// divided by a (harmonic balance); k(0) at a = 0.
double effective_stiffness(const Stiffness& spring, double amplitude_rad);

}  // namespace quell::robot
