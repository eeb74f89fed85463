// firmware/controller — operator command limiting and rate limiting.
//
// Room: firmware core (tick path). Whatever the joypad, UDP socket or scenario
// says, the controller only ever sees commands inside the parameter limits and
// changing no faster than the rate limits. The yaw reference integrates the
// commanded yaw rate (plus the operator's yaw offset).
#pragma once

#include <cmath>

#include "common/command.hpp"
#include "common/types.hpp"
#include "controller/params.hpp"

namespace wbc {

struct ShapedCommand {
  Vec2 H_v = Vec2::Zero();     ///< base velocity in H [m/s]
  Scalar wz = 0;               ///< yaw rate [rad/s]
  Scalar roll = 0;             ///< [rad]
  Scalar pitch = 0;            ///< [rad]
  Scalar yaw_offset = 0;       ///< [rad]
  Scalar yaw_integrated = 0;   ///< integral of wz since activation [rad]
  Scalar roll_rate = 0;        ///< d roll / dt of the shaped reference [rad/s]
  Scalar pitch_rate = 0;       ///< d pitch / dt of the shaped reference [rad/s]
  Scalar yaw_offset_rate = 0;  ///< d yaw_offset / dt of the shaped reference [rad/s]
  Scalar height = 0;           ///< [m]
  Gait gait = Gait::kStand;
};

class CommandShaper {
 public:
  void configure(const ControllerParams& p) { p_ = &p; }
  /// Restart from rest at yaw `yaw0` [rad] and height `height0` [m].
  void reset(Scalar yaw0, Scalar height0) {
    s_ = ShapedCommand{};
    s_.yaw_integrated = yaw0;
    s_.height = height0;
  }
  /// `stop` forces zero twist and the stand gait (command timeout).
  void update(const OperatorCommand& c, Scalar dt, bool stop) {
    const ControllerParams& p = *p_;
    const bool finite = std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.wz) &&
                        std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.yaw) &&
                        std::isfinite(c.height);
    const bool hold = stop || !finite;  // a NaN command is treated as "stop", never applied
    const Scalar vx = hold ? 0 : clamp(c.vx, p.vx_max);
    const Scalar vy = hold ? 0 : clamp(c.vy, p.vy_max);
    const Scalar wz = hold ? 0 : clamp(c.wz, p.wz_max);
    s_.H_v.x() = rate(s_.H_v.x(), vx, p.lin_acc_max * dt);
    s_.H_v.y() = rate(s_.H_v.y(), vy, p.lin_acc_max * dt);
    s_.wz = rate(s_.wz, wz, p.yaw_acc_max * dt);
    s_.yaw_integrated += s_.wz * dt;
    s_.roll_rate = s_.pitch_rate = s_.yaw_offset_rate = 0;
    if (!finite) return;
    // The rates of the orientation reference feed the orientation task forward (eq. 8,
    // omega_d) and the stance references; without them the trunk lags a ramp by Kd/Kp.
    const Scalar roll = rate(s_.roll, clamp(c.roll, p.roll_max), p.angle_rate_max * dt);
    const Scalar pitch = rate(s_.pitch, clamp(c.pitch, p.pitch_max), p.angle_rate_max * dt);
    const Scalar yaw_offset =
        rate(s_.yaw_offset, clamp(c.yaw, p.yaw_offset_max), p.angle_rate_max * dt);
    if (dt > 0) {
      s_.roll_rate = (roll - s_.roll) / dt;
      s_.pitch_rate = (pitch - s_.pitch) / dt;
      s_.yaw_offset_rate = (yaw_offset - s_.yaw_offset) / dt;
    }
    s_.roll = roll;
    s_.pitch = pitch;
    s_.yaw_offset = yaw_offset;
    const Scalar h_target = c.height > 0
                                ? std::fmin(p.height_max, std::fmax(p.height_min, c.height))
                                : p.nominal_height;
    s_.height = rate(s_.height, h_target, p.height_rate_max * dt);
    s_.gait = stop ? Gait::kStand : c.gait;
  }
  const ShapedCommand& shaped() const { return s_; }

 private:
  static Scalar clamp(Scalar x, Scalar m) { return std::fmin(m, std::fmax(-m, x)); }
  static Scalar rate(Scalar from, Scalar to, Scalar step) {
    return from + std::fmin(step, std::fmax(-step, to - from));
  }
  const ControllerParams* p_ = nullptr;
  ShapedCommand s_{};
};

}  // namespace wbc
