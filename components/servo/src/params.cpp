#include "quell/servo/servo.hpp"

namespace quell::servo {

ServoParams ServoParams::defaults() {
  ServoParams p;
  // The two-inertia trap (linearised closed-loop sweep, test ServoSweep): the light motor
  // (J_m r² ≈ 25 kg·m² against ~960 kg·m² of link) must be held stiffly for the residual
  // mode to stay a structural one (K_v K_p r² ≈ 2.6e6 N·m/rad at the link, ten times the
  // spring's soft stiffness), while integral gain beyond a few N·m/rad turns the link modes
  // unstable. K_v is bounded by the 1 kHz sampling (K_v / J_m · dt ≈ 0.7). Torque limits: the
  // peak torque of a heavy-payload robot's servomotors.
  p.axes[0] = {.position_gain_1_s = 150.0, .velocity_gain_Nms = 1.2, .velocity_integral_Nm = 2.0, .torque_limit_Nm = 150.0};
  p.axes[1] = {.position_gain_1_s = 150.0, .velocity_gain_Nms = 1.65, .velocity_integral_Nm = 2.0, .torque_limit_Nm = 150.0};
  p.axes[2] = p.axes[1];
  return p;
}

}  // namespace quell::servo
