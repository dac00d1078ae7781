#include "quell/plant/model.hpp"

#include <cmath>

namespace quell::plant {

RobotModel::RobotModel(RobotParams params) : params_(std::move(params)) {}

namespace {
// Shorthands of eqs. 8-14. L = l_d - l_b: the tip's distance in front of the elbow.
struct Terms {
  double A, B, C, M44, M66, L;
};
Terms terms(const RobotParams& p) {
  const auto& k = p.links;
  const double mP = p.payload_kg;
  const double L = k.l_d_m - k.l_b_m;
  return {
      k.m_a_kg * k.l_ga_m * k.l_ga_m + k.J_a_kgm2 + k.J_c_kgm2,
      k.m_b_kg * k.l_gb_m * k.l_gb_m + k.J_b_kgm2 + k.J_d_kgm2,
      k.m_d_kg * k.l_a_m * k.l_gd_m - k.m_c_kg * k.l_b_m * k.l_gc_m + mP * k.l_a_m * L,  // eq. 11
      k.m_a_kg * k.l_ga_m * k.l_ga_m + k.J_a_kgm2 + k.m_c_kg * k.l_gc_m * k.l_gc_m + k.J_c_kgm2 +
          k.m_d_kg * k.l_a_m * k.l_a_m + mP * k.l_a_m * k.l_a_m,  // eq. 10
      k.m_b_kg * k.l_gb_m * k.l_gb_m + k.J_b_kgm2 + k.m_c_kg * k.l_b_m * k.l_b_m + k.m_d_kg * k.l_gd_m * k.l_gd_m +
          k.J_d_kgm2 + mP * L * L,  // eq. 14 (its l_ab, l_ad read as l_gb, l_gd)
      L,
  };
}
}  // namespace

Matrix3 RobotModel::inertia(const Vector3& q) const {
  const auto& k = params_.links;
  const Terms t = terms(params_);
  const double c2 = std::cos(q[1]), c3 = std::cos(q[2]);
  const double rc = k.l_b_m * c3 - k.l_gc_m * c2;
  const double rd = k.l_c_m * c2 + k.l_gd_m * c3;
  const double rp = k.l_c_m * c2 + t.L * c3;
  Matrix3 M = Matrix3::Zero();
  M(0, 0) = t.A * c2 * c2 + t.B * c3 * c3 + k.m_c_kg * rc * rc + k.m_d_kg * rd * rd + params_.payload_kg * rp * rp;  // eq. 8
  M(1, 1) = t.M44;
  M(1, 2) = M(2, 1) = t.C * std::cos(q[1] - q[2]);  // eqs. 11, 12
  M(2, 2) = t.M66;
  return M;
}

Matrix3 RobotModel::inertia_derivative(const Vector3& q, int k_axis) const {
  Matrix3 dM = Matrix3::Zero();
  if (k_axis == 0) return dM;  // nothing depends on the swing angle
  const auto& k = params_.links;
  const Terms t = terms(params_);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]), c3 = std::cos(q[2]), s3 = std::sin(q[2]);
  const double rc = k.l_b_m * c3 - k.l_gc_m * c2;
  const double rd = k.l_c_m * c2 + k.l_gd_m * c3;
  const double rp = k.l_c_m * c2 + t.L * c3;
  const double mP = params_.payload_kg;
  if (k_axis == 1) {
    dM(0, 0) = -2 * t.A * c2 * s2 + 2 * k.m_c_kg * rc * (k.l_gc_m * s2) + 2 * k.m_d_kg * rd * (-k.l_c_m * s2) +
               2 * mP * rp * (-k.l_c_m * s2);
    dM(1, 2) = dM(2, 1) = -t.C * std::sin(q[1] - q[2]);
  } else {
    dM(0, 0) = -2 * t.B * c3 * s3 + 2 * k.m_c_kg * rc * (-k.l_b_m * s3) + 2 * k.m_d_kg * rd * (-k.l_gd_m * s3) +
               2 * mP * rp * (-t.L * s3);
    dM(1, 2) = dM(2, 1) = t.C * std::sin(q[1] - q[2]);
  }
  return dM;
}

Vector3 RobotModel::coriolis(const Vector3& q, const Vector3& qd) const {
  Matrix3 Mdot = Matrix3::Zero();
  Vector3 half_grad = Vector3::Zero();
  for (int k = 1; k < 3; ++k) {
    const Matrix3 dM = inertia_derivative(q, k);
    Mdot += dM * qd[k];
    half_grad[k] = 0.5 * qd.dot(dM * qd);
  }
  return Mdot * qd - half_grad;
}

namespace {
// V = g (P2 sin θ2 + P3 sin θ3): the heights of the centres of gravity, from Fig. 1's
// parallelogram (b points backwards from the shoulder, c parallel to a from b's end, d's
// elbow on a's end).
std::pair<double, double> gravity_moments(const RobotParams& p) {
  const auto& k = p.links;
  const double L = k.l_d_m - k.l_b_m;
  const double P2 = k.m_a_kg * k.l_ga_m + k.m_c_kg * k.l_gc_m + (k.m_d_kg + p.payload_kg) * k.l_a_m;
  const double P3 = -k.m_b_kg * k.l_gb_m - k.m_c_kg * k.l_b_m + k.m_d_kg * k.l_gd_m + p.payload_kg * L;
  return {P2, P3};
}
}  // namespace

double RobotModel::potential(const Vector3& q) const {
  const auto [P2, P3] = gravity_moments(params_);
  return params_.gravity_m_s2 * (P2 * std::sin(q[1]) + P3 * std::sin(q[2]));
}

Vector3 RobotModel::gravity(const Vector3& q) const {
  const auto [P2, P3] = gravity_moments(params_);
  return {0.0, params_.gravity_m_s2 * P2 * std::cos(q[1]), params_.gravity_m_s2 * P3 * std::cos(q[2])};
}

void RobotModel::derivative(const State& x, const Vector3& tau, State& dx) const {
  const Vector3 theta_m = x.segment<3>(0), theta = x.segment<3>(3);
  const Vector3 theta_m_dot = x.segment<3>(6), theta_dot = x.segment<3>(9);
  Vector3 spring;  // s_i, link side
  Vector3 motor_accel;
  for (int i = 0; i < 3; ++i) {
    const auto& d = params_.drives[i];
    const double deflection = theta_m[i] / d.gear_ratio - theta[i];
    const double deflection_rate = theta_m_dot[i] / d.gear_ratio - theta_dot[i];
    spring[i] = d.stiffness.torque(deflection) + d.spring_damping_Nms * deflection_rate;
    motor_accel[i] = (tau[i] - d.motor_viscous_Nms * theta_m_dot[i] - spring[i] / d.gear_ratio) / d.motor_inertia_kgm2;
  }
  Vector3 link_viscous;
  for (int i = 0; i < 3; ++i) link_viscous[i] = params_.drives[i].link_viscous_Nms * theta_dot[i];
  const Vector3 h = spring - link_viscous - coriolis(theta, theta_dot) - gravity(theta);
  const Matrix3 M = inertia(theta);
  // M is block diagonal: the swing axis apart, a 2x2 block for θ2, θ3.
  Vector3 link_accel;
  link_accel[0] = h[0] / M(0, 0);
  link_accel.tail<2>() = M.bottomRightCorner<2, 2>().llt().solve(h.tail<2>());
  dx.segment<3>(0) = theta_m_dot;
  dx.segment<3>(3) = theta_dot;
  dx.segment<3>(6) = motor_accel;
  dx.segment<3>(9) = link_accel;
}

double RobotModel::energy(const State& x) const {
  const Vector3 theta_m = x.segment<3>(0), theta = x.segment<3>(3);
  const Vector3 theta_m_dot = x.segment<3>(6), theta_dot = x.segment<3>(9);
  double e = 0.5 * theta_dot.dot(inertia(theta) * theta_dot) + potential(theta);
  for (int i = 0; i < 3; ++i) {
    const auto& d = params_.drives[i];
    e += 0.5 * d.motor_inertia_kgm2 * theta_m_dot[i] * theta_m_dot[i];
    e += d.stiffness.energy(theta_m[i] / d.gear_ratio - theta[i]);
  }
  return e;
}

Kinematics RobotModel::kinematics(const Vector3& q, const Vector3& qd) const {
  const auto& k = params_.links;
  const double L = k.l_d_m - k.l_b_m;
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c3 = std::cos(q[2]), s3 = std::sin(q[2]);
  const double rho = k.l_c_m * c2 + L * c3;
  const double rho_dot = -k.l_c_m * s2 * qd[1] - L * s3 * qd[2];
  Kinematics out;
  out.p_WTip_W = {rho * c1, rho * s1, k.l_c_m * s2 + L * s3};
  out.J << -rho * s1, -k.l_c_m * s2 * c1, -L * s3 * c1,  //
      rho * c1, -k.l_c_m * s2 * s1, -L * s3 * s1,          //
      0.0, k.l_c_m * c2, L * c3;
  // The tip acceleration's terms without θ̈ (see tip_acceleration).
  const double rho_ddot_v = -k.l_c_m * c2 * qd[1] * qd[1] - L * c3 * qd[2] * qd[2];
  out.Jdot_thetadot << rho_ddot_v * c1 - 2 * rho_dot * s1 * qd[0] - rho * c1 * qd[0] * qd[0],
      rho_ddot_v * s1 + 2 * rho_dot * c1 * qd[0] - rho * s1 * qd[0] * qd[0],
      -k.l_c_m * s2 * qd[1] * qd[1] - L * s3 * qd[2] * qd[2];
  return out;
}

Vector3 RobotModel::tip_acceleration(const Vector3& q, const Vector3& qd, const Vector3& qdd) const {
  const Kinematics k = kinematics(q, qd);
  return k.J * qdd + k.Jdot_thetadot;
}

State RobotModel::equilibrium(const Vector3& theta) const {
  const Vector3 g = gravity(theta);
  State x = State::Zero();
  for (int i = 0; i < 3; ++i) {
    const auto& d = params_.drives[i];
    x[i] = d.gear_ratio * (theta[i] + d.stiffness.deflection_for(g[i]));
    x[3 + i] = theta[i];
  }
  return x;
}

}  // namespace quell::plant
