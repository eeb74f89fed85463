// tests/can_vm — the joystick reader (firmware/app/operator/joystick.hpp) against
// the real kernel joystick driver: runs INSIDE the VM (run_can_vm.sh loads uinput
// and joydev). A virtual gamepad made with uinput (xpad-like axes and buttons)
// becomes /dev/input/js0 through joydev; sticks and buttons must reach the
// OperatorCommand, and destroying the device must be seen as a disconnect.
//
// Room: tests (guest side). May use anything; touches only /dev/uinput.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/input.h>
#include <linux/uinput.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "operator/joystick.hpp"

namespace wbc::op {
namespace {

class VirtualPad {
 public:
  bool create() {
    fd_ = ::open("/dev/uinput", O_WRONLY | O_NONBLOCK);
    if (fd_ < 0) return false;
    ioctl(fd_, UI_SET_EVBIT, EV_KEY);
    ioctl(fd_, UI_SET_EVBIT, EV_ABS);
    ioctl(fd_, UI_SET_EVBIT, EV_SYN);
    // joydev numbers buttons in key-code order: A 0, B 1, X(NORTH) 2, Y(WEST) 3, TL 4, TR 5
    for (int k : {BTN_SOUTH, BTN_EAST, BTN_NORTH, BTN_WEST, BTN_TL, BTN_TR})
      ioctl(fd_, UI_SET_KEYBIT, k);
    // and axes in code order: X 0, Y 1, Z 2, RX 3, RY 4, RZ 5 (the xpad layout)
    for (int a : {ABS_X, ABS_Y, ABS_Z, ABS_RX, ABS_RY, ABS_RZ}) {
      ioctl(fd_, UI_SET_ABSBIT, a);
      uinput_abs_setup abs{};
      abs.code = static_cast<__u16>(a);
      abs.absinfo.minimum = -32767;
      abs.absinfo.maximum = 32767;
      if (ioctl(fd_, UI_ABS_SETUP, &abs) != 0) return false;
    }
    uinput_setup setup{};
    setup.id.bustype = BUS_VIRTUAL;
    setup.id.vendor = 0x1234;
    setup.id.product = 0x5678;
    std::strncpy(setup.name, "wbc virtual gamepad", UINPUT_MAX_NAME_SIZE - 1);
    if (ioctl(fd_, UI_DEV_SETUP, &setup) != 0) return false;
    return ioctl(fd_, UI_DEV_CREATE) == 0;
  }
  void emit(int type, int code, int value) {
    input_event ev{};
    ev.type = static_cast<__u16>(type);
    ev.code = static_cast<__u16>(code);
    ev.value = value;
    ASSERT_EQ(write(fd_, &ev, sizeof ev), static_cast<ssize_t>(sizeof ev));
  }
  void sync() { emit(EV_SYN, SYN_REPORT, 0); }
  void destroy() {
    if (fd_ >= 0) {
      ioctl(fd_, UI_DEV_DESTROY);
      close(fd_);
    }
    fd_ = -1;
  }
  ~VirtualPad() { destroy(); }

 private:
  int fd_ = -1;
};

bool waitFor(const char* path, bool present) {
  for (int i = 0; i < 300; ++i) {
    struct stat st {};
    if ((stat(path, &st) == 0) == present) return true;
    usleep(10000);
  }
  return false;
}

/// Polls (10 ms apart, bounded) until `done` holds.
template <class F>
bool pollUntil(JoystickReader& js, double& now, OperatorCommand& out, F done) {
  for (int i = 0; i < 200; ++i) {
    now += 0.01;
    js.poll(now, out);
    if (done()) return true;
    usleep(10000);
  }
  return false;
}

TEST(JoystickVm, VirtualGamepadDrivesTheCommand) {
  VirtualPad pad;
  ASSERT_TRUE(pad.create()) << std::strerror(errno);
  ASSERT_TRUE(waitFor("/dev/input/js0", true)) << "joydev made no /dev/input/js0";
  JoystickReader js;
  const JoystickMapping map;  // defaults: the xpad layout
  int err = 0;
  ASSERT_TRUE(js.open("/dev/input/js0", map, err)) << std::strerror(err);
  js.reopen_period_s = 0;  // stays away once destroyed
  double now = 10.0;
  OperatorCommand out;
  js.poll(now, out);
  EXPECT_EQ(out.stamp, now);
  EXPECT_EQ(out.vx, 0);
  EXPECT_EQ(out.mode, ModeRequest::kNone);  // the INIT burst is no button press

  pad.emit(EV_ABS, ABS_Y, -32767);   // left stick full forward
  pad.emit(EV_ABS, ABS_X, 16384);    // half right
  pad.emit(EV_ABS, ABS_RX, -32767);  // right stick full left: turn left
  pad.sync();
  ASSERT_TRUE(pollUntil(js, now, out, [&] { return out.vx > 0 && out.wz > 0 && out.vy < 0; }));
  EXPECT_NEAR(out.vx, map.limits.vx_max, 1e-3);
  EXPECT_NEAR(out.vy, -0.5 * map.limits.vy_max, 0.01);
  EXPECT_NEAR(out.wz, map.limits.wz_max, 1e-3);

  pad.emit(EV_KEY, BTN_WEST, 1);  // joydev button 3: trot
  pad.sync();
  pad.emit(EV_KEY, BTN_WEST, 0);
  pad.emit(EV_KEY, BTN_SOUTH, 1);  // button 0: stand up
  pad.sync();
  bool stood = false;
  ASSERT_TRUE(pollUntil(js, now, out, [&] {
    stood = stood || out.mode == ModeRequest::kStandUp;
    return stood && out.gait == Gait::kTrot;
  }));
  js.poll(now + 0.01, out);
  EXPECT_EQ(out.mode, ModeRequest::kNone);  // one request per press
  EXPECT_EQ(js.stats().invalid, 0u);

  const double last_connected = now + 0.01;
  pad.destroy();  // unplugged
  ASSERT_TRUE(waitFor("/dev/input/js0", false));
  now = last_connected;
  ASSERT_TRUE(pollUntil(js, now, out, [&] { return !js.connected(); }));
  EXPECT_EQ(js.stats().disconnects, 1u);
  EXPECT_EQ(js.stats().last_errno, ENODEV);
  EXPECT_EQ(out.vx, 0);
  EXPECT_EQ(out.wz, 0);
  const double frozen = out.stamp;
  EXPECT_LT(frozen, now);  // the stamp stopped: the controller's watchdog stops walking
  js.poll(now + 1.0, out);
  EXPECT_EQ(out.stamp, frozen);
}

}  // namespace
}  // namespace wbc::op
