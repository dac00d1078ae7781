// Shapers against their residual-vibration curves.
#include "quell/shaper/impulses.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace quell::shaper {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

double worst_in_band(ShaperKind kind, double zeta, double low, double high) {
  const auto seq = design(kind, 3.5, zeta);
  double worst = 0;
  for (double r = low; r <= high + 1e-12; r += 0.001)
    worst = std::max(worst, residual_vibration(seq, kTwoPi * 3.5 * r, zeta));
  return worst;
}

TEST(Shapers, ZvIsThePapersEquationsSixteenAndSeventeen) {
  const double zeta = 0.03, f = 3.5;
  const auto zv = design(ShaperKind::kZv, f, zeta);
  ASSERT_EQ(zv.size(), 2u);
  EXPECT_NEAR(zv[0].amplitude, 1 / (1 + std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta))), 1e-15);
  EXPECT_NEAR(zv[1].time_s, std::numbers::pi / (kTwoPi * f * std::sqrt(1 - zeta * zeta)), 1e-15);
  EXPECT_NEAR(zv[0].amplitude + zv[1].amplitude, 1.0, 1e-15);
}

TEST(Shapers, EveryDesignCancelsItsOwnMode) {
  for (auto kind : {ShaperKind::kZv, ShaperKind::kZvd, ShaperKind::kMzv}) {
    for (double zeta : {0.0, 0.03, 0.1}) {
      EXPECT_LT(residual_vibration(design(kind, 3.5, zeta), kTwoPi * 3.5, zeta), 1e-12) << to_string(kind) << zeta;
    }
  }
  // EI shapers leave their tolerance at the design frequency, by design (ζ = 0 exactly).
  EXPECT_NEAR(residual_vibration(design(ShaperKind::kEi, 3.5, 0), kTwoPi * 3.5, 0), 0.05, 1e-12);
}

TEST(Shapers, ZvLeavesFifteenPointSixPercentAtTenPercentError) {
  const auto zv = design(ShaperKind::kZv, 3.5, 0.0);
  EXPECT_NEAR(residual_vibration(zv, kTwoPi * 3.5 * 1.1, 0.0), 0.156, 0.0005);
  EXPECT_NEAR(residual_vibration(zv, kTwoPi * 3.5 * 0.9, 0.0), 0.156, 0.0005);
  // The closed forms at ζ = 0: ZV |cos(πr/2)|, ZVD cos²(πr/2).
  const auto zvd = design(ShaperKind::kZvd, 3.5, 0.0);
  for (double r : {0.7, 0.85, 1.2, 1.4}) {
    EXPECT_NEAR(residual_vibration(zv, kTwoPi * 3.5 * r, 0), std::abs(std::cos(std::numbers::pi * r / 2)), 1e-12);
    EXPECT_NEAR(residual_vibration(zvd, kTwoPi * 3.5 * r, 0), std::pow(std::cos(std::numbers::pi * r / 2), 2), 1e-12);
  }
}

TEST(Shapers, RobustShapersStayWithinTheirToleranceOverTheirBand) {
  // EI: V = |0.475 + 0.525 cos(πr)| at ζ = 0: 5 % up to ±19.8 %, 5.03 % at exactly ±20 %.
  EXPECT_LE(worst_in_band(ShaperKind::kEi, 0.0, 0.802, 1.198), 0.05 + 1e-9) << "EI: 5 % within ±19.8 %";
  EXPECT_NEAR(worst_in_band(ShaperKind::kEi, 0.0, 0.8, 1.2), 0.0503, 0.0001);
  EXPECT_LE(worst_in_band(ShaperKind::kEi2Hump, 0.0, 0.7, 1.3), 0.05 + 1e-9) << "2-hump EI: within ±30 %";
  EXPECT_LE(worst_in_band(ShaperKind::kEi3Hump, 0.0, 0.65, 1.35), 0.05 + 1e-9) << "3-hump EI: within ±35 %";
  EXPECT_LE(worst_in_band(ShaperKind::kZvd, 0.0, 0.9, 1.1), 0.025) << "ZVD: cos² (π 1.1/2) = 2.4 %";
  // With the few percent damping of the robot the EI still holds its band.
  EXPECT_LE(worst_in_band(ShaperKind::kEi, 0.03, 0.8, 1.2), 0.055);
}

TEST(Shapers, TheMoreRobustTheLonger) {
  const double zv = design(ShaperKind::kZv, 3.5, 0.03).back().time_s;
  EXPECT_NEAR(design(ShaperKind::kZvd, 3.5, 0.03).back().time_s, 2 * zv, 1e-12);
  EXPECT_NEAR(design(ShaperKind::kEi, 3.5, 0.03).back().time_s, 2 * zv, 1e-12);
  EXPECT_NEAR(design(ShaperKind::kEi2Hump, 3.5, 0.03).back().time_s, 3 * zv, 1e-12);
  EXPECT_NEAR(design(ShaperKind::kEi3Hump, 3.5, 0.03).back().time_s, 4 * zv, 1e-12);
  EXPECT_NEAR(design(ShaperKind::kMzv, 3.5, 0.03).back().time_s, 1.5 * zv, 1e-12);
}

TEST(Shapers, BadParametersAreRefused) {
  EXPECT_THROW(design(ShaperKind::kZv, 0.0, 0.03), std::invalid_argument);
  EXPECT_THROW(design(ShaperKind::kZv, 3.5, 1.0), std::invalid_argument);
  EXPECT_THROW(two_impulse(1.5, 0.1), std::invalid_argument);
  EXPECT_THROW(two_impulse(0.6, -0.1), std::invalid_argument);
  EXPECT_THROW(parse_shaper_kind("zz"), std::invalid_argument);
  EXPECT_EQ(parse_shaper_kind("2hump_ei"), ShaperKind::kEi2Hump);
}

}  // namespace
}  // namespace quell::shaper
