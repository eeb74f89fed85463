// sim_host — the MuJoCo world built at run time from robots/<name>/<name>.urdf.
//
// Host only (MuJoCo 2.2.2, std library). Units: SI (m, s, rad, N, N m).
// Frames: W is MuJoCo's world frame (z up, origin at the spawn point on the
// terrain); B is the URDF base link frame.
//
// Build route (MuJoCo 2.2.2 has no model-editing API):
//  1. the URDF is copied to a temp file with a `world` link + `floating` joint
//     (MuJoCo's URDF importer turns that into a free joint) and a
//     <mujoco><compiler discardvisual="true" fusestatic="false"
//     balanceinertia="false"/></mujoco> element (keep every link a body, keep
//     the URDF inertias exactly);
//  2. mj_loadXML + mj_saveLastXML give the robot as MJCF text;
//  3. the MJCF is edited as text: <option>, contact defaults for the robot's
//     collision geoms (foot spheres, shank cylinders, trunk box), an IMU site and sensors,
//     terrain, one torque motor per joint (gear 1, ctrlrange = URDF effort);
//  4. that MJCF is compiled by mj_loadXML into the final model.
//
// Solver settings (defaults, all in WorldConfig) and why:
//  - timestep 1 ms: one physics step per 1 kHz control tick (the control
//    period may be any integer multiple); at 1 ms the default contact time
//    constant used here (solref 0.01 s, > 2 timesteps as MuJoCo requires) is
//    resolved, and the lightest bodies (ANYmal shanks, 0.35 kg) are stable
//    under the drivers' PD at physics rate.
//  - integrator Euler (semi-implicit): cheapest, and stable at 1 ms for these
//    robots; RK4 costs 4x and gains nothing with stiff contacts.
//  - solver Newton (exact-ish, converges in a few iterations for a handful of
//    contacts; the best choice for small models per the MuJoCo docs),
//    iterations 50, tolerance 1e-10.
//  - cone elliptic: the physical Coulomb cone (the controller uses linearised
//    friction pyramids, so the plant must not share that approximation).
//  - impratio 100: MuJoCo's contacts are soft, and with the default impratio 1
//    a foot under a steady tangential load creeps (measured: HyQ standing, the
//    feet slid 17 mm in the first second and kept creeping for 10 s, the base
//    rose 5 mm). A friction impedance 100x the normal one stops the creep
//    (0.2 mm) at no measurable cost, without stiffening the normal contact
//    (the MuJoCo docs' remedy for slip with elliptic cones). noslip stays off
//    (0 iterations): it gives the same result here for +25% CPU.
//  - condim 3 for feet and trunk (point contact with sliding friction, no
//    torsional/rolling friction: a point foot), friction mu = 0.8 (paper).
//  - robot geoms contype 2 / conaffinity 1, terrain contype 1 / conaffinity 2:
//    robot-terrain contacts only, no self-collision.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "terrain.hpp"

namespace wbc::sim {

inline constexpr int kSimJoints = 12;
inline constexpr int kSimFeet = 4;

/// Everything needed to build a world.
struct WorldConfig {
  std::string robot = "hyq";       ///< robot name (robots/<robot>/<robot>.urdf)
  std::string urdf;                ///< explicit URDF path (overrides the robot's)
  std::string robots_dir;          ///< directory holding robots/<name>/ (default: source tree)
  TerrainSpec terrain{};           ///< terrain (default flat)
  std::uint64_t seed = 1;          ///< run seed (terrain and sensor noise streams)
  double friction = 0.8;           ///< Coulomb friction coefficient mu [-]
  double timestep = 0.001;         ///< physics step [s]
  int solver_iterations = 50;      ///< Newton iterations [-]
  double solref_timeconst = 0.01;  ///< contact time constant [s] (>= 2 timesteps)
  bool elliptic_cone = true;       ///< elliptic (true) or pyramidal (false) friction cone
  int noslip_iterations = 0;       ///< noslip post-solver iterations (0 = off)
  double impratio = 100;  ///< friction-to-normal impedance ratio [-] (see the comment above)
  double spawn_clearance = 0.01;  ///< initial gap between the lowest foot and the terrain [m]
  std::array<double, kSimJoints> q_init{};  ///< initial joint angles [rad]
  bool has_q_init = false;                  ///< q_init given (else zero = legs straight down)
  /// Foot body names LF, RF, LH, RH (the generated model's foot_names; empty = "<LEG>_foot").
  std::array<std::string, kSimFeet> foot_bodies{};
};

/// Ground truth of the simulated robot: for metrics and logs ONLY. The
/// controller never receives this type (see sim_hal.hpp).
struct GroundTruth {
  double time = 0;                             ///< simulation time [s]
  std::array<double, 3> W_p_base{};            ///< base origin position in W [m]
  std::array<double, 4> W_q_base{1, 0, 0, 0};  ///< base orientation B -> W (w, x, y, z)
  std::array<double, 3> W_v_base{};            ///< base origin linear velocity in W [m/s]
  std::array<double, 3> W_omega_base{};        ///< base angular velocity in W [rad/s]
  std::array<double, 3> rpy{};                 ///< base roll, pitch, yaw (ZYX) [rad]
  double height = 0;                           ///< base origin above the terrain below it [m]
  double height_feet =
      0;  ///< base origin above the mean of the feet in contact (centres), NaN if none [m]
  double tilt = 0;                                         ///< angle between base z and W z [rad]
  std::array<std::array<double, 3>, kSimFeet> W_p_foot{};  ///< foot centres in W [m]
  std::array<std::array<double, 3>, kSimFeet> W_f_foot{};  ///< contact force on each foot in W [N]
  std::array<bool, kSimFeet> contact{};                    ///< foot touching the terrain
  bool trunk_contact = false;                              ///< trunk box touching the terrain
  std::array<double, 3> W_p_com{};  ///< whole-robot centre of mass in W (log only) [m]
};

/// A compiled MuJoCo world with the robot. Not copyable. Errors are reported by create().
class World {
 public:
  /// Builds the world; on failure returns nullptr and fills `error` with a message naming the
  /// problem.
  static std::unique_ptr<World> create(const WorldConfig& cfg, std::string& error);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Sets joint torques [N m] (clamped to the effort limits by MuJoCo's ctrlrange).
  void setJointTorques(const std::array<double, kSimJoints>& tau);
  /// Force [N] applied at the base CoM, in W, until cleared (disturbances).
  void setBaseForce(const std::array<double, 3>& W_f);
  /// One physics step. State (positions, velocities, sensors, ground truth) is
  /// consistent with qpos/qvel after the call.
  void step();

  double time() const { return d_->time; }
  double timestep() const { return m_->opt.timestep; }
  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_; }
  /// Joint angle [rad], rate [rad/s], applied torque [N m] of joint i (LF..RH, HAA..KFE).
  double jointPos(int i) const { return d_->qpos[qpos_adr_[i]]; }
  double jointVel(int i) const { return d_->qvel[dof_adr_[i]]; }
  double jointTorque(int i) const { return d_->actuator_force[i]; }
  double effortLimit(int i) const { return effort_[i]; }
  /// IMU site readings (in the site frame): quaternion S -> W, gyro [rad/s], accelerometer [m/s^2].
  void imuRaw(double W_q_S[4], double S_omega[3], double S_acc[3]) const;
  /// Orientation of the IMU site in the base frame (B_q_S, w x y z).
  const std::array<double, 4>& imuMount() const { return B_q_S_; }

  /// Ground truth (metrics/logs only).
  GroundTruth groundTruth() const;
  const Terrain& terrain() const { return *terrain_; }
  /// The MJCF text compiled into the model (for debugging: --save-mjcf).
  const std::string& mjcf() const { return mjcf_; }
  /// Joint names in the project's order.
  static const char* jointName(int i);

  /// Test hook: overwrites the base pose/twist (not the joints) and recomputes
  /// derived quantities. Used to prove the controller-facing path ignores them.
  void setBaseState(const std::array<double, 3>& W_p, const std::array<double, 4>& W_q,
                    const std::array<double, 3>& W_v, const std::array<double, 3>& B_omega);
  /// Sets the joint angles [rad] and rates [rad/s] and recomputes derived quantities.
  void setJointState(const std::array<double, kSimJoints>& q,
                     const std::array<double, kSimJoints>& qd);

 private:
  World() = default;
  void refresh();          // mj_forward-like recomputation after a state edit
  void captureContacts();  // contact forces after a step

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::unique_ptr<Terrain> terrain_;
  std::string mjcf_;
  int base_body_ = -1;
  int trunk_geom_ = -1;
  int imu_site_ = -1;
  int sens_quat_ = -1, sens_gyro_ = -1, sens_acc_ = -1;  // sensordata addresses
  std::array<int, kSimJoints> qpos_adr_{}, dof_adr_{};
  std::array<double, kSimJoints> effort_{};
  std::array<int, kSimFeet> foot_body_{}, foot_geom_{};
  std::array<double, 4> B_q_S_{1, 0, 0, 0};
  std::array<std::array<double, 3>, kSimFeet> foot_force_{};
  std::array<bool, kSimFeet> foot_contact_{};
  bool trunk_contact_ = false;
};

}  // namespace wbc::sim
