// firmware/wbc — tasks and constraints of the whole-body inverse-dynamics QP
// (paper §2.1-2.3), built into fixed-size storage every tick.
//
// Room: firmware core (tick path). No heap, no exceptions.
// Decision variables x = [qdd (18); F (12)]: generalized accelerations
// (W_a_B [m/s^2], W_alpha_B [rad/s^2], joint qdd [rad/s^2]) and the ground
// reaction forces on the feet LF, RF, LH, RH in W [N].
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "common/types.hpp"
#include "controller/params.hpp"
#include "estimation/estimation.hpp"
#include "model/robot_model.hpp"

namespace wbc {

inline constexpr int kNx = kNv + 3 * kNFeet;   ///< QP variables (30)
inline constexpr int kNeqDyn = 6;              ///< eq. 4 rows
inline constexpr int kNfric = 4 * kNFeet;      ///< eq. 10 rows (4-sided pyramid per foot)
inline constexpr int kNtau = kNj;              ///< torque rows (addition: actuated rows of eq. 3)
inline constexpr int kNineq = kNfric + kNtau;  ///< all two-sided inequality rows

using VecX = Eigen::Matrix<Scalar, kNx, 1>;
using MatX = Eigen::Matrix<Scalar, kNx, kNx>;

/// What the tasks need each tick; everything measured or referenced, no base position.
struct WbcInput {
  const ModelDynamics* dyn = nullptr;       ///< M, h, foot Jacobians, Jdot v at the measured state
  const BaseState* base = nullptr;          ///< orientation, angular velocity
  VecJ q = VecJ::Zero();                    ///< measured joint angles [rad]
  VecJ qd = VecJ::Zero();                   ///< measured joint rates [rad/s]
  VecJ q_des = VecJ::Zero();                ///< postural reference (WPG) [rad]
  VecJ qd_des = VecJ::Zero();               ///< postural reference rate [rad/s]
  Quat W_q_B_des = Quat::Identity();        ///< trunk orientation reference
  Vec3 W_omega_des = Vec3::Zero();          ///< [rad/s]
  Vec3 W_omegadot_des = Vec3::Zero();       ///< [rad/s^2]
  std::array<bool, kNFeet> stance{};        ///< contact tasks and forces on these feet
  std::array<Scalar, kNFeet> load_scale{};  ///< 0..1 scale of F_z bounds (§4.2)
  std::array<Scalar, kNFeet> min_load{};    ///< extra lower F_z bound (§6 stability margin) [N]
  Vec3 W_n_terrain = Vec3::UnitZ();         ///< terrain normal for the friction cones
  /// Joint limits [rad] for the position-aware qdd bounds (addition to eq. 12): the URDF's,
  /// the knees kept off the straight leg (gait/joint_range.hpp); +-inf = unbounded (the
  /// paper's plain eq. 12).
  VecJ q_min = VecJ::Constant(-std::numeric_limits<Scalar>::infinity());
  VecJ q_max = VecJ::Constant(std::numeric_limits<Scalar>::infinity());
  /// URDF effort limits [N m] for the torque rows (addition to the paper's QP); +inf = none.
  VecJ tau_max = VecJ::Constant(std::numeric_limits<Scalar>::infinity());
  Scalar friction_mu = 0.8;  ///< [-]
};

/// The three tasks as least-squares rows ||A x - b||^2 (eq. 6-9) and the constraints
/// (eq. 4, 10, 11, 12), kept apart so S1 (weighted sum) and S3 (cascade) share them.
struct WbcTasks {
  // Contact tasks, eq. 7: J_c,i qdd = -Jdot_c,i v for the stance feet (rows 3*k.. of the
  // n_contact_rows used ones). Only the qdd block is non-zero.
  Eigen::Matrix<Scalar, 3 * kNFeet, kNv> A_contact = decltype(A_contact)::Zero();
  Eigen::Matrix<Scalar, 3 * kNFeet, 1> b_contact = decltype(b_contact)::Zero();
  int n_contact_rows = 0;
  // Trunk orientation task, eq. 8: J_bl = [0 I 0] selects W_alpha_B; b = xdd_r.
  Vec3 b_orientation = Vec3::Zero();
  Vec3 e_orientation = Vec3::Zero();  ///< quaternion error e_o (footnote 8) [rad]
  // Postural task, eq. 9: qdd_a = qdd_r.
  VecJ b_posture = VecJ::Zero();

  // Constraints.
  Eigen::Matrix<Scalar, kNeqDyn, kNx> A_dyn = decltype(A_dyn)::Zero();  ///< eq. 4
  Eigen::Matrix<Scalar, kNeqDyn, 1> b_dyn = decltype(b_dyn)::Zero();
  Eigen::Matrix<Scalar, kNfric, kNx> C_fric = decltype(C_fric)::Zero();  ///< eq. 10
  Eigen::Matrix<Scalar, kNfric, 1> c_lo = decltype(c_lo)::Zero();
  Eigen::Matrix<Scalar, kNfric, 1> c_hi = decltype(c_hi)::Zero();
  /// Torque rows (addition to the paper, whose QP has no torque limits): the actuated rows
  /// of eq. 3, tau_lo - h_a <= [M_a  -J_c,a^T] x <= tau_hi - h_a. n_tau_rows is 0 (off, or
  /// no finite tau_max) or kNtau.
  Eigen::Matrix<Scalar, kNtau, kNx> C_tau = decltype(C_tau)::Zero();
  Eigen::Matrix<Scalar, kNtau, 1> tau_lo = decltype(tau_lo)::Zero();
  Eigen::Matrix<Scalar, kNtau, 1> tau_hi = decltype(tau_hi)::Zero();
  int n_tau_rows = 0;
  VecX lb = VecX::Zero();  ///< eq. 11-12 (swing feet: forces fixed at 0)
  VecX ub = VecX::Zero();
};

/// Addition to eq. 12 (issue 8; the paper bounds |qdd| <= qdd_max only): the box of one
/// joint, tightened so that at constant qdd over the braking horizon T [s] the joint ends
/// inside [q_min + margin, q_max - margin] [rad]:
///   ub = min(qdd_max, 2 (q_max - margin - q - qd T) / T^2), lb symmetric,
/// both clamped to [-qdd_max, qdd_max] [rad/s^2]. lb <= ub always (a range narrower than
/// 2 margin gives lb = ub at its middle), so the QP stays feasible: eq. 4 can always be
/// met by the base accelerations. T <= 0 leaves the plain box.
void jointQddBounds(Scalar q, Scalar qd, Scalar q_min, Scalar q_max, Scalar qdd_max, Scalar margin,
                    Scalar T, Scalar& lb, Scalar& ub);

/// Which joints' accelerations x[6 + j] sit on their eq. 12 box [t.lb, t.ub] (jointQddBounds):
/// -1 on the lower bound, +1 on the upper, 0 inside (tolerance 1e-6 (1 + |bound|) rad/s^2;
/// a box of zero width reads +1). Telemetry: a swing leg that does not follow its reference
/// while the QP asks for all it may.
std::array<std::int8_t, kNj> qddAtBound(const WbcTasks& t, const VecX& x);

/// Fills `t` from the input (paper eq. 4, 7-12). `gains` selects the swing/stance
/// postural gains per leg (§5); `M` leg blocks are used for the inertia scaling (App. A).
void buildTasks(const WbcInput& in, const ControllerParams& p, WbcTasks& t);

/// Torques from the actuated rows of eq. 3: tau = M_a qdd + h_a - J_c,a^T F [N m].
VecJ inverseDynamicsTorques(const ModelDynamics& dyn, const VecX& x);

/// Weighted residual norms of the tasks at x (for telemetry and tests).
struct TaskResiduals {
  Scalar contact = 0;      ///< ||A_c x - b_c|| [m/s^2]
  Scalar orientation = 0;  ///< ||alpha - xdd_r|| [rad/s^2]
  Scalar posture = 0;      ///< ||qdd_a - qdd_r|| [rad/s^2]
};
TaskResiduals taskResiduals(const WbcTasks& t, const VecX& x);

}  // namespace wbc
