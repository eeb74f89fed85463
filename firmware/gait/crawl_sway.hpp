// firmware/gait — the crawl's lateral sway (issue 8, §6; not in the paper).
//
// Room: firmware core (tick path). Header-only pure function, no heap, no exceptions.
// In a crawl every support triangle has the nominal CoM on one of its edges (a diagonal),
// so the base balances on that diagonal and tips towards the swinging corner (tests/suite/README.md
// "Rough-ground crawl apex"). The CoM cannot be moved into the triangle after the lift-off:
// to accelerate away from the edge the centre of pressure must lie on the far side of the
// CoM, outside the triangle. A periodic sway can: for a CoM moving as y = -A sin(2 pi phi)
// the centre of pressure of the linear inverted pendulum is y (1 + (2 pi f)^2 h / g), in
// phase with it, so it sits on the side of the legs that stay down for the whole swing
// and crosses a diagonal only when the support switches across it. The sway is the first
// harmonic, over the cycle, of the swinging legs' sides: for HyQ's and ANYmal's sequence
// (LH, LF, RH, RF) the base sways right while the left legs swing and left while the right
// ones do, zero at the switches LF -> RH and RF -> LH. Kinematic only: no CoM estimate.
#pragma once

#include <cmath>

#include "common/types.hpp"
#include "controller/params.hpp"

namespace wbc {

inline constexpr Scalar kCrawlSwayTwoPi = Scalar(6.283185307179586);  ///< one cycle [rad]

/// The sway's shape for a gait: the first harmonic of side(t) = +1 while a left leg (LF, LH)
/// swings, -1 for a right one (each swing window taken at its middle), side ~ C cos(2 pi phi)
/// + S sin(2 pi phi), and its norm. Depends on the gait only (the WPG keeps it from configure()).
struct CrawlSwayShape {
  Scalar C = 0, S = 0, norm = 0;
  bool valid() const { return norm > Scalar(1e-3); }  ///< false: no left/right harmonic
};

inline CrawlSwayShape crawlSwayShape(const GaitParams& g) {
  CrawlSwayShape k;
  for (int i = 0; i < kNumLegs; ++i) {
    const Scalar side = (i == 0 || i == 2) ? Scalar(1) : Scalar(-1);
    const Scalar mid = g.liftoff_phase[i] + (1 - g.duty_factor) / 2;
    k.C += side * std::cos(kCrawlSwayTwoPi * mid);
    k.S += side * std::sin(kCrawlSwayTwoPi * mid);
  }
  k.norm = std::sqrt(k.C * k.C + k.S * k.S);
  return k;
}

/// Lateral base sway of shape `k` at cycle phase `phase` [-] (periodic: any real phase, 1 is
/// a cycle): the offset `y` [m] of the base from the feet's pattern along y of H (left), and
/// its rate per unit of phase `dy_dphase` [m] (times the cycle frequency f_sw (1 - duty) for
/// m/s). `amplitude` [m] is the offset's peak. Returns false (zero) for a shape without a
/// left/right harmonic (both sides swing symmetrically in time) or amplitude <= 0.
inline bool crawlSway(const CrawlSwayShape& k, Scalar phase, Scalar amplitude, Scalar& y,
                      Scalar& dy_dphase) {
  y = 0;
  dy_dphase = 0;
  if (!k.valid() || !(amplitude > 0)) return false;
  const Scalar c = std::cos(kCrawlSwayTwoPi * phase), s = std::sin(kCrawlSwayTwoPi * phase);
  // Away from the swinging side: -amplitude x the unit first harmonic.
  y = -amplitude * (k.C * c + k.S * s) / k.norm;
  dy_dphase = -amplitude * kCrawlSwayTwoPi * (k.S * c - k.C * s) / k.norm;
  return true;
}

/// The same for gait `g` (its shape computed here).
inline bool crawlSway(const GaitParams& g, Scalar phase, Scalar amplitude, Scalar& y,
                      Scalar& dy_dphase) {
  return crawlSway(crawlSwayShape(g), phase, amplitude, y, dy_dphase);
}

}  // namespace wbc
