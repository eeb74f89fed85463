// tests/hal/can — the userspace CAN transport (hal/can/userspace_can.hpp): frames
// round-trip byte-identical, FD, would-block, invalid frames rejected and counted,
// error frames and latched bus-off, filters, named unix sockets, UDP, the poller;
// and the SocketCAN backend's failure report on a kernel without CAN.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "hal/can/socketcan.hpp"
#include "hal/can/userspace_can.hpp"

namespace wbc::hal::can {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t len, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.fd = fd;
  f.len = len;
  for (int i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(id + 7 * i);
  return f;
}

TEST(UserspaceCan, PairRoundTripClassicAndFd) {
  UserspaceCan a, b;
  ASSERT_TRUE(UserspaceCan::makePair(a, b).ok());
  EXPECT_STREQ(a.name(), "seqpacket:pair:a");
  CanFrame in;
  EXPECT_EQ(b.receive(in), CanResult::kWouldBlock);
  const double t0 = monotonicNow();
  ASSERT_EQ(a.send(frame(0x101, 8)), CanResult::kOk);
  CanFrame fd = frame(0x102, 64, true);
  fd.brs = true;
  ASSERT_EQ(a.send(fd), CanResult::kOk);
  CanFrame ext = frame(0x1FFFFFFF, 3);
  ext.extended = true;
  ASSERT_EQ(a.send(ext), CanResult::kOk);
  ASSERT_EQ(b.receive(in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x101u);
  EXPECT_EQ(in.len, 8);
  EXPECT_EQ(in.data, frame(0x101, 8).data);
  // kernel timestamp moved onto CLOCK_MONOTONIC: between send and now
  EXPECT_GE(in.stamp, t0 - 1e-3);
  EXPECT_LE(in.stamp, monotonicNow() + 1e-3);
  ASSERT_EQ(b.receive(in), CanResult::kOk);
  EXPECT_TRUE(in.fd && in.brs);
  EXPECT_EQ(in.len, 64);
  EXPECT_EQ(in.data, fd.data);
  ASSERT_EQ(b.receive(in), CanResult::kOk);
  EXPECT_TRUE(in.extended);
  EXPECT_EQ(in.id, 0x1FFFFFFFu);
  EXPECT_EQ(b.receive(in), CanResult::kWouldBlock);
  EXPECT_EQ(a.stats().tx_frames, 3u);
  EXPECT_EQ(b.stats().rx_frames, 3u);
}

TEST(UserspaceCan, BytesOnTheSocketAreTheKernelStruct) {
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  UserspaceCan a;
  UserspaceCanConfig c;
  c.kind = UserspaceCanConfig::Kind::kAdoptFd;
  c.fd = sv[0];
  ASSERT_TRUE(a.open(c).ok());
  ASSERT_EQ(a.send(frame(0x7AB, 5)), CanResult::kOk);
  struct can_frame k {};
  ASSERT_EQ(recv(sv[1], &k, sizeof k + 10, 0), static_cast<ssize_t>(sizeof k));
  EXPECT_EQ(k.can_id, 0x7ABu);
  EXPECT_EQ(k.len, 5);
  EXPECT_EQ(k.data[4], static_cast<std::uint8_t>(0x7AB + 28));
  // and the other way: a kernel struct written raw is received
  struct canfd_frame d {};
  d.can_id = 0x33 | CAN_EFF_FLAG;
  d.len = 20;
  d.data[19] = 0x99;
  ASSERT_EQ(send(sv[1], &d, sizeof d, 0), static_cast<ssize_t>(sizeof d));
  CanFrame in;
  ASSERT_EQ(a.receive(in), CanResult::kOk);
  EXPECT_TRUE(in.fd && in.extended);
  EXPECT_EQ(in.len, 20);
  EXPECT_EQ(in.data[19], 0x99);
  close(sv[1]);
}

TEST(UserspaceCan, FdRefusedOnAClassicBus) {
  UserspaceCan a, b;
  ASSERT_TRUE(UserspaceCan::makePair(a, b, /*fd_frames=*/false).ok());
  EXPECT_EQ(a.send(frame(1, 12, true)), CanResult::kInvalidFrame);
  EXPECT_EQ(a.stats().tx_invalid, 1u);
  EXPECT_EQ(a.stats().tx_frames, 0u);
  CanFrame in;
  EXPECT_EQ(b.receive(in), CanResult::kWouldBlock);
}

TEST(UserspaceCan, SendWouldBlockWhenThePeerQueueIsFull) {
  UserspaceCan a, b;
  ASSERT_TRUE(UserspaceCan::makePair(a, b).ok());
  int sent = 0;
  CanResult r = CanResult::kOk;
  for (int i = 0; i < 1000000 && r == CanResult::kOk; ++i) {
    r = a.send(frame(static_cast<std::uint32_t>(i & 0x7FF), 8));
    if (r == CanResult::kOk) ++sent;
  }
  ASSERT_EQ(r, CanResult::kWouldBlock);
  EXPECT_GT(sent, 10);
  EXPECT_EQ(a.stats().tx_dropped, 1u);
  EXPECT_EQ(a.stats().tx_frames, static_cast<std::uint64_t>(sent));
  // draining makes room again; every frame arrives in order
  CanFrame in;
  int got = 0;
  while (b.receive(in) == CanResult::kOk) {
    ASSERT_EQ(in.id, static_cast<std::uint32_t>(got & 0x7FF));
    ++got;
  }
  EXPECT_EQ(got, sent);
  EXPECT_EQ(a.send(frame(1, 1)), CanResult::kOk);
}

class RawPeer : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv_), 0);
    UserspaceCanConfig c;
    c.kind = UserspaceCanConfig::Kind::kAdoptFd;
    c.fd = sv_[0];
    c.fd_frames = fd_frames_;
    c.filters = filters_;
    c.err_mask = err_mask_;
    ASSERT_TRUE(bus_.open(c).ok());
  }
  void TearDown() override { close(sv_[1]); }
  void raw(const void* p, std::size_t n) {
    ASSERT_EQ(send(sv_[1], p, n, 0), static_cast<ssize_t>(n));
  }
  void rawError(std::uint32_t classes, std::uint8_t d1 = 0) {
    struct can_frame k {};
    k.can_id = CAN_ERR_FLAG | classes;
    k.len = CAN_ERR_DLC;
    k.data[1] = d1;
    raw(&k, sizeof k);
  }
  int sv_[2] = {-1, -1};
  bool fd_frames_ = true;
  FilterList filters_{};
  std::uint32_t err_mask_ = kAllErrors;
  UserspaceCan bus_;
};

TEST_F(RawPeer, InvalidFramesAreRejectedAndCounted) {
  std::uint8_t junk[100] = {};
  raw(junk, 10);   // short
  raw(junk, 100);  // too long (truncated read)
  struct can_frame k {};
  k.len = 9;
  raw(&k, sizeof k);
  k.len = 2;
  k.can_id = 0x900;  // 11-bit with bit 11
  raw(&k, sizeof k);
  struct canfd_frame d {};
  d.len = 33;
  raw(&d, sizeof d);
  k.can_id = 0x5;  // and a good one behind them
  raw(&k, sizeof k);
  CanFrame in;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(bus_.receive(in), CanResult::kInvalidFrame) << i;
  ASSERT_EQ(bus_.receive(in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x5u);
  EXPECT_EQ(bus_.stats().rx_invalid, 5u);
  EXPECT_EQ(bus_.stats().rx_frames, 1u);
}

TEST_F(RawPeer, BusOffIsLatchedUntilRecover) {
  rawError(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING);
  CanFrame in;
  ASSERT_EQ(bus_.receive(in), CanResult::kOk);
  EXPECT_TRUE(in.error);
  EXPECT_EQ(bus_.ctrlState(), CtrlState::kErrorWarning);
  rawError(CAN_ERR_BUSOFF);
  ASSERT_EQ(bus_.receive(in), CanResult::kOk);
  EXPECT_TRUE(bus_.stats().bus_off);
  EXPECT_EQ(bus_.stats().bus_off_events, 1u);
  EXPECT_EQ(bus_.ctrlState(), CtrlState::kBusOff);
  EXPECT_EQ(bus_.send(frame(1, 1)), CanResult::kBusOff);
  rawError(CAN_ERR_RESTARTED);  // the controller says it restarted: the latch stays
  ASSERT_EQ(bus_.receive(in), CanResult::kOk);
  EXPECT_TRUE(bus_.stats().bus_off);
  EXPECT_EQ(bus_.send(frame(1, 1)), CanResult::kBusOff);
  EXPECT_EQ(bus_.recover(), CanResult::kOk);
  EXPECT_FALSE(bus_.stats().bus_off);
  EXPECT_EQ(bus_.send(frame(1, 1)), CanResult::kOk);
  EXPECT_EQ(bus_.stats().error_frames, 3u);
  EXPECT_EQ(bus_.stats().rx_frames, 0u);
  EXPECT_EQ(bus_.stats().bus_off_events, 1u);
}

class FilteredPeer : public RawPeer {
 protected:
  void SetUp() override {
    filters_.add(CanFilter::standard(0x140, 0x7F0));
    err_mask_ = CAN_ERR_BUSOFF;
    RawPeer::SetUp();
  }
};

TEST_F(FilteredPeer, FiltersAndErrorMaskApply) {
  struct can_frame k {};
  for (std::uint32_t id : {0x100u, 0x141u, 0x150u, 0x14Fu}) {
    k.can_id = id;
    raw(&k, sizeof k);
  }
  rawError(CAN_ERR_ACK);     // masked out
  rawError(CAN_ERR_BUSOFF);  // passes
  CanFrame in;
  ASSERT_EQ(bus_.receive(in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x141u);
  ASSERT_EQ(bus_.receive(in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x14Fu);
  ASSERT_EQ(bus_.receive(in), CanResult::kOk);
  EXPECT_TRUE(in.error);
  EXPECT_EQ(in.id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  EXPECT_EQ(bus_.receive(in), CanResult::kWouldBlock);
  EXPECT_EQ(bus_.stats().rx_frames, 2u);
  EXPECT_EQ(bus_.stats().error_frames, 1u);
}

std::string tmpPath(const char* tag) {
  return "/tmp/wbc_can_test_" + std::to_string(getpid()) + "_" + tag;
}

TEST(UserspaceCan, NamedUnixSocketListenConnectAndReconnect) {
  const std::string path = tmpPath("bus");
  UserspaceCanConfig lc;
  ASSERT_TRUE(parseUserspaceSpec(("unix-listen:" + path).c_str(), lc));
  std::string spec = "unix-listen:" + path;
  ASSERT_TRUE(parseUserspaceSpec(spec.c_str(), lc));
  UserspaceCan server;
  ASSERT_TRUE(server.open(lc).ok());
  EXPECT_TRUE(server.isOpen());
  EXPECT_FALSE(server.connected());
  CanFrame in;
  EXPECT_EQ(server.receive(in), CanResult::kWouldBlock);
  EXPECT_EQ(server.send(frame(1, 1)), CanResult::kWouldBlock);  // nobody on the bus
  for (int round = 0; round < 2; ++round) {
    UserspaceCan client;
    UserspaceCanConfig cc;
    const std::string cspec = "unix:" + path;
    ASSERT_TRUE(parseUserspaceSpec(cspec.c_str(), cc));
    ASSERT_TRUE(client.open(cc).ok());
    ASSERT_EQ(client.send(frame(0x200 + round, 4)), CanResult::kOk);
    ASSERT_EQ(server.receive(in), CanResult::kOk);
    EXPECT_EQ(in.id, static_cast<std::uint32_t>(0x200 + round));
    ASSERT_EQ(server.send(frame(0x300, 2)), CanResult::kOk);
    ASSERT_EQ(client.receive(in), CanResult::kOk);
    EXPECT_EQ(in.id, 0x300u);
  }  // client closes: the server notices and accepts the next one
  EXPECT_EQ(server.receive(in), CanResult::kWouldBlock);
  EXPECT_EQ(server.peerDisconnects(), 2u);
  server.close();
  EXPECT_NE(access(path.c_str(), F_OK), 0);  // socket file removed
  // connecting to nothing: a named failure
  UserspaceCan lonely;
  UserspaceCanConfig cc;
  cc.kind = UserspaceCanConfig::Kind::kUnixConnect;
  cc.path = path.c_str();
  const OpenResult r = lonely.open(cc);
  EXPECT_EQ(r.result, CanResult::kIoError);
  EXPECT_EQ(r.err, ENOENT);
  EXPECT_NE(std::strstr(r.reason, "connect"), nullptr);
  EXPECT_EQ(lonely.send(frame(1, 1)), CanResult::kNotOpen);
}

TEST(UserspaceCan, ListenRefusesToReplaceARegularFile) {
  const std::string path = tmpPath("file");
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  UserspaceCan s;
  UserspaceCanConfig c;
  c.kind = UserspaceCanConfig::Kind::kUnixListen;
  c.path = path.c_str();
  const OpenResult r = s.open(c);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.err, EEXIST);
  EXPECT_EQ(access(path.c_str(), F_OK), 0);  // untouched
  unlink(path.c_str());
}

std::uint16_t freeUdpPort() {
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  close(s);
  return ntohs(a.sin_port);
}

TEST(UserspaceCan, LoopbackUdp) {
  const std::uint16_t pa = freeUdpPort(), pb = freeUdpPort();
  UserspaceCan a, b;
  UserspaceCanConfig ca, cb;
  const std::string sa = "udp:" + std::to_string(pa) + ":" + std::to_string(pb);
  const std::string sb = "udp:" + std::to_string(pb) + ":" + std::to_string(pa);
  ASSERT_TRUE(parseUserspaceSpec(sa.c_str(), ca));
  ASSERT_TRUE(parseUserspaceSpec(sb.c_str(), cb));
  ASSERT_TRUE(a.open(ca).ok());
  ASSERT_TRUE(b.open(cb).ok());
  ASSERT_EQ(a.send(frame(0x55, 16, true)), CanResult::kOk);
  CanFrame in;
  CanResult r = CanResult::kWouldBlock;
  for (int i = 0; i < 1000 && r == CanResult::kWouldBlock; ++i) {
    r = b.receive(in);
    if (r == CanResult::kWouldBlock) usleep(1000);
  }
  ASSERT_EQ(r, CanResult::kOk);
  EXPECT_TRUE(in.fd);
  EXPECT_EQ(in.len, 16);
  EXPECT_EQ(in.data, frame(0x55, 16, true).data);
}

TEST(UserspaceCan, SpecParsing) {
  UserspaceCanConfig c;
  EXPECT_FALSE(parseUserspaceSpec(nullptr, c));
  EXPECT_FALSE(parseUserspaceSpec("", c));
  EXPECT_FALSE(parseUserspaceSpec("unix:", c));
  EXPECT_FALSE(parseUserspaceSpec("udp:1", c));
  EXPECT_FALSE(parseUserspaceSpec("udp:0:5", c));
  EXPECT_FALSE(parseUserspaceSpec("udp:5:70000", c));
  EXPECT_FALSE(parseUserspaceSpec("udp:5:6x", c));
  EXPECT_FALSE(parseUserspaceSpec("tcp:1:2", c));
  EXPECT_FALSE(parseUserspaceSpec(("unix:" + std::string(200, 'x')).c_str(), c));
  ASSERT_TRUE(parseUserspaceSpec("udp:5000:5001", c));
  EXPECT_EQ(c.kind, UserspaceCanConfig::Kind::kUdp);
  EXPECT_EQ(c.local_port, 5000);
  EXPECT_EQ(c.remote_port, 5001);
}

TEST(BusPoller, ReportsWhichBusHasFrames) {
  UserspaceCan a0, b0, a1, b1;
  ASSERT_TRUE(UserspaceCan::makePair(a0, b0).ok());
  ASSERT_TRUE(UserspaceCan::makePair(a1, b1).ok());
  BusPoller<4> poller;
  ASSERT_TRUE(poller.add(b0));
  ASSERT_TRUE(poller.add(b1));
  EXPECT_EQ(poller.wait(0), 0);
  ASSERT_EQ(a1.send(frame(9, 1)), CanResult::kOk);
  EXPECT_EQ(poller.wait(0.1), 0b10);
  ASSERT_EQ(a0.send(frame(9, 1)), CanResult::kOk);
  EXPECT_EQ(poller.wait(0.1), 0b11);
  BusPoller<1> small;
  EXPECT_TRUE(small.add(b0));
  EXPECT_FALSE(small.add(b1));
}

TEST(SocketCan, OpenFailureIsNamed) {
  SocketCan bus;
  SocketCanConfig c;
  c.ifname = "wbcnosuch0";
  const OpenResult r = bus.open(c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.result, CanResult::kIoError);
  // no CAN in this kernel (EAFNOSUPPORT) or no such interface (ENODEV)
  EXPECT_TRUE(r.err == EAFNOSUPPORT || r.err == ENODEV) << r.err << " " << r.reason;
  EXPECT_FALSE(bus.isOpen());
  EXPECT_EQ(bus.send(frame(1, 1)), CanResult::kNotOpen);
  CanFrame in;
  EXPECT_EQ(bus.receive(in), CanResult::kNotOpen);
  c.ifname = "a_name_longer_than_ifnamsiz";
  EXPECT_EQ(bus.open(c).result, CanResult::kInvalidFrame);
}

}  // namespace
}  // namespace wbc::hal::can
