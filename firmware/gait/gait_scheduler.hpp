// firmware/gait — the gait scheduler (paper §3.1, Fig. 4).
//
// Room: firmware core (tick path). A gait is a timed footstep sequence: one
// clock phase in [0, 1) for the cycle, a duty factor and a lift-off phase per
// leg. The clock is haptically synchronised: it does not advance into a lift-off
// while a leg that must then carry the robot has not touched down yet (late
// touch-down on rough terrain delays the cycle instead of dropping the robot).
// Gait switches (crawl <-> trot <-> stand) happen at an instant when all four
// feet are in stance, so they are seamless (§5: crawl -> trot at ~15 s).
#pragma once

#include <array>

#include "common/command.hpp"
#include "common/types.hpp"
#include "controller/params.hpp"

namespace wbc {

struct GaitSchedulerOutput {
  std::array<bool, kNumLegs> liftoff{};  ///< lift this leg off now (one tick)
  std::array<Scalar, kNumLegs>
      time_to_liftoff{};     ///< scheduled time to the next lift-off [s]; <0: none
  Gait gait = Gait::kStand;  ///< gait in effect
  Scalar phase = 0;          ///< cycle phase [0, 1)
  bool held = false;         ///< the clock waited for a late touch-down this tick
};

class GaitScheduler {
 public:
  /// `unload_time` [s]: how long before a lift-off the leg starts unloading (§4.2); the
  /// legs that will carry the robot must be down for that whole time.
  void configure(const GaitParams& trot, const GaitParams& crawl, Scalar unload_time = 0) {
    trot_ = trot;
    crawl_ = crawl;
    unload_time_ = unload_time;
  }
  void reset() {
    gait_ = Gait::kStand;
    phase_ = 0;
  }
  /// Advances the clock by dt [s]. `requested` is the operator's gait; `stance`
  /// the legs actually in stance now (from the leg state machines).
  void update(Scalar dt, Gait requested, const std::array<bool, kNumLegs>& stance,
              GaitSchedulerOutput& out);

  Gait gait() const { return gait_; }
  /// Sets the trot's swing frequency f_sw [Hz] (rough-terrain timing, issue 8); the clock's
  /// phase is kept, so the next lift-offs come at the new rate.
  void setTrotFrequency(Scalar f_sw) { trot_.swing_frequency = f_sw; }
  /// Sets the trot's swing frequency f_sw [Hz] and duty factor [-] (rough-terrain timing,
  /// issue 8). The phase is kept and a swing window still starts at its lift-off phase,
  /// so lift-offs stay where they were; a duty above 0.5 gives each diagonal switch a
  /// four-feet phase of (2 D - 1) / 2 of the cycle.
  void setTrotTiming(Scalar f_sw, Scalar duty) {
    trot_.swing_frequency = f_sw;
    trot_.duty_factor = duty;
  }
  /// Parameters of a walking gait (trot or crawl).
  const GaitParams& params(Gait g) const { return g == Gait::kCrawl ? crawl_ : trot_; }

 private:
  /// Scheduled to be in swing at phase `phi` in gait `g`?
  bool scheduledSwing(Gait g, int leg, Scalar phi) const;
  Scalar cycleTime(Gait g) const;

  GaitParams trot_{};
  GaitParams crawl_{};
  Scalar unload_time_ = 0;
  Gait gait_ = Gait::kStand;
  Scalar phase_ = 0;
};

}  // namespace wbc
