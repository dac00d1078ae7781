// An outside program on an installed Quell: one MLIST learning step on a machine it simulates
// itself (two lightly damped modes ringing after a move), the learned shaper written as
// shaper.toml and read back. Exit 0 when the step cut the residual vibration.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "quell/learner/mlist.hpp"
#include "quell/shaper/impulses.hpp"
#include "quell/shaper/shaper_file.hpp"

namespace {
constexpr double kDt = 1e-3, kMove = 1.0;

// The machine's residual ν for a command shaped by `shaper`: each impulse starts a copy of the
// move's ringing, two modes on two sensor axes.
quell::learner::Signals ring(const quell::shaper::ImpulseSequence& shaper) {
  quell::learner::Signals nu;
  for (auto& axis : nu) axis.assign(3000, 0.0);
  const double modes[2][3] = {{4.0, 0.03, 1.0}, {9.0, 0.05, 0.5}};  // Hz, zeta, amplitude
  for (const auto& impulse : shaper) {
    for (std::size_t n = 0; n < 3000; ++n) {
      const double t = static_cast<double>(n) * kDt - kMove - impulse.time_s;
      if (t < 0) continue;
      for (std::size_t m = 0; m < 2; ++m) {
        const double w = 2 * std::numbers::pi * modes[m][0], z = modes[m][1];
        nu[m + 1][n] += impulse.amplitude * modes[m][2] * std::exp(-z * w * t) * std::sin(w * std::sqrt(1 - z * z) * t);
      }
    }
  }
  return nu;
}
}  // namespace

int main() {
  const quell::learner::ResidualWindow window{kMove, 1.5};
  quell::learner::MlistSettings settings;
  settings.max_duration_s = 0.3;
  quell::learner::MlistLearner learner(ring({{1.0, 0.0}}), kDt, window, settings);
  const double unshaped = learner.best_M();
  const auto shaper = learner.impulses(learner.next());
  const double shaped = learner.observe(ring(shaper));
  quell::shaper::ShaperFile file;
  file.axes = {quell::shaper::ImpulseSequence{{1.0, 0.0}}, shaper, shaper};
  file.mode = "mlist";
  const auto back = quell::shaper::parse_shaper_file(quell::shaper::shaper_file_text(file), "shaper.toml");
  std::printf("M unshaped %.4f, after one MLIST step %.4f (%zu impulses)\n", unshaped, shaped, shaper.size());
  return shaped < 0.2 * unshaped && back.axes[1].size() == shaper.size() ? 0 : 1;
}
