#include "quell/robot/model.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace quell::robot {

RobotModel::RobotModel(RobotParams params) : params_(std::move(params)) {}

namespace {
// Shorthands of eq. 8, eq. 10, eq. 11 and eq. 14. L = l_d - l_b: the tip's distance in front of the elbow.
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
  M(0, 0) =
      t.A * c2 * c2 + t.B * c3 * c3 + k.m_c_kg * rc * rc + k.m_d_kg * rd * rd + params_.payload_kg * rp * rp;  // eq. 8
  M(1, 1) = t.M44;
  M(1, 2) = M(2, 1) = t.C * std::cos(q[1] - q[2]);  // eq. 11, and eq. 12: M64 = M46
  M(2, 2) = t.M66;
  return M;
}

namespace {
// M22 = A c2² + B c3² + Σ m r², each r = α cos θ2 + β cos θ3 (the horizontal distance of a
// centre of gravity from the swing axis; eq. 8): the three (m, α, β) of links c, d and the
// payload.
struct Radius {
  double m, alpha, beta;
};
std::array<Radius, 3> radii(const RobotParams& p, double L) {
  const auto& k = p.links;
  return {{{k.m_c_kg, -k.l_gc_m, k.l_b_m}, {k.m_d_kg, k.l_c_m, k.l_gd_m}, {p.payload_kg, k.l_c_m, L}}};
}
}  // namespace

Matrix3 RobotModel::inertia_derivative(const Vector3& q, int k_axis) const {
  Matrix3 dM = Matrix3::Zero();
  if (k_axis == 0) return dM;  // nothing depends on the swing angle
  const Terms t = terms(params_);
  const double c2 = std::cos(q[1]), c3 = std::cos(q[2]);
  const double s[3] = {0.0, std::sin(q[1]), std::sin(q[2])};
  double d22 = k_axis == 1 ? -2 * t.A * c2 * s[1] : -2 * t.B * c3 * s[2];
  for (const Radius& r : radii(params_, t.L)) {
    const double value = r.alpha * c2 + r.beta * c3;
    const double rate = k_axis == 1 ? -r.alpha * s[1] : -r.beta * s[2];
    d22 += 2 * r.m * value * rate;
  }
  dM(0, 0) = d22;
  const double sd = std::sin(q[1] - q[2]);
  dM(1, 2) = dM(2, 1) = k_axis == 1 ? -t.C * sd : t.C * sd;
  return dM;
}

Matrix3 RobotModel::inertia_second_derivative(const Vector3& q, int k, int l) const {
  Matrix3 d2M = Matrix3::Zero();
  if (k == 0 || l == 0) return d2M;
  const Terms t = terms(params_);
  const double c[3] = {0.0, std::cos(q[1]), std::cos(q[2])};
  const double s[3] = {0.0, std::sin(q[1]), std::sin(q[2])};
  double d22 = 0;
  if (k == l) d22 = (k == 1 ? -2 * t.A : -2 * t.B) * std::cos(2 * q[k]);
  for (const Radius& r : radii(params_, t.L)) {
    const double coefficient[3] = {0.0, r.alpha, r.beta};
    const double value = r.alpha * c[1] + r.beta * c[2];
    const double rate_k = -coefficient[k] * s[k], rate_l = -coefficient[l] * s[l];
    const double second = k == l ? -coefficient[k] * c[k] : 0.0;
    d22 += 2 * r.m * (rate_k * rate_l + value * second);
  }
  d2M(0, 0) = d22;
  const double cd = std::cos(q[1] - q[2]);
  d2M(1, 2) = d2M(2, 1) = k == l ? -t.C * cd : t.C * cd;
  return d2M;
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
    // eq. 1, eq. 3, eq. 5: the motor side, whose inertia is J_m (eq. 7: M11, eq. 9: M33, eq. 13: M55).
    motor_accel[i] = (tau[i] - d.motor_viscous_Nms * theta_m_dot[i] - spring[i] / d.gear_ratio) / d.motor_inertia_kgm2;
  }
  Vector3 link_viscous;
  for (int i = 0; i < 3; ++i) link_viscous[i] = params_.drives[i].link_viscous_Nms * theta_dot[i];
  // eq. 2, eq. 4, eq. 6: the link side, M(θ) θ̈ = s − b θ̇ − N − G.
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

void RobotModel::jacobian(const State& x, const Vector3& tau, Eigen::Matrix<double, 12, 12>& J) const {
  const Vector3 theta_m = x.segment<3>(0), theta = x.segment<3>(3);
  const Vector3 theta_dot = x.segment<3>(9);
  State f;
  derivative(x, tau, f);
  const Vector3 qdd = f.segment<3>(9);
  J.setZero();
  J.block<3, 3>(0, 6).setIdentity();
  J.block<3, 3>(3, 9).setIdentity();
  // ∂h/∂x for h = s - b θ̇ - N - G (columns: θ_m, θ, θ̇_m, θ̇), then q̈ = M⁻¹ h.
  Eigen::Matrix<double, 3, 12> dh = Eigen::Matrix<double, 3, 12>::Zero();
  for (int i = 0; i < 3; ++i) {
    const auto& d = params_.drives[i];
    const double r = d.gear_ratio, jm = d.motor_inertia_kgm2;
    const double k = d.stiffness.stiffness(theta_m[i] / r - theta[i]);
    const double bk = d.spring_damping_Nms;
    // Motor: J_m θ̈_m = τ - b_m θ̇_m - (τ_s(δ) + b_k δ̇) / r.
    J(6 + i, 0 + i) = -k / (r * r * jm);
    J(6 + i, 3 + i) = k / (r * jm);
    J(6 + i, 6 + i) = (-d.motor_viscous_Nms - bk / (r * r)) / jm;
    J(6 + i, 9 + i) = bk / (r * jm);
    dh(i, 0 + i) = k / r;
    dh(i, 3 + i) = -k;
    dh(i, 6 + i) = bk / r;
    dh(i, 9 + i) = -bk - d.link_viscous_Nms;
  }
  // Coriolis: N = Ṁ θ̇ - ½ [θ̇ᵀ ∂M/∂θ_i θ̇]_i, Ṁ = Σ_k ∂M/∂θ_k θ̇_k.
  std::array<Matrix3, 3> dM;
  Matrix3 Mdot = Matrix3::Zero();
  for (int k = 0; k < 3; ++k) {
    dM[k] = inertia_derivative(theta, k);
    Mdot += dM[k] * theta_dot[k];
  }
  for (int j = 0; j < 3; ++j) {
    // ∂N/∂θ̇_j = ∂M/∂θ_j θ̇ + Ṁ e_j - [(∂M/∂θ_i θ̇)_j]_i
    Vector3 column = dM[j] * theta_dot + Mdot.col(j);
    for (int i = 0; i < 3; ++i) column[i] -= (dM[i] * theta_dot)[j];
    dh.col(9 + j) -= column;
    // ∂N/∂θ_j = Σ_k ∂²M/∂θ_k∂θ_j θ̇_k θ̇ - ½ [θ̇ᵀ ∂²M/∂θ_i∂θ_j θ̇]_i
    Matrix3 Mdot_j = Matrix3::Zero();
    Vector3 half = Vector3::Zero();
    for (int k = 0; k < 3; ++k) {
      const Matrix3 d2 = inertia_second_derivative(theta, k, j);
      Mdot_j += d2 * theta_dot[k];
      half[k] = 0.5 * theta_dot.dot(d2 * theta_dot);
    }
    dh.col(3 + j) -= Mdot_j * theta_dot - half;
  }
  // Gravity: G2 = g P2 cos θ2, G3 = g P3 cos θ3.
  const auto [P2, P3] = gravity_moments(params_);
  dh(1, 4) += params_.gravity_m_s2 * P2 * std::sin(theta[1]);  // -∂G2/∂θ2
  dh(2, 5) += params_.gravity_m_s2 * P3 * std::sin(theta[2]);
  // ∂q̈/∂x = M⁻¹ (∂h/∂x - ∂M/∂x q̈); M depends on θ only.
  for (int j = 0; j < 3; ++j) dh.col(3 + j) -= dM[j] * qdd;
  const Matrix3 M = inertia(theta);
  J.block<1, 12>(9, 0) = dh.row(0) / M(0, 0);
  J.block<2, 12>(10, 0) = M.bottomRightCorner<2, 2>().llt().solve(dh.bottomRows<2>());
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
      rho * c1, -k.l_c_m * s2 * s1, -L * s3 * s1,        //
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

Vector3 RobotModel::holding_torque(const State& x) const {
  Vector3 tau;
  for (int i = 0; i < 3; ++i) {
    const auto& d = params_.drives[i];
    tau[i] = d.stiffness.torque(x[i] / d.gear_ratio - x[3 + i]) / d.gear_ratio;
  }
  return tau;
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

double swing_frequency_motor_held(const RobotModel& model, const Vector3& theta, double amplitude_rad) {
  const double k = effective_stiffness(model.params().drives[0].stiffness, amplitude_rad);
  return std::sqrt(k / model.inertia(theta)(0, 0)) / (2 * std::numbers::pi);
}

}  // namespace quell::robot
