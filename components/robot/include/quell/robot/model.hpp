// The flexible-joint robot's equations of motion (the paper's eq. 1 to eq. 14), as pure functions.
//
// State x (12): θ_m (3, motor angles at the motor shaft) | θ (3, link angles) | dθ_m/dt | dθ/dt.
// Angles follow Table 3: θ1 swing about the vertical; θ2 the lower arm (link a) from the
// horizontal (90° = upright); θ3 the forearm (link d, driven through b and c) from the
// horizontal, positive raised.
//
//   J_m,i θ̈_m,i + b_m,i θ̇_m,i + s_i / r_i = τ_i                       (eq. 1, eq. 3, eq. 5)
//   M(θ) θ̈ + b θ̇ - s + N(θ, θ̇) + G(θ) = 0                             (eq. 2, eq. 4, eq. 6)
//   s_i = K_T,i(δ_i) + b_k,i δ̇_i,   δ_i = θ_r,i = θ_m,i / r_i - θ_i
//
// with eq. 6's typo (K_T3 - θ_r3) read as K_T3 θ_r3. M(θ) is eq. 7 to eq. 14 (M22 the swing inertia,
// M44, M46 = M64, M66 the parallelogram); N and G come from the same Lagrangian:
//   N = Ṁ θ̇ - ½ ∂(θ̇ᵀ M θ̇)/∂θ   (Christoffel symbols of M),   G = ∂V/∂θ.
//
// Frame W: origin on the swing axis at the shoulder (the joint of θ2 and θ3), z up, x along
// the arm's plane at θ1 = 0. The tip (payload) is at
//   ρ = l_c cos θ2 + (l_d - l_b) cos θ3,   p_WTip_W = [ρ cos θ1, ρ sin θ1, l_c sin θ2 + (l_d - l_b) sin θ3].
#pragma once

#include <Eigen/Dense>

#include "quell/robot/params.hpp"

namespace quell::robot {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using State = Eigen::Matrix<double, 12, 1>;

struct Kinematics {
  Vector3 p_WTip_W;       // tip position [m]
  Matrix3 J;              // ∂p/∂θ [m/rad]
  Vector3 Jdot_thetadot;  // J̇ θ̇ [m/s²]
};

class RobotModel {
 public:
  explicit RobotModel(RobotParams params);

  [[nodiscard]] const RobotParams& params() const noexcept { return params_; }

  // Link-side inertia matrix M(θ), eq. 8, eq. 10, eq. 11, eq. 12, eq. 14 (the motor inertias M11,
  // M33, M55 of eq. 7, eq. 9, eq. 13 are J_m, in derivative()).
  [[nodiscard]] Matrix3 inertia(const Vector3& theta) const;
  // ∂M/∂θ_k and ∂²M/∂θ_k∂θ_l.
  [[nodiscard]] Matrix3 inertia_derivative(const Vector3& theta, int k) const;
  [[nodiscard]] Matrix3 inertia_second_derivative(const Vector3& theta, int k, int l) const;
  // Coriolis and centrifugal torques N(θ, θ̇).
  [[nodiscard]] Vector3 coriolis(const Vector3& theta, const Vector3& theta_dot) const;
  // Gravity torques G(θ) = ∂V/∂θ, and the potential V [J].
  [[nodiscard]] Vector3 gravity(const Vector3& theta) const;
  [[nodiscard]] double potential(const Vector3& theta) const;

  // dx/dt for motor torques τ [N·m]; also returns θ̈ (for PlantState) if asked.
  void derivative(const State& x, const Vector3& tau, State& dx) const;

  // ∂(dx/dt)/∂x, analytic (for CVODE's Newton iteration; checked against finite differences).
  void jacobian(const State& x, const Vector3& tau, Eigen::Matrix<double, 12, 12>& J) const;

  // Total mechanical energy [J]: kinetic (links and motors) + springs + gravity.
  [[nodiscard]] double energy(const State& x) const;

  [[nodiscard]] Kinematics kinematics(const Vector3& theta, const Vector3& theta_dot) const;
  // Tip acceleration a = J θ̈ + J̇ θ̇ [m/s²], W frame, gravity not included.
  [[nodiscard]] Vector3 tip_acceleration(const Vector3& theta, const Vector3& theta_dot,
                                         const Vector3& theta_ddot) const;

  // The motor torques at which each motor balances its spring at state x (at a static
  // equilibrium: the torques that hold it).
  [[nodiscard]] Vector3 holding_torque(const State& x) const;

  // The static equilibrium at link angles θ with the motors holding it: motor angles such that
  // every spring carries its gravity torque.
  [[nodiscard]] State equilibrium(const Vector3& theta) const;

 private:
  RobotParams params_;
};

// The swing axis's mode with its motor held: ω² = k(δ) / M22(θ), with k the effective
// (harmonic-balance) stiffness of the spring at vibration amplitude `amplitude_rad`
// (0: the small-amplitude stiffness k_low). [Hz]
double swing_frequency_motor_held(const RobotModel& model, const Vector3& theta, double amplitude_rad);

}  // namespace quell::robot
