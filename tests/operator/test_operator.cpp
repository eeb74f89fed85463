// tests/operator — operator input (firmware/app/operator): the UDP command packet
// against golden bytes made with Python's struct + zlib and against zlib's CRC-32,
// every validation rule, the UDP socket on loopback (counting, sequence, timeout,
// mode events), the wbc-command CLI end to end, and the joystick reader on a FIFO
// standing in for /dev/input/js0 (events in the kernel's struct js_event layout).
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/joystick.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#if WBC_TEST_HAVE_ZLIB
#include <zlib.h>
#endif

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "operator/command_packet.hpp"
#include "operator/joystick.hpp"
#include "operator/udp_command.hpp"

#ifndef WBC_COMMAND_EXE
#error "WBC_COMMAND_EXE must name the wbc-command binary"
#endif

namespace wbc::op {
namespace {

using Bytes = std::array<std::uint8_t, kPacketSize>;

// Python: struct.pack('<IHHII7fBBHI', 0x43434257, 1, 56, 0xDEADBEEF, 42, 0.25, -0.125, 0.5,
//   0.0625, -0.1, 0.2, 0.45, 2, 1, 0, 0) + struct.pack('<I', zlib.crc32(...))
const Bytes kGolden = {0x57, 0x42, 0x43, 0x43, 0x01, 0x00, 0x38, 0x00, 0xef, 0xbe, 0xad, 0xde,
                       0x2a, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3e, 0x00, 0x00, 0x00, 0xbe,
                       0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x80, 0x3d, 0xcd, 0xcc, 0xcc, 0xbd,
                       0xcd, 0xcc, 0x4c, 0x3e, 0x66, 0x66, 0xe6, 0x3e, 0x02, 0x01, 0x00, 0x00,
                       0x00, 0x00, 0x00, 0x00, 0x76, 0xc9, 0xab, 0x42};

CommandPacket goldenPacket() {
  CommandPacket p;
  p.session = 0xDEADBEEF;
  p.sequence = 42;
  p.vx = 0.25f;
  p.vy = -0.125f;
  p.wz = 0.5f;
  p.roll = 0.0625f;
  p.pitch = -0.1f;
  p.yaw = 0.2f;
  p.height = 0.45f;
  p.gait = 2;
  p.mode = 1;
  return p;
}

/// Re-seals bytes 0..51 (to test the checks behind the CRC; crc32 is checked below).
void reseal(Bytes& b) {
  const std::uint32_t c = wbc::op::crc32(b.data(), 52);
  for (int i = 0; i < 4; ++i) b[52 + i] = static_cast<std::uint8_t>(c >> (8 * i));
}
void putFloat(Bytes& b, int at, float f) {
  std::memcpy(b.data() + at, &f, 4);  // little-endian host
  reseal(b);
}

TEST(CommandPacket, Crc32IsZlibs) {
  const char* check = "123456789";
  EXPECT_EQ(wbc::op::crc32(reinterpret_cast<const std::uint8_t*>(check), 9), 0xCBF43926u);
  EXPECT_EQ(wbc::op::crc32(kGolden.data(), 52), 0x42abc976u);  // Python's zlib.crc32
#if WBC_TEST_HAVE_ZLIB
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    std::uint8_t buf[300];
    const std::size_t n = rng() % sizeof buf;
    for (std::size_t k = 0; k < n; ++k) buf[k] = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(wbc::op::crc32(buf, n), static_cast<std::uint32_t>(::crc32(0L, buf, n)));
  }
#endif
}

TEST(CommandPacket, GoldenBytes) {
  Bytes b;
  encodePacket(goldenPacket(), b);
  EXPECT_EQ(b, kGolden);
  CommandPacket p;
  ASSERT_EQ(decodePacket(kGolden.data(), kGolden.size(), CommandLimits{}, p), PacketError::kOk);
  EXPECT_EQ(p.session, 0xDEADBEEFu);
  EXPECT_EQ(p.sequence, 42u);
  EXPECT_EQ(p.vy, -0.125f);
  EXPECT_EQ(p.height, 0.45f);
  const OperatorCommand c = toCommand(p, 12.5);
  EXPECT_EQ(c.gait, Gait::kTrot);
  EXPECT_EQ(c.mode, ModeRequest::kStandUp);
  EXPECT_EQ(c.stamp, 12.5);
  EXPECT_NEAR(c.pitch, -0.1, 1e-7);
}

TEST(CommandPacket, EveryFieldIsChecked) {
  const CommandLimits lim;
  CommandPacket p;
  auto dec = [&](const Bytes& b) { return decodePacket(b.data(), b.size(), lim, p); };
  for (std::size_t n = 0; n < 100; ++n) {
    if (n == kPacketSize) continue;
    std::uint8_t buf[100] = {};
    std::memcpy(buf, kGolden.data(), std::min(n, kPacketSize));
    EXPECT_EQ(decodePacket(buf, n, lim, p), PacketError::kBadSize) << n;
  }
  Bytes b = kGolden;
  b[0] ^= 1;
  EXPECT_EQ(dec(b), PacketError::kBadMagic);
  b = kGolden;
  b[4] = 2;
  EXPECT_EQ(dec(b), PacketError::kBadVersion);
  b = kGolden;
  b[6] = 57;
  EXPECT_EQ(dec(b), PacketError::kBadLength);
  for (int byte = 8; byte < 56; ++byte) {  // any flipped bit past the header fails the CRC
    b = kGolden;
    b[byte] ^= 0x10;
    EXPECT_EQ(dec(b), PacketError::kBadCrc) << byte;
  }
  b = kGolden;
  b[46] = 1;
  reseal(b);
  EXPECT_EQ(dec(b), PacketError::kBadReserved);
  b = kGolden;
  b[50] = 1;
  reseal(b);
  EXPECT_EQ(dec(b), PacketError::kBadReserved);
  for (int at = 16; at <= 40; at += 4) {
    for (float bad :
         {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
          -std::numeric_limits<float>::infinity()}) {
      b = kGolden;
      putFloat(b, at, bad);
      EXPECT_EQ(dec(b), PacketError::kNotFinite) << at;
    }
  }
  // limits: exactly at the limit passes, the next float above fails
  const float maxima[] = {lim.vx_max,   lim.vy_max,    lim.wz_max,
                          lim.roll_max, lim.pitch_max, lim.yaw_offset_max};
  for (int k = 0; k < 6; ++k) {
    const int at = 16 + 4 * k;
    for (float sign : {1.f, -1.f}) {
      b = kGolden;
      putFloat(b, at, sign * maxima[k]);
      EXPECT_EQ(dec(b), PacketError::kOk) << at;
      putFloat(b, at, sign * std::nextafter(maxima[k], 10.f));
      EXPECT_EQ(dec(b), PacketError::kOutOfLimits) << at;
    }
  }
  for (float h : {0.f, lim.height_min, lim.height_max}) {
    b = kGolden;
    putFloat(b, 40, h);
    EXPECT_EQ(dec(b), PacketError::kOk) << h;
  }
  for (float h : {0.1f, -0.4f, std::nextafter(lim.height_max, 1.f)}) {
    b = kGolden;
    putFloat(b, 40, h);
    EXPECT_EQ(dec(b), PacketError::kOutOfLimits) << h;
  }
  b = kGolden;
  b[44] = 3;
  reseal(b);
  EXPECT_EQ(dec(b), PacketError::kBadGait);
  b = kGolden;
  b[45] = 4;
  reseal(b);
  EXPECT_EQ(dec(b), PacketError::kBadMode);
}

TEST(CommandPacket, SequenceGuard) {
  SequenceGuard g;
  EXPECT_TRUE(g.accept(1, 5));
  EXPECT_FALSE(g.accept(1, 5));  // repeat
  EXPECT_FALSE(g.accept(1, 4));  // older
  EXPECT_TRUE(g.accept(1, 6));
  EXPECT_TRUE(g.accept(2, 1));  // a new sender session starts over
  EXPECT_EQ(g.sessionChanges(), 1u);
  EXPECT_FALSE(g.accept(2, 1));
}

class UdpFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    UdpCommandConfig c;
    c.port = 0;
    c.timeout_s = 0.2;
    int err = 0;
    const char* why = nullptr;
    ASSERT_TRUE(src_.open(c, err, why)) << why << " " << err;
    tx_ = socket(AF_INET, SOCK_DGRAM, 0);
    to_.sin_family = AF_INET;
    to_.sin_port = htons(src_.port());
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  void TearDown() override { close(tx_); }
  void sendRaw(const void* p, std::size_t n) {
    ASSERT_EQ(sendto(tx_, p, n, 0, reinterpret_cast<sockaddr*>(&to_), sizeof to_),
              static_cast<ssize_t>(n));
  }
  void sendPacket(const CommandPacket& p) {
    Bytes b;
    encodePacket(p, b);
    sendRaw(b.data(), b.size());
  }
  /// Polls until `n` more datagrams were read (loopback delivers at once; bounded).
  bool pollFor(std::uint64_t n, double now, OperatorCommand& out) {
    const std::uint64_t target = src_.stats().datagrams + n;
    bool fresh = false;
    for (int i = 0; i < 1000 && src_.stats().datagrams < target; ++i) {
      fresh = src_.poll(now, out) || fresh;
      if (src_.stats().datagrams < target) usleep(1000);
    }
    return fresh;
  }
  UdpCommandSource src_;
  int tx_ = -1;
  sockaddr_in to_{};
};

TEST_F(UdpFixture, ValidInvalidStaleAndTimeout) {
  OperatorCommand out;
  EXPECT_FALSE(src_.poll(1.0, out));
  EXPECT_TRUE(src_.timedOut(1.0));  // nothing ever arrived
  EXPECT_TRUE(std::isinf(out.stamp) && out.stamp < 0);
  CommandPacket p = goldenPacket();
  p.mode = 0;
  sendPacket(p);
  EXPECT_TRUE(pollFor(1, 2.0, out));
  EXPECT_EQ(out.stamp, 2.0);
  EXPECT_NEAR(out.vx, 0.25, 1e-7);
  EXPECT_FALSE(src_.timedOut(2.1));
  // garbage, a replay, an older sequence, out of limits: all counted, none applied
  sendRaw("hello", 5);
  sendPacket(p);  // replay of sequence 42
  p.sequence = 41;
  sendPacket(p);
  p.sequence = 43;
  p.vx = 5.f;
  sendPacket(p);
  std::uint8_t big[200] = {};
  sendRaw(big, sizeof big);
  EXPECT_FALSE(pollFor(5, 2.1, out));
  EXPECT_EQ(out.stamp, 2.0);  // still the valid packet's time
  EXPECT_NEAR(out.vx, 0.25, 1e-7);
  const UdpCommandStats& s = src_.stats();
  EXPECT_EQ(s.valid, 1u);
  EXPECT_EQ(s.invalid, 5u);
  EXPECT_EQ(s.by_reason[static_cast<int>(PacketError::kBadSize)], 2u);
  EXPECT_EQ(s.by_reason[static_cast<int>(PacketError::kStaleSequence)], 2u);
  EXPECT_EQ(s.by_reason[static_cast<int>(PacketError::kOutOfLimits)], 1u);
  // no valid packet for longer than timeout_s: visible, twist zeroed, stamp kept old
  EXPECT_FALSE(src_.poll(2.3, out));
  EXPECT_TRUE(src_.timedOut(2.3));
  EXPECT_EQ(out.vx, 0);
  EXPECT_EQ(out.stamp, 2.0);
  EXPECT_EQ(src_.stats().timeouts, 1u);
  p.vx = 0.1f;
  p.sequence = 44;
  sendPacket(p);
  EXPECT_TRUE(pollFor(1, 3.0, out));
  EXPECT_FALSE(src_.timedOut(3.0));
  EXPECT_NEAR(out.vx, 0.1, 1e-7);
}

TEST_F(UdpFixture, ModeRequestsAreEventsAndTheSafestWins) {
  CommandPacket p = goldenPacket();
  p.mode = static_cast<std::uint8_t>(ModeRequest::kStandUp);
  sendPacket(p);
  OperatorCommand out;
  ASSERT_TRUE(pollFor(1, 1.0, out));
  EXPECT_EQ(out.mode, ModeRequest::kStandUp);
  src_.poll(1.01, out);
  EXPECT_EQ(out.mode, ModeRequest::kNone);  // once
  p.sequence = 43;
  p.mode = static_cast<std::uint8_t>(ModeRequest::kDamp);
  sendPacket(p);
  p.sequence = 44;
  p.mode = static_cast<std::uint8_t>(ModeRequest::kStandUp);
  sendPacket(p);
  usleep(20000);  // both queued: one poll reads both
  ASSERT_TRUE(src_.poll(1.02, out));
  EXPECT_EQ(src_.stats().valid, 3u);
  EXPECT_EQ(out.mode, ModeRequest::kDamp);  // damp came first, but it is the safer request
  src_.poll(1.03, out);
  EXPECT_EQ(out.mode, ModeRequest::kNone);
}

TEST(UdpCommand, OpenFailuresAreNamed) {
  UdpCommandSource s;
  UdpCommandConfig c;
  int err = 0;
  const char* why = nullptr;
  c.address = "localhost";  // not a dotted quad
  EXPECT_FALSE(s.open(c, err, why));
  EXPECT_EQ(err, EINVAL);
  c.address = "127.0.0.1";
  c.timeout_s = 0;
  EXPECT_FALSE(s.open(c, err, why));
  c.timeout_s = 0.1;
  c.port = 0;
  UdpCommandSource first;
  ASSERT_TRUE(first.open(c, err, why));
  c.port = first.port();
  EXPECT_FALSE(s.open(c, err, why));  // port in use
  EXPECT_EQ(err, EADDRINUSE);
  EXPECT_NE(std::strstr(why, "bind"), nullptr);
}

int runCli(const std::string& args) {
  const std::string cmd = std::string(WBC_COMMAND_EXE) + " " + args + " >/dev/null 2>&1";
  const int r = std::system(cmd.c_str());
  return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}

TEST_F(UdpFixture, WbcCommandCliEndToEnd) {
  const std::string port = std::to_string(src_.port());
  ASSERT_EQ(runCli("--port " + port +
                   " --vx 0.3 --vy -0.1 --wz 0.2 --gait trot --mode stand-up --count 5 "
                   "--rate 500 --session 7 --seq-start 100"),
            0);
  OperatorCommand out;
  pollFor(5, 1.0, out);
  EXPECT_EQ(src_.stats().valid, 5u);
  EXPECT_EQ(src_.stats().invalid, 0u);
  EXPECT_NEAR(out.vx, 0.3, 1e-6);
  EXPECT_NEAR(out.vy, -0.1, 1e-6);
  EXPECT_EQ(out.gait, Gait::kTrot);
  EXPECT_EQ(out.mode, ModeRequest::kStandUp);  // the first packet's event
  // the same session again from the start: stale, rejected
  ASSERT_EQ(runCli("--port " + port + " --count 2 --rate 500 --session 7 --seq-start 100"), 0);
  pollFor(2, 1.1, out);
  EXPECT_EQ(src_.stats().by_reason[static_cast<int>(PacketError::kStaleSequence)], 2u);
  // an out-of-limit command is sent (with a warning) and rejected by the firmware side
  ASSERT_EQ(runCli("--port " + port + " --vx 3 --session 8"), 0);
  pollFor(1, 1.2, out);
  EXPECT_EQ(src_.stats().by_reason[static_cast<int>(PacketError::kOutOfLimits)], 1u);
  // bad input: exit 2, nothing sent
  const std::uint64_t before = src_.stats().datagrams;
  EXPECT_EQ(runCli("--port " + port + " --vx nan"), 2);
  EXPECT_EQ(runCli("--port " + port + " --gait gallop"), 2);
  EXPECT_EQ(runCli("--port 70000"), 2);
  EXPECT_EQ(runCli("--port " + port + " --host localhost"), 2);
  EXPECT_EQ(runCli("--port " + port + " --count 1 --duration 1"), 2);
  EXPECT_EQ(runCli("--port " + port + " --duration -1"), 2);
  EXPECT_EQ(runCli("--bogus 1"), 2);
  usleep(20000);
  src_.poll(1.3, out);
  EXPECT_EQ(src_.stats().datagrams, before);
}

// ---- joystick ----

std::array<std::uint8_t, 8> jsBytes(std::uint8_t type, std::uint8_t number, std::int16_t value,
                                    std::uint32_t time_ms = 1000) {
  js_event k{};
  k.time = time_ms;
  k.type = type;
  k.number = number;
  k.value = value;
  std::array<std::uint8_t, 8> b;
  std::memcpy(b.data(), &k, 8);
  return b;
}

TEST(Joystick, DecodesTheKernelStruct) {
  JsEvent e;
  auto b = jsBytes(JS_EVENT_AXIS | JS_EVENT_INIT, 3, -1234, 777);
  ASSERT_EQ(decodeJsEvent(b.data(), 8, e), JsDecode::kOk);
  EXPECT_TRUE(e.axis && e.init);
  EXPECT_EQ(e.number, 3);
  EXPECT_EQ(e.value, -1234);
  EXPECT_EQ(e.time_ms, 777u);
  b = jsBytes(JS_EVENT_BUTTON, 5, 1);
  ASSERT_EQ(decodeJsEvent(b.data(), 8, e), JsDecode::kOk);
  EXPECT_FALSE(e.axis);
  EXPECT_EQ(decodeJsEvent(b.data(), 7, e), JsDecode::kBadSize);
  EXPECT_EQ(decodeJsEvent(nullptr, 8, e), JsDecode::kBadSize);
  b = jsBytes(0x04, 0, 0);
  EXPECT_EQ(decodeJsEvent(b.data(), 8, e), JsDecode::kBadType);
  b = jsBytes(JS_EVENT_AXIS | JS_EVENT_BUTTON, 0, 0);
  EXPECT_EQ(decodeJsEvent(b.data(), 8, e), JsDecode::kBadType);
  b = jsBytes(JS_EVENT_BUTTON, 0, 2);
  EXPECT_EQ(decodeJsEvent(b.data(), 8, e), JsDecode::kBadButtonValue);
}

class JoystickFifo : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = "/tmp/wbc_js_test_" + std::to_string(getpid());
    unlink(path_.c_str());
    ASSERT_EQ(mkfifo(path_.c_str(), 0600), 0);
    writer_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK);  // holds the FIFO open
    ASSERT_GE(writer_, 0);
    int err = 0;
    ASSERT_TRUE(js_.open(path_.c_str(), JoystickMapping{}, err)) << err;
  }
  void TearDown() override {
    if (writer_ >= 0) close(writer_);
    unlink(path_.c_str());
  }
  void event(std::uint8_t type, std::uint8_t number, std::int16_t value) {
    const auto b = jsBytes(type, number, value);
    ASSERT_EQ(write(writer_, b.data(), 8), 8);
  }
  std::string path_;
  int writer_ = -1;
  JoystickReader js_;
};

TEST_F(JoystickFifo, SticksButtonsAndDisconnect) {
  const JoystickMapping m;
  OperatorCommand out;
  js_.poll(1.0, out);
  EXPECT_EQ(out.stamp, 1.0);  // connected: fresh even without events
  EXPECT_EQ(out.vx, 0);
  event(JS_EVENT_AXIS, 1, -32767);               // left stick full up -> +vx_max
  event(JS_EVENT_AXIS, 0, 16384);                // left stick half right -> -vy
  event(JS_EVENT_AXIS, 3, 1000);                 // inside the dead zone
  event(JS_EVENT_BUTTON | JS_EVENT_INIT, 0, 1);  // initial state: held, not a press
  event(JS_EVENT_BUTTON, 3, 1);                  // trot
  js_.poll(1.01, out);
  EXPECT_NEAR(out.vx, m.limits.vx_max, 1e-6);
  EXPECT_NEAR(out.vy, -0.5 * m.limits.vy_max, 1e-3);
  EXPECT_EQ(out.wz, 0);
  EXPECT_EQ(out.gait, Gait::kTrot);
  EXPECT_EQ(out.mode, ModeRequest::kNone);
  event(JS_EVENT_BUTTON, 0, 0);
  event(JS_EVENT_BUTTON, 0, 1);  // a real press of stand-up
  js_.poll(1.02, out);
  EXPECT_EQ(out.mode, ModeRequest::kStandUp);
  js_.poll(1.03, out);
  EXPECT_EQ(out.mode, ModeRequest::kNone);  // once per press
  event(JS_EVENT_BUTTON, 0, 0);
  event(JS_EVENT_BUTTON, 0, 1);  // stand up and damp in one poll: damp wins
  event(JS_EVENT_BUTTON, 2, 1);
  js_.poll(1.04, out);
  EXPECT_EQ(out.mode, ModeRequest::kDamp);
  // junk is counted, unknown axes/buttons ignored
  event(0x40, 0, 0);
  event(JS_EVENT_AXIS, 40, 100);
  event(JS_EVENT_BUTTON, 200, 1);
  js_.poll(1.05, out);
  EXPECT_EQ(js_.stats().invalid, 1u);
  EXPECT_EQ(js_.stats().ignored, 2u);
  EXPECT_NEAR(out.vx, m.limits.vx_max, 1e-6);
  // unplugged: stamp freezes (the controller's watchdog stops walking), twist zero
  close(writer_);
  writer_ = -1;
  js_.reopen_period_s = 0;  // and it stays away
  js_.poll(1.06, out);
  EXPECT_FALSE(js_.connected());
  EXPECT_EQ(js_.stats().disconnects, 1u);
  EXPECT_EQ(out.vx, 0);
  EXPECT_EQ(out.stamp, 1.05);
  js_.poll(2.0, out);
  EXPECT_EQ(out.stamp, 1.05);
}

TEST_F(JoystickFifo, ReopensAfterTheDeviceComesBack) {
  OperatorCommand out;
  close(writer_);
  writer_ = -1;
  js_.reopen_period_s = 0.5;
  js_.poll(1.0, out);
  EXPECT_FALSE(js_.connected());
  writer_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(writer_, 0);
  js_.poll(1.2, out);  // too early for a retry (the disconnect poll did not try)
  js_.poll(1.6, out);
  EXPECT_TRUE(js_.connected());
  EXPECT_EQ(js_.stats().reopens, 1u);
  EXPECT_EQ(out.stamp, 1.6);
}

TEST(Joystick, MissingDeviceIsReported) {
  JoystickReader js;
  int err = 0;
  EXPECT_FALSE(js.open("/dev/input/js_wbc_none", JoystickMapping{}, err));
  EXPECT_EQ(err, ENOENT);
  OperatorCommand out;
  js.reopen_period_s = 0;
  js.poll(5.0, out);
  EXPECT_TRUE(std::isinf(out.stamp) && out.stamp < 0);  // never connected: timed out
  EXPECT_FALSE(js.open(std::string(100, 'x').c_str(), JoystickMapping{}, err));
}

}  // namespace
}  // namespace wbc::op
