// The computation the lockstep tests distribute: a chaotic map (so that any deviation, a
// sample used twice or one tick off, changes every later value) split into a "plant" half
// and a "servo" half. x_{n+1} = f(x_n, u_n), u_n = g(x_n, n).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "quell/digest.hpp"

namespace quell::test {

struct PingPongState {
  double x[3];
};

inline PingPongState pingpong_initial(uint64_t seed) {
  const double s = static_cast<double>(seed % 1000) / 1000.0;
  return {{0.1 + 0.3 * s, 0.4, 0.7 - 0.2 * s}};
}

inline void pingpong_servo(const double (&x)[3], uint32_t tick, double (&u)[3]) {
  for (int i = 0; i < 3; ++i) u[i] = 0.5 * std::cos(6.0 * x[(i + 1) % 3] + 1e-3 * tick);
}

inline void pingpong_plant(PingPongState& s, const double (&u)[3]) {
  for (int i = 0; i < 3; ++i) s.x[i] = std::fmod(3.9 * s.x[i] * (1.0 - s.x[i]) + 0.05 * (u[i] + 1.0), 1.0);
}

// The digests both halves report: the plant hashes every x_n and u_n it used, the servo every
// x_n it received and u_n it sent; in a correct run they are equal.
struct PingPongDigests {
  std::string plant;
  std::string servo;
};

inline PingPongDigests pingpong_reference(uint64_t seed, uint32_t ticks) {
  Sha256 plant;
  Sha256 servo;
  PingPongState s = pingpong_initial(seed);
  for (uint32_t n = 0; n < ticks; ++n) {
    double u[3];
    servo.update(s.x);
    pingpong_servo(s.x, n, u);
    servo.update(u);
    plant.update(s.x);
    plant.update(u);
    pingpong_plant(s, u);
  }
  return {plant.hex(), servo.hex()};
}

}  // namespace quell::test
