// firmware/app/operator — Linux joystick input (/dev/input/js*, struct js_event
// of linux/joystick.h) mapped to wbc::OperatorCommand: sticks to the base twist
// (scaled to the command limits, with a dead zone), buttons to mode requests
// (on press, once) and gait selection. Non-blocking; a device that goes away
// (read() fails with ENODEV, or EOF) is detected: the command stamp freezes, so
// the controller's command watchdog stops the robot walking, and the velocities
// drop to zero. The reader re-opens the device at most once per reopen_period_s.
//
// Room: firmware/app (operator input; host + aarch64). std + POSIX: no heap, no
// exceptions. poll() once per tick, bounded (kMaxEventsPerPoll).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "common/command.hpp"
#include "operator/command_packet.hpp"

namespace wbc::op {

/// One decoded struct js_event (8 bytes: u32 time [ms], s16 value, u8 type, u8 number).
struct JsEvent {
  std::uint32_t time_ms = 0;  ///< driver timestamp [ms]
  std::int16_t value = 0;     ///< axis: -32767..32767; button: 0/1
  bool axis = false;          ///< JS_EVENT_AXIS (else JS_EVENT_BUTTON)
  bool init = false;          ///< JS_EVENT_INIT: initial state sent on open
  std::uint8_t number = 0;    ///< axis or button index
};

enum class JsDecode : std::uint8_t { kOk = 0, kBadSize, kBadType, kBadButtonValue };
const char* toString(JsDecode d);

/// Decodes one event; `out` is written only on kOk. Type must be AXIS or BUTTON
/// (optionally | INIT); a button value must be 0 or 1.
JsDecode decodeJsEvent(const std::uint8_t* bytes, std::size_t n, JsEvent& out);

inline constexpr int kMaxAxes = 16;
inline constexpr int kMaxButtons = 32;

/// Which stick and button does what. -1 = unused. Defaults: a common gamepad
/// (xpad layout): left stick y -> vx, left stick x -> vy, right stick x -> wz.
struct JoystickMapping {
  int axis_vx = 1, axis_vy = 0, axis_wz = 3;
  bool invert_vx = true, invert_vy = true, invert_wz = true;  ///< stick up/left is negative
  float deadzone = 0.08f;  ///< |normalised axis| below this is 0 [-]
  int button_stand_up = 0, button_stand_down = 1, button_damp = 2;
  int button_trot = 3, button_crawl = 4, button_stand_gait = 5;
  CommandLimits limits{};  ///< full stick = the limit
};

struct JoystickStats {
  std::uint64_t events = 0;
  std::uint64_t invalid = 0;  ///< events that failed decodeJsEvent
  std::uint64_t ignored = 0;  ///< valid events for axes/buttons beyond the arrays
  std::uint64_t disconnects = 0;
  std::uint64_t reopens = 0;
  int last_errno = 0;
};

class JoystickReader {
 public:
  JoystickReader() = default;
  ~JoystickReader();
  JoystickReader(const JoystickReader&) = delete;
  JoystickReader& operator=(const JoystickReader&) = delete;

  /// Opens `path` (copied, < 64 bytes) non-blocking. False with errno_out on failure;
  /// the path is kept so poll() retries later.
  bool open(const char* path, const JoystickMapping& map, int& errno_out);
  void close();
  bool connected() const { return fd_ >= 0; }

  /// Reads pending events (at most kMaxEventsPerPoll) and writes the command. `now`
  /// [s] is the caller's clock: while connected out.stamp = now; once disconnected
  /// the stamp stays at the last connected poll and vx = vy = wz = 0.
  void poll(double now, OperatorCommand& out);
  const JoystickStats& stats() const { return stats_; }
  /// Normalised axis value [-1, 1] after the dead zone, 0 for unknown axes.
  float axis(int i) const { return i >= 0 && i < kMaxAxes ? axes_[i] : 0.f; }
  bool button(int i) const { return i >= 0 && i < kMaxButtons && buttons_[i]; }

  static constexpr int kMaxEventsPerPoll = 64;
  double reopen_period_s = 1.0;  ///< retry interval after a disconnect [s]; <= 0: never

  /// Applies one event to the state (mode requests on press). Exposed for tests/fuzzing.
  void apply(const JsEvent& e);

 private:
  void disconnect(int err);
  int fd_ = -1;
  char path_[64] = {};
  JoystickMapping map_{};
  JoystickStats stats_{};
  std::array<float, kMaxAxes> axes_{};
  std::array<bool, kMaxButtons> buttons_{};
  Gait gait_ = Gait::kStand;
  ModeRequest pending_mode_ = ModeRequest::kNone;
  double last_connected_ = 0;
  double last_attempt_ = 0;
  bool ever_connected_ = false;
};

}  // namespace wbc::op
