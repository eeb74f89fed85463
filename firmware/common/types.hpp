// firmware/common — scalar and fixed-size vector types shared by every room.
//
// Room: firmware core (reached by the tick). Eigen + std only; no heap, no
// exceptions. All sizes are compile-time constants.
//
// Conventions (../shared/DESIGN.md):
//  - SI units, angles in rad, time in s.
//  - Legs ordered LF, RF, LH, RH; joints per leg HAA, HFE, KFE; joint vectors
//    leg by leg (index = 3 * leg + joint).
//  - W: origin at the base origin, axes of the inertial frame. H: W rotated by
//    the base yaw. B: base (trunk) frame.
//  - Floating-base velocity v = (W_v_B [m/s], W_omega_B [rad/s], qd [rad/s]),
//    linear first, both base parts in W axes; the controller sets W_v_B = 0.
//  - Quaternions (w, x, y, z).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace wbc {

#if defined(WBC_USE_FLOAT) && WBC_USE_FLOAT
using Scalar = float;
#else
using Scalar = double;
#endif

inline constexpr int kNumLegs = 4;                    ///< LF, RF, LH, RH
inline constexpr int kJointsPerLeg = 3;               ///< HAA, HFE, KFE
inline constexpr int kNj = kNumLegs * kJointsPerLeg;  ///< actuated joints (12)
inline constexpr int kNv = 6 + kNj;                   ///< generalized velocities (18)
inline constexpr int kNFeet = kNumLegs;

enum class Leg : std::uint8_t { LF = 0, RF = 1, LH = 2, RH = 3 };
inline constexpr std::array<const char*, kNumLegs> kLegNames = {"LF", "RF", "LH", "RH"};

using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
using Vec4 = Eigen::Matrix<Scalar, 4, 1>;
using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
using VecJ = Eigen::Matrix<Scalar, kNj, 1>;  ///< one value per joint
using VecV = Eigen::Matrix<Scalar, kNv, 1>;  ///< one value per generalized velocity
using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
using MatV = Eigen::Matrix<Scalar, kNv, kNv>;
using Mat3V = Eigen::Matrix<Scalar, 3, kNv>;
using Quat = Eigen::Quaternion<Scalar>;

/// N zero Eigen fixed-size objects. `std::array<Vec3, N> a{}` does not zero them (Eigen's
/// default constructor leaves the coefficients indeterminate), so an output struct
/// default-constructed that way and copied (`out = Output{}`) copied garbage (GCC -O2
/// -Wuninitialized in the sanitizer build, scripts/sanitize.sh).
template <class T, std::size_t N>
std::array<T, N> zeroArray() {
  std::array<T, N> a;
  for (T& x : a) x.setZero();
  return a;
}

/// Index of joint `j` (0 = HAA, 1 = HFE, 2 = KFE) of leg `leg` in a joint vector.
constexpr int jointIndex(int leg, int j) { return kJointsPerLeg * leg + j; }

}  // namespace wbc
