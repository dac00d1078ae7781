#include "quell/robot/params.hpp"

namespace quell::robot {

RobotParams RobotParams::defaults() {
  RobotParams p;
  // Swing axis (θ1): no gravity preload, so its residual vibration lives on the soft part of
  // the harmonic drive. M22 ≈ 962 kg·m² at trajectory 1's final pose with 120 kg; with the
  // motor held, a 60° swing in 1 s (trapezoid, 0.25 s ramps) leaves ~13 mrad of deflection
  // ringing at 3.5 Hz (test Tuning.*), which slows towards 2.6 Hz (k_low) as it decays.
  // J_m r² ≈ 25 kg·m² puts the motor-link mode near 25 Hz on the stiff part.
  // Damping: the structure's own (b, link side) gives the residual mode ζ ≈ 2-5 %; the
  // spring's b_k is kept small, since it acts on the motor-link motion of the light motor and
  // alone would damp the two-inertia mode several times more than the structural one.
  p.drives[0] = {.motor_inertia_kgm2 = 1.75e-3,
                 .gear_ratio = 120.0,
                 .motor_viscous_Nms = 1e-3,
                 .link_viscous_Nms = 800.0,
                 .spring_damping_Nms = 150.0,
                 .stiffness = {.k_low_Nm_rad = 2.5e5, .k_high_Nm_rad = 7.5e5, .transition_rad = 2.0e-3}};
  // θ2, θ3: gravity preloads of 2-3 kN·m keep them on the stiff part of the curve.
  p.drives[1] = {.motor_inertia_kgm2 = 2.4e-3,
                 .gear_ratio = 160.0,
                 .motor_viscous_Nms = 1e-3,
                 .link_viscous_Nms = 1000.0,
                 .spring_damping_Nms = 200.0,
                 .stiffness = {.k_low_Nm_rad = 5.0e5, .k_high_Nm_rad = 1.5e6, .transition_rad = 1.0e-3}};
  p.drives[2] = p.drives[1];  // the same drive on both arm axes
  return p;
}

}  // namespace quell::robot
