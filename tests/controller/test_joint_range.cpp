// Straight-knee guard (issue 8 session 26, params.hpp knee_straight_margin,
// gait/joint_range.hpp): where a URDF's knee range includes the straight leg, the references
// and the QP's eq. 12 box keep the knee knee_straight_margin on its nominal side of it. The
// straight angle is checked against a Jacobian of the generated forward kinematics by
// central differences (foot positions only), not against the generated Jacobian the search
// uses. The generated models and robots/*/params.yaml as committed.
#include <gtest/gtest.h>

#include <cmath>

#include "estimation/estimation.hpp"
#include "gait/joint_range.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "registry.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

constexpr double kPi = 3.14159265358979;

// The float build's kinematics resolve about 1e-7 m: its differences need a longer step and
// its singular det a looser bound.
constexpr bool kFloat = sizeof(Scalar) == 4;
constexpr double kFdStep = kFloat ? 1e-3 : 1e-6;    // [rad]
constexpr double kSingular = kFloat ? 2e-3 : 1e-4;  // |det| at straight / |det| nominal

/// det of d(B_p_foot)/d(q_leg) by central differences of the foot position [m^3/rad^3].
double fdLegDet(const RobotModel& m, const VecJ& q, int leg) {
  const Scalar h = Scalar(kFdStep);
  Mat3 J;
  for (int c = 0; c < 3; ++c) {
    ModelInput a, b;
    a.q = q;
    b.q = q;
    a.q[3 * leg + c] += h;
    b.q[3 * leg + c] -= h;
    ModelKinematics ka, kb;
    m.kinematics(a, ka);
    m.kinematics(b, kb);
    J.col(c) =
        (ka.B_p_foot[static_cast<std::size_t>(leg)] - kb.B_p_foot[static_cast<std::size_t>(leg)]) /
        (2 * h);
  }
  return J.determinant();
}

/// The straight knee of every leg of `robot`, searched over a full turn around q_nominal's
/// knee (not the URDF range), towards the side `sign` x (q_nominal knee) points away from.
void straightKnees(const char* robot, const char* params_dir, std::array<double, kNFeet>& straight,
                   std::array<bool, kNFeet>& found) {
  const RobotModel* m = findRobotModel(robot);
  ASSERT_NE(m, nullptr) << robot;
  const ControllerParams p = test::robotParams(params_dir);
  for (int i = 0; i < kNFeet; ++i) {
    const auto li = static_cast<std::size_t>(i);
    // The straight leg lies on the side of the nominal knee that points back to zero.
    const int dir = p.q_nominal[3 * i + 2] < 0 ? 1 : -1;
    Scalar s = 0;
    found[li] = findStraightKnee(*m, p.q_nominal, i, dir, -kPi, kPi, s);
    straight[li] = s;
  }
}

/// The search's angle is where the finite-difference Jacobian is singular: its det changes
/// sign across it and is under 1e-4 of its nominal value there (float: 2e-3).
void expectStraightIsSingular(const char* robot, const char* params_dir) {
  const RobotModel* m = findRobotModel(robot);
  ASSERT_NE(m, nullptr) << robot;
  const ControllerParams p = test::robotParams(params_dir);
  std::array<double, kNFeet> straight{};
  std::array<bool, kNFeet> found{};
  straightKnees(robot, params_dir, straight, found);
  for (int i = 0; i < kNFeet; ++i) {
    const auto li = static_cast<std::size_t>(i);
    ASSERT_TRUE(found[li]) << robot << " leg " << i;
    const double d0 = fdLegDet(*m, p.q_nominal, i);
    VecJ q = p.q_nominal;
    q[3 * i + 2] = straight[li];
    EXPECT_LT(std::abs(fdLegDet(*m, q, i)), kSingular * std::abs(d0)) << robot << " leg " << i;
    q[3 * i + 2] = straight[li] - 0.01;
    const double below = fdLegDet(*m, q, i);
    q[3 * i + 2] = straight[li] + 0.01;
    const double above = fdLegDet(*m, q, i);
    EXPECT_LT(below * above, 0) << robot << " leg " << i;
  }
}

TEST(KneeGuard, StraightKneeIsWhereTheLegJacobianIsSingular) {
  expectStraightIsSingular("hyq", "hyq");
  expectStraightIsSingular("anymal", "anymal");
}

/// Our two URDFs' knee stops are short of the straight leg (HyQ's -0.349 rad from 0,
/// ANYmal's -0.05 rad from about +0.30, its shank's offset), by about the committed margin,
/// so the guard leaves their ranges as the URDF has them.
void expectStopsShortOfStraight(const char* robot, const char* params_dir) {
  const RobotModel* m = findRobotModel(robot);
  ASSERT_NE(m, nullptr) << robot;
  const ControllerParams p = test::robotParams(params_dir);
  ASSERT_NEAR(p.knee_straight_margin, 0.35, 1e-6) << robot;
  std::array<double, kNFeet> straight{};
  std::array<bool, kNFeet> found{};
  straightKnees(robot, params_dir, straight, found);
  const JointRange r = controlJointRange(*m, p.q_nominal, p.knee_straight_margin);
  for (int i = 0; i < kNFeet; ++i) {
    const auto li = static_cast<std::size_t>(i);
    const int kj = 3 * i + 2;
    ASSERT_TRUE(found[li]) << robot << " leg " << i;
    const double stop = p.q_nominal[kj] < 0 ? m->constants->q_max[static_cast<std::size_t>(kj)]
                                            : m->constants->q_min[static_cast<std::size_t>(kj)];
    EXPECT_NEAR(std::abs(stop - straight[li]), 0.35, 0.01)
        << robot << " leg " << i << " straight " << straight[li] << " stop " << stop;
    EXPECT_FALSE(r.knee_guarded[li]) << robot << " leg " << i;
  }
  for (int j = 0; j < kNj; ++j) {
    EXPECT_EQ(r.q_min[j], m->constants->q_min[static_cast<std::size_t>(j)]) << robot << j;
    EXPECT_EQ(r.q_max[j], m->constants->q_max[static_cast<std::size_t>(j)]) << robot << j;
  }
}

TEST(KneeGuard, OurKneeStopsAreShortOfStraightAndTheGuardLeavesThem) {
  expectStopsShortOfStraight("hyq", "hyq");
  expectStopsShortOfStraight("anymal", "anymal");
}

/// Our ANYmal's generated model with other knee limits: `front_hi` on the front knees'
/// upper stop and `hind_lo` on the hind knees' lower one (the URDF's -0.05 / +0.05 rad), the
/// way a description without a realistic knee stop has them [rad].
struct WidenedAnymal {
  RobotConstants constants{};
  RobotModel model{};
  WidenedAnymal(double front_hi, double hind_lo) {
    const RobotModel* a = findRobotModel("anymal");
    EXPECT_NE(a, nullptr);
    if (a == nullptr) return;
    constants = *a->constants;
    model = *a;
    model.constants = &constants;
    for (int i = 0; i < kNFeet; ++i) {
      const auto kj = static_cast<std::size_t>(3 * i + 2);
      if (i < 2)
        constants.q_max[kj] = Scalar(front_hi);
      else
        constants.q_min[kj] = Scalar(hind_lo);
    }
  }
};

/// ANYmal's knees given room past the straight leg (front up to +1, hind down to -1 rad):
/// each is cut knee_straight_margin short of straight, the other stop stays the URDF's; at
/// margin 0 the range is the (widened) URDF's.
TEST(KneeGuard, AKneeRangeThroughStraightIsCutTheMarginShortOfIt) {
  const WidenedAnymal w(1.0, -1.0);
  ASSERT_NE(w.model.kinematics, nullptr);
  const ControllerParams p = test::robotParams("anymal");
  std::array<double, kNFeet> straight{};
  std::array<bool, kNFeet> found{};
  straightKnees("anymal", "anymal", straight, found);  // the kinematics are ANYmal's
  const JointRange r = controlJointRange(w.model, p.q_nominal, p.knee_straight_margin);
  for (int i = 0; i < kNFeet; ++i) {
    const auto li = static_cast<std::size_t>(i);
    const int kj = 3 * i + 2;
    ASSERT_TRUE(found[li]) << i;
    ASSERT_TRUE(r.knee_guarded[li]) << i;
    EXPECT_NEAR(r.knee_straight[li], straight[li], 1e-5) << i;
    EXPECT_NEAR(r.knee_straight[li], i < 2 ? 0.30 : -0.30, 0.02) << i;
    if (i < 2) {
      EXPECT_NEAR(r.q_max[kj], straight[li] - 0.35, 1e-5) << i;
      EXPECT_EQ(r.q_min[kj], w.constants.q_min[static_cast<std::size_t>(kj)]) << i;
    } else {
      EXPECT_NEAR(r.q_min[kj], straight[li] + 0.35, 1e-5) << i;
      EXPECT_EQ(r.q_max[kj], w.constants.q_max[static_cast<std::size_t>(kj)]) << i;
    }
  }
  const JointRange r0 = controlJointRange(w.model, p.q_nominal, 0);
  for (int j = 0; j < kNj; ++j) {
    EXPECT_EQ(r0.q_min[j], w.constants.q_min[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(r0.q_max[j], w.constants.q_max[static_cast<std::size_t>(j)]) << j;
  }
  for (bool g : r0.knee_guarded) EXPECT_FALSE(g);
}

/// A stop short of straight but nearer to it than the margin (0.1 rad) is left where the URDF
/// has it: the guard is for ranges through the straight leg, not a second margin.
TEST(KneeGuard, AStopShortOfStraightIsLeftWhereItIs) {
  const WidenedAnymal w(0.20, -0.20);  // straight at about +-0.30
  ASSERT_NE(w.model.kinematics, nullptr);
  const ControllerParams p = test::robotParams("anymal");
  const JointRange r = controlJointRange(w.model, p.q_nominal, p.knee_straight_margin);
  for (int j = 0; j < kNj; ++j) {
    EXPECT_EQ(r.q_min[j], w.constants.q_min[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(r.q_max[j], w.constants.q_max[static_cast<std::size_t>(j)]) << j;
  }
  for (bool g : r.knee_guarded) EXPECT_FALSE(g);
}

/// A continuous knee (+-9.42 rad, as the published ANYmal B's URDF has them) meets the
/// straight leg on both sides of the nominal knee: cut at straight -+ margin and a turn away.
TEST(KneeGuard, AContinuousKneeIsCutOnBothSides) {
  WidenedAnymal w(9.42, -9.42);
  ASSERT_NE(w.model.kinematics, nullptr);
  for (int i = 0; i < kNFeet; ++i) {
    const auto kj = static_cast<std::size_t>(3 * i + 2);
    w.constants.q_min[kj] = Scalar(-9.42);
    w.constants.q_max[kj] = Scalar(9.42);
  }
  const ControllerParams p = test::robotParams("anymal");
  const JointRange r = controlJointRange(w.model, p.q_nominal, p.knee_straight_margin);
  for (int i = 0; i < kNFeet; ++i) {
    const auto li = static_cast<std::size_t>(i);
    const int kj = 3 * i + 2;
    ASSERT_TRUE(r.knee_guarded[li]) << i;
    const double s = r.knee_straight[li];
    if (i < 2) {  // the front knees bend below straight (+0.30)
      EXPECT_NEAR(r.q_max[kj], s - 0.35, 1e-5) << i;
      EXPECT_NEAR(r.q_min[kj], s - 2 * kPi + 0.35, 1e-5) << i;
    } else {
      EXPECT_NEAR(r.q_min[kj], s + 0.35, 1e-5) << i;
      EXPECT_NEAR(r.q_max[kj], s + 2 * kPi - 0.35, 1e-5) << i;
    }
    EXPECT_GT(p.q_nominal[kj], r.q_min[kj]) << i;
    EXPECT_LT(p.q_nominal[kj], r.q_max[kj]) << i;
  }
}

/// The WPG configured with `model` keeps the range computed for it, and its references
/// inside it less joint_reference_margin while every swing reaches down `reach_depth`
/// (max_reach_depth) for ground it never finds; returns the ticks a knee reference sat on a
/// guarded bound, and in `past` those a knee reference was outside `guarded` (less the margin).
int referencesWhileReaching(const RobotModel& model, const ControllerParams& params,
                            Scalar reach_depth, const JointRange& guarded, int& past) {
  ControllerParams p = params;
  p.max_reach_depth = reach_depth;
  test::WalkingWpg w(model, p, Gait::kTrot, Scalar(0.25));
  const JointRange r = controlJointRange(model, p.q_nominal, p.knee_straight_margin);
  for (int j = 0; j < kNj; ++j) {
    EXPECT_EQ(w.r.wpg.jointRange().q_min[j], r.q_min[j]) << j;
    EXPECT_EQ(w.r.wpg.jointRange().q_max[j], r.q_max[j]) << j;
  }
  const WpgOutput& out = w.out;
  int at_guard = 0;
  past = 0;
  for (int k = 0; k < 3000; ++k) {
    // No contact out of stance: each swing reaches down to its give-up (the rig's tick()
    // would count a reaching foot as down).
    for (int i = 0; i < kNFeet; ++i) w.wi.contact[i] = out.state[i] == LegState::kStance;
    w.r.wpg.update(w.wi, w.r.base, w.r.kin, p.q_nominal, w.out);
    for (int j = 0; j < kNj; ++j) {
      const double mj = std::fmin(p.joint_reference_margin, (r.q_max[j] - r.q_min[j]) / 4);
      EXPECT_GE(out.q_des[j], r.q_min[j] + mj - 1e-6) << "joint " << j << " tick " << k;
      EXPECT_LE(out.q_des[j], r.q_max[j] - mj + 1e-6) << "joint " << j << " tick " << k;
      if (j % 3 != 2 || !guarded.knee_guarded[static_cast<std::size_t>(j / 3)]) continue;
      const double gm = p.joint_reference_margin;
      if (out.q_des[j] <= guarded.q_min[j] + gm + 1e-6 ||
          out.q_des[j] >= guarded.q_max[j] - gm - 1e-6)
        ++at_guard;
      if (out.q_des[j] < guarded.q_min[j] + gm - 1e-4 ||
          out.q_des[j] > guarded.q_max[j] - gm + 1e-4)
        ++past;
    }
  }
  return at_guard;
}

/// Swings reaching 0.4 m below their lift-off (0.12 committed) stretch the knees of the
/// widened ANYmal to the guard and hold them there; without the guard (margin 0) the same
/// reach takes them past it.
TEST(KneeGuard, ReferencesStopAtTheGuard) {
  const WidenedAnymal w(1.0, -1.0);
  ASSERT_NE(w.model.kinematics, nullptr);
  const ControllerParams p = test::robotParams("anymal");
  const JointRange guarded = controlJointRange(w.model, p.q_nominal, p.knee_straight_margin);
  int past = 0;
  EXPECT_GT(referencesWhileReaching(w.model, p, Scalar(0.4), guarded, past), 100);
  EXPECT_EQ(past, 0);
  ControllerParams p0 = p;
  p0.knee_straight_margin = 0;
  referencesWhileReaching(w.model, p0, Scalar(0.4), guarded, past);
  EXPECT_GT(past, 100);
}

#ifdef WBC_PUBLISHED_MODELS
/// The published ANYmal B (../shared/models): its URDF's knees span +-9.42 rad, through the
/// straight leg at about +-0.30 rad (front +, hind -), as our ANYmal's kinematics. The guard
/// cuts each knee 0.35 rad short of it and a turn away; its references stop there while
/// the swings reach down 0.4 m, and pass it without the guard. The published HyQ's URDF stops
/// its knees short of straight, as ours: its range stays the URDF's.
TEST(KneeGuard, PublishedDescriptions) {
  expectStraightIsSingular("pub_anymal_b", "published/pub_anymal_b");
  const RobotModel* m = findRobotModel("pub_anymal_b");
  ASSERT_NE(m, nullptr);
  const ControllerParams p = test::robotParams("published/pub_anymal_b");
  const JointRange r = controlJointRange(*m, p.q_nominal, p.knee_straight_margin);
  for (int i = 0; i < kNFeet; ++i) {
    const auto li = static_cast<std::size_t>(i);
    const int kj = 3 * i + 2;
    ASSERT_TRUE(r.knee_guarded[li]) << i;
    const double st = r.knee_straight[li];
    EXPECT_NEAR(st, i < 2 ? 0.30 : -0.30, 0.03) << i;
    if (i < 2) {
      EXPECT_NEAR(r.q_max[kj], st - 0.35, 1e-9) << i;
      EXPECT_NEAR(r.q_min[kj], st - 2 * kPi + 0.35, 1e-9) << i;
    } else {
      EXPECT_NEAR(r.q_min[kj], st + 0.35, 1e-9) << i;
      EXPECT_NEAR(r.q_max[kj], st + 2 * kPi - 0.35, 1e-9) << i;
    }
  }
  int past = 0;
  EXPECT_GT(referencesWhileReaching(*m, p, Scalar(0.4), r, past), 100);
  EXPECT_EQ(past, 0);
  ControllerParams p0 = p;
  p0.knee_straight_margin = 0;
  referencesWhileReaching(*m, p0, Scalar(0.4), r, past);
  EXPECT_GT(past, 100);
  expectStopsShortOfStraight("pub_hyq", "published/pub_hyq");
}
#endif

}  // namespace
}  // namespace wbc
