// tests/hal/can — the candump -L CAN log format (firmware/app/can_log): lines written as
// can-utils' candump -L prints them (examples from its format: "(1436509052.249713) can0
// 123#DEADBEEF"), parsed back, and malformed lines refused with a reason.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>

#include "app/can_log.hpp"

namespace wbc::app {
namespace {

std::string format(const hal::can::CanFrame& f, double stamp, double offset = 0) {
  CanLogRecord r;
  r.stamp = stamp;
  r.frame = f;
  char buf[256];
  const int n = formatCandumpLine(r, offset, "can0", buf, static_cast<int>(sizeof buf));
  return std::string(buf, static_cast<std::size_t>(n));
}

TEST(CanLog, FormatsLikeCandump) {
  hal::can::CanFrame f;
  f.id = 0x123;
  f.len = 4;
  f.data[0] = 0xDE;
  f.data[1] = 0xAD;
  f.data[2] = 0xBE;
  f.data[3] = 0xEF;
  EXPECT_EQ(format(f, 1436509052.249713), "(1436509052.249713) can0 123#DEADBEEF\n");
  EXPECT_EQ(format(f, 10.0, 1436509042.5), "(1436509052.500000) can0 123#DEADBEEF\n");
  f.extended = true;
  f.id = 0x1ABCDEF0;
  EXPECT_EQ(format(f, 1.0), "(0000000001.000000) can0 1ABCDEF0#DEADBEEF\n");
  hal::can::CanFrame e;
  e.error = true;
  e.id = CAN_ERR_BUSOFF;
  e.len = 8;
  EXPECT_EQ(format(e, 2.0), "(0000000002.000000) can0 20000040#0000000000000000\n");
  hal::can::CanFrame r;
  r.id = 0x7FF;
  r.rtr = true;
  EXPECT_EQ(format(r, 3.0), "(0000000003.000000) can0 7FF#R\n");
  hal::can::CanFrame z;  // zero-length data frame
  z.id = 0x5;
  EXPECT_EQ(format(z, 4.0), "(0000000004.000000) can0 005#\n");
}

TEST(CanLog, ParsesCandumpLines) {
  CandumpLine l;
  std::string err;
  ASSERT_TRUE(parseCandumpLine("(1436509052.249713) can0 123#DEADBEEF", l, err)) << err;
  EXPECT_NEAR(l.time, 1436509052.249713, 1e-6);
  EXPECT_EQ(l.ifname, "can0");
  EXPECT_EQ(l.frame.id, 0x123u);
  EXPECT_FALSE(l.frame.extended);
  ASSERT_EQ(l.frame.len, 4);
  EXPECT_EQ(l.frame.data[3], 0xEF);
  ASSERT_TRUE(parseCandumpLine("(0.000001) vcan1 18FF0001#0102", l, err)) << err;
  EXPECT_TRUE(l.frame.extended);
  EXPECT_EQ(l.frame.id, 0x18FF0001u);
  ASSERT_TRUE(parseCandumpLine("(5.5) can2 20000040#0000000000000000", l, err)) << err;
  EXPECT_TRUE(l.frame.error);
  EXPECT_EQ(l.frame.id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  ASSERT_TRUE(parseCandumpLine("(5.5) can2 7FF#R", l, err)) << err;
  EXPECT_TRUE(l.frame.rtr);
  ASSERT_TRUE(parseCandumpLine("(5.5) can2 042##1" + std::string(24, 'A'), l, err)) << err;
  EXPECT_TRUE(l.frame.fd);
  EXPECT_TRUE(l.frame.brs);
  EXPECT_EQ(l.frame.len, 12);
}

TEST(CanLog, RoundTrip) {
  hal::can::CanFrame f;
  f.id = 0x003;
  f.len = 8;
  for (int i = 0; i < 8; ++i)
    f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(0x11 * i);
  std::string line = format(f, 12.345678);
  line.pop_back();
  CandumpLine l;
  std::string err;
  ASSERT_TRUE(parseCandumpLine(line, l, err)) << err;
  EXPECT_EQ(l.frame.id, f.id);
  EXPECT_EQ(l.frame.len, f.len);
  EXPECT_EQ(l.frame.data, f.data);
  EXPECT_NEAR(l.time, 12.345678, 1e-6);
}

TEST(CanLog, RefusesMalformedLines) {
  CandumpLine l;
  std::string err;
  for (const char* bad :
       {"", "can0 123#00", "(1.0 can0 123#00", "(x) can0 123#00", "(1.0)can0 123#00",
        "(1.0) can0 12#00", "(1.0) can0 800#00", "(1.0) can0 12G#00", "(1.0) can0 123#0",
        "(1.0) can0 123#000000000000000000", "(1.0) can0 123", "(1.0) can0 123#GG"}) {
    EXPECT_FALSE(parseCandumpLine(bad, l, err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
  }
}

}  // namespace
}  // namespace wbc::app
