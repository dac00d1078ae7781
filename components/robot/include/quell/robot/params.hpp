// Parameters of the 3-axis flexible-joint robot (paper section 2, Fig. 1, Fig. 2, Table 1).
// Table 1 gives the lengths and masses; everything else is a choice documented here and in
// docs/model.md ("Plant model").
#pragma once

#include <array>

#include "quell/robot/stiffness.hpp"

namespace quell::robot {

// Link geometry and mass (Table 1), uniform links (the paper's assumption under eq. 7).
struct LinkParams {
  double l_a_m = 1.25, l_b_m = 0.5, l_c_m = 1.25, l_d_m = 1.8;           // Table 1
  double m_a_kg = 160.0, m_b_kg = 260.0, m_c_kg = 30.0, m_d_kg = 260.0;  // Table 1
  // Centres of gravity: half of each link's length, measured from the joint the paper's
  // eq. 8 measures it from (for link d: the elbow). This is the uniform-link reading that gives
  // M22 ≈ 962 kg·m² at trajectory 1's final pose with 120 kg.
  double l_ga_m = 0.625, l_gb_m = 0.25, l_gc_m = 0.625, l_gd_m = 0.9;
  // Moments of inertia of uniform slender rods about their centre: J = m l² / 12.
  double J_a_kgm2 = 160.0 * 1.25 * 1.25 / 12.0;
  double J_b_kgm2 = 260.0 * 0.5 * 0.5 / 12.0;
  double J_c_kgm2 = 30.0 * 1.25 * 1.25 / 12.0;
  double J_d_kgm2 = 260.0 * 1.8 * 1.8 / 12.0;

  bool operator==(const LinkParams&) const = default;
};

// One axis's drive: motor, gear, harmonic-drive spring and damping (paper Fig. 2).
struct DriveParams {
  double motor_inertia_kgm2 = 0;  // J_m, at the motor shaft
  double gear_ratio = 1;          // r: θ_link = θ_m / r when the spring is relaxed
  double motor_viscous_Nms = 0;   // b_m, at the motor shaft [N·m·s/rad]
  double link_viscous_Nms = 0;    // b_i, at the link [N·m·s/rad]
  double spring_damping_Nms = 0;  // b_k, across the spring, link side [N·m·s/rad]
  Stiffness stiffness;            // K_T(δ), link side

  bool operator==(const DriveParams&) const = default;
};

struct RobotParams {
  LinkParams links;
  std::array<DriveParams, 3> drives;
  double payload_kg = 120.0;  // m_P, at the tip
  double gravity_m_s2 = 9.80665;

  // The defaults (see params.cpp): at trajectory 1's final pose with 120 kg, the swing mode
  // with the motor held rings at 3.5 Hz after a 1 s move; motor-link modes near 25 Hz;
  // damping ratios of a few percent.
  static RobotParams defaults();

  // These parameters carrying a trial's payload in place of the configured one (every
  // component that models the robot for a trial takes the trial's).
  [[nodiscard]] RobotParams with_payload(double kg) const {
    RobotParams p = *this;
    p.payload_kg = kg;
    return p;
  }

  bool operator==(const RobotParams&) const = default;
};

}  // namespace quell::robot
