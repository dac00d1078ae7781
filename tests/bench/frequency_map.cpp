// The plant's modes over poses and payloads: a study, not a test. For Table 3's poses at 0, 60
// and 120 kg it prints the swing mode with the motor held (small amplitude and at 2 mrad) and
// the linear modes of the motor-held and of the free system, frequency and damping ratio.
//   quell_frequency_map
#include <cstdio>
#include <utility>
#include <vector>

#include "quell/analysis/modes.hpp"
#include "quell/robot/model.hpp"
#include "quell/units.hpp"

int main() {
  using namespace quell::robot;
  using quell::analysis::modes_at;
  using quell::analysis::Motors;
  std::printf("swing mode with the motor held [Hz] (small amplitude / 2 mrad), and linear modes of the free system\n");
  std::printf("%8s %6s %6s %8s %8s   %s\n", "payload", "th2", "th3", "f_small", "f_2mrad",
              "motor-held modes [Hz] (zeta) | free-motor modes");
  for (const double payload : {0.0, 60.0, 120.0}) {
    RobotParams p = RobotParams::defaults();
    p.payload_kg = payload;
    const RobotModel model(p);
    for (const auto& [t2, t3] : std::vector<std::pair<double, double>>{{90, 0}, {57, 36}, {26, 0}, {132, 14}}) {
      const Vector3 theta(0, t2 * quell::kDeg, t3 * quell::kDeg);
      std::printf("%8.0f %6.0f %6.0f %8.3f %8.3f  ", payload, t2, t3, swing_frequency_motor_held(model, theta, 0.0),
                  swing_frequency_motor_held(model, theta, 2e-3));
      for (const auto& mode : modes_at(model, theta, Motors::kHeld))
        std::printf(" %.2f (%.3f)", mode.frequency_hz, mode.damping_ratio);
      std::printf("  |");
      for (const auto& mode : modes_at(model, theta))
        std::printf(" %.2f (%.3f)", mode.frequency_hz, mode.damping_ratio);
      std::printf("\n");
    }
  }
  return 0;
}
