#include "quell/robot/stiffness.hpp"

#include <gtest/gtest.h>

namespace quell::robot {
namespace {

const Stiffness kSpring{.k_low_Nm_rad = 2e5, .k_high_Nm_rad = 6e5, .transition_rad = 1e-3};

TEST(Stiffness, SoftNearZeroStiffUnderLoad) {
  EXPECT_DOUBLE_EQ(kSpring.stiffness(0.0), 2e5);
  EXPECT_NEAR(kSpring.stiffness(0.1), 6e5, 0.001 * 6e5);
  EXPECT_DOUBLE_EQ(kSpring.torque(0.0), 0.0);
  EXPECT_DOUBLE_EQ(kSpring.torque(-2e-3), -kSpring.torque(2e-3)) << "odd";
}

TEST(Stiffness, TorqueIsTheDerivativeOfEnergyAndStiffnessOfTorque) {
  for (double d : {-5e-3, -1e-3, -2e-4, 0.0, 3e-4, 1e-3, 4e-3, 2e-2}) {
    const double h = 1e-7;
    EXPECT_NEAR((kSpring.energy(d + h) - kSpring.energy(d - h)) / (2 * h), kSpring.torque(d), 1e-6 * 6e5 * 1e-3 + 1e-9)
        << d;
    EXPECT_NEAR((kSpring.torque(d + h) - kSpring.torque(d - h)) / (2 * h), kSpring.stiffness(d), 1e-4 * 6e5) << d;
  }
}

TEST(Stiffness, DeflectionForInvertsTorque) {
  for (double t : {-3000.0, -10.0, 0.0, 5.0, 150.0, 2500.0}) {
    EXPECT_NEAR(kSpring.torque(kSpring.deflection_for(t)), t, 1e-9 * (1 + std::abs(t)));
  }
}

TEST(Stiffness, EffectiveStiffnessGrowsWithAmplitude) {
  EXPECT_DOUBLE_EQ(effective_stiffness(kSpring, 0.0), 2e5);
  double previous = 2e5;
  for (double a : {1e-4, 5e-4, 1e-3, 3e-3, 1e-2}) {
    const double k = effective_stiffness(kSpring, a);
    EXPECT_GT(k, previous) << a;
    EXPECT_LT(k, 6e5) << a;
    previous = k;
  }
  // A linear spring's effective stiffness is its stiffness.
  const Stiffness linear{.k_low_Nm_rad = 4e5, .k_high_Nm_rad = 4e5, .transition_rad = 1e-3};
  EXPECT_NEAR(effective_stiffness(linear, 2e-3), 4e5, 1e-6 * 4e5);
}

}  // namespace
}  // namespace quell::robot
