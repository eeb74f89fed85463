// firmware/estimation — terrain estimator (see terrain_estimator.hpp).
#include "estimation/terrain_estimator.hpp"

#include <cmath>

#include "common/rotation.hpp"

namespace wbc {

namespace {

constexpr int kMaxPoints = kTerrainRing + kNFeet;

/// Least squares z = a x + b y + c over points[0..n) except `skip` (-1: none), on centred
/// coordinates (the 2x2 normal equations of the slopes, then c from the means). false if
/// fewer than three points or the xy scatter's weaker principal standard deviation is below
/// min_spread / 2 (two points min_spread apart have that deviation).
bool planeLs(const Vec3* pts, int n, int skip, Scalar min_spread, Scalar& a, Scalar& b, Scalar& c) {
  int m = 0;
  Vec3 mean = Vec3::Zero();
  for (int k = 0; k < n; ++k) {
    if (k == skip) continue;
    mean += pts[k];
    ++m;
  }
  if (m < 3) return false;
  mean /= Scalar(m);
  Scalar sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
  for (int k = 0; k < n; ++k) {
    if (k == skip) continue;
    const Vec3 d = pts[k] - mean;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
    sxz += d.x() * d.z();
    syz += d.y() * d.z();
  }
  // Weaker principal variance of the xy scatter: smaller eigenvalue of [sxx sxy; sxy syy]/m.
  const Scalar tr = (sxx + syy) / Scalar(m);
  const Scalar det = (sxx * syy - sxy * sxy) / (Scalar(m) * Scalar(m));
  const Scalar disc = std::sqrt(std::fmax(Scalar(0), tr * tr / 4 - det));
  const Scalar lambda_min = tr / 2 - disc;
  const Scalar half = min_spread / 2;
  if (!(lambda_min >= half * half) || !(std::abs(det) > Scalar(0))) return false;
  const Scalar D = sxx * syy - sxy * sxy;
  a = (syy * sxz - sxy * syz) / D;
  b = (sxx * syz - sxy * sxz) / D;
  c = mean.z() - a * mean.x() - b * mean.y();
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

}  // namespace

bool fitTerrainPlane(const Vec3* points, int n, Scalar outlier_threshold, Scalar min_spread,
                     TerrainPlane& out) {
  if (n > kMaxPoints) n = kMaxPoints;
  Scalar a = 0, b = 0, c = 0;
  if (!planeLs(points, n, -1, min_spread, a, b, c)) return false;
  TerrainPlane res;
  res.a = a;
  res.b = b;
  res.c = c;
  res.used = n;
  // One leave-one-out pass: the point farthest from the plane of the others. A plain
  // residual would be pulled towards the outlier by the outlier itself.
  if (n >= 4) {
    int worst = -1;
    Scalar worst_r = 0;
    Scalar wa = 0, wb = 0, wc = 0;
    for (int k = 0; k < n; ++k) {
      Scalar ka = 0, kb = 0, kc = 0;
      if (!planeLs(points, n, k, min_spread, ka, kb, kc)) continue;
      const Scalar r = std::abs(points[k].z() - (ka * points[k].x() + kb * points[k].y() + kc));
      if (r > worst_r) {
        worst_r = r;
        worst = k;
        wa = ka;
        wb = kb;
        wc = kc;
      }
    }
    if (worst >= 0 && worst_r > outlier_threshold) {
      res.a = wa;
      res.b = wb;
      res.c = wc;
      res.used = n - 1;
      res.rejected = worst;
    }
  }
  out = res;
  return true;
}

void terrainRollPitch(const Vec3& F_n, Scalar& roll, Scalar& pitch) {
  // Ry(p) Rx(r) e_z = (cos r sin p, -sin r, cos r cos p).
  roll = std::asin(std::fmax(Scalar(-1), std::fmin(Scalar(1), -F_n.y())));
  pitch = std::atan2(F_n.x(), F_n.z());
}

void TerrainEstimator::reset() {
  for (Entry& e : ring_) e = Entry{};
  next_ = 0;
  first_ = true;
  for (int i = 0; i < kNFeet; ++i) {
    W_p_prev_[i].setZero();
    stance_prev_[i] = false;
  }
  est_ = TerrainEstimate{};
}

int TerrainEstimator::footholds() const {
  int n = 0;
  for (const Entry& e : ring_) n += e.leg >= 0 ? 1 : 0;
  return n;
}

void TerrainEstimator::update(Scalar dt, const std::array<Vec3, kNFeet>& W_p_foot,
                              const std::array<bool, kNFeet>& stance, Scalar yaw) {
  // ---- base displacement from the feet that stayed on the ground (leg odometry) ----
  // A foot at rest in the world seen from the base moves by minus the base displacement
  // (W axes are inertial, so base rotation does not enter).
  Vec3 d = Vec3::Zero();
  int nd = 0;
  if (!first_) {
    for (int i = 0; i < kNFeet; ++i) {
      if (stance[i] && stance_prev_[i]) {
        d += W_p_foot[i] - W_p_prev_[i];
        ++nd;
      }
    }
  }
  if (nd > 0) d /= Scalar(nd);
  first_ = false;

  for (Entry& e : ring_) {
    if (e.leg < 0) continue;
    const int i = e.leg;
    if (e.on_ground && stance[i]) {
      e.W_p = W_p_foot[i];  // still standing on it: the measurement itself
    } else {
      e.on_ground = false;  // lifted off: the foothold stays in the world
      e.W_p += d;
    }
  }
  for (int i = 0; i < kNFeet; ++i) {
    if (stance[i] && !stance_prev_[i]) {  // touch-down: a new foothold
      for (Entry& e : ring_)
        if (e.leg == i) e.on_ground = false;
      Entry& e = ring_[static_cast<std::size_t>(next_)];
      e.W_p = W_p_foot[i];
      e.leg = static_cast<std::int8_t>(i);
      e.on_ground = true;
      next_ = (next_ + 1) % kTerrainRing;
    }
    W_p_prev_[i] = W_p_foot[i];
    stance_prev_[i] = stance[i];
  }

  // ---- plane fit, filter, bound ----
  std::array<Vec3, kTerrainRing> pts{};
  int n = 0;
  for (const Entry& e : ring_)
    if (e.leg >= 0) pts[static_cast<std::size_t>(n++)] = e.W_p;
  TerrainPlane pl;
  if (fitTerrainPlane(pts.data(), n, p_.outlier_threshold, p_.min_spread, pl)) {
    if (pl.rejected >= 0) ++est_.rejected_total;
    est_.points = pl.used;
    if (!est_.valid) {
      est_.slope_x = pl.a;
      est_.slope_y = pl.b;
      est_.valid = true;
    } else {
      const Scalar alpha = p_.filter_time > 0 ? dt / (p_.filter_time + dt) : Scalar(1);
      est_.slope_x += alpha * (pl.a - est_.slope_x);
      est_.slope_y += alpha * (pl.b - est_.slope_y);
    }
    const Scalar s = std::hypot(est_.slope_x, est_.slope_y);
    const Scalar s_max = std::tan(p_.max_inclination);
    if (s > s_max) {
      est_.slope_x *= s_max / s;
      est_.slope_y *= s_max / s;
    }
  }
  est_.W_n = Vec3(-est_.slope_x, -est_.slope_y, 1).normalized();
  est_.H_n = rotZ(-yaw) * est_.W_n;
  terrainRollPitch(est_.H_n, est_.roll, est_.pitch);
}

}  // namespace wbc
