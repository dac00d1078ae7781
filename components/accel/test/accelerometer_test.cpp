#include "quell/accel/accelerometer.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace quell::accel {
namespace {

TEST(Accelerometer, NoiseHasTheConfiguredDensity) {
  Accelerometer sensor({}, 42, 1e-3);
  const double expected = 100e-6 * kStandardGravity * std::sqrt(500.0);  // 0.0219 m/s²
  EXPECT_NEAR(sensor.noise_sigma(), expected, 1e-15);
  double sum = 0, sum2 = 0;
  constexpr int kN = 200000;
  for (int n = 0; n < kN; ++n) {
    const double x = sensor.measure(Vector3::Zero(), 0.0)[0];
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / kN, sigma = std::sqrt(sum2 / kN - mean * mean);
  EXPECT_NEAR(mean, 0.05, 0.001) << "the bias";
  // Quantisation adds LSB²/12 to the variance.
  const double lsb = 32.0 * kStandardGravity / 65536.0;
  EXPECT_NEAR(sigma, std::sqrt(expected * expected + lsb * lsb / 12), 0.02 * expected);
}

TEST(Accelerometer, ReadsGravityAndTurnsWithTheSwingAxis) {
  AccelParams quiet;
  quiet.noise_density_ug_rtHz = 0;
  quiet.bias_m_s2.setZero();
  quiet.lsb_m_s2 = 0;
  Accelerometer sensor(quiet, 1, 1e-3);
  EXPECT_TRUE(sensor.measure(Vector3::Zero(), 0.3).isApprox(Vector3(0, 0, kStandardGravity))) << "at rest: 1 g up";
  // At θ1 = 90° the arm points along y_W: a radial acceleration along y_W reads on x_S.
  const Vector3 f = sensor.measure(Vector3(0, 2.0, 0), std::numbers::pi / 2);
  EXPECT_NEAR(f[0], 2.0, 1e-12);
  EXPECT_NEAR(f[1], 0.0, 1e-12);
}

TEST(Accelerometer, QuantisesAndClips) {
  AccelParams p;
  p.noise_density_ug_rtHz = 0;
  p.bias_m_s2.setZero();
  Accelerometer sensor(p, 1, 1e-3);
  const Vector3 f = sensor.measure(Vector3(0.001, 1000.0, 0), 0.0);
  EXPECT_EQ(f[0], 0.0) << "below half an LSB";
  EXPECT_NEAR(f[1], 16 * kStandardGravity, p.lsb_m_s2) << "clipped at the range";
  EXPECT_NEAR(std::remainder(f[2], p.lsb_m_s2), 0.0, 1e-12);
}

TEST(Accelerometer, SeededPerTrialBitForBit) {
  auto stream = [](uint64_t seed) {
    Accelerometer sensor({}, Accelerometer::trial_seed(seed, 0), 1e-3);
    std::vector<double> v;
    for (int n = 0; n < 1000; ++n) v.push_back(sensor.measure(Vector3(0.1, 0.2, 0.3), 0.1)[2]);
    return v;
  };
  EXPECT_EQ(stream(7), stream(7));
  EXPECT_NE(stream(7), stream(8));
  EXPECT_NE(Accelerometer::trial_seed(7, 0), Accelerometer::trial_seed(7, 1)) << "each robot its own stream";
  // The first deviates of seed 1, and robot 0's trial seed, are fixed forever (pinned as this
  // build computed them): a platform or a change whose samples differ breaks every stored digest.
  GaussianSource g(1);
  for (double pinned : {1.312851528985562, 1.5159465040060625, 1.2506039211781217, 0.16617138105239221})
    EXPECT_EQ(g.next(), pinned);
  EXPECT_EQ(Accelerometer::trial_seed(1, 0), 5526572629421534995ULL);
}

}  // namespace
}  // namespace quell::accel
