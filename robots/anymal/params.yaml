# ANYmal-class controller parameters: the HyQ defaults with the changes marked "ANYmal:".
# Table 2 and §5. Units: SI, angles in rad. Every key is required.
robot: anymal
posture:
  # Nominal posture (paper Fig. 2; DESIGN.md "Facts the paper's text lacks"),
  # in this project's joint convention (robots/README.md): LF, RF, LH, RH x HAA, HFE, KFE.
  # ANYmal: HAA 0.05 outwards (was -0.1 inwards, the published stance). Feet do not slide
  # during stand-up, so this mainly widens the virtual footholds x_f^0 (y +-0.20 -> ~+-0.27 m
  # once stepped): the narrow 0.40 m track made each trot diagonal a 28 deg line and the
  # robot trotted at 0.66-0.72 of v_d forward, with 2000+ clipped ticks; +-0.1 outwards loses
  # lateral speed (0.63 of v_d), +-0.2 trips HAA clipping.
  q_nominal: [0.05, 0.7, -1.0,  -0.05, 0.7, -1.0,  0.05, -0.7, 1.0,  -0.05, -0.7, 1.0]
  nominal_height: 0.48      # ANYmal: base above the foot centres at q_nominal [m]
wbc:
  stack: S1                 # S1 (eq. 15) or S3 (eq. 14)
  s3_exact_contact: true    # S3: contact rows as exact equalities first, level-1 QP only if infeasible
  w_contact: 1.0e6          # eq. 7 weight; levels differ by >= 1e3 (§2.3)
  w_orientation: 1.0e3      # eq. 8 weight
  w_posture: 1.0            # eq. 9 weight
  regularization: 1.0e-6    # Table 2 Hessian regularisation
  qp_step_budget: 40        # GI steps per S1 solve [steps], 0 = unbounded; HyQ's until session 13 (HyQ 28 since, for the timing logs' instruction target; tests/timing/README.md "Session 13: the step budget 28 meets the instruction target again"): ANYmal ±6 cm 2/30 vs 3/30, cobbles trot 21/30 vs 21/30 unbounded
  kp_orientation: [1000, 1000, 1000]   # §5 [1/s^2]
  kd_orientation: [100, 100, 100]      # §5 [1/s]
  posture_swing:  {kp: [75, 75, 75], kd: [2, 3, 1.25]}     # ANYmal: HyQ's /4 (legs ~4x lighter; N m/rad with inertia scaling); 300 clips swing joints
  # ANYmal: stance kd 40 (§5's 20): more damping of the base over the stance feet; 10 deg
  # up went 0/1 -> 1/1 (short of 3 m with 20: the base slid back in two-leg support),
  # rough +-3 cm 8 -> 9/10 (tests/suite/README.md "ANYmal stance damping"; 30 and 60 measured too).
  posture_stance: {kp: [500, 500, 500], kd: [40, 40, 40]}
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
  # of eq. 3 bounded by +-fraction x tau_max (URDF effort) inside the QP (0 = off); 0.95
  # leaves the drives 5 % so solver tolerance does not count as clipping (tests/suite/README.md "Torque rows in the QP").
  torque_limit_fraction: 0.95
  load_ramp_time: 0.1       # ANYmal: 0.1 s (was 0.05): softer touch-down loading, no HFE clipping at impact [s]
gait:
  trot:  {swing_frequency: 2.0, duty_factor: 0.5,  liftoff_phase: [0.0, 0.5, 0.5, 0.0],   step_height: 0.06}  # ANYmal: 6 cm, slower touch-down (pi f h)
  # ANYmal: crawl 2.5 Hz swings and duty 0.8 (was 2.0 / 0.75): with duty 0.75 there is no
  # four-feet phase to sway in, the CoM sits on the diagonal edge and falls (~3 s).
  crawl: {swing_frequency: 2.5, duty_factor: 0.8,  liftoff_phase: [0.25, 0.75, 0.0, 0.5], step_height: 0.06}
  clik_gain: 10             # Table 2 P [1/s]
  # ANYmal: 0.1 m/s (issue 8 session 15, tests/suite/README.md "ANYmal's slope lean and bounded height rise"): at least
  # v_d tan(20 deg); the +-6 cm falls and the 20 deg climb's stall came from the jumps.
  height_rise_rate_max: 0.1        # bound on eq. 32's correction clik_gain (h_d - h) raising the base [m/s], 0 = unbounded (the paper)
  # ANYmal: 40 N (session 23, tests/suite/README.md "ANYmal's touch-down threshold"; 30 N before, a third
  # of HyQ's load per leg): on rough ground eq. 18 reads up to 29-70 N on a swinging foot in
  # the air (the leg accelerations it neglects, footnote 12), and at 30 N some of those were
  # touch-downs. +-6 cm 551 -> 569 of 600 seeds (falls 31 -> 14), cobbles trot 98 -> 100/100,
  # 20 deg down with sensor noise 9 -> 10/10; the 8 cm riser at 96 positions, trot, 96 -> 91
  # (a foot pressed on the riser's face at 25-37 N no longer reads as a touch-down).
  contact_threshold: 40
  # ANYmal: 3 ms (issue 8 session 9, tests/suite/README.md "Touch-down hold"): +-6 cm 46 -> 68 of 260 seeds,
  # cobbles trot 169 -> 174 of 200; HyQ measured without effect (120 / 117 of 200).
  touchdown_hold_time: 0.003   # haptic touch-down once eq. 18 has read contact this long [s], 0 = first tick (§3.3)
  # ANYmal: 0 (tests/suite/README.md "Eq. 18 with its inertial term"): at 2 cobbles trot 360 -> 318 of 400.
  # Session 23 (tests/suite/README.md "ANYmal's touch-down threshold"): at 2 +-6 cm 551 -> 574 of 600, but
  # 20 deg down with sensor noise 9 -> 0/10 (the fall of "Eq. 18 with its inertial term").
  contact_accel_window: 0    # eq. 18 with its inertial term, measured qdd differenced over this many ticks (1-8), 0 = neglected (footnote 12) [ticks]
  # ANYmal: rough-terrain trot timing on (issue 8, §7; tests/suite/README.md "ANYmal's rough-terrain trot timing"): from 3 to
  # 5 mm of measured roughness (flat 1.2-1.8 mm, 10 deg slopes 7-25 mm, +-3 cm 14 mm) the
  # trot goes from the paper's 2 Hz / duty 0.5 to 2.5 Hz swings with duty 0.65 (a four-feet
  # phase at each diagonal switch) and stance tracking x, y 2 -> 5 1/s.
  rough_trot_frequency: 2.5    # trot f_sw on rough ground, 0 = off (issue 8, §7) [Hz]
  rough_trot_duty: 0.65        # trot duty factor at roughness_high, 0 = keep trot.duty_factor [-]
  rough_stance_tracking_xy: 5.0  # stance tracking x, y at roughness_high, 0 = keep [1/s]
  roughness_low: 0.003         # roughness where the rough timing starts [m]
  roughness_high: 0.005        # roughness at the full rough timing [m]
  # ANYmal: 0.10 (issue 8 session 10, tests/suite/README.md "ANYmal's rough trot apex"): the 6 cm apex stubs
  # 8 cm boxes; seeds 101-300 (suite criterion) cobbles 154 -> 179, +-6 cm 38 -> 87 of 200.
  rough_step_height: 0.10    # trot swing apex on rough ground (same roughness band), 0 = off [m]
  # ANYmal: crawl apex 8 cm on rough ground (6 cm flat; cobbles are boxes up to 8 cm): with
  # 6 cm the crawl stubbed box sides and walked 0.19 m per step instead of 0.3 ("short" x9 on
  # cobbles; tests/suite/README.md "ANYmal's rough-ground crawl apex", helper A session 5).
  rough_crawl_step_height: 0.08  # crawl swing apex on rough ground (same roughness band), 0 = off [m]
  rough_swing_rise: 0.0        # trot swing rises first for this fraction of T_sw on rough ground (same band), 0 = off [-]
  crawl_speed_gain: 0.0        # crawl speed loop: integral gain on v_cmd - v_kin added to v_d, 0 = off [1/s]
  crawl_speed_boost_max: 0.2   # ... bounded at this fraction of |v_cmd| [-]
  trot_speed_gain: 0.0         # trot speed loop: the same on the trot's v_d, gain and bound times the rough share, 0 = off [1/s] (ANYmal: foothold_mean_velocity_gain instead)
  trot_speed_boost_max: 0.2    # ... bounded at this fraction of |v_cmd| [-]
  swing_lead: 0.15             # ANYmal: every swing at its foothold x by 0.85 T_sw (tests/suite/README.md "ANYmal's swing lead": +-6 cm 394 -> 442 of 480 seeds with foothold_mean_velocity_time 3 s; the lead alone at 1 s: 202 -> 202 of 240), not on slopes [-]
  # Riser memory (issue 8 session 6, tests/suite/README.md "Step-up adaptation"): 8 cm up trot 0/1 (fall) -> 1/1,
  # crawl 0/1 (short) -> 1/1, six step positions trot 0/6 -> 5/6, crawl 2/6 -> 6/6; cobbles crawl
  # 10 -> 9/10.
  step_up_threshold: 0.04      # riser memory: a stance foot sinking / a front foot climbing more than this adapts the next swings, 0 = off (issue 8) [m]
  step_up_clearance: 0.04     # adapted apex: at least the read height + this above lift-off [m]
  step_up_rise: 0.15           # adapted swing rises first for this fraction of T_sw [-]
  step_up_replan_reach: 0.0   # riser re-plan: an adapted swing stopped half-way up goes over, foothold this much further, 0 = off [m]
  step_up_replan_retry: false  # ... a re-planned hind swing stopped half-way up again, the other hind adapted too: the next adapted swing re-plans as well (tests/suite/README.md "The riser re-plan's retry") [-]
  step_up_swings: 6           # the same-side hind leg's swings adapted after a front foot climbed [-]
  step_up_across: true       # true: a front foot's slide off an edge also adapts the other front leg's next swing [-]
  roughness_filter: 0.1        # low-pass weight of each touch-down's height error [-]
  max_reach_depth: 0.12     # reaching below lift-off height (§3.3) [m]
  swing_reflex_force: 0     # swing collision reflex: force against the travel direction [N], 0 = off (issue 8)
  swing_reflex_start: 0.1   # reflex armed from this fraction of T_sw (lift-off transient) [-]
  swing_reflex_phase: 1.0   # ... until this fraction of T_sw [-]
  swing_reflex_ratio: 0.7   # ... and the force against the travel exceeds this x its normal part [-]
  swing_reflex_backoff: 0.02  # re-planned lift-off this far back along the travel direction [m]
  swing_reflex_height: 0.1  # apex raise per reflex [m]
  swing_reflex_max: 2       # reflexes per swing [-]
  swing_reflex_duration: 0.6  # re-planned swing lasts this fraction of the swing's T_sw [-]
  swing_reflex_rise: 0.3    # re-planned swing rises this fraction of its time before advancing [-]
  max_step_length: 0.3      # ANYmal: 0.3 m (was 0.22) so the crawl step v_d 0.9 T_st is not clipped [m]
  foothold_velocity_gain: 0.1   # ANYmal: 0.1 (0.3 before issue 8 session 16, tests/suite/README.md "ANYmal's foothold gains"): +-6 cm 210 -> 272 of 320 seeds [s]
  foothold_mean_velocity_gain: 0.3  # trot: k_mean (low-passed v_kin - v_des) on the virtual foothold [s], 0 = off (issue 8); ANYmal 0.3: the flat trot's speed with k 0.1, and the trot after a crawl (0: it walks back for 4 s)
  foothold_mean_velocity_time: 3.0  # ... its low-pass time constant [s]; ANYmal 3 s since session 17 (1 s before): with the swing lead, 1 s costs +-6 cm passes (202 vs 219 of 240)
  crawl_velocity_gain: 0.0      # ANYmal: 0 (HyQ 0.05; 0.1 before issue 8 session 5): v_kin in the crawl is sway, not progress; on cobbles 0.1 placed the feet short [s]
  crawl_neutral_fraction: 0.5  # crawl touch-down v_d * 0.5 T_st ahead of x_f^0 (kinematic neutral point) [-]
  stance_centering_gain: 0.2   # ANYmal: 0.2 (was 0.5): less pull-back of stance feet that land behind x_f^0 [1/s]
  stance_tracking_gain: [2, 2, 4]  # ANYmal: xy 2 (HyQ 8): 8 costs ANYmal 3% of its fastest trot
  min_opposite_load: 0.0      # §6: weight fraction kept on the leg opposite a crawl swing [-]
  crawl_sway: 0.2             # ANYmal: 0.2 (was 0): CoM into the support triangle (0.15 slow, 0.4 falls) [-]
  sway_gain: 5.0              # pull of that sway [1/s]
  crawl_lateral_sway: 0.0      # crawl without a four-feet phase: peak lateral sway of the base, 0 = off (gait/crawl_sway.hpp) [m]
  crawl_lateral_sway_lead: 0.0 # ... its phase lead [cycles]
limits:
  vx_max: 0.6
  vy_max: 0.3
  wz_max: 0.6
  lin_acc_max: 0.25         # ANYmal: 0.25 m/s^2 (was 0.5): gentler speed change at a gait switch
  yaw_acc_max: 1.0
  roll_max: 0.2
  pitch_max: 0.2
  yaw_offset_max: 0.3
  angle_rate_max: 0.3
  height_min: 0.36
  height_max: 0.52
  height_rate_max: 0.1
safety:
  stand_up_time: 1.5
  stand_down_time: 1.5
  stand_kp: [80, 80, 80]    # ANYmal: 40 N m drives
  stand_kd: [4, 4, 4]
  damping_kd: 2
  tilt_limit: 0.6
  command_timeout: 0.5
  sensor_timeout: 0.005
  max_qp_failures: 2
  max_qp_partial_ticks: 20   # ticks in a row without an optimal QP (budget-limited or failed) -> damping
  joint_limit_margin: 0.05
  torque_limit_time: 0.5     # ANYmal: 0.5 s as HyQ (was 0.1): touch-downs on rough terrain clip the 40 N m drives for 0.1-0.2 s while the robot stays up (issue 8 suite) [s]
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
  trot_sway_gain: 5.0     # ANYmal: 5 (issue 8, helper C): trot four-feet phase pulls the base to the next support diagonal line; cobbles 10 -> 14/20 (tests/suite/README.md "ANYmal trot: the next support line in the four-feet phase")
  trot_sway_max: 0.1      # ... that offset bounded to [m]
  trot_sway_deadband: 0.05 # ANYmal: 5 cm dead band (a nominal trot is 1-4 cm off by the planner; 3-4 cm slowed the trot to "short")
  trot_sway_kin_weight: 0.5 # ANYmal: 0.5: the CoM predicted halfway between v_d and the legs' v_kin (+-6 cm 1 -> 4/20 against 0)
  trot_hold_offset: 0.0   # trot lift-off waits while the offset exceeds this [m], 0 = off
  trot_hold_max: 0.1      # ... at most this long per lift-off [s]
  foothold_workspace_radius: 0.2  # planned foothold within this of x_f^0 in H (leg workspace) [m]
  joint_reference_margin: 0.1     # postural reference kept this far inside the joint limits [rad]
  knee_straight_margin: 0.35    # knee kept this far from the straight leg where the URDF's knee range passes through it, as our ANYmal's stop is (tests/suite/README.md "The straight-knee guard"; a stop short of straight stays) [rad]
  # Trailing-leg governor (issue 8 session 14, tests/suite/README.md "The trailing-leg governor"): +-6 cm
  # 113 -> 138 of 260 seeds (falls 121 -> 66, runs short of 3 m 26 -> 56), cobbles trot
  # 88 -> 90/100 (falls 6 -> 0).
  trail_slow_start: 0.08      # trot: a stance foot this far behind its planned place along v_d slows the WPG's v_d ... [m]
  trail_slow_stop: 0.20       # ... to zero this far (<= start = off) [m]
slope:
  # Slope posture (issue 8 round 6; §7 "the posture may need to be tuned per terrain"): acts
  # on the estimated terrain pitch past spread_start only; 0 = off (tests/suite/README.md "Slope posture").
  stance_spread: 0.0        # uphill: front footholds forward, hind backward by this x (|pitch| - spread_start) [m/rad], 0 = off
  spread_start: 0.2         # [rad]
  pitch_relief: 0.0         # trunk pitch reference closer to level by this x (|pitch| - spread_start) [rad/rad], 0 = off
  timing_pitch_low: 0.0     # rough-terrain gait share from 0 at this |terrain pitch| [rad] ...
  timing_pitch_high: 0.0    # ... to 1 at this one (high <= low = off) [rad]
  duty_pitch_low: 0.0       # rough_trot_duty's four-feet phase faded out from this |terrain pitch| [rad] ...
  duty_pitch_high: 0.0      # ... to none at this one (high <= low = off) [rad]
  lead_pitch_low: 0.12      # ANYmal: the swing lead faded out from 0.12 rad (+-6 cm: |terrain pitch| < 0.112 in 99.9 % of ticks) ...
  lead_pitch_high: 0.17     # ... to none at 0.17 rad (just under 10 deg); 20 deg noise probes with the committed keys up 10/10, down 9/10 (lead 0.2 on slopes, T 1 s: up 6/10, down 3/10) [rad]
  lean: 0.2                 # all four footholds downhill along x by this x (|pitch| - lean_start) [m/rad], 0 = off (paper footnote 9)
  lean_start: 0.1           # [rad]
