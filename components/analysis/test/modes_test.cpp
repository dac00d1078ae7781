// The linearised robot against the model and the simulator: the model's analytic Jacobian
// against central differences of its derivative, the simulator's free vibration against the
// linearised modes, and the swing mode against eq. 8's inertia.
#include "quell/analysis/modes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "poses.hpp"
#include "quell/plant/integrator.hpp"
#include "quell/units.hpp"
#include "vibration.hpp"

namespace quell::analysis {
namespace {

using test::deg;

using plant::Integrator;
using robot::RobotModel;
using robot::RobotParams;
using robot::State;
using robot::Vector3;

TEST(Modes, TheModelsAnalyticJacobianMatchesCentralDifferences) {
  const RobotModel model(RobotParams::defaults());
  for (const auto& q : test::test_poses()) {
    State x = model.equilibrium(q);
    x[0] += 0.05;  // off equilibrium, on the soft part of the swing spring
    x[4] += 2e-4;
    x.segment<3>(6) << 30.0, -20.0, 50.0;
    x.segment<3>(9) << 0.4, -0.7, 0.9;
    const Vector3 tau(1.0, -2.0, 3.0);
    Eigen::Matrix<double, 12, 12> analytic;
    model.jacobian(x, tau, analytic);
    const auto numeric = state_jacobian(model, x, tau);  // central differences of derivative()
    for (int r = 0; r < 12; ++r) {
      for (int c = 0; c < 12; ++c) {
        EXPECT_NEAR(analytic(r, c), numeric(r, c), 1e-5 * (1.0 + std::abs(numeric(r, c)))) << r << "," << c;
      }
    }
  }
}

// Excites one linear mode (its shape, small enough to stay linear) and measures the
// frequency of the free vibration.
double simulated_mode_frequency(const RobotModel& model, const Vector3& theta, const Mode& mode, int watch_state) {
  State x = model.equilibrium(theta);
  const Vector3 hold = model.holding_torque(x);
  Eigen::Matrix<double, 12, 1> shape = mode.shape.real();
  shape /= shape.segment<3>(3).cwiseAbs().maxCoeff() + shape.segment<3>(0).cwiseAbs().maxCoeff() / 200.0;
  x += 2e-6 * shape;  // ~2 µrad: well inside the springs' linear range
  Integrator integrator(model, x);
  const double dt = 2e-4;
  std::vector<double> signal;
  const State x_eq = model.equilibrium(theta);
  for (int n = 0; n < static_cast<int>(2.0 / dt); ++n) {
    integrator.advance(hold, dt);
    signal.push_back(integrator.state()[watch_state] - x_eq[watch_state]);
  }
  return test::zero_crossing_frequency(signal, dt);
}

// Held motors are simulated as motors of enormous inertia.
void check_modes(const RobotModel& model, const Vector3& theta, Motors motors, std::size_t expected) {
  const auto modes = modes_at(model, theta, motors);
  ASSERT_EQ(modes.size(), expected);
  {
    {
      for (std::size_t m = 0; m < modes.size(); ++m) {
        const auto& shape = modes[m].shape;
        int watch = 3;
        for (int i = 3; i < 6; ++i)
          if (std::abs(shape[i]) > std::abs(shape[watch])) watch = i;
        const double f_sim = simulated_mode_frequency(model, theta, modes[m], watch);
        EXPECT_NEAR(f_sim, modes[m].frequency_hz, 0.02 * modes[m].frequency_hz)
            << "payload " << model.params().payload_kg << " mode " << m << " motors "
            << (motors == Motors::kHeld ? "held" : "free");
      }
    }
  }
}

TEST(Modes, TheSimulatorsFreeVibrationMatchesTheLinearisedModes) {
  for (const double payload : {0.0, 60.0, 120.0}) {
    RobotParams p = RobotParams::defaults();
    p.payload_kg = payload;
    RobotParams held = p;
    for (auto& d : held.drives) d.motor_inertia_kgm2 = 1e12;
    for (const Vector3& theta : {deg(0, 57, 36), deg(0, 90, 0), deg(0, 26, 0)}) {
      check_modes(RobotModel(p), theta, Motors::kFree, 3);
      check_modes(RobotModel(held), theta, Motors::kHeld, 3);
    }
  }
}

// The swing mode (motor held, small amplitude) varies with θ2, θ3 and payload exactly as
// eq. 8's M22 does: f² M22 = k_low / 4π² everywhere.
TEST(Modes, SwingFrequencyFollowsEquationEight) {
  const double k_low = RobotParams::defaults().drives[0].stiffness.k_low_Nm_rad;
  for (const double payload : {0.0, 60.0, 120.0}) {
    RobotParams p = RobotParams::defaults();
    p.payload_kg = payload;
    const RobotModel model(p);
    for (const auto& [t2, t3] :
         std::vector<std::pair<double, double>>{{90, 0}, {57, 36}, {26, 0}, {132, 14}, {70, -20}}) {
      const Vector3 theta = deg(0, t2, t3);
      const auto modes = modes_at(model, theta, Motors::kHeld);
      const auto swing = std::max_element(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
        return std::abs(a.shape[3]) / a.shape.norm() < std::abs(b.shape[3]) / b.shape.norm();
      });
      const double omega_undamped =
          2 * std::numbers::pi * swing->frequency_hz / std::sqrt(1 - std::pow(swing->damping_ratio, 2));
      EXPECT_NEAR(omega_undamped * omega_undamped * model.inertia(theta)(0, 0), k_low, 0.01 * k_low)
          << "payload " << payload << " at " << t2 << "/" << t3;
    }
  }
}

}  // namespace
}  // namespace quell::analysis
