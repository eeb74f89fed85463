// tests/controller — the terrain estimator (firmware/estimation/terrain_estimator) against
// known planes: exact fits, one outlier, fewer than three footholds, collinear footholds,
// the leg-odometry transport of old footholds, the filter, and the swing frame on the
// plane (firmware/gait/rough_terrain.hpp). References are computed here independently
// (plane normals from the plane's own definition, rotations from Eigen's AngleAxis).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <type_traits>

#include "estimation/terrain_estimator.hpp"
#include "gait/rough_terrain.hpp"

namespace wbc {
namespace {

// Exactness the checks can expect of the firmware's Scalar (double, or float in the
// float build of toolchain/cross-test.sh).
constexpr double kExact = std::is_same_v<Scalar, float> ? 2e-5 : 1e-12;
constexpr double kLoose = std::is_same_v<Scalar, float> ? 1e-4 : 1e-9;

/// The plane z = a x + b y + c at (x, y).
Vec3 onPlane(Scalar a, Scalar b, Scalar c, Scalar x, Scalar y) {
  return Vec3(x, y, a * x + b * y + c);
}

/// Unit normal of z = a x + b y + c, pointing up: the cross product of the plane's two
/// tangents (1, 0, a) x (0, 1, b).
Vec3 planeNormal(Scalar a, Scalar b) { return Vec3(1, 0, a).cross(Vec3(0, 1, b)).normalized(); }

TEST(TerrainPlane, ExactPlaneThroughFootholds) {
  const Scalar a = std::tan(0.2), b = -0.1, c = -0.5;
  std::array<Vec3, 6> p = {onPlane(a, b, c, 0.37, 0.33),  onPlane(a, b, c, 0.37, -0.33),
                           onPlane(a, b, c, -0.37, 0.33), onPlane(a, b, c, -0.37, -0.33),
                           onPlane(a, b, c, 0.52, 0.30),  onPlane(a, b, c, -0.20, -0.36)};
  TerrainPlane pl;
  ASSERT_TRUE(fitTerrainPlane(p.data(), 6, 0.04, 0.05, pl));
  EXPECT_NEAR(pl.a, a, kExact);
  EXPECT_NEAR(pl.b, b, kExact);
  EXPECT_NEAR(pl.c, c, kExact);
  EXPECT_EQ(pl.used, 6);
  EXPECT_EQ(pl.rejected, -1);
}

TEST(TerrainPlane, LeastSquaresOfNoisyPlane) {
  // Zero-mean noise of 5 mm on 8 points: the slope error stays within the noise / spread.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.005);
  const Scalar a = 0.3, b = 0.05, c = -0.45;
  std::array<Vec3, 8> p{};
  for (int k = 0; k < 8; ++k) {
    const Scalar x = (k % 2 ? 0.4 : -0.4) + 0.05 * k, y = (k % 4 < 2 ? 0.3 : -0.3);
    p[static_cast<std::size_t>(k)] = onPlane(a, b, c, x, y) + Vec3(0, 0, Scalar(noise(rng)));
  }
  TerrainPlane pl;
  ASSERT_TRUE(fitTerrainPlane(p.data(), 8, 0.04, 0.05, pl));
  EXPECT_NEAR(pl.a, a, 0.02);
  EXPECT_NEAR(pl.b, b, 0.02);
  EXPECT_EQ(pl.rejected, -1);  // nothing near the 4 cm outlier threshold
}

TEST(TerrainPlane, RejectsOneOutlier) {
  // A foothold on a 10 cm stone among seven on a 15 deg slope.
  const Scalar a = std::tan(-0.26), b = 0.0, c = -0.5;
  std::array<Vec3, 8> p = {onPlane(a, b, c, 0.37, 0.33),  onPlane(a, b, c, 0.37, -0.33),
                           onPlane(a, b, c, -0.37, 0.33), onPlane(a, b, c, -0.37, -0.33),
                           onPlane(a, b, c, 0.50, 0.33),  onPlane(a, b, c, 0.50, -0.33),
                           onPlane(a, b, c, -0.24, 0.33), onPlane(a, b, c, -0.24, -0.33)};
  p[5].z() += 0.10;
  TerrainPlane pl;
  ASSERT_TRUE(fitTerrainPlane(p.data(), 8, 0.04, 0.05, pl));
  EXPECT_EQ(pl.rejected, 5);
  EXPECT_EQ(pl.used, 7);
  EXPECT_NEAR(pl.a, a, kExact);
  EXPECT_NEAR(pl.b, b, kExact);
  // Without rejection the stone would tilt the plane: the test can tell the difference.
  TerrainPlane raw;
  ASSERT_TRUE(fitTerrainPlane(p.data(), 8, 1.0, 0.05, raw));
  EXPECT_EQ(raw.rejected, -1);
  EXPECT_GT(std::abs(raw.b - b), 0.01);
}

TEST(TerrainPlane, FewerThanThreeOrCollinearIsRejected) {
  const std::array<Vec3, 4> two = {Vec3(0.3, 0.3, -0.5), Vec3(-0.3, -0.3, -0.5), Vec3::Zero(),
                                   Vec3::Zero()};
  TerrainPlane pl;
  pl.a = 7;  // untouched on failure
  EXPECT_FALSE(fitTerrainPlane(two.data(), 2, 0.04, 0.05, pl));
  EXPECT_FALSE(fitTerrainPlane(two.data(), 0, 0.04, 0.05, pl));
  // A trot diagonal seen twice: all points on one line (any height profile along it).
  const std::array<Vec3, 4> line = {Vec3(0.37, 0.33, -0.50), Vec3(-0.37, -0.33, -0.45),
                                    Vec3(0.10, 0.0892, -0.48), Vec3(-0.2, -0.1784, -0.47)};
  EXPECT_FALSE(fitTerrainPlane(line.data(), 4, 0.04, 0.05, pl));
  EXPECT_EQ(pl.a, 7);
}

TEST(TerrainRollPitch, MatchesRotationOfTheVertical) {
  for (const Scalar r : {-0.3, 0.0, 0.2})
    for (const Scalar p : {-0.35, 0.0, 0.1}) {
      const Vec3 n =
          (Eigen::AngleAxis<Scalar>(p, Vec3::UnitY()) * Eigen::AngleAxis<Scalar>(r, Vec3::UnitX()))
              .toRotationMatrix() *
          Vec3::UnitZ();
      Scalar rr = 0, pp = 0;
      terrainRollPitch(n, rr, pp);
      EXPECT_NEAR(rr, r, kExact);
      EXPECT_NEAR(pp, p, kExact);
    }
  // A plane rising along +x (uphill ahead) has a negative pitch: nose up.
  Scalar r = 0, p = 0;
  terrainRollPitch(planeNormal(std::tan(0.2), 0), r, p);
  EXPECT_NEAR(p, -0.2, kExact);
  EXPECT_NEAR(r, 0, kExact);
}

/// Four feet of a standing robot on the plane, relative to the base (base `h` above the
/// plane at its origin, base at world (x, 0)); feet in W axes relative to the base.
std::array<Vec3, kNFeet> feetOn(Scalar a, Scalar b, Scalar base_x, Scalar h,
                                const std::array<Vec2, kNFeet>& world_xy) {
  std::array<Vec3, kNFeet> f{};
  const Vec3 base(base_x, 0, a * base_x + h);
  for (int i = 0; i < kNFeet; ++i)
    f[static_cast<std::size_t>(i)] = onPlane(a, b, 0, world_xy[static_cast<std::size_t>(i)].x(),
                                             world_xy[static_cast<std::size_t>(i)].y()) -
                                     base;
  return f;
}

TEST(TerrainEstimator, StandingOnASlopeGivesItsNormal) {
  TerrainEstimator te;
  TerrainEstimatorParams p;
  p.filter_time = 0;  // no filter: the estimate is the fit
  te.configure(p);
  te.reset();
  const Scalar a = std::tan(0.35), b = std::tan(-0.1);
  const auto feet = feetOn(
      a, b, 0, 0.5, {Vec2(0.37, 0.33), Vec2(0.37, -0.33), Vec2(-0.37, 0.33), Vec2(-0.37, -0.33)});
  te.update(0.001, feet, {true, true, true, true}, 0.0);
  ASSERT_TRUE(te.estimate().valid);
  EXPECT_NEAR((te.estimate().W_n - planeNormal(a, b)).norm(), 0, kExact);
  EXPECT_EQ(te.estimate().points, 4);
  // H rotated by yaw: the same normal seen from a heading of 90 deg.
  te.update(0.001, feet, {true, true, true, true}, Scalar(1.5707963267948966));
  EXPECT_NEAR((te.estimate().H_n -
               Eigen::AngleAxis<Scalar>(-1.5707963267948966, Vec3::UnitZ()) * planeNormal(a, b))
                  .norm(),
              0, kExact);
}

TEST(TerrainEstimator, TrotKeepsOldFootholdsByLegOdometryAndHoldsWithTwoFeet) {
  // A trot up a 10 deg slope along x: the base moves 0.05 m per step; footholds of the legs
  // in swing are carried by the displacement of the two stance feet. With the ring holding
  // old footholds, two stance feet are enough; after reset() with only two feet down the
  // estimate is the last one (flat, not valid).
  TerrainEstimator te;
  TerrainEstimatorParams p;
  p.filter_time = 0;
  te.configure(p);
  te.reset();
  const Scalar a = std::tan(10 * 3.14159265358979 / 180), b = 0;
  std::array<Vec2, kNFeet> world = {Vec2(0.37, 0.33), Vec2(0.37, -0.33), Vec2(-0.37, 0.33),
                                    Vec2(-0.37, -0.33)};
  Scalar base_x = 0;
  te.update(0.001, feetOn(a, b, base_x, 0.5, world), {true, true, true, true}, 0);
  for (int step = 0; step < 6; ++step) {
    // Diagonal LF+RH (even steps) or RF+LH swings while the base moves 0.05 m in 10 ticks.
    const bool diag_a = step % 2 == 0;
    const std::array<bool, kNFeet> st = {!diag_a, diag_a, diag_a, !diag_a};
    for (int k = 0; k < 10; ++k) {
      base_x += 0.005;
      auto f = feetOn(a, b, base_x, 0.5, world);
      // Swinging feet are somewhere in the air (not on the plane): they must not be used.
      for (int i = 0; i < kNFeet; ++i)
        if (!st[static_cast<std::size_t>(i)]) f[static_cast<std::size_t>(i)] += Vec3(0.1, 0, 0.08);
      te.update(0.001, f, st, 0);
    }
    // Touch-down 0.1 m further on, on the plane.
    for (int i = 0; i < kNFeet; ++i)
      if (!st[static_cast<std::size_t>(i)]) world[static_cast<std::size_t>(i)].x() += 0.1;
    te.update(0.001, feetOn(a, b, base_x, 0.5, world), {true, true, true, true}, 0);
    EXPECT_NEAR((te.estimate().W_n - planeNormal(a, b)).norm(), 0, kLoose) << "step " << step;
  }
  EXPECT_EQ(te.footholds(), kTerrainRing);

  TerrainEstimator fresh;
  fresh.configure(p);
  fresh.reset();
  fresh.update(0.001, feetOn(a, b, 0, 0.5, world), {true, false, false, true}, 0);
  EXPECT_FALSE(fresh.estimate().valid);
  EXPECT_NEAR((fresh.estimate().W_n - Vec3::UnitZ()).norm(), 0, kExact);
}

TEST(TerrainEstimator, FilterAndBound) {
  TerrainEstimator te;
  TerrainEstimatorParams p;
  p.filter_time = 0.2;
  p.max_inclination = 0.3;
  te.configure(p);
  te.reset();
  const std::array<Vec2, kNFeet> world = {Vec2(0.37, 0.33), Vec2(0.37, -0.33), Vec2(-0.37, 0.33),
                                          Vec2(-0.37, -0.33)};
  const std::array<bool, kNFeet> all = {true, true, true, true};
  te.update(0.001, feetOn(0, 0, 0, 0.5, world), all, 0);  // first fit: flat, taken as is
  EXPECT_EQ(te.estimate().slope_x, 0);
  // The same four feet now measured on a 10 deg plane (they stand: their footholds are the
  // measurements): the fit is the plane at once, the estimate follows it by first order.
  const Scalar a = std::tan(0.1745), alpha = 0.001 / (0.2 + 0.001);
  te.update(0.001, feetOn(a, 0, 0, 0.5, world), all, 0);
  EXPECT_NEAR(te.estimate().slope_x, alpha * a, kExact);
  for (int k = 1; k < 200; ++k) te.update(0.001, feetOn(a, 0, 0, 0.5, world), all, 0);
  EXPECT_NEAR(te.estimate().slope_x, a * (1 - std::pow(1 - alpha, 200)), kLoose);
  // A 40 deg plane is bounded to 0.3 rad.
  TerrainEstimatorParams p0 = p;
  p0.filter_time = 0;
  TerrainEstimator te3;
  te3.configure(p0);
  te3.reset();
  te3.update(0.001, feetOn(std::tan(0.7), 0, 0, 0.5, world), all, 0);
  EXPECT_NEAR(std::atan(std::hypot(te3.estimate().slope_x, te3.estimate().slope_y)), 0.3, kExact);
}

TEST(SwingFrame, OnTerrainHasNormalZAndHeadingInThePlane) {
  const Vec3 n = planeNormal(std::tan(0.3), std::tan(-0.15));
  for (const Scalar psi : {0.0, 0.7, -2.0}) {
    const Mat3 R = swingFrameOnTerrain(psi, n);
    EXPECT_NEAR((R.col(2) - n).norm(), 0, kExact);  // z along the normal
    EXPECT_NEAR(R.col(0).dot(n), 0, kExact);        // x in the plane
    EXPECT_NEAR(R.col(0).y() * std::cos(psi) - R.col(0).x() * std::sin(psi), 0, kExact);  // heading
    EXPECT_GT(R.col(0).x() * std::cos(psi) + R.col(0).y() * std::sin(psi), 0);
    EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0, kExact);
  }
  // Flat: exactly the flat swing frame of eq. 27.
  EXPECT_EQ(swingFrameOnTerrain(0.4, Vec3::UnitZ()), rotZ(0.4));
}

TEST(PushRecovery, GainAndWorkspaceBounds) {
  EXPECT_EQ(pushFootholdGain(0.25, 0.0, 1.0, 0.15), 0.25);              // off
  EXPECT_EQ(pushFootholdGain(0.25, 0.45, 0.10, 0.15), 0.25);            // below the threshold
  EXPECT_NEAR(pushFootholdGain(0.25, 0.45, 0.30, 0.15), 0.45, kExact);  // twice past it
  const Scalar mid = pushFootholdGain(0.25, 0.45, 0.225, 0.15);
  EXPECT_NEAR(mid, 0.35, kExact);  // smoothstep midpoint
  const Vec2 vf(0.37, 0.33);
  EXPECT_EQ(boundToWorkspace(Vec2(0.40, 0.30), vf, 0.2), Vec2(0.40, 0.30));
  const Vec2 b = boundToWorkspace(Vec2(0.37, 0.93), vf, 0.2);
  EXPECT_NEAR((b - Vec2(0.37, 0.53)).norm(), 0, kExact);
  // Stance sweep: stopped outward at the radius, free inward and tangential.
  const Vec2 ref(0.37, 0.33 - 0.25);  // 0.25 m inside of x_f^0 in y
  EXPECT_EQ(boundStanceSweep(Vec2(-0.2, 0.0), ref, vf, 0.3), Vec2(-0.2, 0.0));
  const Vec2 out = boundStanceSweep(Vec2(-0.2, -0.1), ref, vf, 0.2);
  EXPECT_NEAR(out.y(), 0, kExact);
  EXPECT_NEAR(out.x(), -0.2, kExact);
  EXPECT_EQ(boundStanceSweep(Vec2(0.0, 0.1), ref, vf, 0.2), Vec2(0.0, 0.1));
}

}  // namespace
}  // namespace wbc
