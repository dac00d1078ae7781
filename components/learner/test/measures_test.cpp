#include "quell/learner/measures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "quell/learner/identify.hpp"

namespace quell::learner {
namespace {

constexpr double kDt = 1e-3;

std::vector<double> damped(double f, double zeta, double start, int samples, double amplitude = 1.0, double phase = 0) {
  std::vector<double> x(samples, 0.0);
  const double wn = 2 * std::numbers::pi * f / std::sqrt(1 - zeta * zeta);
  for (int n = 0; n < samples; ++n) {
    const double t = n * kDt - start;
    if (t >= 0) x[n] = amplitude * std::exp(-zeta * wn * t) * std::sin(2 * std::numbers::pi * f * t + phase);
  }
  return x;
}

TEST(Measures, MIsTheTrapezoidalIntegralOfTheNormOverTheWindow) {
  Signals nu;
  for (auto& s : nu) s.assign(3000, 0.0);
  for (int n = 0; n < 3000; ++n) nu[2][n] = 2.0;  // constant 2 m/s² on one axis
  const ResidualWindow w{1.0, 1.5};
  EXPECT_NEAR(integrate_window(norm_of(nu), kDt, w), 3.0, 1e-12);
  for (int n = 0; n < 3000; ++n) nu[0][n] = n * kDt;  // a ramp on another
  std::vector<double> ramp(3000);
  for (int n = 0; n < 3000; ++n) ramp[n] = n * kDt;
  EXPECT_NEAR(integrate_window(ramp, kDt, w), 0.5 * (2.5 * 2.5 - 1.0), 1e-9);
  EXPECT_THROW(integrate_window(ramp, kDt, {2.0, 1.5}), std::invalid_argument) << "window beyond the record";
}

TEST(Measures, SplitByAxisRecoversTheJointAccelerations) {
  Matrix3 J;
  J << 0.0, -1.05, -1.05, 1.73, 0.0, 0.0, 0.0, 0.68, 1.05;
  const double theta1 = 0.4;
  Signals nu;
  for (auto& s : nu) s.resize(10);
  for (int n = 0; n < 10; ++n) {
    const Vector3 qdd(0.1 * n, -0.2, 0.05 * n * n);
    const Vector3 a_W = J * qdd;
    const double c = std::cos(theta1), s = std::sin(theta1);
    nu[0][n] = c * a_W[0] + s * a_W[1];  // into the sensor frame
    nu[1][n] = -s * a_W[0] + c * a_W[1];
    nu[2][n] = a_W[2];
  }
  const AxisVibration split = split_by_axis(nu, J, theta1);
  for (int n = 0; n < 10; ++n) {
    EXPECT_NEAR(split.joint_accel[0][n], 0.1 * n, 1e-12);
    EXPECT_NEAR(split.joint_accel[1][n], -0.2, 1e-12);
    EXPECT_NEAR(split.tip_share[1][n], 0.2 * J.col(1).norm(), 1e-12);
  }
}

TEST(Measures, TheArmsMeasureAddsItsJointsSharesAtTheTip) {
  // θ2 and θ3 ringing against each other: their shares partly cancel at the tip.
  Matrix3 J;
  J << 0.0, -1.05, -1.05, 1.73, 0.0, 0.0, 0.0, 0.68, 1.05;
  Signals nu;
  for (auto& s : nu) s.resize(3000);
  for (int n = 0; n < 3000; ++n) {
    const double v = std::sin(2 * std::numbers::pi * 6.0 * n * kDt);
    const Vector3 a_W = J * Vector3(0.0, v, -0.8 * v);  // θ1 = 0: world and sensor frames agree
    for (int k = 0; k < 3; ++k) nu[k][n] = a_W[k];
  }
  const ResidualWindow w{1.0, 1.5};
  const Measures m = measure(nu, J, 0.0, kDt, w);
  EXPECT_NEAR(m.M_arm, m.M, 1e-9) << "the swing is still: the arm is all of the tip's vibration";
  const double shares = (J.col(1) - 0.8 * J.col(2)).norm() / (J.col(1).norm() + 0.8 * J.col(2).norm());
  EXPECT_NEAR(m.M_arm / (m.M_axis[1] + m.M_axis[2]), shares, 1e-6);
  EXPECT_LT(m.M_arm, 0.5 * (m.M_axis[1] + m.M_axis[2]));
}

TEST(Measures, PhaseOfAShiftedVibration) {
  const auto base = damped(3.5, 0.03, 1.0, 3000);
  const auto lead = damped(3.5, 0.03, 1.0, 3000, 0.3, 0.8);
  const double phi = phase_against(lead, base, 2 * std::numbers::pi * 3.5, kDt, {1.0, 1.5});
  EXPECT_NEAR(phi, 0.8, 0.02);
  EXPECT_NEAR(phase_against(damped(3.5, 0.03, 1.0, 3000, 1, -2.5), base, 2 * std::numbers::pi * 3.5, kDt, {1.0, 1.5}),
              -2.5, 0.02);
}

TEST(Identify, RecoversFrequencyAndDampingFromANoisyDecay) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (const auto& [f, zeta] : std::vector<std::pair<double, double>>{{3.5, 0.03}, {5.7, 0.05}, {2.4, 0.02}}) {
    auto x = damped(f, zeta, 1.0, 3000);
    for (double& v : x) v += noise(rng);
    const IdentifiedMode mode = identify_mode(x, kDt, {1.0, 1.5});
    EXPECT_NEAR(mode.frequency_hz, f, 0.01 * f) << f;
    EXPECT_NEAR(mode.damping_ratio, zeta, 0.15 * zeta) << f;
    EXPECT_GT(mode.extrema, 5);
  }
}

// Two damped modes in one window: `main` (amplitude 1), `other` at `amplitude` and `phase`.
std::vector<double> two_modes(double main_hz, double other_hz, double amplitude, double phase) {
  auto x = damped(main_hz, 0.03, 1.0, 3000);
  const auto other = damped(other_hz, 0.03, 1.0, 3000, amplitude, phase);
  for (std::size_t n = 0; n < x.size(); ++n) x[n] += other[n];
  return x;
}

TEST(Identify, FindsTheLowerOfTwoModesBelowTheMainPeak) {
  // Trajectory 2 at 100 kg: the upper mode rings highest, the lower one close behind.
  const auto x = two_modes(9.2, 6.0, 0.6, 0.5);
  const IdentifiedMode main = identify_mode(x, kDt, {1.0, 1.5});
  EXPECT_NEAR(main.frequency_hz, 9.2, 0.05);
  const auto peak = other_peak(x, kDt, {1.0, 1.5}, main.frequency_hz, 4.6, 8.0);
  ASSERT_TRUE(peak.has_value());
  EXPECT_NEAR(peak->frequency_hz, 6.0, 0.05);
  EXPECT_GT(peak->relative, 0.6);  // 0.6 × 9.2 / 6.0 ≈ 0.9
}

TEST(Identify, FindsTheUpperOfTwoModes) {
  // The arm on trajectory 2: a lower mode and an upper one at about a third of its height.
  const auto x = two_modes(6.4, 9.7, 0.3, 1.0);
  const IdentifiedMode lower = identify_mode(x, kDt, {1.0, 1.5});
  EXPECT_NEAR(lower.frequency_hz, 6.4, 0.05);
  const auto peak = other_peak(x, kDt, {1.0, 1.5}, lower.frequency_hz, 7.4, 12.8);
  ASSERT_TRUE(peak.has_value());
  EXPECT_NEAR(peak->frequency_hz, 9.7, 0.05);
  // Peak heights go with amplitude over decay rate (ζω): 0.3 × 6.4 / 9.7 ≈ 0.2.
  EXPECT_NEAR(peak->relative, 0.2, 0.03);
}

TEST(Identify, ASingleModeHasNoUpperModeOfNote) {
  const auto x = damped(6.4, 0.03, 1.0, 3000);
  const auto peak = other_peak(x, kDt, {1.0, 1.5}, 6.4, 7.4, 12.8);
  // Only the Hann window's side lobes (−31 dB at most) lie above a lone mode.
  if (peak) {
    EXPECT_LT(peak->relative, 0.03);
  }
  // Nothing above the band's top, and a main frequency outside the spectrum gives nothing.
  EXPECT_FALSE(other_peak(x, kDt, {1.0, 1.5}, 6.4, 7.4, 7.0).has_value());
  EXPECT_FALSE(other_peak(x, kDt, {1.0, 1.5}, 1e6, 7.4, 12.8).has_value());
}

TEST(Identify, NoVibrationIsAClearError) {
  std::vector<double> flat(3000, 0.0);
  EXPECT_THROW(identify_mode(flat, kDt, {1.0, 1.5}), std::runtime_error);
}

}  // namespace
}  // namespace quell::learner
