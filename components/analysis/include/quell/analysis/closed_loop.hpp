// The servo's closed loop, linearised: plant (discretised with a zero-order hold) and servo at
// a standstill at link angles θ. Its poles tell stability, margin and the residual modes.
#pragma once

#include <complex>
#include <vector>

#include "quell/robot/model.hpp"
#include "quell/servo/servo.hpp"

namespace quell::analysis {

struct ClosedLoopPole {
  std::complex<double> z;  // discrete pole
  double frequency_hz;     // of s = ln(z)/dt
  double damping_ratio;    // −Re s / |s|; 1 for real poles
  double swing_share;      // |θ1 link| share of the mode's link motion (which axis rings)
};

// Poles of the 15-state closed loop (12 plant states, 3 velocity integrators), sorted by
// frequency. `gain_scale` multiplies every loop gain (K_p, K_v, K_i), for gain margins.
std::vector<ClosedLoopPole> closed_loop_poles(const servo::ServoParams& params, const robot::RobotModel& model,
                                              const robot::Vector3& theta, double dt_s, double gain_scale = 1.0);

// Largest |z|: below 1 is stable.
double spectral_radius(const std::vector<ClosedLoopPole>& poles);

}  // namespace quell::analysis
