# HyQ-class controller parameters. Defaults are the paper's (Raiola et al. 2020):
# Table 2 and §5. Units: SI, angles in rad. Every key is required.
robot: hyq
posture:
  # Nominal posture (paper Fig. 2; DESIGN.md "Facts the paper's text lacks"),
  # in this project's joint convention (robots/README.md): LF, RF, LH, RH x HAA, HFE, KFE.
  q_nominal: [0.1, 0.75, -1.5,  -0.1, 0.75, -1.5,  0.1, -0.75, 1.5,  -0.1, -0.75, 1.5]
  nominal_height: 0.50      # base above the foot centres at q_nominal [m] (eq. 17)
wbc:
  stack: S1                 # S1 (eq. 15) or S3 (eq. 14)
  s3_exact_contact: true    # S3: contact rows as exact equalities first, level-1 QP only if infeasible
  w_contact: 1.0e6          # eq. 7 weight; levels differ by >= 1e3 (§2.3)
  w_orientation: 1.0e3      # eq. 8 weight
  w_posture: 1.0            # eq. 9 weight
  regularization: 1.0e-6    # Table 2 Hessian regularisation
  qp_step_budget: 28        # GI steps per S1 solve [steps], 0 = unbounded; 28 keeps the worst counted tick of the timing logs at 0.29 M instructions with WBC_MARCH=x86-64-v3 with the torque rows (40: 0.33 M; issue 7's target 0.30 M); +-6 cm with the suite's noise 172 / 168 / 159 of 200 at 40 / 28 / 25, without 176 at 28 (tests/timing/README.md "Session 13: the step budget 28 meets the instruction target again")
  kp_orientation: [1000, 1000, 1000]   # §5 [1/s^2]
  kd_orientation: [100, 100, 100]      # §5 [1/s]
  posture_swing:  {kp: [300, 300, 300], kd: [8, 12, 5]}     # §5
  posture_stance: {kp: [500, 500, 500], kd: [20, 20, 20]}   # §5
  posture_inertia_scaling: true        # swing gains as joint stiffness (App. A, §4.1, §5)
  friction_mu: 0.8          # §5
  f_max_xy: 1000            # Table 2 [N]
  f_min_z: 20               # Table 2 [N]
  f_max_z: 1000             # Table 2 [N]
  qdd_max: 500              # Table 2 [rad/s^2]
  base_acc_max: 500         # same bound on the base [m/s^2, rad/s^2]
  # Addition to eq. 12 (issue 8): qdd box per joint so that q + qd T + qdd T^2/2 stays
  # inside [q_min + m, q_max - m] (T = horizon); the QP has no other joint-limit awareness.
  qdd_limit_margin: 0.02    # m, inside the URDF limits [rad]
  qdd_limit_horizon: 0.05   # T [s] (0 = off)
  # Addition to eq. 4/10-12 (issue 8; the paper's QP has no torque rows): the actuated rows
  # of eq. 3 bounded by +-fraction x tau_max (URDF effort) inside the QP (0 = off). HyQ: 1.0
  # (issue 8 session 12, tests/suite/README.md "HyQ's torque rows"): +-6 cm 136 -> 160/200 (seeds 101-300),
  # cobbles crawl 43 -> 50/50, omnidirectional rough trot 35 -> 37/40 seeds; 0.95 the same
  # within a seed or two but its suite cells 10 cm up 0/1. A bound-active tick at 1.0 counts
  # toward torque_limit_time as the drive's clipping did with the rows off.
  torque_limit_fraction: 1.0
  load_ramp_time: 0.05      # smooth (un)loading of F_z bounds (§4.2, §6) [s]
gait:
  trot:  {swing_frequency: 2.0, duty_factor: 0.5,  liftoff_phase: [0.0, 0.5, 0.5, 0.0],   step_height: 0.1}
  crawl: {swing_frequency: 2.5, duty_factor: 0.75, liftoff_phase: [0.25, 0.75, 0.0, 0.5], step_height: 0.14}  # [m]; 0.10 until session 21: the front feet clipped a 10 cm riser's edge (with crawl_speed_gain, tests/suite/README.md "HyQ's crawl over a riser")
  clik_gain: 10             # Table 2 P [1/s]
  height_rise_rate_max: 0.0        # bound on eq. 32's correction clik_gain (h_d - h) raising the base [m/s], 0 = unbounded (the paper)
  contact_threshold: 50     # §4.3 [N]
  touchdown_hold_time: 0.0   # haptic touch-down once eq. 18 has read contact this long [s], 0 = first tick (§3.3)
  # HyQ: 2 (issue 8 session 11, tests/suite/README.md "Eq. 18 with its inertial term"): +-6 cm 329 -> 393 of
  # 600 seeds (101-700), cobbles trot 93 -> 96/100, cobbles crawl 41 -> 43/50 (seeds 11-60;
  # 9 -> 8/10 on the suite's 1-10), every other suite cell as before.
  contact_accel_window: 2    # eq. 18 with its inertial term, measured qdd differenced over this many ticks (1-8), 0 = neglected (footnote 12) [ticks]
  rough_trot_frequency: 3.0    # trot f_sw on rough ground, 0 = off (issue 8, §7) [Hz]
  rough_step_height: 0.12      # trot swing apex on rough ground (same roughness band), 0 = off [m] (tests/suite/README.md "Rough-ground trot apex and a swing collision reflex": +-6 cm 3 -> 7/10, 0.13: 4/10, 0.15: 0/10)
  rough_crawl_step_height: 0.0   # crawl swing apex on rough ground (same roughness band), 0 = off [m] (0.12 until session 21, tests/suite/README.md "Rough-ground crawl apex and the crawl's foothold feedback": 10 cm up crawl 0 -> 1/1, 5/6 step positions; below crawl.step_height 0.14 it does nothing)
  rough_swing_rise: 0.0        # trot swing rises first for this fraction of T_sw on rough ground (same band), 0 = off [-]
  crawl_speed_gain: 0.5        # crawl speed loop: integral gain on v_cmd - v_kin added to v_d, 0 = off [1/s] (HyQ: flat crawl 3.32 -> 3.63 m of the suite's 3.6 commanded, with the 0.14 m apex)
  crawl_speed_boost_max: 0.2   # ... bounded at this fraction of |v_cmd| [-]
  trot_speed_gain: 1.0         # trot speed loop: the same on the trot's v_d, gain and bound times the rough share, 0 = off [1/s] (HyQ +-6 cm, seeds 1-600: 551 -> 569 of 600, runs short 18 -> 11, falls 31 -> 20; tests/suite/README.md "HyQ's trot speed loop")
  trot_speed_boost_max: 0.2    # ... bounded at this fraction of |v_cmd| [-]
  swing_lead: 0.0              # every swing (not on slopes, slope.lead_pitch_*): x of eq. 26 completes this fraction of T_sw early, the rest of the descent along z of S, 0 = eq. 26 [-]
  # Riser memory (issue 8 session 6, tests/suite/README.md "Step-up adaptation"): 10 cm up trot 0/1 (short,
  # RH against the riser face) -> 1/1, six step positions 3/6 -> 5/6, +-6 cm 7/10 as before.
  step_up_threshold: 0.07      # riser memory: a stance foot sinking / a front foot climbing more than this adapts the next swings, 0 = off (issue 8) [m]
  step_up_clearance: 0.04     # adapted apex: at least the read height + this above lift-off [m]
  step_up_rise: 0.15           # adapted swing rises first for this fraction of T_sw [-]
  step_up_replan_reach: 0.08  # riser re-plan: an adapted swing stopped half-way up goes over, foothold this much further, 0 = off [m]
  step_up_replan_retry: true   # ... a re-planned hind swing stopped half-way up again, the other hind adapted too: the next adapted swing re-plans as well (tests/suite/README.md "The riser re-plan's retry") [-]
  step_up_swings: 6           # the same-side hind leg's swings adapted after a front foot climbed [-]
  step_up_across: false       # true: a front foot's slide off an edge also adapts the other front leg's next swing [-]
  # HyQ: a four-feet phase at each diagonal switch on rough ground, faded out on slopes
  # (issue 8 session 9, tests/suite/README.md "HyQ's rough duty 0.6": 0.6, +-6 cm 39 -> 61/100 seeds);
  # 0.55 with the torque rows (session 13, "HyQ's rough duty 0.55 and step budget 28"):
  # +-6 cm 535 -> 567/660.
  rough_trot_duty: 0.55        # trot duty factor at roughness_high, 0 = keep trot.duty_factor [-]
  rough_stance_tracking_xy: 0.0  # stance tracking x, y at roughness_high, 0 = keep [1/s]
  roughness_low: 0.0035        # roughness where the trot starts to speed up [m]
  roughness_high: 0.005        # roughness at rough_trot_frequency [m]
  roughness_filter: 0.1        # low-pass weight of each touch-down's height error [-]
  max_reach_depth: 0.12     # reaching below lift-off height (§3.3) [m]
  swing_reflex_force: 0     # swing collision reflex: force against the travel direction [N], 0 = off (issue 8; measured worse at 35-60 N, tests/suite/README.md "Rough-ground trot apex and a swing collision reflex")
  swing_reflex_start: 0.1   # reflex armed from this fraction of T_sw (lift-off transient) [-]
  swing_reflex_phase: 1.0   # ... until this fraction of T_sw [-]
  swing_reflex_ratio: 0.7   # ... and the force against the travel exceeds this x its normal part [-]
  swing_reflex_backoff: 0.02  # re-planned lift-off this far back along the travel direction [m]
  swing_reflex_height: 0.1  # apex raise per reflex [m]
  swing_reflex_max: 2       # reflexes per swing [-]
  swing_reflex_duration: 0.6  # re-planned swing lasts this fraction of the swing's T_sw [-]
  swing_reflex_rise: 0.3    # re-planned swing rises this fraction of its time before advancing [-]
  max_step_length: 0.3      # leg workspace bound on L_s [m]
  foothold_velocity_gain: 0.25  # k (v_kin - v_des) on the virtual foothold [s] (0 = paper only)
  foothold_mean_velocity_gain: 0.0  # trot: k_mean (low-passed v_kin - v_des) on the virtual foothold [s], 0 = off (issue 8)
  foothold_mean_velocity_time: 1.0  # ... its low-pass time constant [s]
  crawl_velocity_gain: 0.05     # the same in the crawl (three feet down) [s] (tests/suite/README.md "Rough-ground crawl apex and the crawl's foothold feedback": 0.25 drove a sideways limit cycle after the 5 cm step down)
  crawl_neutral_fraction: 0.5  # crawl touch-down v_d * 0.5 T_st ahead of x_f^0 (kinematic neutral point) [-]
  stance_centering_gain: 0.5   # pull of stance references to the virtual footholds [1/s]
  stance_tracking_gain: [8, 8, 4]  # pull of stance references to the measured feet, x y z of H [1/s]
  min_opposite_load: 0.0      # §6: weight fraction kept on the leg opposite a crawl swing [-]
  crawl_sway: 0.0             # crawl: sway towards the next support triangle [-]
  sway_gain: 5.0              # pull of that sway [1/s]
  # HyQ's crawl sway (issue 8 session 18, tests/suite/README.md "HyQ's crawl sway"): 10 cm up over 48 riser
  # positions 25 -> 45/48, cobbles crawl 202 -> 202 of 210 seeds (1-210), the crawl ~10 %
  # slower; crawl_sway above (the triangle sway) needs a four-feet phase, which the duty 0.75
  # crawl does not have.
  crawl_lateral_sway: 0.025     # crawl: peak lateral sway of the base away from the swinging side, 0 = off (gait/crawl_sway.hpp) [m]
  crawl_lateral_sway_lead: 0.04 # ... its phase lead over the gait clock (the base lags its references; 0.02-0.05: 43-46/48, 0: 41, 0.06: 37) [cycles]
limits:
  vx_max: 0.6
  vy_max: 0.3
  wz_max: 0.6
  lin_acc_max: 0.5
  yaw_acc_max: 1.0
  roll_max: 0.2
  pitch_max: 0.2
  yaw_offset_max: 0.3
  angle_rate_max: 0.3
  height_min: 0.40
  height_max: 0.56
  height_rate_max: 0.1
safety:
  stand_up_time: 1.5
  stand_down_time: 1.5
  stand_kp: [300, 300, 300]
  stand_kd: [15, 15, 15]
  damping_kd: 10
  tilt_limit: 0.6
  command_timeout: 0.5
  sensor_timeout: 0.005
  max_qp_failures: 2
  max_qp_partial_ticks: 20   # ticks in a row without an optimal QP (budget-limited or failed) -> damping
  joint_limit_margin: 0.05
  torque_limit_time: 0.5     # continuous torque clipping that trips damping [s]
terrain:
  # Terrain estimator (issue 8; paper §3.3, §4.6): plane of the recent footholds from leg
  # kinematics. Used for the swing frame (eq. 27), friction-cone and contact normals
  # (eq. 10, 18) and the trunk orientation reference on slopes.
  estimator: true
  filter_time: 0.2          # low-pass of the plane slopes [s]
  outlier_threshold: 0.04   # leave-one-out residual that rejects a foothold [m]
  max_inclination: 0.6      # bound on the estimated inclination [rad]
  min_spread: 0.05          # footholds must span this in both axes, else keep the estimate [m]
  trunk_alignment: 1.0      # fraction of the terrain roll/pitch in the trunk reference (§4.6) [-]
stability:
  trot_min_stance_load: 0.0       # §6 in a trot: weight fraction kept per leg of the staying pair while the other unloads [-]
  push_gain_scale: 0.0            # push recovery: capture-point foothold gain sqrt(h/g) x this past the threshold [-]
  push_velocity_threshold: 0.15   # |v_kin - v_d| that counts as a disturbance [m/s]
  trot_sway_gain: 0.0     # trot four-feet phase: pull of the base to the next support diagonal's line [1/s], 0 = off (issue 8)
  trot_sway_max: 0.1      # ... that offset bounded to [m]
  trot_sway_deadband: 0.0 # ... less this dead band [m]
  trot_sway_kin_weight: 0.0 # ... CoM predicted at v_d + this x (v_kin - v_d) [-]
  trot_hold_offset: 0.0   # trot lift-off waits while the offset exceeds this [m], 0 = off
  trot_hold_max: 0.1      # ... at most this long per lift-off [s]
  foothold_workspace_radius: 0.25 # planned foothold within this of x_f^0 in H (leg workspace) [m]
  joint_reference_margin: 0.1     # postural reference kept this far inside the joint limits [rad]
  knee_straight_margin: 0.35    # knee kept this far from the straight leg where the URDF's knee range passes through it, as our ANYmal's stop is (tests/suite/README.md "The straight-knee guard"; a stop short of straight stays) [rad]
  # Trailing-leg governor (issue 8 session 14, tests/suite/README.md "The trailing-leg governor"): +-6 cm
  # 567 -> 622 of 660 seeds (85.9 -> 94.2 %), 168 -> 196/200 with the suite's noise; a
  # blocked front swing that touched down short no longer leaves its leg behind at the HFE
  # torque limit.
  trail_slow_start: 0.05      # trot: a stance foot this far behind its planned place along v_d slows the WPG's v_d ... [m]
  trail_slow_stop: 0.20       # ... to zero this far (<= start = off) [m]
slope:
  # Slope posture (issue 8 round 6; §7 "the posture may need to be tuned per terrain"): acts
  # on the estimated terrain pitch past spread_start only; 0 = off (tests/suite/README.md "Slope posture").
  stance_spread: 0.83       # uphill: front footholds forward, hind backward by this x (|pitch| - spread_start) [m/rad], 0 = off
  spread_start: 0.2         # [rad]
  pitch_relief: 0.23        # trunk pitch reference closer to level by this x (|pitch| - spread_start) [rad/rad], 0 = off
  timing_pitch_low: 0.2     # rough-terrain gait share from 0 at this |terrain pitch| [rad] ...
  timing_pitch_high: 0.25   # ... to 1 at this one (high <= low = off) [rad]
  duty_pitch_low: 0.1       # rough_trot_duty's four-feet phase faded out from this |terrain pitch| [rad] ...
  duty_pitch_high: 0.2      # ... to none at this one (high <= low = off) [rad]
  lead_pitch_low: 0.0       # gait.swing_lead faded out from this |terrain pitch| [rad] ...
  lead_pitch_high: 0.0      # ... to none at this one (high <= low = off) [rad]
  lean: 0.0                 # all four footholds downhill along x by this x (|pitch| - lean_start) [m/rad], 0 = off (paper footnote 9)
  lean_start: 0.1           # [rad]
