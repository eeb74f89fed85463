// firmware/gait — the walking pattern generator (paper §3, Fig. 3-7).
//
// Room: firmware core (tick path). Works only at the feet: gait scheduler,
// per-leg state machine (Fig. 5), robo-centric foothold planner (eq. 19-25),
// elliptic swing in the swing frame (eq. 26-29), haptic touch-down (§3.3, §4.3)
// and CLIK to joint references (eq. 30-32). Its output is the joint-space
// reference of the postural task (§4.1: the swing is sent to the postural task)
// and which feet carry the robot.
#pragma once

#include <array>
#include <cstdint>

#include "common/command.hpp"
#include "common/types.hpp"
#include "controller/params.hpp"
#include "estimation/estimation.hpp"
#include "gait/crawl_sway.hpp"
#include "gait/gait_scheduler.hpp"
#include "gait/joint_range.hpp"
#include "gait/swing.hpp"
#include "model/robot_model.hpp"

namespace wbc {

/// Per-leg state machine of Fig. 5.
enum class LegState : std::uint8_t {
  kStance = 0,     ///< foot on the ground, carrying load
  kSwingUp = 1,    ///< first half of the swing: haptic detection disabled (§4.3)
  kSwingDown = 2,  ///< second half: touch-down checked every tick
  kReaching = 3,   ///< past T_sw without contact: keep reaching down (§3.3)
};

/// What the WPG needs each tick (all measured or commanded; no base position/velocity).
struct WpgInput {
  Scalar dt = 0.001;            ///< control period [s]
  Vec2 H_v_des = Vec2::Zero();  ///< desired base velocity in H (shaped) [m/s]
  Vec2 H_v_kin = Vec2::Zero();  ///< base velocity from stance-leg kinematics in H [m/s]
  Scalar yaw_rate_des = 0;      ///< desired yaw rate (shaped) [rad/s]
  /// Angular velocity of the trunk orientation reference from the roll/pitch/yaw offsets
  /// alone (the shaped offsets' rates, not the yaw rate above), in W [rad/s].
  Vec3 W_omega_offset_des = Vec3::Zero();
  Scalar height_des = 0.5;   ///< desired base height [m]
  Gait gait = Gait::kStand;  ///< requested gait
  /// Terrain normal in H (terrain estimator; e_z on flat ground or when it is off): the
  /// swing frame of eq. 27 has z along it and x along the step heading.
  Vec3 H_n_terrain = Vec3::UnitZ();
  std::array<bool, kNFeet> contact{};  ///< haptic contact from eq. 18
  /// Estimated ground/obstacle force on each foot from eq. 18, in W [N] (swing reflex).
  std::array<Vec3, kNFeet> W_F_foot = zeroArray<Vec3, kNFeet>();
};

struct WpgOutput {
  VecJ q_des = VecJ::Zero();                ///< postural reference q_a,d [rad]
  VecJ qd_des = VecJ::Zero();               ///< its rate [rad/s]
  std::array<bool, kNFeet> stance{};        ///< contact task active, forces allowed
  std::array<LegState, kNFeet> state{};     ///< leg state machine
  std::array<Scalar, kNFeet> load_scale{};  ///< 0..1 scale of the F_z upper bound (§4.2)
  std::array<Scalar, kNFeet> min_load{};    ///< §6 minimum load on the swing leg's opposite [N]
  std::array<Vec3, kNFeet> W_p_foot_des =
      zeroArray<Vec3, kNFeet>();  ///< swing/stance foot reference in W [m]
  std::array<Vec3, kNFeet> W_v_foot_des = zeroArray<Vec3, kNFeet>();  ///< its velocity [m/s]
  std::array<bool, kNFeet> blind_touchdown{};  ///< touch-down forced after max reach (flag)
  /// Swing reflex: eq. 18's force against the travel direction of each leg's current (or
  /// last) swing [N], and the reflexes of that swing [-].
  std::array<Scalar, kNFeet> swing_back_force{};
  std::array<int, kNFeet> reflexes{};
  std::array<Scalar, kNFeet> swing_height{};  ///< apex of the current or last swing [m]
  GaitSchedulerOutput schedule{};
  Scalar roughness = 0;       ///< measured terrain roughness (touch-down height error) [m]
  Scalar trot_frequency = 0;  ///< trot swing frequency for the next swings [Hz]
  Scalar trot_duty = 0;       ///< trot duty factor in effect [-]
  Vec3 stance_tracking_gain = Vec3::Zero();  ///< stance tracking gain in effect, H axes [1/s]
  /// Trot four-feet phase: predicted CoM to the next support diagonal's line, H xy [m]
  /// (gait/trot_support.hpp; zero outside it), and whether a lift-off waits for it.
  Vec2 support_offset = Vec2::Zero();
  bool trot_hold = false;
  /// Trailing-leg governor: share of the velocity command the WPG plans with [-].
  Scalar v_scale = 1;
  /// Speed loop's velocity added to the commanded one, in H (params.hpp crawl_speed_gain,
  /// trot_speed_gain) [m/s].
  Vec2 speed_boost = Vec2::Zero();
};

class WalkingPatternGenerator {
 public:
  /// `model` for forward kinematics at the reference posture (CLIK); `B_p_vf` the
  /// virtual footholds x_f^0 (nominal foot positions, xy used, in H) [m].
  void configure(const RobotModel& model, const ControllerParams& params);
  /// Starts from the measured posture with all feet in stance.
  void reset(const VecJ& q_measured);
  /// The joint ranges the references stay inside: the URDF's, the knees kept off the
  /// straight leg (joint_range.hpp); set by configure().
  const JointRange& jointRange() const { return range_; }
  /// One tick. `base` and `kin` come from estimation at the measured state.
  void update(const WpgInput& in, const BaseState& base, const ModelKinematics& kin,
              const VecJ& q_measured, WpgOutput& out);

 private:
  struct Leg {
    LegState state = LegState::kStance;
    Scalar t_swing = 0;               ///< time since lift-off [s]
    Scalar t_stance = 10;             ///< time since touch-down [s]
    Scalar f_sw = 2;                  ///< swing frequency of this swing, set at lift-off [Hz]
    Vec3 H_p_liftoff = Vec3::Zero();  ///< foot at lift-off (or at the reflex re-plan), in H [m]
    Scalar f_sw_liftoff = 2;          ///< f_sw at lift-off (before any reflex re-plan) [Hz]
    Scalar step_height = 0.1;         ///< apex of this swing above H_p_liftoff [m]
    Scalar H_z_apex = 0;              ///< the swing's apex height in H [m]
    Vec2 H_u_step = Vec2::UnitX();    ///< travel direction of the swing (last plan), in H
    int reflexes = 0;                 ///< collision reflexes in this swing
    Scalar rise = 0;                  ///< swingPoint's rise of this swing, set at lift-off [-]
    Scalar lead = 0;                  ///< swingPoint's lead of this swing, set at lift-off [-]
    Scalar reach = 0;                 ///< foothold moved along the command (riser re-plan) [m]
    Scalar adapted_height = 0;        ///< riser read ahead (front climb) it is adapted to [m]
    bool replan_armed = false;        ///< a re-plan is still allowed for the latest riser read
    Scalar t_contact = 0;             ///< time eq. 18 has read contact without a break [s]
    // Step-up adaptation (params.hpp step_up_*):
    Vec3 H_slip = Vec3::Zero();    ///< stance: moved relative to the other stance feet since
                                   ///< touch-down, H axes [m]
    Vec3 H_p_prev = Vec3::Zero();  ///< foot in H last tick [m]
    Scalar climb = 0;              ///< last touch-down's height above its lift-off, H z [m]
    Scalar step_up_height = 0;     ///< height read by another foot (front climb, slide) [m]
    int step_up_left = 0;          ///< swings still adapted to it [-]
    bool slide_read = false;       ///< this stance's slide already passed to the other front leg
  };

  const RobotModel* model_ = nullptr;
  const ControllerParams* params_ = nullptr;
  GaitScheduler scheduler_{};
  std::array<Leg, kNFeet> legs_{};
  std::array<Vec2, kNFeet> H_p_vf_ = zeroArray<Vec2, kNFeet>();  ///< virtual footholds x_f^0
  Scalar tau_lip_ = Scalar(0.22);  ///< sqrt(h/g) at the nominal height [s]
  Scalar switch_wait_ = 0;         ///< time a walking-gait switch has been pending [s]
  /// The crawl's lateral sway (gait/crawl_sway.hpp) for params.crawl, set in configure(): its
  /// shape and each leg's offset at its touch-down phase plus the lead [m] (the gait's
  /// constants; the tick computes only the offset at the current phase).
  CrawlSwayShape crawl_sway_shape_{};
  std::array<Scalar, kNFeet> crawl_sway_touchdown_{};
  Scalar roughness_ = 0;     ///< low-passed touch-down height error [m]
  JointRange range_;         ///< joint ranges of the references (configure())
  Scalar rough_share_ = 0;   ///< 0..1 place of roughness_ in the roughness band
  Vec2 B_c_ = Vec2::Zero();  ///< CoM xy in B at the nominal posture (model constant) [m]
  std::array<Scalar, kNFeet> ttl_prev_{};  ///< last tick's time_to_liftoff (trot hold) [s]
  Scalar trot_hold_time_ = 0;              ///< time the current trot lift-off has been held [s]
  Scalar v_scale_ = 1;                     ///< trailing-leg governor's velocity share [-]
  Vec2 dv_mean_ = Vec2::Zero();            ///< low-passed v_kin - v_des (trot) [m/s]
  Vec2 speed_boost_ = Vec2::Zero();        ///< speed loop's integral, added to v_d [m/s]
  bool p_prev_valid_ = false;              ///< Leg::H_p_prev holds last tick's feet [-]
  VecJ q_des_ = VecJ::Zero();
  ModelInput ref_in_{};
  ModelKinematics ref_kin_{};
};

}  // namespace wbc
