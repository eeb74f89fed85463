// firmware/controller — every tunable of the controller in one fixed-size struct.
//
// Room: firmware core. Plain data; filled at start-up (firmware/app/params_yaml,
// host/start-up only) from robots/<name>/params.yaml and validated there.
// Defaults are the paper's HyQ values (Table 2 and §5); units in each comment.
#pragma once

#include <array>

#include "common/types.hpp"
#include "estimation/terrain_estimator.hpp"

namespace wbc {

/// A gait as a timed footstep sequence (paper §3.1).
struct GaitParams {
  Scalar swing_frequency = 2.0;  ///< f_sw [Hz]: a swing lasts T_sw = 1/f_sw (Table 2, eq. 19, 26)
  Scalar duty_factor = 0.5;      ///< fraction of the cycle a leg is in stance [-], in (0, 1)
  /// Phase [0, 1) of the cycle at which each leg (LF, RF, LH, RH) lifts off.
  std::array<Scalar, kNumLegs> liftoff_phase = {0.0, 0.5, 0.5, 0.0};
  Scalar step_height = 0.1;  ///< H_s [m] (Table 2)
};

/// Stance/swing posture gains for one leg's three joints (HAA, HFE, KFE) (§5, eq. 9).
struct LegGains {
  Vec3 kp = Vec3::Constant(500);  ///< [1/s^2], or [N m/rad] when inertia-scaled (App. A)
  Vec3 kd = Vec3::Constant(20);   ///< [1/s],   or [N m s/rad] when inertia-scaled
};

struct ControllerParams {
  // ---- robot posture ----------------------------------------------------------------------
  VecJ q_nominal = VecJ::Zero();  ///< nominal joint posture (paper Fig. 2) [rad]
  Scalar nominal_height = 0.5;    ///< base height above the stance feet at q_nominal [m]

  // ---- whole-body QP, stack S1 (eq. 15) / S3 (eq. 14) -----------------------------------------
  Scalar w_contact = 1e6;        ///< weight of the contact tasks (eq. 7) [-]
  Scalar w_orientation = 1e3;    ///< weight of the trunk orientation task (eq. 8) [-]
  Scalar w_posture = 1.0;        ///< weight of the postural task (eq. 9) [-]
  Scalar regularization = 1e-6;  ///< lambda of eq. 13 (Table 2 "eta") [-]
  /// GI steps per S1 solve [steps], 0 = unbounded (issue 7: bounds the worst tick; S3 is
  /// not bounded). A solve that reaches it returns kPartial: the controller holds its last
  /// optimal solution and the next tick's solve continues from the working set reached;
  /// see max_qp_partial_ticks.
  int qp_step_budget = 0;
  Vec3 kp_orientation = Vec3::Constant(1000);  ///< K_P,o [1/s^2] (§5)
  Vec3 kd_orientation = Vec3::Constant(100);   ///< K_D,o [1/s] (§5; capped at 400 on HyQ, §4.4)
  LegGains swing_gains{Vec3::Constant(300), Vec3(8, 12, 5)};       ///< §5 swing
  LegGains stance_gains{Vec3::Constant(500), Vec3::Constant(20)};  ///< §5 stance
  bool posture_inertia_scaling =
      false;            ///< swing legs: gains pre-multiplied by M_leg^-1 (App. A, §4.1)
  bool use_s3 = false;  ///< hard priorities (S3 cascade) instead of S1
  /// S3: try the contact rows as exact equalities first (skips the level-1 QP when the
  /// contacts are exactly achievable, which they normally are) [-].
  bool s3_exact_contact = true;

  Scalar friction_mu = 0.8;   ///< mu of eq. 10 (paper §5: 0.8) [-]
  Scalar f_max_xy = 1000;     ///< |F_x|, |F_y| bound of eq. 11 (Table 2) [N]
  Scalar f_min_z = 20;        ///< lower F_z bound in stance (Table 2) [N]
  Scalar f_max_z = 1000;      ///< upper F_z bound in stance (Table 2) [N]
  Scalar qdd_max = 500;       ///< joint acceleration bound of eq. 12 (Table 2) [rad/s^2]
  Scalar base_acc_max = 500;  ///< bound on base linear [m/s^2] and angular [rad/s^2] acceleration
  /// Addition to eq. 12 (not in the paper): each joint's qdd box is tightened so that, at
  /// constant acceleration over qdd_limit_horizon, the joint stays within
  /// [q_min + qdd_limit_margin, q_max - qdd_limit_margin]. Margin [rad]; horizon [s]
  /// (0 = off, the paper's plain |qdd| <= qdd_max).
  Scalar qdd_limit_margin = 0.0;
  Scalar qdd_limit_horizon = 0.0;
  /// Addition to eq. 4/10-12 (not in the paper, whose QP has no torque rows): the actuated
  /// rows of eq. 3, tau = M_a qdd + h_a - J_c,a^T F, bounded by +-torque_limit_fraction *
  /// tau_max (URDF effort) as two-sided inequalities, so the QP redistributes forces and
  /// accelerations instead of the drives clipping its solution [-] (0 = off).
  Scalar torque_limit_fraction = 0.0;
  Scalar load_ramp_time = 0.05;  ///< smooth loading/unloading of F_z bounds (§4.2, §6) [s]

  // ---- walking pattern generator (§3) -------------------------------------------------------
  GaitParams trot{};
  GaitParams crawl{2.0, 0.75, {0.25, 0.75, 0.0, 0.5}, 0.1};  ///< LH, LF, RH, RF sequence
  Scalar clik_gain = 10;                                     ///< P of eq. 30-31 (Table 2) [1/s]
  /// Bound on eq. 32's P term clik_gain * (h_d - h) where it raises the base, as a vertical
  /// rate of the stance references [m/s] (0 = unbounded, the paper; the other terms of the
  /// stance z rate are not bounded). Eq. 17's h steps when the stance set changes over uneven
  /// ground; unbounded, each step down of h becomes a jump of the base that the stance feet
  /// stop by unloading (tests/suite/README.md "ANYmal's slope lean and bounded height rise"). It
  /// must be about the climb rate v_d tan(slope) or more: 0.09 m/s was the smallest to pass the
  /// suite's 20 deg up at 0.25 m/s. Faster uphill (ANYmal's vx_max 0.6 m/s is 0.22 m/s of
  /// climb on 20 deg, 0.11 on 10 deg) the base sinks until eq. 32 is at the bound.
  /// Lowering stays unbounded.
  Scalar height_rise_rate_max = 0;
  Scalar contact_threshold = 50;  ///< normal force for haptic touch-down (§4.3) [N]
  /// Haptic touch-down (§3.3) only once eq. 18's normal force has stayed above
  /// contact_threshold for this long [s] (0 = the first tick above it, the paper's rule).
  /// Against one-tick spikes in the air: an ANYmal foot read 44 N for one tick 3.5 cm above
  /// the ground as the opposite foot slid off a cell edge, and that leg was then taken as
  /// support (tests/suite/README.md "Touch-down hold").
  Scalar touchdown_hold_time = 0;
  /// Eq. 18 with its inertial term (0 = neglected, the paper's footnote 12): the leg rows of
  /// M times the measured generalized acceleration, joint rates and gyro differenced over
  /// this many ticks, the accelerometer averaged over them (MeasuredAcceleration) [ticks].
  /// Without it a swing leg's own acceleration reads as a ground force: an ANYmal front leg
  /// reaching down a 20 deg edge, its knee near straight, read 28-30 N in the air and was
  /// taken as support (tests/suite/README.md "Eq. 18 with its inertial term").
  int contact_accel_window = 0;
  /// Rough-terrain trot timing (issue 8; §7 "the posture may need tuning per terrain"): the
  /// trot's swing frequency rises from trot.swing_frequency to rough_trot_frequency [Hz]
  /// (0 = off) as the measured roughness goes from roughness_low to roughness_high [m].
  /// Roughness: the touch-down height off the terrain plane through the feet already down
  /// (leg kinematics and the terrain estimator's normal), low-passed with weight
  /// roughness_filter per touch-down [-]. A two-feet stance is an inverted pendulum across
  /// its diagonal (time constant sqrt(h/g) = 0.23 s for HyQ): every foothold error grows by
  /// about exp(T_st / 0.23) over a stance T_st, 9x at 2 Hz, 4.3x at 3 Hz.
  Scalar rough_trot_frequency = 0;
  /// Trot swing apex on rough ground [m] (0 = off): from trot.step_height at roughness_low
  /// to rough_step_height at roughness_high, set at each lift-off. The trot's 0.1 m apex is
  /// the height of a 10 cm riser, which the foot centre then clears by less than the foot
  /// radius (HyQ's foot sphere is 2 cm).
  Scalar rough_step_height = 0;
  /// The same for the crawl [m] (0 = off): from crawl.step_height at roughness_low to
  /// rough_crawl_step_height at roughness_high, set at each lift-off.
  Scalar rough_crawl_step_height = 0;
  /// Trot swing on rough ground: x of eq. 26 starts after this fraction of T_sw (rise
  /// first, swingPoint's `rise`) at roughness_high, interpolated like the apex [-] (0 = off).
  Scalar rough_swing_rise = 0;
  /// Speed loop, in the walking crawl: integral gain on v_cmd - v_kin (stance-leg
  /// kinematics with the lateral sway's commanded rate taken out; no base velocity estimate)
  /// added to the crawl's v_d [1/s] (0 = off), and its bound as a fraction of |v_cmd| [-].
  /// Faded out over 0.1 s in a gait without its loop, and down to a lowered bound (a smaller
  /// command, the other gait's bound) over the same 0.1 s; dropped standing.
  Scalar crawl_speed_gain = 0;
  Scalar crawl_speed_boost_max = Scalar(0.2);
  /// The same loop in the walking trot (the same integral, its own gain [1/s] and bound [-]),
  /// both scaled by the rough share (roughness_low/high, slope_timing_pitch_*): off on flat
  /// ground.
  Scalar trot_speed_gain = 0;
  Scalar trot_speed_boost_max = Scalar(0.2);
  /// Every swing (faded out on slopes, slope_lead_pitch_*): x of eq. 26 completes this
  /// fraction of T_sw early and the rest of the descent is along z of the swing frame alone
  /// (swingPoint's `lead`), set at each lift-off [-] (0 = eq. 26). A foot meeting the ground
  /// before T_sw (a raised patch) then lands at its foothold, not short of it (eq. 26 at
  /// 0.8 T_sw has covered 0.90 of the step). ANYmal on +-6 cm touches down before 0.85 T_sw
  /// in a quarter of its swings (flat: at 1.01 T_sw), and those short steps slowed the walk.
  /// Re-planned reflex swings and step-up swings keep it after their rise (swingPoint).
  Scalar swing_lead = 0;
  /// With the rough timing on: the trot's duty factor at roughness_high [-] (0 = keep
  /// trot.duty_factor), interpolated like the frequency. Above 0.5 each diagonal switch
  /// gets a four-feet phase, where the support is a polygon instead of the diagonal's
  /// inverted pendulum.
  Scalar rough_trot_duty = 0;
  /// With the rough timing on: the x and y stance tracking gain at roughness_high [1/s]
  /// (0 = keep stance_tracking_gain), interpolated like the frequency.
  Scalar rough_stance_tracking_xy = 0;
  Scalar roughness_low = 0.01;
  Scalar roughness_high = 0.025;
  Scalar roughness_filter = 0.2;
  Scalar max_reach_depth = 0.12;  ///< how far below lift-off height a swing may reach (§3.3) [m]
  /// Swing-leg collision reflex (issue 8; not in the paper, in the spirit of §3.3's haptic
  /// touch-down and of HyQ's reactive "step reflex", Barasuol et al. 2013): while a foot
  /// swings (from swing_reflex_start to swing_reflex_phase x T_sw; the first ticks after
  /// lift-off read the unloading foot's friction, up to 60 N on flat ground), a force from eq. 18
  /// against its travel direction (horizontal, in H) above swing_reflex_force [N] (0 = off) means
  /// the foot ran into an obstacle (a riser). The swing is then re-planned from where the foot is:
  /// lift-off moved swing_reflex_backoff [m] back along the travel direction, the apex raised by
  /// swing_reflex_height [m] above the last one, the same foothold; at most swing_reflex_max
  /// times per swing.
  Scalar swing_reflex_force = 0;
  Scalar swing_reflex_start = 0.1;
  Scalar swing_reflex_phase = 1.0;
  Scalar swing_reflex_backoff = 0.02;
  Scalar swing_reflex_height = 0.1;
  int swing_reflex_max = 2;
  /// Duration of the re-planned swing as a fraction of the swing's T_sw [-]: the trot clock
  /// waits for the late foot, and every extra instant on two feet lets the diagonal's
  /// inverted pendulum diverge, so the re-planned swing is shorter than a fresh one.
  Scalar swing_reflex_duration = 0.6;
  /// Fraction of the re-planned swing spent rising before the foot advances (swingPoint's
  /// `rise`); a further reflex is armed only once it advances again, and only until 0.75 of
  /// the re-planned swing (its touch-down on the obstacle's top is not a collision) [-].
  Scalar swing_reflex_rise = 0.3;
  /// ... and only if that force exceeds swing_reflex_ratio x its component along the terrain
  /// normal [-]: a foot landing on flat ground reads up to 0.55 of its normal force backwards
  /// on the touch-down tick (eq. 18 without the leg's deceleration), a step edge 1.5-2.3.
  Scalar swing_reflex_ratio = 0.7;
  Scalar max_step_length = 0.3;  ///< bound on L_s of eq. 24 (leg workspace) [m]
  /// k of the foothold velocity correction k (v_kin - v_des) added to x_f^0 [s]; 0 = the
  /// paper's planner alone. v_kin comes from the stance legs (encoders + gyro), never from
  /// a base state estimator. sqrt(h/g) is the capture-point value.
  Scalar foothold_velocity_gain = 0.2;
  /// k_mean [s]: in the trot (duty <= 0.7) x_f^0 also moves by k_mean times a first-order
  /// low-pass of (v_kin - v_des) [m/s] (0 = off; issue 8, not in the paper). Over rough
  /// ground v_kin jumps at every touch-down and a large instantaneous gain turns those jumps
  /// into foothold errors; a small one leaves the robot walking slower than v_des (the
  /// correction is proportional, so some speed error remains). The low-passed error is the
  /// mean speed error over a few strides: it corrects the walking speed without the jumps. It
  /// starts from 0 at each trot start (zero while standing and in the crawl). tests/suite/README.md
  /// "ANYmal's foothold gains", "ANYmal's swing lead".
  Scalar foothold_mean_velocity_gain = 0;
  /// Its time constant [s]: ANYmal's 3 s is about three trot cycles, the 2 Hz touch-down
  /// jumps pass at under 3 % of their size, and the error a crawl-to-trot switch leaves
  /// (seconds long) is still corrected.
  Scalar foothold_mean_velocity_time = 1;
  /// The same gain in gaits with three feet down (crawl) [s].
  Scalar crawl_velocity_gain = 0.1;
  /// Crawl neutral point: touch-down v_d * crawl_neutral_fraction * T_st ahead of x_f^0 [-].
  Scalar crawl_neutral_fraction = 0.5;
  /// Pull of the stance references towards the virtual footholds [1/s] (keeps the stance
  /// centred; the height part of eq. 31 uses clik_gain).
  Scalar stance_centering_gain = 2.0;
  /// Pull of each stance reference towards the measured foot, per axis of H [1/s]
  /// (0 = the reference integrates eq. 31 and the commanded twist open loop).
  Vec3 stance_tracking_gain = Vec3::Zero();
  /// §6 margin: fraction of the robot's weight kept on the leg diagonally opposite a
  /// swinging leg in a three-legged gait (crawl) [-].
  Scalar min_opposite_load = 0.0;
  /// Crawl: fraction of the way the base sways towards the next support triangle's centroid
  /// through the stance references [-] (0 = none), and the gain of that pull [1/s].
  Scalar crawl_sway = 0.0;
  Scalar sway_gain = 5.0;
  /// Crawl: peak lateral sway of the base [m], 0 = off (gait/crawl_sway.hpp): y of H at
  /// -amplitude x the first harmonic of the swinging legs' sides over the cycle, for a crawl
  /// with no four-feet phase (the sway above has none to move the CoM in), and its phase
  /// lead [cycles] (the base lags its stance references).
  Scalar crawl_lateral_sway = 0.0;
  Scalar crawl_lateral_sway_lead = 0.0;

  // ---- operator command limits ----------------------------------------------------------------
  Scalar vx_max = 0.6;           ///< [m/s]
  Scalar vy_max = 0.3;           ///< [m/s]
  Scalar wz_max = 0.6;           ///< [rad/s]
  Scalar lin_acc_max = 0.5;      ///< rate limit of vx, vy [m/s^2]
  Scalar yaw_acc_max = 1.0;      ///< rate limit of wz [rad/s^2]
  Scalar roll_max = 0.2;         ///< [rad]
  Scalar pitch_max = 0.2;        ///< [rad]
  Scalar yaw_offset_max = 0.3;   ///< [rad]
  Scalar angle_rate_max = 0.3;   ///< rate limit of roll/pitch/yaw references [rad/s]
  Scalar height_min = 0.4;       ///< [m]
  Scalar height_max = 0.6;       ///< [m]
  Scalar height_rate_max = 0.1;  ///< [m/s]

  // ---- modes and safety ---------------------------------------------------------------------
  Scalar stand_up_time = 1.5;           ///< ramp of the stand-up PD [s]
  Scalar stand_down_time = 1.5;         ///< ramp of the stand-down PD [s]
  Vec3 stand_kp = Vec3(300, 300, 300);  ///< stand-up joint PD stiffness [N m/rad]
  Vec3 stand_kd = Vec3(15, 15, 15);     ///< stand-up joint PD damping [N m s/rad]
  Scalar damping_kd = 10;               ///< joint damping in the safe state [N m s/rad]
  Scalar tilt_limit = 0.6;              ///< trunk tilt that trips the safe state [rad]
  Scalar command_timeout = 0.5;         ///< operator command age that stops walking [s]
  Scalar sensor_timeout = 0.005;        ///< joint/IMU data age that trips the safe state [s]
  int max_qp_failures = 2;              ///< consecutive failed QP results before damping [-]
  /// Consecutive ticks without an optimal QP (budget-limited or failed) before damping [ticks]:
  /// a budget-limited tick alone is not a failure, a QP that stays unconverged is.
  int max_qp_partial_ticks = 20;
  Scalar torque_limit_time = 0.1;    ///< continuous torque clipping that trips damping [s]
  Scalar joint_limit_margin = 0.05;  ///< beyond the URDF limit by this much trips damping [rad]

  // ---- rough terrain (issue 8): terrain estimator, §6 margins, push recovery --------------------
  /// Plane of the recent footholds (§3.3, §4.6): swing frame, friction-cone and contact
  /// normals, trunk orientation reference. Off = flat (n = e_z), the paper's assumption.
  TerrainEstimatorParams terrain{};
  /// §6 in a trot: while a diagonal pair unloads (load_ramp_time before lift-off), each leg
  /// of the other pair keeps at least this fraction of the robot's weight [-] (0 = off).
  Scalar trot_min_stance_load = 0.0;
  /// Push recovery: the foothold velocity correction k (v_kin - v_d) grows to the
  /// capture-point gain sqrt(h/g) (times push_gain_scale) once |v_kin - v_d| exceeds
  /// push_velocity_threshold [m/s]; 0 scale = off [-].
  Scalar push_gain_scale = 0.0;
  Scalar push_velocity_threshold = 0.15;
  /// Trot's next support line (issue 8, helper C session 5; gait/trot_support.hpp): in the
  /// four-feet phase of a trot, the stance references move the base towards the line of the
  /// diagonal that carries the next swing, at this gain [1/s] (0 = off), the offset bounded
  /// to trot_sway_max [m] after a dead band of trot_sway_deadband [m] (a nominal trot is
  /// 1-4 cm off by the foothold planner's neutral point; a foot that slid off a box edge
  /// leaves 7-14 cm, tests/suite/README.md "ANYmal trot: the next support line in the four-feet
  /// phase"); and a diagonal's lift-off waits while that offset exceeds trot_hold_offset [m] (0 =
  /// off), at most trot_hold_max [s] per lift-off.
  Scalar trot_sway_gain = 0.0;
  Scalar trot_sway_max = 0.1;
  Scalar trot_sway_deadband = 0.0;
  /// Velocity the CoM is predicted with: v_d + trot_sway_kin_weight (v_kin - v_d), v_kin
  /// from the stance legs' kinematics (0 = the command alone, 1 = v_kin) [-].
  Scalar trot_sway_kin_weight = 0.0;
  Scalar trot_hold_offset = 0.0;
  Scalar trot_hold_max = 0.1;
  /// Leg workspace: a planned foothold stays within this radius of the leg's virtual
  /// foothold x_f^0, in H [m] (bounds the push correction; eq. 24's max_step_length bounds
  /// the step itself).
  Scalar foothold_workspace_radius = 0.3;
  /// Trailing-leg governor (issue 8), in the trot: a stance foot measured more than
  /// trail_slow_start behind where the plan has it along the commanded velocity (touch-down
  /// at the neutral point ahead of x_f^0, then the sweep at -v_d; a blocked swing that
  /// touched down short is behind it) scales the WPG's velocity command down, to zero at
  /// trail_slow_stop, so the base waits for that leg's next swing instead of leaving it
  /// behind at its workspace (and torque) limit [m] (stop <= start = off).
  Scalar trail_slow_start = 0.0;
  Scalar trail_slow_stop = 0.0;  ///< behind the plan where the scale reaches 0 [m]
  /// The postural reference stays this far inside the URDF joint limits [rad] (0 = at them).
  Scalar joint_reference_margin = 0.0;
  /// Straight-knee guard (issue 8, tests/suite/README.md "The straight-knee guard"): where a
  /// URDF's knee range includes the straight leg (det of the leg Jacobian changes sign), the
  /// knee is kept this far on its nominal side of it, as a joint limit for the references
  /// and the QP's eq. 12 box (the safety's check keeps the URDF's) [rad]; 0 = the URDF
  /// range only. A URDF knee stop short of straight is left where it is, whatever the margin.
  Scalar knee_straight_margin = 0.0;

  // ---- slope posture (issue 8 round 6, helper B; §7 "the posture may need to be tuned per
  // terrain"). Each acts on the estimated terrain pitch |theta| (terrain estimator, in H)
  // past slope_spread_start [rad] only; 0 = off = the posture of the rounds before. ----
  /// On an uphill pitch the virtual footholds x_f^0 of the front legs move forward and those
  /// of the hind legs backward by slope_stance_spread * (|theta| - slope_spread_start) each,
  /// along x of H [m/rad] (0 = off). With the trunk aligned to the slope, feet under the
  /// hips in W (which the balance needs) add the trunk pitch to every HFE: on 20 deg up
  /// HyQ's front HFE works at 1.0-1.2 rad against its 1.22 limit (the reference is held
  /// 0.1 rad inside it), and a front foot behind its hip cannot lift without more HFE.
  /// Spreading keeps the midpoints of both trot diagonals (the CoM's support lines) and
  /// moves the front HFE back into its range.
  Scalar slope_stance_spread = 0.0;
  Scalar slope_spread_start = 0.2;
  /// The trunk pitch reference (trunk_alignment x terrain pitch, §4.6) moves towards level
  /// by slope_pitch_relief * (|theta| - slope_spread_start) [rad/rad] (0 = off): a trunk
  /// pitched less than the slope puts the feet under the hips with less HFE.
  Scalar slope_pitch_relief = 0.0;
  /// Slope timing: the share of the rough-terrain gait changes (rough_trot_frequency,
  /// rough_step_height, rough_stance_tracking_xy; not rough_trot_duty, below) is at least
  /// |theta| scaled from slope_timing_pitch_low (0) to slope_timing_pitch_high (1) [rad]
  /// (high <= low = off). The roughness decays on a uniform slope, and the longer 2 Hz
  /// stride takes a front foot further behind its hip than HyQ's HFE range allows.
  Scalar slope_timing_pitch_low = 0.0;
  Scalar slope_timing_pitch_high = 0.0;
  /// The four-feet phase of rough_trot_duty is for rough ground, not for slopes: its share
  /// (the roughness share) is scaled by 1 at |theta| <= slope_duty_pitch_low down to 0 at
  /// slope_duty_pitch_high [rad] (high <= low = off: the roughness share alone). A slope's
  /// entry reads as rough (the plane lags its footholds: 25-40 mm on HyQ's 20 deg): with no
  /// fade HyQ lost both 20 deg cells, faded over 0.2-0.25 rad its 20 deg down probe went
  /// 9/10 -> 5/10 (tests/suite/README.md "HyQ's rough duty 0.6").
  Scalar slope_duty_pitch_low = 0.0;
  Scalar slope_duty_pitch_high = 0.0;
  /// swing_lead is for flat and rough ground: scaled by 1 at |theta| <= slope_lead_pitch_low
  /// down to 0 at slope_lead_pitch_high [rad] (high <= low = off: the lead on slopes too).
  /// ANYmal's 20 deg probes with a lead of 0.2 on slopes: up 10/10 -> 6/10, down 6/10 -> 3/10.
  Scalar slope_lead_pitch_low = 0.0;
  Scalar slope_lead_pitch_high = 0.0;
  /// Slope lean (the paper's footnote 9: lean forward when climbing a ramp): all four
  /// virtual footholds x_f^0 move downhill along x of H by slope_lean * (|theta| -
  /// slope_lean_start) [m/rad] (0 = off), uphill and downhill alike. On ANYmal's 20 deg up
  /// each trot diagonal took over with the CoM 3 cm behind its line (tests/suite/README.md
  /// "ANYmal's slope lean and bounded height rise"): the two-feet phase slowed the climb until it
  /// stopped.
  Scalar slope_lean = 0.0;
  Scalar slope_lean_start = 0.1;  ///< [rad]

  // ---- step-up adaptation (issue 8, session 6, helper B; a blind robot's memory of a riser
  // from its own touch-downs, leg kinematics only). step_up_threshold 0 = off = the apex and
  // swing profile of the rounds before. ----
  /// A riser is read from two events, each larger than step_up_threshold [m] (0 = off), both
  /// measured by leg kinematics relative to the stance feet (so a rising or sinking base does
  /// not count) and off the estimated terrain plane (so a slope's rise does not count):
  /// (own) a stance foot that sank that far since its touch-down while sliding back against
  /// its travel direction slid off something as high (a riser edge): its next swing is adapted
  /// with that height; (front) a front foot that stood that far above its previous stance at
  /// its next lift-off (its swing's climb less any sink since: a touch-down in the air or on
  /// an edge it slid off does not count) stepped up: the same-side hind leg's next
  /// step_up_swings swings are adapted with that height, or until that hind foot has climbed
  /// as much itself. An adapted swing has its apex at least the height plus step_up_clearance
  /// [m] above lift-off and rises first for step_up_rise x T_sw (swingPoint's `rise`) [-]: a
  /// hind foot standing at the riser's foot otherwise presses into its face from the lift-off
  /// (tests/suite/README.md "Step-up adaptation", HyQ 10 cm up).
  Scalar step_up_threshold = 0.0;
  Scalar step_up_clearance = 0.04;
  Scalar step_up_rise = 0.0;
  /// Riser re-plan [m] (0 = off): a swing adapted to a riser read ahead of it (a front
  /// foot's climb or slide, above) that touches down between a quarter and three quarters of
  /// the read height above its lift-off, on the ground (H_slip, as the climb), stopped on
  /// neither the low ground nor the step: a knees-in robot's hind shank, its knee pointing
  /// forward, rests on the riser's edge while the foot hangs 7-11 cm short of the face
  /// (tests/suite/README.md "Shank collisions and the riser re-plan"). The swing is then re-planned
  /// from where the foot is, as the swing collision reflex's (swing_reflex_backoff, _duration,
  /// _rise), once per riser read (re-planned every adapted swing, the trot on rough ground stalled;
  /// see step_up_replan_retry for the one exception): its apex the adapted one, its foothold this
  /// much further along the command, so that it lands past the edge (within
  /// foothold_workspace_radius and max_step_length).
  Scalar step_up_replan_reach = 0.0;
  /// Riser re-plan retry: a re-planned hind swing that stops in the same band again, while
  /// the other hind leg is adapted too (both front feet climbed: a riser across the path),
  /// arms the re-plan for that leg's next adapted swing (at most step_up_swings per riser
  /// read). Re-arming every adapted swing cost HyQ +-6 cm passes (tests/suite/README.md "The riser
  /// re-plan's retry").
  bool step_up_replan_retry = false;
  int step_up_swings = 6;
  /// A front stance foot's slide off an edge also adapts the other front leg's next swing
  /// (a riser spans the path; read as it happens, during the stance) [-] (false = off).
  bool step_up_across = false;
};

}  // namespace wbc
