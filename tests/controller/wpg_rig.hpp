// tests/controller — the common start of the WPG-only tests (no simulator): a walking
// pattern generator configured for a robot at q_nominal, level, its four feet measured on
// the ground where the kinematics put them.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "app/params_yaml.hpp"
#include "estimation/estimation.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "registry.hpp"

namespace wbc::test {

/// robots/<robot>/params.yaml as committed (a test failure if it does not load). Needs
/// WBC_SOURCE_DIR and wbc_app_params.
inline ControllerParams robotParams(const char* robot) {
  ControllerParams p;
  EXPECT_TRUE(
      app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/" + robot + "/params.yaml", p).ok)
      << robot;
  return p;
}
inline ControllerParams hyqParams() { return robotParams("hyq"); }

struct NominalWpg {
  WalkingPatternGenerator wpg;
  ModelKinematics kin;  ///< at q_nominal
  BaseState base;       ///< level, four feet in stance (H_p_foot: the nominal feet in H [m])
};

/// Fills `r` for `model` with params `p`.
inline void makeNominalWpg(const RobotModel& model, const ControllerParams& p, NominalWpg& r) {
  r.wpg.configure(model, p);
  r.wpg.reset(p.q_nominal);
  ModelInput in;
  in.q = p.q_nominal;
  model.kinematics(in, r.kin);
  updateBaseState(Quat::Identity(), Vec3::Zero(), r.kin, {true, true, true, true}, r.base);
}

/// Fills `r` for `robot` with params `p` (false, and a test failure, if the robot is unknown).
inline bool makeNominalWpg(const char* robot, const ControllerParams& p, NominalWpg& r) {
  const RobotModel* model = findRobotModel(robot);
  EXPECT_NE(model, nullptr) << robot;
  if (model == nullptr) return false;
  makeNominalWpg(*model, p, r);
  return true;
}

/// `robot` at q_nominal walking gait `g` at `vx` [m/s] in H, feet fixed (the WPG alone): the
/// measured velocity is the command, and a foot is in contact in stance or once past T_sw
/// (kReaching), so each swing runs its whole profile and ends at its foothold.
struct WalkingWpg {
  NominalWpg r;
  WpgInput wi;
  WpgOutput out;
  ControllerParams p;
  WalkingWpg(const char* robot, const ControllerParams& params, Gait g, Scalar vx) : p(params) {
    makeNominalWpg(robot, p, r);
    start(g, vx);
  }
  /// The same for a model not in the registry (a test's variant of one).
  WalkingWpg(const RobotModel& model, const ControllerParams& params, Gait g, Scalar vx)
      : p(params) {
    makeNominalWpg(model, p, r);
    start(g, vx);
  }
  void start(Gait g, Scalar vx) {
    wi.dt = 0.001;
    wi.gait = g;
    wi.H_v_des = Vec2(vx, 0);
    wi.H_v_kin = wi.H_v_des;
    wi.height_des = p.nominal_height;
  }
  void tick() {
    for (int i = 0; i < kNFeet; ++i)
      wi.contact[i] = out.state[i] == LegState::kStance || out.state[i] == LegState::kReaching;
    r.wpg.update(wi, r.base, r.kin, p.q_nominal, out);
  }
};

}  // namespace wbc::test
