// Unit tests of the walking pattern generator pieces against the paper's
// equations computed by hand (eq. 19-29) and the gait timing of §3.1.
#include <gtest/gtest.h>

#include <cmath>

#include "common/rotation.hpp"
#include "gait/gait_scheduler.hpp"
#include "gait/swing.hpp"

namespace wbc {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Rotation, QuaternionErrorMatchesAxisAngleOfRelativeRotation) {
  // Footnote 8: e_o is the axis-angle of q_a * q_d^-1, expressed in W.
  const Quat qd(Eigen::AngleAxis<Scalar>(0.4, Vec3(1, 2, 3).normalized()));
  const Eigen::AngleAxis<Scalar> delta(0.25, Vec3(-1, 0.5, 0.2).normalized());
  const Quat qa = Quat(delta) * qd;
  const Vec3 e = quaternionError(qa, qd);
  EXPECT_NEAR((e - 0.25 * delta.axis()).norm(), 0, 1e-12);
  // The same rotation with the quaternion sign flipped gives the same error.
  const Quat qa_neg(-qa.w(), -qa.x(), -qa.y(), -qa.z());
  EXPECT_NEAR((quaternionError(qa_neg, qd) - e).norm(), 0, 1e-12);
  EXPECT_NEAR(quaternionError(qd, qd).norm(), 0, 1e-15);
}

TEST(Rotation, RpyRoundTrip) {
  const Mat3 R = rotRpy(0.1, -0.2, 2.5);
  const Vec3 rpy = rpyFromRotation(R);
  EXPECT_NEAR(rpy[0], 0.1, 1e-12);
  EXPECT_NEAR(rpy[1], -0.2, 1e-12);
  EXPECT_NEAR(rpy[2], 2.5, 1e-12);
  const Mat3 Re =
      (Eigen::AngleAxis<Scalar>(2.5, Vec3::UnitZ()) *
       Eigen::AngleAxis<Scalar>(-0.2, Vec3::UnitY()) * Eigen::AngleAxis<Scalar>(0.1, Vec3::UnitX()))
          .toRotationMatrix();
  EXPECT_NEAR((R - Re).norm(), 0, 1e-12);
}

TEST(Foothold, Equations19To25ByHand) {
  // f_sw = 2 Hz, v = (0.3, 0.1), yaw rate 0.2 rad/s, hip at (0.37, 0.2).
  const Vec3 hip(0.37, 0.2, 0);
  const Vec2 vf(0.37, 0.3), foot(0.30, 0.32);
  const Foothold f = planFoothold(Vec2(0.3, 0.1), 0.2, 2.0, hip, vf, foot, 1.0);
  // eq. 19: (0.15, 0.05); eq. 20: (0,0,0.2) x (0.37,0.2,0) / 2 = (-0.02, 0.037)
  // eq. 22: (0.07, -0.02); eq. 23: (0.2, 0.067)
  EXPECT_NEAR(f.H_dL.x(), 0.15 - 0.02 + 0.07, 1e-12);
  EXPECT_NEAR(f.H_dL.y(), 0.05 + 0.037 - 0.02, 1e-12);
  EXPECT_NEAR(f.step_length, std::hypot(0.2, 0.067), 1e-12);   // eq. 24
  EXPECT_NEAR(f.step_heading, std::atan2(0.067, 0.2), 1e-12);  // eq. 25
  // Workspace bound.
  const Foothold g = planFoothold(Vec2(3.0, 0), 0, 2.0, hip, vf, foot, 0.3);
  EXPECT_NEAR(g.step_length, 0.3, 1e-12);
}

TEST(Swing, EllipseEndpointsApexAndDerivative) {
  const Scalar L = 0.2, H = 0.1, f = 2.0, T = 1 / f;
  Vec3 p, v;
  swingPoint(L, H, f, 0, 0.1, p, v);
  EXPECT_NEAR(p.norm(), 0, 1e-15);
  swingPoint(L, H, f, T / 2, 0.1, p, v);
  EXPECT_NEAR(p.x(), L / 2, 1e-12);
  EXPECT_NEAR(p.z(), H, 1e-12);  // apex: step height
  swingPoint(L, H, f, T, 0.1, p, v);
  EXPECT_NEAR(p.x(), L, 1e-12);
  EXPECT_NEAR(p.z(), 0, 1e-12);
  // eq. 29 is the time derivative of eq. 26.
  for (Scalar t = 0.01; t < T; t += 0.037) {
    Vec3 p0, p1, v0, unused;
    const Scalar h = 1e-6;
    swingPoint(L, H, f, t - h, 0.1, p0, unused);
    swingPoint(L, H, f, t + h, 0.1, p1, unused);
    swingPoint(L, H, f, t, 0.1, p, v0);
    EXPECT_NEAR(((p1 - p0) / (2 * h) - v0).norm(), 0, 1e-6);
  }
  // Reaching past T_sw goes down at the touch-down speed, bounded by the reach depth.
  swingPoint(L, H, f, T + 0.05, 0.1, p, v);
  EXPECT_NEAR(p.z(), -kPi * f * H * 0.05, 1e-12);
  EXPECT_NEAR(v.z(), -kPi * f * H, 1e-12);
  swingPoint(L, H, f, T + 5, 0.1, p, v);
  EXPECT_NEAR(p.z(), -0.1, 1e-12);
  EXPECT_NEAR(v.norm(), 0, 1e-15);
}

struct SchedulerRun {
  GaitScheduler s;
  std::array<bool, 4> stance{true, true, true, true};
  std::array<double, 4> swing_left{};  // remaining swing time of each leg [s]
  GaitSchedulerOutput out;
  void step(double dt, Gait g, double swing_time, bool late_leg0 = false) {
    s.update(dt, g, stance, out);
    for (int i = 0; i < 4; ++i) {
      if (out.liftoff[i]) {
        stance[i] = false;
        swing_left[i] = swing_time + ((late_leg0 && i == 0) ? 0.2 : 0.0);
      } else if (!stance[i]) {
        swing_left[i] -= dt;
        if (swing_left[i] <= 0) stance[i] = true;
      }
    }
  }
};

TEST(GaitScheduler, TrotLiftsDiagonalPairsHalfACycleApart) {
  ControllerParams p;
  SchedulerRun r;
  r.s.configure(p.trot, p.crawl);
  std::array<double, 4> first_liftoff{-1, -1, -1, -1};
  double t = 0;
  for (int k = 0; k < 3000; ++k, t += 0.001) {
    r.step(0.001, Gait::kTrot, 0.5);
    for (int i = 0; i < 4; ++i)
      if (r.out.liftoff[i] && first_liftoff[i] < 0) first_liftoff[i] = t;
    const int swinging = !r.stance[0] + !r.stance[1] + !r.stance[2] + !r.stance[3];
    ASSERT_LE(swinging, 2);
  }
  EXPECT_NEAR(first_liftoff[0], first_liftoff[3], 1e-9);  // LF with RH
  EXPECT_NEAR(first_liftoff[1], first_liftoff[2], 1e-9);  // RF with LH
  EXPECT_NEAR(std::abs(first_liftoff[1] - first_liftoff[0]), 0.5, 0.0021);
}

TEST(GaitScheduler, CrawlSwingsOneLegAtATimeInTheOrderLhLfRhRf) {
  ControllerParams p;
  SchedulerRun r;
  r.s.configure(p.trot, p.crawl);
  int order[8], n = 0;
  for (int k = 0; k < 6000 && n < 8; ++k) {
    r.step(0.001, Gait::kCrawl, 0.49);
    for (int i = 0; i < 4; ++i)
      if (r.out.liftoff[i]) order[n++] = i;
    ASSERT_LE(!r.stance[0] + !r.stance[1] + !r.stance[2] + !r.stance[3], 1);
  }
  ASSERT_EQ(n, 8);
  const int expected[4] = {2, 0, 3, 1};  // LH, LF, RH, RF
  int start = 0;
  while (order[start] != 2) ++start;
  for (int k = 0; k < 4; ++k) EXPECT_EQ(order[start + k], expected[k]);
}

TEST(GaitScheduler, LateTouchDownHoldsTheClock) {
  ControllerParams p;
  SchedulerRun r;
  r.s.configure(p.trot, p.crawl);
  bool held = false;
  for (int k = 0; k < 3000; ++k) {
    r.step(0.001, Gait::kTrot, 0.5, /*late_leg0=*/true);
    held = held || r.out.held;
    // RF/LH never lift while LF (late) is still in the air.
    if (!r.stance[0]) {
      EXPECT_FALSE(r.out.liftoff[1]);
      EXPECT_FALSE(r.out.liftoff[2]);
    }
  }
  EXPECT_TRUE(held);
}

TEST(GaitScheduler, CrawlToTrotSwitchHappensWithAllFeetDown) {
  ControllerParams p;
  SchedulerRun r;
  r.s.configure(p.trot, p.crawl);
  for (int k = 0; k < 5000; ++k) r.step(0.001, Gait::kCrawl, 0.49);
  bool switched = false;
  for (int k = 0; k < 5000; ++k) {
    const std::array<bool, 4> before = r.stance;
    r.step(0.001, Gait::kTrot, 0.49);
    if (!switched && r.out.gait == Gait::kTrot) {
      switched = true;
      EXPECT_TRUE(before[0] && before[1] && before[2] && before[3]);
    }
  }
  EXPECT_TRUE(switched);
  EXPECT_EQ(r.s.gait(), Gait::kTrot);
  // And back to standing: no more lift-offs once stopped.
  for (int k = 0; k < 2000; ++k) r.step(0.001, Gait::kStand, 0.49);
  EXPECT_EQ(r.s.gait(), Gait::kStand);
  for (int k = 0; k < 2000; ++k) {
    r.step(0.001, Gait::kStand, 0.49);
    for (int i = 0; i < 4; ++i) EXPECT_FALSE(r.out.liftoff[i]);
  }
}

}  // namespace
}  // namespace wbc
