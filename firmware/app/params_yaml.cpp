#include "app/params_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace wbc::app {

namespace {

/// Thrown inside this file only (start-up code); converted to a result at the API.
struct ParamError {
  std::string key, what;
};

class Reader {
 public:
  explicit Reader(const YAML::Node& root) : root_(root) {}

  YAML::Node node(const std::string& key) const {
    // Walk with reset(): Node::operator= would assign into the tree (yaml-cpp semantics),
    // and a non-const operator[] would insert the missing key.
    YAML::Node n;
    n.reset(root_);
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '.')) {
      const YAML::Node& cn = n;
      if (!cn.IsMap()) throw ParamError{key, "missing key"};
      const YAML::Node next = cn[part];
      if (!next) throw ParamError{key, "missing key"};
      n.reset(next);
    }
    return n;
  }

  Scalar number(const std::string& key, Scalar lo, Scalar hi) const {
    const YAML::Node n = node(key);
    if (!n.IsScalar()) throw ParamError{key, "expected a number"};
    double v = 0;
    const std::string& s = n.Scalar();
    if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == "nan" || s == "NaN")
      throw ParamError{key, "is NaN"};
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      throw ParamError{key, "expected a number, got '" + s + "'"};
    }
    if (!std::isfinite(v)) throw ParamError{key, "is not finite"};
    if (v < lo || v > hi) {
      std::ostringstream m;
      m << "value " << v << " outside [" << lo << ", " << hi << "]";
      throw ParamError{key, m.str()};
    }
    return Scalar(v);
  }

  template <int N>
  Eigen::Matrix<Scalar, N, 1> vec(const std::string& key, Scalar lo, Scalar hi) const {
    const YAML::Node n = node(key);
    if (!n.IsSequence() || static_cast<int>(n.size()) != N) {
      throw ParamError{key, "expected a list of " + std::to_string(N) + " numbers"};
    }
    Eigen::Matrix<Scalar, N, 1> v;
    for (int i = 0; i < N; ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      const YAML::Node e = n[static_cast<std::size_t>(i)];
      if (!e.IsScalar()) throw ParamError{k, "expected a number"};
      double x = 0;
      try {
        x = e.as<double>();
      } catch (const YAML::Exception&) {
        throw ParamError{k, "expected a number, got '" + e.Scalar() + "'"};
      }
      if (!std::isfinite(x)) throw ParamError{k, "is not finite"};
      if (x < lo || x > hi) {
        std::ostringstream m;
        m << "value " << x << " outside [" << lo << ", " << hi << "]";
        throw ParamError{k, m.str()};
      }
      v[i] = Scalar(x);
    }
    return v;
  }

  bool boolean(const std::string& key) const {
    const YAML::Node n = node(key);
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      throw ParamError{key, "expected true or false"};
    }
  }

  std::string text(const std::string& key) const {
    const YAML::Node n = node(key);
    if (!n.IsScalar()) throw ParamError{key, "expected a string"};
    return n.Scalar();
  }

 private:
  YAML::Node root_;
};

constexpr Scalar kBig = 1e12;

GaitParams readGait(const Reader& r, const std::string& k) {
  GaitParams g;
  g.swing_frequency = r.number(k + ".swing_frequency", 0.1, 20);
  g.duty_factor = r.number(k + ".duty_factor", 0.05, 0.95);
  const Vec4 ph = r.vec<4>(k + ".liftoff_phase", 0, 0.999999);
  for (int i = 0; i < 4; ++i) g.liftoff_phase[i] = ph[i];
  g.step_height = r.number(k + ".step_height", 0, 0.5);
  return g;
}

ControllerParams read(const Reader& r) {
  ControllerParams p;
  p.q_nominal = r.vec<kNj>("posture.q_nominal", -7, 7);
  p.nominal_height = r.number("posture.nominal_height", 0.05, 3);

  const std::string stack = r.text("wbc.stack");
  if (stack != "S1" && stack != "S3")
    throw ParamError{"wbc.stack", "expected S1 or S3, got '" + stack + "'"};
  p.use_s3 = stack == "S3";
  p.s3_exact_contact = r.boolean("wbc.s3_exact_contact");
  p.w_contact = r.number("wbc.w_contact", 0, kBig);
  p.w_orientation = r.number("wbc.w_orientation", 0, kBig);
  p.w_posture = r.number("wbc.w_posture", 0, kBig);
  p.regularization = r.number("wbc.regularization", 1e-12, 1);
  p.qp_step_budget = static_cast<int>(r.number("wbc.qp_step_budget", 0, 10000));
  if (p.qp_step_budget != 0 && p.qp_step_budget < 8)
    throw ParamError{"wbc.qp_step_budget",
                     "must be 0 (unbounded) or at least 8 GI steps "
                     "(the 6 rows of eq. 4 take one step each)"};
  p.kp_orientation = r.vec<3>("wbc.kp_orientation", 0, kBig);
  p.kd_orientation = r.vec<3>("wbc.kd_orientation", 0, kBig);
  p.swing_gains.kp = r.vec<3>("wbc.posture_swing.kp", 0, kBig);
  p.swing_gains.kd = r.vec<3>("wbc.posture_swing.kd", 0, kBig);
  p.stance_gains.kp = r.vec<3>("wbc.posture_stance.kp", 0, kBig);
  p.stance_gains.kd = r.vec<3>("wbc.posture_stance.kd", 0, kBig);
  p.posture_inertia_scaling = r.boolean("wbc.posture_inertia_scaling");
  p.friction_mu = r.number("wbc.friction_mu", 0.01, 5);
  p.f_max_xy = r.number("wbc.f_max_xy", 0, kBig);
  p.f_min_z = r.number("wbc.f_min_z", 0, kBig);
  p.f_max_z = r.number("wbc.f_max_z", 0, kBig);
  if (p.f_min_z > p.f_max_z) throw ParamError{"wbc.f_min_z", "larger than wbc.f_max_z"};
  p.qdd_max = r.number("wbc.qdd_max", 1e-3, kBig);
  p.base_acc_max = r.number("wbc.base_acc_max", 1e-3, kBig);
  p.qdd_limit_margin = r.number("wbc.qdd_limit_margin", 0, 0.5);
  p.qdd_limit_horizon = r.number("wbc.qdd_limit_horizon", 0, 1);
  if (p.qdd_limit_horizon > 0 && p.qdd_limit_horizon < 1e-3)
    throw ParamError{"wbc.qdd_limit_horizon", "must be 0 (off) or at least 0.001 s"};
  p.torque_limit_fraction = r.number("wbc.torque_limit_fraction", 0, 1);
  if (p.torque_limit_fraction > 0 && p.torque_limit_fraction < 0.1)
    throw ParamError{"wbc.torque_limit_fraction", "must be 0 (off) or at least 0.1"};
  p.load_ramp_time = r.number("wbc.load_ramp_time", 0, 1);

  p.trot = readGait(r, "gait.trot");
  p.crawl = readGait(r, "gait.crawl");
  p.clik_gain = r.number("gait.clik_gain", 0, 1000);
  p.height_rise_rate_max = r.number("gait.height_rise_rate_max", 0, 10);
  p.contact_threshold = r.number("gait.contact_threshold", 0, kBig);
  p.touchdown_hold_time = r.number("gait.touchdown_hold_time", 0, 0.05);
  {
    // 8 = MeasuredAcceleration::kMaxWindow (controller.cpp asserts it).
    const double w = r.number("gait.contact_accel_window", 0, 8);
    if (w != std::floor(w))
      throw ParamError{"gait.contact_accel_window", "must be a whole number of ticks"};
    p.contact_accel_window = static_cast<int>(w);
  }
  p.rough_trot_frequency = r.number("gait.rough_trot_frequency", 0, 20);
  if (p.rough_trot_frequency > 0 && p.rough_trot_frequency < 0.1)
    throw ParamError{"gait.rough_trot_frequency", "must be 0 (off) or at least 0.1 Hz"};
  p.rough_step_height = r.number("gait.rough_step_height", 0, 0.5);
  p.rough_crawl_step_height = r.number("gait.rough_crawl_step_height", 0, 0.5);
  p.rough_swing_rise = r.number("gait.rough_swing_rise", 0, 0.9);
  p.crawl_speed_gain = r.number("gait.crawl_speed_gain", 0, 10);
  p.crawl_speed_boost_max = r.number("gait.crawl_speed_boost_max", 0, 1);
  p.trot_speed_gain = r.number("gait.trot_speed_gain", 0, 10);
  p.trot_speed_boost_max = r.number("gait.trot_speed_boost_max", 0, 1);
  p.swing_lead = r.number("gait.swing_lead", 0, 0.5);
  // At most 0.7: above it the WPG treats a gait as three-legged (crawl neutral point and
  // sway), which a trot is not.
  p.rough_trot_duty = r.number("gait.rough_trot_duty", 0, 0.7);
  if (p.rough_trot_duty > 0 && p.rough_trot_duty < 0.05)
    throw ParamError{"gait.rough_trot_duty", "must be 0 (keep) or at least 0.05"};
  p.rough_stance_tracking_xy = r.number("gait.rough_stance_tracking_xy", 0, 100);
  p.roughness_low = r.number("gait.roughness_low", 0, 1);
  p.roughness_high = r.number("gait.roughness_high", 0, 1);
  if (!(p.roughness_high > p.roughness_low))
    throw ParamError{"gait.roughness_high", "must be larger than gait.roughness_low"};
  p.roughness_filter = r.number("gait.roughness_filter", 0, 1);
  p.max_reach_depth = r.number("gait.max_reach_depth", 0, 1);
  p.swing_reflex_force = r.number("gait.swing_reflex_force", 0, kBig);
  p.swing_reflex_start = r.number("gait.swing_reflex_start", 0, 1);
  p.swing_reflex_phase = r.number("gait.swing_reflex_phase", 0, 2);
  p.swing_reflex_ratio = r.number("gait.swing_reflex_ratio", 0, 100);
  p.swing_reflex_backoff = r.number("gait.swing_reflex_backoff", 0, 0.2);
  p.swing_reflex_height = r.number("gait.swing_reflex_height", 0, 0.3);
  p.swing_reflex_max = static_cast<int>(r.number("gait.swing_reflex_max", 0, 5));
  p.swing_reflex_duration = r.number("gait.swing_reflex_duration", 0.1, 2);
  p.swing_reflex_rise = r.number("gait.swing_reflex_rise", 0, 0.9);
  p.max_step_length = r.number("gait.max_step_length", 0, 2);
  p.foothold_velocity_gain = r.number("gait.foothold_velocity_gain", 0, 2);
  p.foothold_mean_velocity_gain = r.number("gait.foothold_mean_velocity_gain", 0, 2);
  p.foothold_mean_velocity_time = r.number("gait.foothold_mean_velocity_time", 0.01, 10);
  p.crawl_velocity_gain = r.number("gait.crawl_velocity_gain", 0, 2);
  p.crawl_neutral_fraction = r.number("gait.crawl_neutral_fraction", 0, 1);
  p.stance_centering_gain = r.number("gait.stance_centering_gain", 0, 100);
  p.stance_tracking_gain = r.vec<3>("gait.stance_tracking_gain", 0, 100);
  p.min_opposite_load = r.number("gait.min_opposite_load", 0, 0.5);
  p.crawl_sway = r.number("gait.crawl_sway", 0, 1);
  p.sway_gain = r.number("gait.sway_gain", 0, 100);
  p.crawl_lateral_sway = r.number("gait.crawl_lateral_sway", 0, 0.1);
  p.crawl_lateral_sway_lead = r.number("gait.crawl_lateral_sway_lead", -0.25, 0.25);

  p.vx_max = r.number("limits.vx_max", 0, 10);
  p.vy_max = r.number("limits.vy_max", 0, 10);
  p.wz_max = r.number("limits.wz_max", 0, 10);
  p.lin_acc_max = r.number("limits.lin_acc_max", 1e-3, 100);
  p.yaw_acc_max = r.number("limits.yaw_acc_max", 1e-3, 100);
  p.roll_max = r.number("limits.roll_max", 0, 1);
  p.pitch_max = r.number("limits.pitch_max", 0, 1);
  p.yaw_offset_max = r.number("limits.yaw_offset_max", 0, 3.2);
  p.angle_rate_max = r.number("limits.angle_rate_max", 1e-3, 10);
  p.height_min = r.number("limits.height_min", 0.01, 3);
  p.height_max = r.number("limits.height_max", 0.01, 3);
  if (p.height_min > p.height_max)
    throw ParamError{"limits.height_min", "larger than limits.height_max"};
  p.height_rate_max = r.number("limits.height_rate_max", 1e-3, 10);

  p.stand_up_time = r.number("safety.stand_up_time", 0.01, 60);
  p.stand_down_time = r.number("safety.stand_down_time", 0.01, 60);
  p.stand_kp = r.vec<3>("safety.stand_kp", 0, kBig);
  p.stand_kd = r.vec<3>("safety.stand_kd", 0, kBig);
  p.damping_kd = r.number("safety.damping_kd", 0, kBig);
  p.tilt_limit = r.number("safety.tilt_limit", 0.01, 3.14);
  p.command_timeout = r.number("safety.command_timeout", 1e-3, 60);
  p.sensor_timeout = r.number("safety.sensor_timeout", 1e-4, 1);
  p.max_qp_failures = static_cast<int>(r.number("safety.max_qp_failures", 1, 1000));
  p.max_qp_partial_ticks = static_cast<int>(r.number("safety.max_qp_partial_ticks", 1, 100000));
  p.joint_limit_margin = r.number("safety.joint_limit_margin", 0, 1);
  p.torque_limit_time = r.number("safety.torque_limit_time", 0, 10);

  // Rough terrain (issue 8).
  p.terrain.enabled = r.boolean("terrain.estimator");
  p.terrain.filter_time = r.number("terrain.filter_time", 0, 10);
  p.terrain.outlier_threshold = r.number("terrain.outlier_threshold", 1e-3, 1);
  p.terrain.max_inclination = r.number("terrain.max_inclination", 0, 1.2);
  p.terrain.min_spread = r.number("terrain.min_spread", 1e-3, 2);
  p.terrain.trunk_alignment = r.number("terrain.trunk_alignment", 0, 1);
  p.trot_min_stance_load = r.number("stability.trot_min_stance_load", 0, 0.5);
  p.push_gain_scale = r.number("stability.push_gain_scale", 0, 5);
  p.push_velocity_threshold = r.number("stability.push_velocity_threshold", 0, 10);
  p.trot_sway_gain = r.number("stability.trot_sway_gain", 0, 100);
  p.trot_sway_max = r.number("stability.trot_sway_max", 0, 0.5);
  p.trot_sway_deadband = r.number("stability.trot_sway_deadband", 0, 0.5);
  p.trot_sway_kin_weight = r.number("stability.trot_sway_kin_weight", 0, 1);
  p.trot_hold_offset = r.number("stability.trot_hold_offset", 0, 0.5);
  p.trot_hold_max = r.number("stability.trot_hold_max", 0, 1);
  p.foothold_workspace_radius = r.number("stability.foothold_workspace_radius", 0.01, 2);
  p.joint_reference_margin = r.number("stability.joint_reference_margin", 0, 0.5);
  p.knee_straight_margin = r.number("stability.knee_straight_margin", 0, 1);
  p.trail_slow_start = r.number("stability.trail_slow_start", 0, 1);
  p.trail_slow_stop = r.number("stability.trail_slow_stop", 0, 1);
  // slope posture (issue 8 round 6, helper B)
  p.slope_stance_spread = r.number("slope.stance_spread", 0, 1);
  p.slope_spread_start = r.number("slope.spread_start", 0, 1);
  p.slope_pitch_relief = r.number("slope.pitch_relief", 0, 1);
  p.slope_timing_pitch_low = r.number("slope.timing_pitch_low", 0, 1);
  p.slope_timing_pitch_high = r.number("slope.timing_pitch_high", 0, 1);
  p.slope_duty_pitch_low = r.number("slope.duty_pitch_low", 0, 1);
  p.slope_duty_pitch_high = r.number("slope.duty_pitch_high", 0, 1);
  p.slope_lead_pitch_low = r.number("slope.lead_pitch_low", 0, 1);
  p.slope_lead_pitch_high = r.number("slope.lead_pitch_high", 0, 1);
  p.slope_lean = r.number("slope.lean", 0, 0.5);
  p.slope_lean_start = r.number("slope.lean_start", 0, 1);
  // step-up adaptation (issue 8 session 6, helper B)
  p.step_up_threshold = r.number("gait.step_up_threshold", 0, 0.5);
  p.step_up_clearance = r.number("gait.step_up_clearance", 0, 0.5);
  p.step_up_rise = r.number("gait.step_up_rise", 0, 0.9);
  p.step_up_replan_reach = r.number("gait.step_up_replan_reach", 0, 0.3);
  p.step_up_replan_retry = r.boolean("gait.step_up_replan_retry");
  p.step_up_swings = static_cast<int>(r.number("gait.step_up_swings", 0, 100));
  p.step_up_across = r.boolean("gait.step_up_across");
  return p;
}

}  // namespace

ParamsLoadResult loadParamsFromString(const std::string& yaml, const std::string& name,
                                      ControllerParams& out) {
  ParamsLoadResult res;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    res.error = name + ": malformed YAML: " + e.what();
    return res;
  }
  if (!root.IsMap()) {
    res.error = name + ": expected a YAML mapping at the top level";
    return res;
  }
  try {
    const ControllerParams p = read(Reader(root));
    out = p;
    res.ok = true;
  } catch (const ParamError& e) {
    res.error = name + ": " + e.key + ": " + e.what;
  }
  return res;
}

ParamsLoadResult loadParams(const std::string& path, ControllerParams& out) {
  std::ifstream f(path);
  if (!f) {
    ParamsLoadResult r;
    r.error = path + ": cannot open file";
    return r;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return loadParamsFromString(ss.str(), path, out);
}

}  // namespace wbc::app
