// tests/hal/can — CanFrame <-> kernel bytes (hal/can/can_wire.hpp) against the
// kernel's own struct layout (linux/can.h) and hand-written golden bytes, receive
// filters with the kernel's rule, error-frame classification (linux/can/error.h).
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include <cstring>
#include <random>

#include "hal/can/can_wire.hpp"

namespace wbc::hal::can {
namespace {

CanFrame classic(std::uint32_t id, std::initializer_list<std::uint8_t> data, bool ext = false) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  f.len = static_cast<std::uint8_t>(data.size());
  std::size_t i = 0;
  for (std::uint8_t b : data) f.data[i++] = b;
  return f;
}

TEST(CanWire, ClassicGoldenBytes) {
  // little-endian host: can_id 0x123, len 3, pad/res0/len8_dlc 0, data 01 02 03 then zeros
  const std::uint8_t golden[16] = {0x23, 0x01, 0, 0, 3, 0, 0, 0, 1, 2, 3, 0, 0, 0, 0, 0};
  WireFrame w;
  ASSERT_EQ(encodeWire(classic(0x123, {1, 2, 3}), false, w), CanResult::kOk);
  ASSERT_EQ(w.size, 16u);
  EXPECT_EQ(std::memcmp(w.bytes.data(), golden, 16), 0);
  CanFrame back;
  ASSERT_EQ(decodeWire(golden, 16, false, back), WireError::kOk);
  EXPECT_EQ(back.id, 0x123u);
  EXPECT_EQ(back.len, 3);
  EXPECT_FALSE(back.extended || back.rtr || back.error || back.fd);
}

TEST(CanWire, MatchesKernelStructLayout) {
  // the kernel's struct filled by field: extended id, RTR, FD with BRS
  struct can_frame k {};
  k.can_id = 0x1ABCDEF0u | CAN_EFF_FLAG;
  k.len = 8;
  for (int i = 0; i < 8; ++i) k.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  CanFrame f = classic(0x1ABCDEF0u, {0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5, 0xA6, 0xA7}, true);
  WireFrame w;
  ASSERT_EQ(encodeWire(f, false, w), CanResult::kOk);
  EXPECT_EQ(std::memcmp(w.bytes.data(), &k, sizeof k), 0);

  struct can_frame r {};
  r.can_id = 0x7FFu | CAN_RTR_FLAG;
  r.len = 4;  // requested length; an RTR frame carries no data
  CanFrame rf;
  rf.id = 0x7FF;
  rf.rtr = true;
  rf.len = 4;
  rf.data[0] = 0x55;  // ignored for RTR
  ASSERT_EQ(encodeWire(rf, false, w), CanResult::kOk);
  EXPECT_EQ(std::memcmp(w.bytes.data(), &r, sizeof r), 0);

  struct canfd_frame d {};
  d.can_id = 0x42;
  d.len = 48;
  d.flags = CANFD_BRS;
  CanFrame ff;
  ff.id = 0x42;
  ff.fd = true;
  ff.brs = true;
  ff.len = 48;
  for (int i = 0; i < 48; ++i) d.data[i] = ff.data[i] = static_cast<std::uint8_t>(3 * i + 1);
  ASSERT_EQ(encodeWire(ff, true, w), CanResult::kOk);
  ASSERT_EQ(w.size, sizeof d);
  EXPECT_EQ(std::memcmp(w.bytes.data(), &d, sizeof d), 0);
  CanFrame back;
  ASSERT_EQ(decodeWire(reinterpret_cast<const std::uint8_t*>(&d), sizeof d, true, back),
            WireError::kOk);
  EXPECT_TRUE(back.fd && back.brs);
  EXPECT_EQ(back.len, 48);
  EXPECT_EQ(std::memcmp(back.data.data(), d.data, 48), 0);
  EXPECT_EQ(decodeWire(reinterpret_cast<const std::uint8_t*>(&d), sizeof d, false, back),
            WireError::kFdRefused);
}

TEST(CanWire, FdLengthsAreExactlyTheDlcLengths) {
  const int valid[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int len = 0; len <= 255; ++len) {
    bool expect = false;
    for (int v : valid) expect = expect || v == len;
    EXPECT_EQ(isFdLength(static_cast<std::uint8_t>(len)), expect) << len;
    CanFrame f;
    f.fd = true;
    f.len = static_cast<std::uint8_t>(len);
    WireFrame w;
    EXPECT_EQ(encodeWire(f, true, w), expect ? CanResult::kOk : CanResult::kInvalidFrame) << len;
  }
}

TEST(CanWire, SendRefusesWhatABusCannotCarry) {
  WireFrame w;
  w.size = 99;
  CanFrame f = classic(0x800, {});  // 12-bit id on an 11-bit frame
  EXPECT_EQ(encodeWire(f, true, w), CanResult::kInvalidFrame);
  EXPECT_EQ(w.size, 99u);  // untouched
  f = classic(0x20000000u, {}, true);
  EXPECT_EQ(encodeWire(f, true, w), CanResult::kInvalidFrame);
  f = classic(0x1, {});
  f.len = 9;
  EXPECT_EQ(encodeWire(f, true, w), CanResult::kInvalidFrame);
  f.len = 8;
  f.brs = true;  // BRS is FD-only
  EXPECT_EQ(encodeWire(f, true, w), CanResult::kInvalidFrame);
  f.brs = false;
  f.error = true;
  EXPECT_EQ(encodeWire(f, true, w), CanResult::kInvalidFrame);
  f.error = false;
  f.fd = true;  // FD on a classic bus
  EXPECT_EQ(encodeWire(f, false, w), CanResult::kInvalidFrame);
  f.rtr = true;  // no RTR in FD
  EXPECT_EQ(encodeWire(f, true, w), CanResult::kInvalidFrame);
  EXPECT_EQ(w.size, 99u);
}

TEST(CanWire, DecodeRejectsMalformedBytes) {
  std::uint8_t b[100] = {};
  CanFrame out;
  out.id = 77;
  for (std::size_t n = 0; n < sizeof b; ++n) {
    if (n == 16 || n == 72) continue;
    EXPECT_EQ(decodeWire(b, n, true, out), WireError::kBadSize) << n;
  }
  EXPECT_EQ(decodeWire(nullptr, 16, true, out), WireError::kBadSize);
  struct can_frame k {};
  for (int len = 9; len <= 255; ++len) {
    k.len = static_cast<std::uint8_t>(len);
    EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&k), 16, true, out), WireError::kBadLen);
  }
  k.len = 8;
  k.len8_dlc = 12;  // legal: 8 bytes, DLC 12
  EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&k), 16, true, out), WireError::kOk);
  k.len = 5;  // len8_dlc with a short payload
  EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&k), 16, true, out), WireError::kBadLen);
  k.len8_dlc = 0;
  k.can_id = 0x800;  // 11-bit frame with bit 11 set
  EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&k), 16, true, out), WireError::kBadId);
  struct canfd_frame d {};
  d.len = 13;
  EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&d), 72, true, out), WireError::kBadLen);
  d.len = 12;
  d.flags = 0x08;
  EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&d), 72, true, out), WireError::kBadFlags);
  d.flags = CANFD_ESI | CANFD_FDF;
  EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&d), 72, true, out), WireError::kOk);
  d.can_id = CAN_RTR_FLAG | 1;
  EXPECT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&d), 72, true, out), WireError::kBadFlags);
}

TEST(CanWire, DataPastLenIsZeroedOnDecode) {
  struct can_frame k {};
  k.can_id = 0x10;
  k.len = 2;
  std::memset(k.data, 0xEE, 8);
  CanFrame out;
  ASSERT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&k), 16, false, out), WireError::kOk);
  EXPECT_EQ(out.data[1], 0xEE);
  for (int i = 2; i < 64; ++i) EXPECT_EQ(out.data[i], 0) << i;
}

TEST(CanWire, RandomRoundTrip) {
  std::mt19937 rng(12345);
  const std::uint8_t fd_lens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int i = 0; i < 20000; ++i) {
    CanFrame f;
    f.extended = rng() & 1;
    f.id = rng() & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
    f.fd = rng() & 1;
    if (f.fd) {
      f.brs = rng() & 1;
      f.len = fd_lens[rng() % 16];
    } else {
      f.rtr = (rng() % 8) == 0;
      f.len = static_cast<std::uint8_t>(rng() % 9);
    }
    if (!f.rtr)
      for (int b = 0; b < f.len; ++b) f.data[b] = static_cast<std::uint8_t>(rng());
    WireFrame w;
    ASSERT_EQ(encodeWire(f, true, w), CanResult::kOk);
    CanFrame back;
    ASSERT_EQ(decodeWire(w.bytes.data(), w.size, true, back), WireError::kOk);
    EXPECT_EQ(back.id, f.id);
    EXPECT_EQ(back.extended, f.extended);
    EXPECT_EQ(back.rtr, f.rtr);
    EXPECT_EQ(back.fd, f.fd);
    EXPECT_EQ(back.brs, f.brs);
    EXPECT_EQ(back.len, f.len);
    EXPECT_EQ(back.data, f.data);
  }
}

TEST(CanFilter, KernelSemantics) {
  FilterList fl;
  EXPECT_TRUE(filtersAccept(fl, classic(0x123, {})));      // no filter: everything
  ASSERT_TRUE(fl.add(CanFilter::standard(0x140, 0x7F0)));  // 0x140..0x14F
  EXPECT_TRUE(filtersAccept(fl, classic(0x14A, {})));
  EXPECT_FALSE(filtersAccept(fl, classic(0x150, {})));
  EXPECT_FALSE(filtersAccept(fl, classic(0x14A, {}, true)));  // extended frame with the same bits
  CanFrame rtr = classic(0x141, {});
  rtr.rtr = true;
  EXPECT_FALSE(filtersAccept(fl, rtr));
  ASSERT_TRUE(fl.add(CanFilter::extended(0x18FF0001)));
  EXPECT_TRUE(filtersAccept(fl, classic(0x18FF0001, {}, true)));
  FilterList inv;
  CanFilter f = CanFilter::standard(0x7FF);
  f.invert = true;
  ASSERT_TRUE(inv.add(f));
  EXPECT_FALSE(filtersAccept(inv, classic(0x7FF, {})));
  EXPECT_TRUE(filtersAccept(inv, classic(0x7FE, {})));
  FilterList full;
  for (std::size_t i = 0; i < kMaxFilters; ++i) EXPECT_TRUE(full.add(CanFilter::standard(1)));
  EXPECT_FALSE(full.add(CanFilter::standard(1)));
}

CanFrame errorFrame(std::uint32_t classes, std::uint8_t d1 = 0, std::uint8_t d6 = 0,
                    std::uint8_t d7 = 0) {
  CanFrame f;
  f.error = true;
  f.id = classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = d1;
  f.data[6] = d6;
  f.data[7] = d7;
  return f;
}

TEST(CanError, Classification) {
  ErrorInfo e = classifyError(errorFrame(CAN_ERR_BUSOFF));
  EXPECT_TRUE(e.bus_off);
  ASSERT_TRUE(e.has_state);
  EXPECT_EQ(e.state, CtrlState::kBusOff);
  e = classifyError(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_EQ(e.state, CtrlState::kErrorPassive);
  EXPECT_FALSE(e.bus_off);
  e = classifyError(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING));
  EXPECT_EQ(e.state, CtrlState::kErrorWarning);
  e = classifyError(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
  EXPECT_TRUE(e.rx_overflow);
  EXPECT_FALSE(e.has_state);
  e = classifyError(errorFrame(CAN_ERR_RESTARTED));
  EXPECT_TRUE(e.restarted);
  EXPECT_EQ(e.state, CtrlState::kErrorActive);
  e = classifyError(errorFrame(CAN_ERR_PROT | CAN_ERR_BUSERROR | CAN_ERR_CNT, 0, 130, 7));
  EXPECT_TRUE(e.protocol && e.bus_error && e.has_counters);
  EXPECT_EQ(e.tx_errors, 130);
  EXPECT_EQ(e.rx_errors, 7);
  e = classifyError(errorFrame(CAN_ERR_ACK | CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_TRX));
  EXPECT_TRUE(e.no_ack && e.tx_timeout && e.lost_arbitration && e.transceiver);
  EXPECT_FALSE(e.has_state);
  // bus-off dominates a passive report in the same frame
  e = classifyError(errorFrame(CAN_ERR_BUSOFF | CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_EQ(e.state, CtrlState::kBusOff);
  e = classifyError(classic(CAN_ERR_BUSOFF, {}));  // a data frame is no error
  EXPECT_FALSE(e.bus_off);
  EXPECT_EQ(e.classes, 0u);
  // decoded from the kernel's bytes
  struct can_frame k {};
  k.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  k.len = CAN_ERR_DLC;
  CanFrame out;
  ASSERT_EQ(decodeWire(reinterpret_cast<std::uint8_t*>(&k), 16, false, out), WireError::kOk);
  EXPECT_TRUE(out.error);
  EXPECT_TRUE(classifyError(out).bus_off);
}

TEST(CanResultNames, AllNamed) {
  EXPECT_STREQ(toString(CanResult::kOk), "ok");
  EXPECT_STREQ(toString(CanResult::kWouldBlock), "would_block");
  EXPECT_STREQ(toString(CanResult::kBusOff), "bus_off");
  EXPECT_STREQ(toString(WireError::kBadLen), "bad_len");
  EXPECT_STREQ(toString(CtrlState::kErrorPassive), "error_passive");
}

}  // namespace
}  // namespace wbc::hal::can
