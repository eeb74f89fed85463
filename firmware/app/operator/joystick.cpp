// firmware/app/operator — Linux joystick reader (see joystick.hpp).
//
// Room: firmware/app. std + POSIX; no heap, no exceptions.
#include "operator/joystick.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/joystick.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "operator/udp_command.hpp"

namespace wbc::op {

static_assert(sizeof(js_event) == 8, "struct js_event layout");

const char* toString(JsDecode d) {
  switch (d) {
    case JsDecode::kOk:
      return "ok";
    case JsDecode::kBadSize:
      return "bad_size";
    case JsDecode::kBadType:
      return "bad_type";
    case JsDecode::kBadButtonValue:
      return "bad_button_value";
  }
  return "unknown";
}

JsDecode decodeJsEvent(const std::uint8_t* bytes, std::size_t n, JsEvent& out) {
  if (bytes == nullptr || n != sizeof(js_event)) return JsDecode::kBadSize;
  js_event k{};
  std::memcpy(&k, bytes, sizeof k);  // the driver's native layout
  const std::uint8_t type = k.type & static_cast<std::uint8_t>(~JS_EVENT_INIT);
  if (type != JS_EVENT_AXIS && type != JS_EVENT_BUTTON) return JsDecode::kBadType;
  if (type == JS_EVENT_BUTTON && k.value != 0 && k.value != 1) return JsDecode::kBadButtonValue;
  JsEvent e;
  e.time_ms = k.time;
  e.value = k.value;
  e.axis = type == JS_EVENT_AXIS;
  e.init = (k.type & JS_EVENT_INIT) != 0;
  e.number = k.number;
  out = e;
  return JsDecode::kOk;
}

JoystickReader::~JoystickReader() { close(); }

void JoystickReader::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool JoystickReader::open(const char* path, const JoystickMapping& map, int& errno_out) {
  close();
  map_ = map;
  errno_out = 0;
  if (path == nullptr || std::strlen(path) == 0 || std::strlen(path) >= sizeof path_) {
    errno_out = ENAMETOOLONG;
    path_[0] = '\0';
    return false;
  }
  std::memcpy(path_, path, std::strlen(path) + 1);
  const int fd = ::open(path_, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    errno_out = errno;
    stats_.last_errno = errno_out;
    return false;
  }
  fd_ = fd;
  ever_connected_ = true;
  return true;
}

void JoystickReader::disconnect(int err) {
  ::close(fd_);
  fd_ = -1;
  ++stats_.disconnects;
  stats_.last_errno = err;
  axes_.fill(0.f);  // a lost stick is a centred stick
  buttons_.fill(false);
  pending_mode_ = ModeRequest::kNone;
}

void JoystickReader::apply(const JsEvent& e) {
  if (e.axis) {
    if (e.number >= kMaxAxes) {
      ++stats_.ignored;
      return;
    }
    float v = static_cast<float>(e.value) / 32767.f;
    v = std::fmax(-1.f, std::fmin(1.f, v));  // -32768 maps to -1 too
    axes_[e.number] = std::fabs(v) < map_.deadzone ? 0.f : v;
    return;
  }
  if (e.number >= kMaxButtons) {
    ++stats_.ignored;
    return;
  }
  const bool pressed = e.value != 0;
  const bool edge = pressed && !buttons_[e.number] && !e.init;  // INIT state is no press
  buttons_[e.number] = pressed;
  if (!edge) return;
  const int b = e.number;
  ModeRequest m = ModeRequest::kNone;
  if (b == map_.button_damp)
    m = ModeRequest::kDamp;
  else if (b == map_.button_stand_down)
    m = ModeRequest::kStandDown;
  else if (b == map_.button_stand_up)
    m = ModeRequest::kStandUp;
  if (modePriority(m) > modePriority(pending_mode_)) pending_mode_ = m;
  if (b == map_.button_trot)
    gait_ = Gait::kTrot;
  else if (b == map_.button_crawl)
    gait_ = Gait::kCrawl;
  else if (b == map_.button_stand_gait)
    gait_ = Gait::kStand;
}

void JoystickReader::poll(double now, OperatorCommand& out) {
  if (fd_ < 0 && path_[0] != '\0' && reopen_period_s > 0 &&
      now - last_attempt_ >= reopen_period_s) {
    last_attempt_ = now;
    const int fd = ::open(path_, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) {
      fd_ = fd;
      ++stats_.reopens;
      ever_connected_ = true;
    }
  }
  for (int i = 0; fd_ >= 0 && i < kMaxEventsPerPoll; ++i) {
    std::uint8_t buf[sizeof(js_event)];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR) continue;
      disconnect(errno);  // ENODEV when the joystick is unplugged
      break;
    }
    if (n == 0) {  // EOF: the device (or a pipe standing in for it) is gone
      disconnect(0);
      break;
    }
    ++stats_.events;
    JsEvent e;
    if (decodeJsEvent(buf, static_cast<std::size_t>(n), e) != JsDecode::kOk) {
      ++stats_.invalid;
      continue;
    }
    apply(e);
  }
  if (fd_ >= 0) last_connected_ = now;
  const auto stick = [&](int axis, bool invert, float limit) {
    const float v = this->axis(axis);
    return static_cast<Scalar>((invert ? -v : v) * limit);
  };
  OperatorCommand c;
  if (fd_ >= 0) {
    c.vx = stick(map_.axis_vx, map_.invert_vx, map_.limits.vx_max);
    c.vy = stick(map_.axis_vy, map_.invert_vy, map_.limits.vy_max);
    c.wz = stick(map_.axis_wz, map_.invert_wz, map_.limits.wz_max);
  }
  c.gait = gait_;
  c.mode = pending_mode_;
  pending_mode_ = ModeRequest::kNone;
  c.stamp = ever_connected_ ? last_connected_ : -std::numeric_limits<double>::infinity();
  out = c;
}

}  // namespace wbc::op
