// tests/hal/can — the MIT-mode codec: golden bit-layout vectors (computed by hand from
// the layout of Ben Katz's motorcontrol CAN_com.cpp / the CubeMars AK manual, see
// hal/can/mit_codec.hpp) and round-trip properties over the full ranges. Built twice:
// as is, and with -fsanitize=address,undefined (test_mit_codec_ubsan) so that every
// extreme input (NaN, inf, 1e308, codes past their fields) is checked for UB.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "hal/can/mit_codec.hpp"

namespace wbc::hal::can {
namespace {

MitRanges cheetah() { return MitRanges{12.5, 65.0, 500.0, 5.0, 18.0}; }

std::array<std::uint8_t, 8> bytes8(const CanFrame& f) {
  std::array<std::uint8_t, 8> b{};
  for (int i = 0; i < 8; ++i) b[static_cast<std::size_t>(i)] = f.data[static_cast<std::size_t>(i)];
  return b;
}

CanFrame reply(std::uint32_t id, std::initializer_list<int> data) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(data.size());
  int i = 0;
  for (int d : data) f.data[static_cast<std::size_t>(i++)] = static_cast<std::uint8_t>(d);
  return f;
}

// ---- independent reference of the layout: one 64-bit big-endian word ----
// command = p << 48 | v << 36 | kp << 24 | kd << 12 | t  (16 + 12 + 12 + 12 + 12 = 64 bits)
std::uint64_t refCommandWord(std::uint64_t p, std::uint64_t v, std::uint64_t kp, std::uint64_t kd,
                             std::uint64_t t) {
  return (p << 48) | (v << 36) | (kp << 24) | (kd << 12) | t;
}
std::uint64_t wordOf(const CanFrame& f) {
  std::uint64_t w = 0;
  for (int i = 0; i < 8; ++i) w = (w << 8) | f.data[static_cast<std::size_t>(i)];
  return w;
}

TEST(MitCodec, SpecialFrames) {
  const MitCodec c(cheetah(), 0);
  CanFrame f;
  ASSERT_TRUE(c.encodeControl(ControlFrame::kEnable, 0, 5, f));
  EXPECT_EQ(f.id, 5u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(bytes8(f),
            (std::array<std::uint8_t, 8>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}));
  ASSERT_TRUE(c.encodeControl(ControlFrame::kDisable, 0, 5, f));
  EXPECT_EQ(f.data[7], 0xFD);
  ASSERT_TRUE(c.encodeControl(ControlFrame::kSetZero, 0, 5, f));
  EXPECT_EQ(f.data[7], 0xFE);
  EXPECT_FALSE(c.encodeControl(ControlFrame::kEnable, 1, 5, f));
  MotorCommand m;
  EXPECT_EQ(c.decodeCommandDriver(reply(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}), m),
            MitCodec::DriverFrame::kEnter);
  EXPECT_EQ(c.decodeCommandDriver(reply(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD}), m),
            MitCodec::DriverFrame::kExit);
  EXPECT_EQ(c.decodeCommandDriver(reply(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE}), m),
            MitCodec::DriverFrame::kZero);
  EXPECT_EQ(c.decodeCommandDriver(reply(5, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE}), m),
            MitCodec::DriverFrame::kInvalid);
}

// Golden command vectors. Codes by hand (host side rounds to nearest):
//  zero: p (0 + 12.5) * 65535 / 25 = 32767.5 -> 32768 = 0x8000; v 2047.5 -> 0x800;
//        kp, kd 0; t 2047.5 -> 0x800                          -> 80 00 80 00 00 00 08 00
//  extremes: p 12.5 -> 0xFFFF; v -65 -> 0; kp 500 -> 0xFFF; kd 2.5 -> 2047.5 -> 0x800;
//        t -18 -> 0                                           -> FF FF 00 0F FF 80 00 00
//  mid: p 1.0 -> 13.5 * 65535 / 25 = 35388.9 -> 35389 = 0x8A3D; v 13 -> 78 * 4095 / 130 =
//        2457 = 0x999; kp 100 -> 819 = 0x333; kd 1 -> 0x333; t 3.6 -> 21.6 * 4095 / 36 =
//        2457 = 0x999                                         -> 8A 3D 99 93 33 33 39 99
TEST(MitCodec, GoldenCommands) {
  const MitCodec c(cheetah(), 0);
  CanFrame f;
  ASSERT_TRUE(c.encodeCommand(1, MotorCommand{0, 0, 0, 0, 0}, f));
  EXPECT_EQ(f.id, 1u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(bytes8(f),
            (std::array<std::uint8_t, 8>{0x80, 0x00, 0x80, 0x00, 0x00, 0x00, 0x08, 0x00}));
  ASSERT_TRUE(c.encodeCommand(2, MotorCommand{12.5, -65, 500, 2.5, -18}, f));
  EXPECT_EQ(bytes8(f),
            (std::array<std::uint8_t, 8>{0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0x80, 0x00, 0x00}));
  ASSERT_TRUE(c.encodeCommand(3, MotorCommand{1.0, 13, 100, 1, 3.6}, f));
  EXPECT_EQ(bytes8(f),
            (std::array<std::uint8_t, 8>{0x8A, 0x3D, 0x99, 0x93, 0x33, 0x33, 0x39, 0x99}));
  // Saturation: far beyond the ranges gives the end codes, never a wrap.
  ASSERT_TRUE(c.encodeCommand(3, MotorCommand{1e6, -1e6, 1e9, -5, 1e30}, f));
  EXPECT_EQ(wordOf(f), refCommandWord(0xFFFF, 0, 0xFFF, 0, 0xFFF));
  // Non-finite: reported, and the frame is the all-zero command (no torque).
  EXPECT_FALSE(c.encodeCommand(3, MotorCommand{std::nan(""), 0, 10, 1, 2}, f));
  EXPECT_EQ(wordOf(f), refCommandWord(0x8000, 0x800, 0, 0, 0x800));
}

// The driver firmware truncates: zero -> 0x7FFF, 0x7FF, 0, 0, 0x7FF.
TEST(MitCodec, GoldenDriverReply) {
  const MitCodec c(cheetah(), 0);
  CanFrame f;
  c.encodeReplyDriver(7, 0.0, 0.0, 0.0, f);
  EXPECT_EQ(f.id, 0u);
  ASSERT_EQ(f.len, 6);
  // p 32767.5 -> 32767 = 0x7FFF; v 2047.5 -> 0x7FF; t 0x7FF -> 07 7F FF 7F F7 FF
  const std::array<std::uint8_t, 6> want{0x07, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF};
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(f.data[static_cast<std::size_t>(i)], want[static_cast<std::size_t>(i)]) << i;
}

// Golden reply vectors, decoded values by hand: x = code * span / (2^bits - 1) + min.
TEST(MitCodec, GoldenReplies) {
  const MitCodec c(cheetah(), 0);
  MotorReply r;
  // 01 80 00 80 08 00: id 1, p 0x8000 -> 25 / (2 * 65535) = 1.9074e-4 rad,
  // v 0x800 -> 65 / 4095 = 0.015873 rad/s, t 0x800 -> 18 / 4095 = 0.0043956 N m
  ASSERT_EQ(c.decodeReply(reply(0, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00}), r), DecodeResult::kOk);
  EXPECT_EQ(r.motor_id, 1);
  EXPECT_NEAR(r.p, 1.9074e-4, 1e-8);
  EXPECT_NEAR(r.v, 0.0158730, 1e-7);
  EXPECT_NEAR(r.t, 0.0043956, 1e-7);
  // 02 4C CD 99 96 66: p 0x4CCD = 19661 -> 19661 * 25 / 65535 - 12.5 = -4.999809 rad,
  // v 0x999 = 2457 -> 0.6 * 130 - 65 = 13 rad/s, t 0x666 = 1638 -> 0.4 * 36 - 18 = -3.6 N m
  ASSERT_EQ(c.decodeReply(reply(0, {0x02, 0x4C, 0xCD, 0x99, 0x96, 0x66}), r), DecodeResult::kOk);
  EXPECT_EQ(r.motor_id, 2);
  EXPECT_NEAR(r.p, -4.999809, 1e-6);
  EXPECT_NEAR(r.v, 13.0, 1e-9);
  EXPECT_NEAR(r.t, -3.6, 1e-9);
  // 03 FF FF FF F0 00: p and v codes at the top of their ranges -> out of range (flagged),
  // t 0 -> -18 N m
  ASSERT_EQ(c.decodeReply(reply(0, {0x03, 0xFF, 0xFF, 0xFF, 0xF0, 0x00}), r),
            DecodeResult::kOutOfRange);
  EXPECT_TRUE(r.p_saturated);
  EXPECT_TRUE(r.v_saturated);
  EXPECT_NEAR(r.p, 12.5, 1e-12);
  EXPECT_NEAR(r.t, -18.0, 1e-12);
  // Wrong length, wrong id, flags.
  EXPECT_EQ(c.decodeReply(reply(0, {0x01, 0x80, 0x00, 0x80, 0x08}), r), DecodeResult::kWrongLength);
  EXPECT_EQ(c.decodeReply(reply(0, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00, 0x00}), r),
            DecodeResult::kWrongLength);
  EXPECT_EQ(c.decodeReply(reply(0x10, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00}), r),
            DecodeResult::kNotForUs);
  CanFrame e = reply(0, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00});
  e.extended = true;
  EXPECT_EQ(c.decodeReply(e, r), DecodeResult::kBadFlags);
  e.extended = false;
  e.error = true;
  EXPECT_EQ(c.decodeReply(e, r), DecodeResult::kBadFlags);
  const MitCodec other_master(cheetah(), 0x7F);
  EXPECT_EQ(other_master.decodeReply(reply(0x7F, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00}), r),
            DecodeResult::kOk);
}

// The bit packing against the 64-bit-word reference for random codes (and the unpacking).
TEST(MitCodec, PackingMatchesReferenceWord) {
  std::mt19937_64 rng(42);
  for (int k = 0; k < 20000; ++k) {
    MitCommandCodes c;
    c.p = static_cast<std::uint16_t>(rng() & 0xFFFF);
    c.v = static_cast<std::uint16_t>(rng() & 0xFFF);
    c.kp = static_cast<std::uint16_t>(rng() & 0xFFF);
    c.kd = static_cast<std::uint16_t>(rng() & 0xFFF);
    c.t = static_cast<std::uint16_t>(rng() & 0xFFF);
    CanFrame f;
    mitPackCommand(c, f.data.data());
    ASSERT_EQ(wordOf(f), refCommandWord(c.p, c.v, c.kp, c.kd, c.t));
    const MitCommandCodes b = mitUnpackCommand(f.data.data());
    ASSERT_TRUE(b.p == c.p && b.v == c.v && b.kp == c.kp && b.kd == c.kd && b.t == c.t);
    MitReplyCodes r;
    r.id = static_cast<std::uint8_t>(rng() & 0xFF);
    r.p = static_cast<std::uint16_t>(rng() & 0xFFFF);
    r.v = static_cast<std::uint16_t>(rng() & 0xFFF);
    r.t = static_cast<std::uint16_t>(rng() & 0xFFF);
    std::uint8_t d[6];
    mitPackReply(r, d);
    // reply = id << 40 | p << 24 | v << 12 | t
    std::uint64_t w = 0;
    for (unsigned char x : d) w = (w << 8) | x;
    ASSERT_EQ(w, (std::uint64_t{r.id} << 40) | (std::uint64_t{r.p} << 24) |
                     (std::uint64_t{r.v} << 12) | r.t);
    const MitReplyCodes rb = mitUnpackReply(d);
    ASSERT_TRUE(rb.id == r.id && rb.p == r.p && rb.v == r.v && rb.t == r.t);
  }
  // Codes wider than their field are masked, not smeared into the neighbour.
  MitCommandCodes wide;
  wide.v = 0xFFFF;
  CanFrame f;
  mitPackCommand(wide, f.data.data());
  EXPECT_EQ(wordOf(f), refCommandWord(0, 0xFFF, 0, 0, 0));
}

/// Round trip host command -> driver decode over the full ranges (and 20% beyond): error at
/// most half a code inside, the range end outside; and driver reply -> host decode: error
/// within one code (the driver truncates), never above the true value.
TEST(MitCodec, RoundTripProperties) {
  const MitRanges models[] = {cheetah(), MitRanges{12.5, 50, 500, 5, 18},
                              MitRanges{12.5, 30, 500, 50, 160}, MitRanges{95.5, 30, 500, 5, 18}};
  std::mt19937_64 rng(7);
  for (const MitRanges& r : models) {
    const MitCodec c(r, 0);
    const double lsb_p = 2 * r.p_max / 65535, lsb_v = 2 * r.v_max / 4095, lsb_kp = r.kp_max / 4095,
                 lsb_kd = r.kd_max / 4095, lsb_t = 2 * r.t_max / 4095;
    std::uniform_real_distribution<double> up(-1.2 * r.p_max, 1.2 * r.p_max),
        uv(-1.2 * r.v_max, 1.2 * r.v_max), ukp(-0.2 * r.kp_max, 1.2 * r.kp_max),
        ukd(-0.2 * r.kd_max, 1.2 * r.kd_max), ut(-1.2 * r.t_max, 1.2 * r.t_max);
    auto sat = [](double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); };
    for (int k = 0; k < 50000; ++k) {
      const MotorCommand in{up(rng), uv(rng), ukp(rng), ukd(rng), ut(rng)};
      CanFrame f;
      ASSERT_TRUE(c.encodeCommand(9, in, f));
      MotorCommand out;
      ASSERT_EQ(c.decodeCommandDriver(f, out), MitCodec::DriverFrame::kCommand);
      const double eps = 1e-9;
      ASSERT_LE(std::abs(out.p_des - sat(in.p_des, -r.p_max, r.p_max)), lsb_p / 2 + eps);
      ASSERT_LE(std::abs(out.v_des - sat(in.v_des, -r.v_max, r.v_max)), lsb_v / 2 + eps);
      ASSERT_LE(std::abs(out.kp - sat(in.kp, 0, r.kp_max)), lsb_kp / 2 + eps);
      ASSERT_LE(std::abs(out.kd - sat(in.kd, 0, r.kd_max)), lsb_kd / 2 + eps);
      // The torque may be pulled one code down when all fields saturate high (special frames).
      ASSERT_LE(std::abs(out.t_ff - sat(in.t_ff, -r.t_max, r.t_max)), 4 * lsb_t + eps);
      // Driver reply within the ranges -> host: within one code below the truth.
      const double p = up(rng) / 1.2, v = uv(rng) / 1.2, t = ut(rng) / 1.2;
      c.encodeReplyDriver(4, p, v, t, f);
      MotorReply rep;
      const DecodeResult d = c.decodeReply(f, rep);
      ASSERT_TRUE(d == DecodeResult::kOk || d == DecodeResult::kOutOfRange);
      ASSERT_EQ(rep.motor_id, 4);
      ASSERT_LE(rep.p, p + eps);
      ASSERT_GE(rep.p, p - lsb_p - eps);
      ASSERT_LE(rep.v, v + eps);
      ASSERT_GE(rep.v, v - lsb_v - eps);
      ASSERT_LE(rep.t, t + eps);
      ASSERT_GE(rep.t, t - lsb_t - eps);
    }
    // Beyond the ranges the reply saturates and is flagged.
    CanFrame f;
    MotorReply rep;
    c.encodeReplyDriver(4, 2 * r.p_max, 0, 0, f);
    EXPECT_EQ(c.decodeReply(f, rep), DecodeResult::kOutOfRange);
    EXPECT_NEAR(rep.p, r.p_max, 1e-12);
    c.encodeReplyDriver(4, 0, -2 * r.v_max, 0, f);
    EXPECT_EQ(c.decodeReply(f, rep), DecodeResult::kOutOfRange);
    EXPECT_NEAR(rep.v, -r.v_max, 1e-12);
  }
}

// A command never collides with the special frames, however it saturates.
TEST(MitCodec, CommandNeverASpecialFrame) {
  const MitCodec c(cheetah(), 0);
  CanFrame f;
  ASSERT_TRUE(c.encodeCommand(1, MotorCommand{100, 100, 1e4, 1e4, 100}, f));
  MotorCommand out;
  EXPECT_EQ(c.decodeCommandDriver(f, out), MitCodec::DriverFrame::kCommand);
  EXPECT_NEAR(out.t_ff, 18.0 - 4 * 36.0 / 4095, 1e-9);
}

// Extreme and non-finite inputs: no UB (the _ubsan build aborts on any), defined results.
TEST(MitCodec, ExtremeInputs) {
  const double inf = std::numeric_limits<double>::infinity();
  const double vals[] = {std::nan(""),
                         inf,
                         -inf,
                         1e308,
                         -1e308,
                         4.9e-324,
                         -0.0,
                         std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::lowest()};
  for (double x : vals) {
    for (int bits : {12, 16}) {
      const std::uint32_t code = mitFloatToUint(x, -12.5, 12.5, bits, true);
      EXPECT_LE(code, (1u << bits) - 1);
      const std::uint32_t code2 = mitFloatToUint(x, -12.5, 12.5, bits, false);
      EXPECT_LE(code2, (1u << bits) - 1);
    }
  }
  EXPECT_EQ(mitFloatToUint(std::nan(""), -12.5, 12.5, 16, true), 32768u);  // the code of 0
  EXPECT_EQ(mitFloatToUint(inf, -12.5, 12.5, 16, true), 32768u);  // not a number to saturate
  EXPECT_EQ(mitFloatToUint(-inf, -12.5, 12.5, 16, true), 32768u);
  EXPECT_EQ(mitFloatToUint(1e308, -12.5, 12.5, 16, true), 65535u);  // saturates
  EXPECT_EQ(mitFloatToUint(-1e308, -12.5, 12.5, 16, true), 0u);
  EXPECT_NEAR(mitUintToFloat(0xFFFFFFFFu, -12.5, 12.5, 16), 12.5, 1e-12);  // clamped code
  const MitCodec c(cheetah(), 0);
  CanFrame f;
  for (double x : vals) {
    (void)c.encodeCommand(1, MotorCommand{x, x, x, x, x}, f);
    c.encodeReplyDriver(1, x, x, x, f);
    MotorReply r;
    (void)c.decodeReply(f, r);
    EXPECT_TRUE(std::isfinite(r.p) && std::isfinite(r.v) && std::isfinite(r.t));
  }
}

}  // namespace
}  // namespace wbc::hal::can
