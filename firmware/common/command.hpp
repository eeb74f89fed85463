// firmware/common — the operator command (joypad, UDP socket, scenario file).
//
// Room: firmware core. Plain data; limiting and rate limiting happen in the
// controller's command shaper, never in the producer.
#pragma once

#include <cstdint>

#include "common/types.hpp"

namespace wbc {

enum class Gait : std::uint8_t { kStand = 0, kCrawl = 1, kTrot = 2 };

enum class ModeRequest : std::uint8_t {
  kNone = 0,       ///< keep the current mode
  kStandUp = 1,    ///< idle/damping -> stand up -> active
  kStandDown = 2,  ///< active -> stand down -> damping
  kDamp = 3,       ///< go to joint damping now
};

/// What the operator asks for. Units in each field; all in the horizontal frame H.
struct OperatorCommand {
  Scalar vx = 0;      ///< desired forward base velocity in H [m/s]
  Scalar vy = 0;      ///< desired lateral base velocity in H [m/s]
  Scalar wz = 0;      ///< desired yaw rate [rad/s]
  Scalar roll = 0;    ///< desired base roll [rad]
  Scalar pitch = 0;   ///< desired base pitch [rad]
  Scalar yaw = 0;     ///< desired base yaw offset on top of the integrated yaw rate [rad]
  Scalar height = 0;  ///< desired base height above the stance feet [m]; 0 = robot nominal
  Gait gait = Gait::kStand;
  ModeRequest mode = ModeRequest::kNone;
  double stamp = 0;  ///< time the command was produced [s] (for the command timeout)
};

}  // namespace wbc
