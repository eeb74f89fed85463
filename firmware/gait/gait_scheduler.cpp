#include "gait/gait_scheduler.hpp"

#include <cmath>

namespace wbc {

namespace {
Scalar wrap01(Scalar x) {
  x = x - std::floor(x);
  return x >= Scalar(1) ? Scalar(0) : x;
}
}  // namespace

Scalar GaitScheduler::cycleTime(Gait g) const {
  const GaitParams& p = params(g);
  // a swing lasts T_sw = 1/f_sw and covers (1 - duty) of the cycle
  return Scalar(1) / (p.swing_frequency * (Scalar(1) - p.duty_factor));
}

bool GaitScheduler::scheduledSwing(Gait g, int leg, Scalar phi) const {
  if (g == Gait::kStand) return false;
  const GaitParams& p = params(g);
  return wrap01(phi - p.liftoff_phase[leg]) < (Scalar(1) - p.duty_factor);
}

void GaitScheduler::update(Scalar dt, Gait requested, const std::array<bool, kNumLegs>& stance,
                           GaitSchedulerOutput& out) {
  out.liftoff.fill(false);
  out.held = false;
  const bool all_stance = stance[0] && stance[1] && stance[2] && stance[3];

  // Stopping (or a gait switch from stance) is only done with all feet down.
  if (requested != gait_ && all_stance) {
    if (requested == Gait::kStand) {
      gait_ = Gait::kStand;
    } else if (gait_ == Gait::kStand) {
      // Start walking: put the clock just before the first lift-off of the new gait,
      // so the leg to swing has the unloading ramp time (§4.2).
      gait_ = requested;
      const GaitParams& p = params(gait_);
      Scalar first = p.liftoff_phase[0];
      for (int i = 1; i < kNumLegs; ++i) first = std::fmin(first, p.liftoff_phase[i]);
      phase_ = wrap01(first - Scalar(0.1) / cycleTime(gait_));
    } else {
      // Walking -> walking: switch at the next lift-off instant. Find the leg the
      // current gait lifts next and continue the new gait from that leg's lift-off.
      const Scalar next_phi = wrap01(phase_ + dt / cycleTime(gait_));
      for (int i = 0; i < kNumLegs; ++i) {
        if (!scheduledSwing(gait_, i, phase_) && scheduledSwing(gait_, i, next_phi)) {
          gait_ = requested;
          phase_ = wrap01(params(gait_).liftoff_phase[i] - dt / cycleTime(gait_));
          break;
        }
      }
    }
  }
  out.gait = gait_;
  if (gait_ == Gait::kStand) {
    out.time_to_liftoff.fill(Scalar(-1));
    out.phase = phase_;
    return;
  }

  const Scalar T = cycleTime(gait_);
  const Scalar next = wrap01(phase_ + dt / T);
  // Would the clock enter the unloading window of a lift-off while a leg scheduled to
  // carry the robot after that lift-off is still in the air? Look ahead by the unloading
  // time: the phase at which the lift-off happens is `ahead`.
  const Scalar ahead = wrap01(next + unload_time_ / T);
  bool entering = false;
  bool blocked = false;
  for (int i = 0; i < kNumLegs; ++i) {
    const bool lifts = !scheduledSwing(gait_, i, phase_) && scheduledSwing(gait_, i, next);
    const bool lifts_soon = !scheduledSwing(gait_, i, wrap01(phase_ + unload_time_ / T)) &&
                            scheduledSwing(gait_, i, ahead);
    entering = entering || lifts || lifts_soon;
    if (!scheduledSwing(gait_, i, ahead) && !stance[i]) blocked = true;
  }
  if (entering && blocked) {
    out.held = true;  // hold the clock (haptic synchronisation)
  } else {
    for (int i = 0; i < kNumLegs; ++i)
      out.liftoff[i] = !scheduledSwing(gait_, i, phase_) && scheduledSwing(gait_, i, next);
    phase_ = next;
  }
  const GaitParams& p = params(gait_);
  for (int i = 0; i < kNumLegs; ++i) {
    out.time_to_liftoff[i] =
        scheduledSwing(gait_, i, phase_) ? Scalar(-1) : wrap01(p.liftoff_phase[i] - phase_) * T;
  }
  out.phase = phase_;
}

}  // namespace wbc
