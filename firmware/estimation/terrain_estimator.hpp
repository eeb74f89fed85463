// firmware/estimation — terrain estimator: a plane fitted to the recent stance footholds
// (paper §3.3 "we assume that a terrain estimator is providing the local inclination",
// §4.6; Focchi et al. 2020), giving the terrain normal and its roll and pitch.
//
// Room: firmware core (tick path). Fixed-size storage, no heap, no exceptions, bounded
// work (a ring of kTerrainRing footholds, at most kTerrainRing + 1 3x3 solves per tick).
//
// What it knows: only leg kinematics and the IMU. Footholds are positions of the feet
// relative to the base origin in W axes (the controller's W, DESIGN.md: origin at the
// base, inertial axes from the IMU), W_p_foot = W_R_B B_p_foot. A foothold stays fixed
// in the world while the base moves, so the ring entries are carried along by the base
// displacement measured on the feet that stay in stance ("leg odometry" over one stride,
// never integrated beyond the ring's age; no base position estimate, no ground truth).
// An entry of a leg that is still standing on it is refreshed to its measured position.
//
// Fit: z = a x + b y + c by least squares over the valid entries (W axes, relative to
// the base); one leave-one-out pass drops the single worst point when its residual
// against the plane of the others exceeds `outlier_threshold` (robust to one outlier);
// the slopes (a, b) are low-pass filtered (time constant `filter_time`) and clamped to
// `max_inclination`. With fewer than three footholds, or footholds that span no area
// (collinear: trot diagonals), the previous estimate is kept.
//
// Conventions: the normal n = (-a, -b, 1) / |.| points up. Roll and pitch of the terrain
// in a frame F (H, or a swing heading frame) are the angles with Ry(pitch) Rx(roll) e_z =
// F_n (common/rotation.hpp's R = Rz Ry Rx with yaw 0): a plane rising along +x has
// pitch = -atan(slope) (nose up, as the base pitches when it is aligned with it).
#pragma once

#include <array>
#include <cstdint>

#include "common/types.hpp"

namespace wbc {

inline constexpr int kTerrainRing = 8;  ///< footholds kept (two trot strides) [-]

/// Tunables (robots/<name>/params.yaml, section `terrain`).
struct TerrainEstimatorParams {
  bool enabled = false;             ///< use the estimate in the controller (else flat, n = e_z)
  Scalar filter_time = 0.2;         ///< low-pass time constant of the slopes [s]
  Scalar outlier_threshold = 0.04;  ///< leave-one-out residual that rejects a foothold [m]
  Scalar max_inclination = 0.6;     ///< bound on the estimated inclination [rad]
  Scalar min_spread = 0.05;         ///< footholds must span at least this in both axes [m]
  Scalar trunk_alignment = 1.0;     ///< fraction of the terrain roll/pitch given to the trunk
                                    ///< orientation reference (§4.6) [-]
};

/// Result of one fit (also the raw output of fitTerrainPlane).
struct TerrainPlane {
  Scalar a = 0, b = 0, c = 0;  ///< z = a x + b y + c (W axes, relative to the base) [-, -, m]
  int used = 0;                ///< points in the final fit [-]
  int rejected = -1;           ///< index of the rejected outlier, -1 if none
};

/// Least-squares plane through `n` points (`n` <= kTerrainRing + 4) with one leave-one-out
/// outlier rejection (threshold [m]). false (and `out` untouched) if fewer than three
/// points or their xy spread is below `min_spread` [m] along the weaker principal axis.
bool fitTerrainPlane(const Vec3* points, int n, Scalar outlier_threshold, Scalar min_spread,
                     TerrainPlane& out);

/// Roll and pitch [rad] of a unit normal `F_n` given in frame F (see the header comment).
void terrainRollPitch(const Vec3& F_n, Scalar& roll, Scalar& pitch);

/// The estimate as the controller uses it.
struct TerrainEstimate {
  Vec3 W_n = Vec3::UnitZ();  ///< unit terrain normal in W axes
  Vec3 H_n = Vec3::UnitZ();  ///< the same in H
  Scalar roll = 0;           ///< terrain roll in H [rad]
  Scalar pitch = 0;          ///< terrain pitch in H [rad]
  Scalar slope_x = 0;        ///< filtered a (dz/dx in W) [-]
  Scalar slope_y = 0;        ///< filtered b (dz/dy in W) [-]
  bool valid = false;        ///< at least one fit succeeded since reset
  int points = 0;            ///< footholds in the last successful fit [-]
  int rejected_total = 0;    ///< outliers rejected since reset [-]
};

class TerrainEstimator {
 public:
  void configure(const TerrainEstimatorParams& p) { p_ = p; }
  /// Forgets every foothold; the estimate goes back to flat.
  void reset();
  /// One tick. `W_p_foot` feet relative to the base in W axes [m] (leg kinematics at the
  /// IMU orientation); `stance` which feet carry the robot now (the leg state machines);
  /// `yaw` of H [rad]; `dt` [s]. A foot entering stance is a touch-down: a new foothold.
  void update(Scalar dt, const std::array<Vec3, kNFeet>& W_p_foot,
              const std::array<bool, kNFeet>& stance, Scalar yaw);
  const TerrainEstimate& estimate() const { return est_; }
  /// Footholds currently held (for tests and telemetry) [-].
  int footholds() const;

 private:
  struct Entry {
    Vec3 W_p = Vec3::Zero();  ///< foothold relative to the base, W axes [m]
    std::int8_t leg = -1;     ///< leg index, -1 = empty
    bool on_ground = false;   ///< the leg still stands on it (refreshed every tick)
  };
  TerrainEstimatorParams p_{};
  std::array<Entry, kTerrainRing> ring_{};
  int next_ = 0;
  std::array<Vec3, kNFeet> W_p_prev_ = zeroArray<Vec3, kNFeet>();
  std::array<bool, kNFeet> stance_prev_{};
  bool first_ = true;
  TerrainEstimate est_{};
};

}  // namespace wbc
