// The equations of motion against the paper's numbers and against themselves: inertia values,
// derivatives and kinematics by finite differences, and the power balance that ties the
// Coriolis and gravity terms to the Lagrangian.
#include "quell/robot/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include "poses.hpp"

namespace quell::robot {
namespace {

using test::deg;

TEST(RobotModel, SwingInertiaAtTrajectoryOnesFinalPose) {
  const RobotModel model(RobotParams::defaults());
  EXPECT_NEAR(model.inertia(deg(0, 57, 36))(0, 0), 962.0, 2.0) << "eq. 8 with Table 1, uniform links, 120 kg";
  RobotParams empty = RobotParams::defaults();
  empty.payload_kg = 0;
  EXPECT_LT(RobotModel(empty).inertia(deg(0, 57, 36))(0, 0), 700.0) << "the payload is a third of it";
}

// The swing inertia summed another way than eq. 8's closed form: each Table 1 link a uniform
// rod of point masses placed in 3D by the linkage's geometry (a and c along θ2, b backwards and
// d forwards along θ3, c hung from b's end, d and the payload from the elbow at l_c along a),
// each mass times its squared distance from the swing axis.
TEST(RobotModel, SwingInertiaEqualsTheLinksSummedAsPointMasses) {
  const RobotParams p = RobotParams::defaults();
  const auto& k = p.links;
  auto summed = [&](const Vector3& q) {
    const Eigen::Vector2d u2(std::cos(q[1]), std::sin(q[1])), u3(std::cos(q[2]), std::sin(q[2]));  // (r, z)
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
    double J = 0;
    // A rod from `from` along `dir`, its masses at the midpoints of n equal pieces.
    auto rod = [&](double mass, const Eigen::Vector2d& from, const Eigen::Vector2d& dir, double length) {
      constexpr int n = 20000;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d rz = from + ((i + 0.5) / n) * length * dir;
        const Eigen::Vector3d x(rz[0] * c1, rz[0] * s1, rz[1]);  // world frame, swing axis along z
        J += (mass / n) * (x[0] * x[0] + x[1] * x[1]);
      }
    };
    const Eigen::Vector2d origin(0, 0), b_end = -k.l_b_m * u3, elbow = k.l_c_m * u2;
    rod(k.m_a_kg, origin, u2, k.l_a_m);
    rod(k.m_b_kg, origin, -u3, k.l_b_m);
    rod(k.m_c_kg, b_end, u2, k.l_c_m);
    rod(k.m_d_kg, elbow, u3, k.l_d_m);
    const Eigen::Vector2d tip = elbow + (k.l_d_m - k.l_b_m) * u3;
    J += p.payload_kg * tip[0] * tip[0];
    return J;
  };
  const RobotModel model(p);
  for (const auto& q : test::test_poses())
    EXPECT_NEAR(summed(q), model.inertia(q)(0, 0), 1e-6 * summed(q)) << q.transpose();
  EXPECT_NEAR(summed(deg(0, 57, 36)), 962.0, 2.0);
}

TEST(RobotParams, WithPayloadChangesThePayloadAndNothingElse) {
  const RobotParams base = RobotParams::defaults();
  const RobotParams light = base.with_payload(7.5);
  EXPECT_EQ(light.payload_kg, 7.5);
  EXPECT_NE(light, base);
  EXPECT_EQ(light.with_payload(base.payload_kg), base) << "every other parameter kept";
  const Vector3 pose(0.3, 1.2, 0.4);
  const RobotModel heavy_model(base), light_model(light), again(light.with_payload(base.payload_kg));
  EXPECT_EQ(again.inertia(pose), heavy_model.inertia(pose));
  EXPECT_LT(light_model.inertia(pose)(0, 0), heavy_model.inertia(pose)(0, 0));
}

TEST(RobotModel, InertiaIsSymmetricPositiveDefiniteAndItsDerivativeMatches) {
  const RobotModel model(RobotParams::defaults());
  for (const auto& q : test::test_poses()) {
    const Matrix3 M = model.inertia(q);
    EXPECT_TRUE(M.isApprox(M.transpose()));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix3>(M).eigenvalues().minCoeff(), 0.0);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Vector3 qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const Matrix3 fd = (model.inertia(qp) - model.inertia(qm)) / (2 * h);
      EXPECT_LT((fd - model.inertia_derivative(q, k)).norm(), 1e-6 * M.norm()) << "axis " << k;
    }
  }
}

TEST(RobotModel, SecondInertiaDerivativesMatchFiniteDifferences) {
  const RobotModel model(RobotParams::defaults());
  for (const auto& q : test::test_poses()) {
    for (int k = 0; k < 3; ++k) {
      for (int l = 0; l < 3; ++l) {
        const double h = 1e-6;
        Vector3 qp = q, qm = q;
        qp[l] += h;
        qm[l] -= h;
        const Matrix3 fd = (model.inertia_derivative(qp, k) - model.inertia_derivative(qm, k)) / (2 * h);
        EXPECT_LT((fd - model.inertia_second_derivative(q, k, l)).norm(), 1e-6 * model.inertia(q).norm())
            << k << "," << l;
      }
    }
  }
}

TEST(RobotModel, GravityIsTheGradientOfThePotential) {
  const RobotModel model(RobotParams::defaults());
  for (const auto& q : test::test_poses()) {
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Vector3 qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      EXPECT_NEAR((model.potential(qp) - model.potential(qm)) / (2 * h), model.gravity(q)[k], 1e-5);
    }
  }
}

// With no damping and no torque, dE/dt = ∇E · f(x) = 0 exactly: this holds only if N is the
// Coriolis/centrifugal term of the same Lagrangian as M, and G the gradient of V.
TEST(RobotModel, PowerBalanceWithoutDampingOrTorque) {
  RobotParams p = RobotParams::defaults();
  for (auto& d : p.drives) d.motor_viscous_Nms = d.link_viscous_Nms = d.spring_damping_Nms = 0;
  const RobotModel model(p);
  for (const auto& q : test::test_poses()) {
    State x = model.equilibrium(q);
    x.segment<3>(9) << 0.7, -0.4, 0.9;
    x.segment<3>(6) << 80.0, -50.0, 140.0;
    x[0] += 0.3;
    State f;
    model.derivative(x, Vector3::Zero(), f);
    const double h = 1e-6;
    const double dE = (model.energy(x + h * f) - model.energy(x - h * f)) / (2 * h);
    const double scale = std::abs(model.energy(x));
    EXPECT_LT(std::abs(dE), 1e-7 * scale) << "dE/dt = " << dE;
  }
}

TEST(RobotModel, JacobianAndItsRateMatchFiniteDifferences) {
  const RobotModel model(RobotParams::defaults());
  const Vector3 qd(0.3, -0.8, 0.5);
  for (const auto& q : test::test_poses()) {
    const Kinematics k = model.kinematics(q, qd);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Vector3 qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Vector3 fd = (model.kinematics(qp, qd).p_WTip_W - model.kinematics(qm, qd).p_WTip_W) / (2 * h);
      EXPECT_LT((fd - k.J.col(j)).norm(), 1e-8) << "column " << j;
    }
    // J̇ θ̇ = d/dt (J) θ̇ along q(t) = q + t θ̇.
    const Matrix3 Jdot = (model.kinematics(q + h * qd, qd).J - model.kinematics(q - h * qd, qd).J) / (2 * h);
    EXPECT_LT((Jdot * qd - k.Jdot_thetadot).norm(), 1e-7);
    // The tip acceleration is the second derivative of the position along a path.
    const Vector3 qdd(1.5, -2.0, 0.7);
    auto p_at = [&](double t) { return model.kinematics(q + qd * t + 0.5 * qdd * t * t, qd).p_WTip_W; };
    const double dt = 1e-4;
    const Vector3 fd_acc = (p_at(dt) - 2 * p_at(0) + p_at(-dt)) / (dt * dt);
    EXPECT_LT((fd_acc - model.tip_acceleration(q, qd, qdd)).norm(), 1e-5);
  }
}

TEST(RobotModel, TipPositionFollowsTheParallelogram) {
  const RobotModel model(RobotParams::defaults());
  // Trajectory 1's start: lower arm upright, forearm horizontal: the tip is 1.3 m in front of
  // the elbow, which is 1.25 m above the shoulder.
  const Vector3 p = model.kinematics(deg(0, 90, 0), Vector3::Zero()).p_WTip_W;
  EXPECT_NEAR(p[0], 1.3, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  EXPECT_NEAR(p[2], 1.25, 1e-12);
  // A swing of 90° turns it onto the y axis.
  EXPECT_NEAR(model.kinematics(deg(90, 90, 0), Vector3::Zero()).p_WTip_W[1], 1.3, 1e-12);
}

TEST(RobotModel, TheEquilibriumIsAtRest) {
  const RobotModel model(RobotParams::defaults());
  for (const auto& q : test::test_poses()) {
    const State x = model.equilibrium(q);
    const Vector3 tau = model.holding_torque(x);
    State f;
    model.derivative(x, tau, f);
    EXPECT_LT(f.norm(), 1e-9) << f.transpose();
  }
}

}  // namespace
}  // namespace quell::robot
