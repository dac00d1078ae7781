// The band-pass against scipy 1.10's numbers (computed once with
// scipy.signal.butter(2, [2, 30], 'bandpass', fs=1000) and filtfilt; tests/integration checks
// a whole run against scipy live).
#include "quell/learner/filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace quell::learner {
namespace {

TEST(Butterworth, MatchesScipyDesign) {
  const IirFilter f = butterworth_bandpass(2, 2, 30, 1000);
  const std::vector<double> b{0.00686786572868267, 0.0, -0.01373573145736534, 0.0, 0.00686786572868267};
  const std::vector<double> a{1.0, -3.7478133700665, 5.27589415599775, -3.307815266941865, 0.7797394590280968};
  ASSERT_EQ(f.b.size(), 5u);
  ASSERT_EQ(f.a.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(f.b[i], b[i], 1e-13) << i;
    EXPECT_NEAR(f.a[i], a[i], 1e-12) << i;
  }
}

TEST(Butterworth, FiltfiltMatchesScipy) {
  std::vector<double> x;
  for (int n = 0; n < 200; ++n) x.push_back(std::sin(n * 0.05) + 0.01 * n);
  const auto y = filtfilt(butterworth_bandpass(2, 2, 30, 1000), x);
  ASSERT_EQ(y.size(), 200u);
  EXPECT_NEAR(y[0], -0.19424987688045303, 1e-10);
  EXPECT_NEAR(y[1], -0.1427806748652506, 1e-10);
  EXPECT_NEAR(y[2], -0.09125090509935489, 1e-10);
  EXPECT_NEAR(y[100], -1.0637234794376818, 1e-10);
  EXPECT_NEAR(y[198], 0.24591130628163133, 1e-10);
  EXPECT_NEAR(y[199], 0.21540641461147747, 1e-10);
}

TEST(Butterworth, PassesTheBandStopsTheRest) {
  const IirFilter f = butterworth_bandpass(2, 2, 30, 1000);
  auto amplitude_after = [&](double hz) {
    std::vector<double> x;
    for (int n = 0; n < 6000; ++n) x.push_back(std::sin(2 * std::numbers::pi * hz * n / 1000.0));
    const auto y = filtfilt(f, x);
    double peak = 0;
    for (std::size_t n = 2000; n < 4000; ++n) peak = std::max(peak, std::abs(y[n]));
    return peak;
  };
  EXPECT_NEAR(amplitude_after(7.7), 1.0, 0.02);  // √(2·30) ≈ the band's centre
  EXPECT_NEAR(amplitude_after(2.0), 0.5, 0.02);  // −3 dB at each edge, twice (forward and back)
  EXPECT_NEAR(amplitude_after(30.0), 0.5, 0.02);
  EXPECT_LT(amplitude_after(0.2), 0.02);  // drift
  EXPECT_LT(amplitude_after(150), 0.05);  // noise
  EXPECT_THROW(filtfilt(f, std::vector<double>(10, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace quell::learner
