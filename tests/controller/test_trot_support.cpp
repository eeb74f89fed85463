// Trot's next support line (issue 8, helper C session 5): gait/trot_support.hpp against
// hand-computed geometry (a point off a known line, the diagonal chosen from the schedule).
#include <gtest/gtest.h>

#include <array>
#include <type_traits>

#include "gait/trot_support.hpp"

namespace wbc {
namespace {

constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-12;

TEST(TrotSupport, OffsetToLineIsThePerpendicularToTheLine) {
  // Line y = x through (0, 0) and (1, 1); the point (1, 0) is at (0.5, 0.5) - (1, 0).
  const Vec2 off = offsetToLine(Vec2(1, 0), Vec2(0, 0), Vec2(1, 1));
  EXPECT_NEAR(off.x(), -0.5, kTol);
  EXPECT_NEAR(off.y(), 0.5, kTol);
  // A point on the line and a degenerate line give zero.
  EXPECT_NEAR(offsetToLine(Vec2(2, 2), Vec2(0, 0), Vec2(1, 1)).norm(), 0, kTol);
  EXPECT_NEAR(offsetToLine(Vec2(1, 0), Vec2(0.3, 0.3), Vec2(0.3, 0.3)).norm(), 0, kTol);
}

std::array<Vec3, kNFeet> feet(Scalar dx_lf_rh) {
  // LF, RF, LH, RH of a 0.6 x 0.4 m stance; the LF-RH diagonal shifted by dx_lf_rh along x.
  return {Vec3(0.3 + dx_lf_rh, 0.2, -0.5), Vec3(0.3, -0.2, -0.5), Vec3(-0.3, 0.2, -0.5),
          Vec3(-0.3 + dx_lf_rh, -0.2, -0.5)};
}

TEST(TrotSupport, NextSupportIsTheDiagonalLiftingLater) {
  const std::array<bool, kNFeet> down{true, true, true, true};
  // RF-LH lift first (0.05 s): LF-RH carries the next swing. LF-RH shifted 0.1 m forward:
  // the line through (0.4, 0.2), (-0.2, -0.2) has the direction (3, 2) / sqrt(13); the
  // origin's offset to it is (2, -3) * 0.2 / 13.
  const std::array<Scalar, kNFeet> ttl{0.3, 0.05, 0.05, 0.3};
  Vec2 off;
  ASSERT_TRUE(trotNextSupportOffset(feet(0.1), down, ttl, Vec2::Zero(), Vec2::Zero(), 0.4, off));
  EXPECT_NEAR(off.x(), 0.4 / 13, kTol);
  EXPECT_NEAR(off.y(), -0.6 / 13, kTol);
  // The other diagonal (RF-LH, through the origin) when LF-RH lifts first.
  const std::array<Scalar, kNFeet> ttl2{0.05, 0.3, 0.3, 0.05};
  ASSERT_TRUE(trotNextSupportOffset(feet(0.1), down, ttl2, Vec2::Zero(), Vec2::Zero(), 0.4, off));
  EXPECT_NEAR(off.norm(), 0, kTol);
  // The CoM predicted at mid-swing: v 0.25 m/s over 0.05 + 0.4 / 2 s = 0.0625 m along x
  // onto the shifted line's offset: the same geometry from (0.0625, 0).
  ASSERT_TRUE(trotNextSupportOffset(feet(0.1), down, ttl, Vec2::Zero(), Vec2(0.25, 0), 0.4, off));
  const Vec2 expect = offsetToLine(Vec2(0.0625, 0), Vec2(0.4, 0.2), Vec2(-0.2, -0.2));
  EXPECT_NEAR((off - expect).norm(), 0, kTol);
  EXPECT_GT(expect.norm(), 0.01);
}

TEST(TrotSupport, OnlyInTheFourFeetPhase) {
  const std::array<Scalar, kNFeet> ttl{0.3, 0.05, 0.05, 0.3};
  Vec2 off;
  const std::array<bool, kNFeet> swinging{true, false, false, true};
  EXPECT_FALSE(
      trotNextSupportOffset(feet(0.1), swinging, ttl, Vec2::Zero(), Vec2::Zero(), 0.4, off));
  EXPECT_EQ(off.norm(), 0);
  const std::array<bool, kNFeet> down{true, true, true, true};
  const std::array<Scalar, kNFeet> none{-1, 0.05, 0.05, 0.3};
  EXPECT_FALSE(trotNextSupportOffset(feet(0.1), down, none, Vec2::Zero(), Vec2::Zero(), 0.4, off));
}

TEST(TrotSupport, DeadBandThenBound) {
  EXPECT_EQ(deadbandAndBound(Vec2(0.03, 0.04), 0.05, 0.1).norm(), 0);  // |v| = 0.05: inside
  const Vec2 v = deadbandAndBound(Vec2(0.06, 0.08), 0.05, 0.1);        // |v| = 0.1
  EXPECT_NEAR(v.x(), 0.03, kTol);
  EXPECT_NEAR(v.y(), 0.04, kTol);
  EXPECT_NEAR(deadbandAndBound(Vec2(0.6, 0.8), 0.05, 0.1).norm(), 0.1, kTol);
  EXPECT_NEAR(deadbandAndBound(Vec2(0.6, 0.8), 0, 0).norm(), 1.0, kTol);  // off: unchanged
}

}  // namespace
}  // namespace wbc
