// What the tests measure of a simulated vibration.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace quell::test {

// Frequency of a sampled oscillation from its upward zero crossings, counted only while it is
// above 1 % of its initial peak (a decayed vibration's numerical noise does not count); 0 if
// there are fewer than 3 crossings. [Hz]
inline double zero_crossing_frequency(const std::vector<double>& signal, double dt) {
  double start = 0;
  for (std::size_t i = 0; i < std::max<std::size_t>(1, signal.size() / 20); ++i)
    start = std::max(start, std::abs(signal[i]));
  std::size_t end = signal.size();
  for (std::size_t i = signal.size(); i-- > 0;) {
    if (std::abs(signal[i]) > 0.01 * start) {
      end = i + 1;
      break;
    }
  }
  std::vector<double> crossings;
  for (std::size_t i = 1; i < end; ++i) {
    if (signal[i - 1] < 0 && signal[i] >= 0) {
      crossings.push_back((static_cast<double>(i - 1) + signal[i - 1] / (signal[i - 1] - signal[i])) * dt);
    }
  }
  if (crossings.size() < 3) return 0;
  return static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
}

}  // namespace quell::test
