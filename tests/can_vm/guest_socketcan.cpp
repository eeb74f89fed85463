// tests/can_vm — the SocketCAN backend (hal/can/socketcan.hpp) against the real
// kernel CAN stack: runs INSIDE the VM (run_can_vm.sh) on vcan0 (CAN FD, MTU 72)
// and vcan1 (classic, MTU 16), and on can0/can1: two emulated SJA1000 controllers
// (qemu kvaser_pci) on one CAN bus with the kernel's real driver. Statically
// linked; gtest prints the details, the exit code is the result the host checks.
//
// Room: tests (guest side). May use anything; touches only vcan0/1 and can0/1.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/can/socketcan.hpp"

namespace wbc::hal::can {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t len, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.fd = fd;
  f.len = len;
  for (int i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(id * 3 + i);
  return f;
}

SocketCanConfig on(const char* ifname) {
  SocketCanConfig c;
  c.ifname = ifname;
  return c;
}

/// Receives one frame, waiting up to 1 s (vcan delivers at once; this only bounds a bug).
CanResult receiveWait(SocketCan& bus, CanFrame& out) {
  for (int i = 0; i < 1000; ++i) {
    const CanResult r = bus.receive(out);
    if (r != CanResult::kWouldBlock) return r;
    usleep(1000);
  }
  return CanResult::kWouldBlock;
}

TEST(SocketCanVm, OpensBothBusesWithTheirMtu) {
  SocketCan fd_bus, classic_bus;
  const OpenResult r0 = fd_bus.open(on("vcan0"));
  ASSERT_TRUE(r0.ok()) << r0.reason << " errno " << r0.err;
  const OpenResult r1 = classic_bus.open(on("vcan1"));
  ASSERT_TRUE(r1.ok()) << r1.reason << " errno " << r1.err;
  EXPECT_EQ(fd_bus.mtu(), 72);
  EXPECT_TRUE(fd_bus.fdEnabled());
  EXPECT_EQ(classic_bus.mtu(), 16);
  EXPECT_FALSE(classic_bus.fdEnabled());
  EXPECT_STREQ(fd_bus.name(), "vcan0");
  SocketCan missing;
  const OpenResult rm = missing.open(on("vcan9"));
  EXPECT_EQ(rm.result, CanResult::kIoError);
  EXPECT_EQ(rm.err, ENODEV);
  EXPECT_NE(std::strstr(rm.reason, "SIOCGIFINDEX"), nullptr);
  SocketCanConfig need_fd = on("vcan1");
  need_fd.require_fd = true;
  const OpenResult rf = missing.open(need_fd);
  EXPECT_EQ(rf.err, EOPNOTSUPP);
  EXPECT_FALSE(missing.isOpen());
}

TEST(SocketCanVm, ClassicAndFdFramesRoundTrip) {
  SocketCan tx, rx;
  ASSERT_TRUE(tx.open(on("vcan0")).ok());
  ASSERT_TRUE(rx.open(on("vcan0")).ok());
  CanFrame ext = frame(0x1ABCDE01, 8);
  ext.extended = true;
  CanFrame rtr = frame(0x321, 0);
  rtr.rtr = true;
  rtr.len = 6;
  CanFrame fd = frame(0x77, 64, true);
  fd.brs = true;
  const CanFrame sent[] = {frame(0x123, 3), ext, rtr, fd, frame(0x78, 12, true), frame(0, 0)};
  for (const CanFrame& f : sent) ASSERT_EQ(tx.send(f), CanResult::kOk);
  for (const CanFrame& f : sent) {
    CanFrame in;
    ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
    EXPECT_EQ(in.id, f.id);
    EXPECT_EQ(in.extended, f.extended);
    EXPECT_EQ(in.rtr, f.rtr);
    EXPECT_EQ(in.fd, f.fd);
    EXPECT_EQ(in.brs, f.brs);
    EXPECT_EQ(in.len, f.len);
    if (!f.rtr) {
      EXPECT_EQ(in.data, f.data);
    }
  }
  CanFrame in;
  EXPECT_EQ(rx.receive(in), CanResult::kWouldBlock);
  EXPECT_EQ(tx.receive(in), CanResult::kWouldBlock);  // no own messages by default
  EXPECT_EQ(tx.stats().tx_frames, 6u);
  EXPECT_EQ(rx.stats().rx_frames, 6u);
}

TEST(SocketCanVm, FdFramesRefusedOnTheClassicBus) {
  SocketCan bus;
  ASSERT_TRUE(bus.open(on("vcan1")).ok());
  EXPECT_EQ(bus.send(frame(0x10, 12, true)), CanResult::kInvalidFrame);
  EXPECT_EQ(bus.send(frame(0x10, 8, true)), CanResult::kInvalidFrame);
  EXPECT_EQ(bus.stats().tx_invalid, 2u);
  EXPECT_EQ(bus.send(frame(0x10, 8)), CanResult::kOk);
  // a classic-only socket on the FD bus does not see FD traffic (kernel rule)
  SocketCanConfig classic_only = on("vcan0");
  classic_only.fd_frames = false;
  SocketCan rx, tx;
  ASSERT_TRUE(rx.open(classic_only).ok());
  ASSERT_TRUE(tx.open(on("vcan0")).ok());
  ASSERT_EQ(tx.send(frame(0x11, 16, true)), CanResult::kOk);
  ASSERT_EQ(tx.send(frame(0x12, 2)), CanResult::kOk);
  CanFrame in;
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x12u);
}

TEST(SocketCanVm, KernelFilters) {
  SocketCanConfig c = on("vcan0");
  ASSERT_TRUE(c.filters.add(CanFilter::standard(0x140, 0x7F0)));
  ASSERT_TRUE(c.filters.add(CanFilter::extended(0x18FF0001)));
  SocketCan rx, tx;
  ASSERT_TRUE(rx.open(c).ok());
  ASSERT_TRUE(tx.open(on("vcan0")).ok());
  CanFrame ext_ok = frame(0x18FF0001, 1);
  ext_ok.extended = true;
  CanFrame ext_no = frame(0x18FF0002, 1);
  ext_no.extended = true;
  for (const CanFrame& f :
       {frame(0x100, 1), frame(0x141, 1), ext_no, frame(0x150, 1), ext_ok, frame(0x14F, 1)})
    ASSERT_EQ(tx.send(f), CanResult::kOk);
  CanFrame in;
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x141u);
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x18FF0001u);
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x14Fu);
  usleep(10000);
  EXPECT_EQ(rx.receive(in), CanResult::kWouldBlock);
  // an inverted filter: everything but 0x7FF
  SocketCanConfig ci = on("vcan0");
  CanFilter f = CanFilter::standard(0x7FF);
  f.invert = true;
  ASSERT_TRUE(ci.filters.add(f));
  SocketCan rxi;
  ASSERT_TRUE(rxi.open(ci).ok());
  ASSERT_EQ(tx.send(frame(0x7FF, 1)), CanResult::kOk);
  ASSERT_EQ(tx.send(frame(0x7FE, 1)), CanResult::kOk);
  ASSERT_EQ(receiveWait(rxi, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x7FEu);
}

TEST(SocketCanVm, KernelTimestampsAreReceiveTimes) {
  SocketCan tx, rx;
  ASSERT_TRUE(tx.open(on("vcan0")).ok());
  ASSERT_TRUE(rx.open(on("vcan0")).ok());
  const double t0 = monotonicNow();
  ASSERT_EQ(tx.send(frame(1, 1)), CanResult::kOk);
  usleep(30000);
  ASSERT_EQ(tx.send(frame(2, 1)), CanResult::kOk);
  const double t1 = monotonicNow();
  usleep(30000);  // both read long after they arrived
  CanFrame a, b;
  ASSERT_EQ(rx.receive(a), CanResult::kOk);
  ASSERT_EQ(rx.receive(b), CanResult::kOk);
  // stamped by the kernel on arrival (not when read): ~30 ms apart, both before t1
  EXPECT_GE(a.stamp, t0 - 1e-3);
  EXPECT_LE(b.stamp, t1 + 1e-3);
  EXPECT_GT(b.stamp - a.stamp, 0.020);
  EXPECT_LT(b.stamp - a.stamp, 1.0);  // generous: the emulated guest may be preempted
  EXPECT_LT(b.stamp, monotonicNow() - 0.020);
}

/// Writes an error frame with a raw CAN_RAW socket: on vcan the kernel loops it back
/// to the sockets whose CAN_RAW_ERR_FILTER matches, as a controller's would arrive.
void injectError(const char* ifname, std::uint32_t classes, std::uint8_t d1 = 0) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  ASSERT_EQ(ioctl(s, SIOCGIFINDEX, &ifr), 0);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = ifr.ifr_ifindex;
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  struct can_frame k {};
  k.can_id = CAN_ERR_FLAG | classes;
  k.len = CAN_ERR_DLC;
  k.data[1] = d1;
  ASSERT_EQ(write(s, &k, sizeof k), static_cast<ssize_t>(sizeof k)) << std::strerror(errno);
  close(s);
}

TEST(SocketCanVm, ErrorFramesAndLatchedBusOff) {
  SocketCan bus, quiet;
  ASSERT_TRUE(bus.open(on("vcan0")).ok());
  SocketCanConfig no_errors = on("vcan0");
  no_errors.err_mask = 0;
  ASSERT_TRUE(quiet.open(no_errors).ok());
  injectError("vcan0", CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  CanFrame in;
  ASSERT_EQ(receiveWait(bus, in), CanResult::kOk);
  EXPECT_TRUE(in.error);
  EXPECT_EQ(bus.ctrlState(), CtrlState::kErrorPassive);
  injectError("vcan0", CAN_ERR_BUSOFF);
  ASSERT_EQ(receiveWait(bus, in), CanResult::kOk);
  EXPECT_TRUE(in.error);
  EXPECT_TRUE(bus.stats().bus_off);
  EXPECT_EQ(bus.stats().bus_off_events, 1u);
  EXPECT_EQ(bus.stats().error_frames, 2u);
  EXPECT_EQ(bus.send(frame(1, 1)), CanResult::kBusOff);
  // recovery only when asked: vcan has no controller to restart (EOPNOTSUPP)
  EXPECT_EQ(bus.recover(), CanResult::kOk);
  EXPECT_EQ(bus.lastRestartErrno(), EOPNOTSUPP);
  EXPECT_FALSE(bus.stats().bus_off);
  EXPECT_EQ(bus.send(frame(1, 1)), CanResult::kOk);
  usleep(10000);
  EXPECT_EQ(quiet.receive(in), CanResult::kOk);  // the data frame only, no error frames
  EXPECT_FALSE(in.error);
  EXPECT_EQ(quiet.receive(in), CanResult::kWouldBlock);
  EXPECT_EQ(quiet.stats().error_frames, 0u);
  EXPECT_FALSE(quiet.stats().bus_off);
}

TEST(SocketCanVm, KernelDropsAreCounted) {
  SocketCanConfig small = on("vcan1");
  small.rcvbuf_bytes = 4096;  // the kernel doubles it; a few dozen frames fit
  SocketCan rx, tx;
  ASSERT_TRUE(rx.open(small).ok());
  ASSERT_TRUE(tx.open(on("vcan1")).ok());
  int sent = 0;
  for (int i = 0; i < 2000; ++i) {
    if (tx.send(frame(static_cast<std::uint32_t>(i & 0x7FF), 8)) == CanResult::kOk) {
      ++sent;
    } else {
      usleep(100);
    }
  }
  EXPECT_GT(sent, 500);
  CanFrame in;
  int got = 0;
  while (rx.receive(in) == CanResult::kOk) ++got;
  EXPECT_GT(got, 0);
  EXPECT_LT(got, sent);
  // the kernel stamps its drop count (SO_RXQ_OVFL) on frames queued after the drops
  EXPECT_EQ(rx.stats().rx_overflow, 0u);
  ASSERT_EQ(tx.send(frame(0x7FF, 1)), CanResult::kOk);
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x7FFu);
  EXPECT_EQ(rx.stats().rx_overflow + got, static_cast<std::uint64_t>(sent));
}

TEST(SocketCanVm, TwoBusesAtOnce) {
  SocketCan tx0, tx1, rx0, rx1;
  ASSERT_TRUE(tx0.open(on("vcan0")).ok());
  ASSERT_TRUE(tx1.open(on("vcan1")).ok());
  ASSERT_TRUE(rx0.open(on("vcan0")).ok());
  ASSERT_TRUE(rx1.open(on("vcan1")).ok());
  BusPoller<2> poller;
  ASSERT_TRUE(poller.add(rx0));
  ASSERT_TRUE(poller.add(rx1));
  EXPECT_EQ(poller.wait(0), 0);
  ASSERT_EQ(tx1.send(frame(0x201, 2)), CanResult::kOk);
  EXPECT_EQ(poller.wait(0.5), 0b10);
  ASSERT_EQ(tx0.send(frame(0x101, 24, true)), CanResult::kOk);
  EXPECT_EQ(poller.wait(0.5), 0b11);
  CanFrame in;
  ASSERT_EQ(rx0.receive(in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x101u);
  EXPECT_TRUE(in.fd);
  ASSERT_EQ(rx1.receive(in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x201u);
  EXPECT_EQ(rx0.receive(in), CanResult::kWouldBlock);  // no cross-talk
  EXPECT_EQ(rx1.receive(in), CanResult::kWouldBlock);
  // interleaved traffic on both buses keeps per-bus order and counts
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(tx0.send(frame(static_cast<std::uint32_t>(i), 8)), CanResult::kOk);
    ASSERT_EQ(tx1.send(frame(static_cast<std::uint32_t>(0x400 + i), 8)), CanResult::kOk);
  }
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(receiveWait(rx0, in), CanResult::kOk);
    EXPECT_EQ(in.id, static_cast<std::uint32_t>(i));
    ASSERT_EQ(receiveWait(rx1, in), CanResult::kOk);
    EXPECT_EQ(in.id, static_cast<std::uint32_t>(0x400 + i));
  }
  EXPECT_EQ(rx0.stats().rx_frames, 101u);
  EXPECT_EQ(rx1.stats().rx_frames, 101u);
}

TEST(SocketCanVm, InterfaceDownIsAnIoError) {
  SocketCan bus;
  ASSERT_TRUE(bus.open(on("vcan1")).ok());
  ASSERT_EQ(system("ip link set down vcan1"), 0);
  EXPECT_EQ(bus.send(frame(1, 1)), CanResult::kIoError);
  EXPECT_EQ(bus.stats().last_errno, ENETDOWN);
  ASSERT_EQ(system("ip link set up vcan1"), 0);
  EXPECT_EQ(bus.send(frame(1, 1)), CanResult::kOk);
}

std::string readFile(const char* path) {
  std::string out;
  if (FILE* f = std::fopen(path, "r")) {
    char buf[512];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    std::fclose(f);
  }
  return out;
}

/// Waits (bounded, 10 s: the guest may be slow under load) until process `pid` has a
/// socket open, plus a margin for its bind().
bool waitForSocket(const std::string& pid_text) {
  const int pid = std::atoi(pid_text.c_str());
  if (pid <= 0) return false;
  for (int i = 0; i < 1000; ++i) {
    for (int fd = 0; fd < 16; ++fd) {
      char link[64], target[128] = {};
      std::snprintf(link, sizeof link, "/proc/%d/fd/%d", pid, fd);
      const ssize_t n = readlink(link, target, sizeof target - 1);
      if (n > 0 && std::strncmp(target, "socket:", 7) == 0) {
        usleep(100000);
        return true;
      }
    }
    usleep(10000);
  }
  return false;
}

// Interop with the standard tools (can-utils, copied into the guest by
// run_can_vm.sh --host-bin): frames from cansend arrive decoded, frames we send
// show in candump -L (the log format the firmware's own CAN log uses).
TEST(SocketCanVm, CanUtilsInterop) {
  ASSERT_EQ(access("/usr/bin/cansend", X_OK), 0) << "cansend not in the guest (can-utils)";
  ASSERT_EQ(access("/usr/bin/candump", X_OK), 0) << "candump not in the guest (can-utils)";
  SocketCan rx;
  ASSERT_TRUE(rx.open(on("vcan0")).ok());
  ASSERT_EQ(system("cansend vcan0 123#DEADBEEF"), 0);
  ASSERT_EQ(system("cansend vcan0 1ABCDE01#R"), 0);
  ASSERT_EQ(system("cansend vcan0 456##1.00112233445566778899AABB"), 0);
  CanFrame in;
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x123u);
  ASSERT_EQ(in.len, 4);
  EXPECT_EQ(in.data[0], 0xDE);
  EXPECT_EQ(in.data[3], 0xEF);
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_TRUE(in.extended && in.rtr);
  EXPECT_EQ(in.id, 0x1ABCDE01u);
  ASSERT_EQ(receiveWait(rx, in), CanResult::kOk);
  EXPECT_TRUE(in.fd && in.brs);
  ASSERT_EQ(in.len, 12);
  EXPECT_EQ(in.data[11], 0xBB);

  ASSERT_EQ(system("candump -L -n 3 -T 10000 vcan0 > /tmp/candump.log 2>&1 & "
                   "echo $! > /tmp/candump.pid"),
            0);
  ASSERT_TRUE(waitForSocket(readFile("/tmp/candump.pid"))) << "candump did not start";
  SocketCan tx;
  ASSERT_TRUE(tx.open(on("vcan0")).ok());
  CanFrame ext = frame(0x18FF0001, 2);
  ext.extended = true;
  CanFrame fd = frame(0x77, 16, true);
  fd.brs = true;
  ASSERT_EQ(tx.send(frame(0x321, 5)), CanResult::kOk);
  ASSERT_EQ(tx.send(ext), CanResult::kOk);
  ASSERT_EQ(tx.send(fd), CanResult::kOk);
  std::string log;
  for (int i = 0; i < 100 && std::count(log.begin(), log.end(), '\n') < 3; ++i) {
    usleep(50000);
    log = readFile("/tmp/candump.log");
  }
  std::printf("candump -L:\n%s", log.c_str());
  // frame(id, len): data[i] = id * 3 + i (low byte)
  EXPECT_NE(log.find(" vcan0 321#6364656667\n"), std::string::npos);
  EXPECT_NE(log.find(" vcan0 18FF0001#0304\n"), std::string::npos);
  // FD flags nibble: BRS (1), plus FDF (4) which 6.1 sets on every FD frame
  const bool fd_ok =
      log.find(" vcan0 077##165666768696A6B6C6D6E6F7071727374\n") != std::string::npos ||
      log.find(" vcan0 077##565666768696A6B6C6D6E6F7071727374\n") != std::string::npos;
  EXPECT_TRUE(fd_ok);
}

// ---- can0, can1: two emulated SJA1000 controllers (Kvaser PCIcan) on one qemu CAN
// bus, 1 Mbit/s, driven by the kernel's sja1000 driver: real CAN netdevs (not vcan).

/// Resets a controller (down/up puts the SJA1000 through reset mode).
void resetController(const char* ifname) {
  const std::string down = std::string("ip link set down ") + ifname;
  const std::string up = std::string("ip link set up ") + ifname;
  ASSERT_EQ(system(down.c_str()), 0);
  ASSERT_EQ(system(up.c_str()), 0);
}

TEST(SocketCanController, FramesCrossTheBusBetweenTwoControllers) {
  // Both from reset (down/up), so earlier traffic cannot matter.
  resetController("can0");
  resetController("can1");
  SocketCan c0, c1;
  const OpenResult r0 = c0.open(on("can0"));
  ASSERT_TRUE(r0.ok()) << r0.reason << " errno " << r0.err;
  ASSERT_TRUE(c1.open(on("can1")).ok());
  EXPECT_EQ(c0.mtu(), 16);  // SJA1000: classic CAN only
  EXPECT_FALSE(c0.fdEnabled());
  EXPECT_EQ(c0.send(frame(0x10, 8, true)), CanResult::kInvalidFrame);
  CanFrame ext = frame(0x0ABCDEF1, 8);
  ext.extended = true;
  // RTR with DLC 0: qemu 7.2's SJA1000 model stores DLC data bytes for an RTR frame
  // in its RX FIFO, which the (correct) driver does not read, shifting every later
  // frame (seen: the next frames arrive garbled). An RTR frame with a DLC is checked
  // on vcan above.
  CanFrame rtr = frame(0x7F0, 0);
  rtr.rtr = true;
  const double t0 = monotonicNow();
  const CanFrame sent[] = {frame(0x001, 8), ext, rtr, frame(0x3FF, 0), frame(0x7FF, 1)};
  for (const CanFrame& f : sent) {
    CanResult r = CanResult::kWouldBlock;
    for (int i = 0; i < 1000 && r == CanResult::kWouldBlock; ++i) {  // one TX buffer
      r = c0.send(f);
      if (r == CanResult::kWouldBlock) usleep(1000);
    }
    ASSERT_EQ(r, CanResult::kOk);
  }
  for (const CanFrame& f : sent) {
    CanFrame in;
    ASSERT_EQ(receiveWait(c1, in), CanResult::kOk);
    EXPECT_EQ(in.id, f.id);
    EXPECT_EQ(in.extended, f.extended);
    EXPECT_EQ(in.rtr, f.rtr);
    EXPECT_EQ(in.len, f.len);
    if (!f.rtr) {
      EXPECT_EQ(in.data, f.data);
    }
    EXPECT_GE(in.stamp, t0 - 1e-3);
    EXPECT_LE(in.stamp, monotonicNow() + 1e-3);
  }
  // and back, with both controllers polled at once alongside a vcan bus
  ASSERT_EQ(c1.send(frame(0x555, 3)), CanResult::kOk);
  BusPoller<2> poller;
  ASSERT_TRUE(poller.add(c0));
  ASSERT_TRUE(poller.add(c1));
  long mask = 0;
  for (int i = 0; i < 100 && (mask & 1) == 0; ++i) mask = poller.wait(0.01);
  EXPECT_EQ(mask & 1, 1);
  CanFrame in;
  ASSERT_EQ(receiveWait(c0, in), CanResult::kOk);
  EXPECT_EQ(in.id, 0x555u);
  EXPECT_EQ(c1.stats().tx_frames, 1u);
  EXPECT_EQ(c1.stats().rx_frames, 5u);
}

TEST(SocketCanController, ControllerStateFromTheKernel) {
  SocketCan c0, v0;
  ASSERT_TRUE(c0.open(on("can0")).ok());
  ASSERT_TRUE(v0.open(on("vcan0")).ok());
  CtrlState st = CtrlState::kBusOff;
  ASSERT_EQ(c0.queryCtrlState(st), CanResult::kOk);
  EXPECT_EQ(st, CtrlState::kErrorActive);
  EXPECT_FALSE(c0.stats().bus_off);
  EXPECT_EQ(v0.queryCtrlState(st), CanResult::kIoError);  // vcan: no controller
  EXPECT_EQ(v0.stats().last_errno, EOPNOTSUPP);
  ASSERT_EQ(system("ip link set down can1"), 0);
  SocketCan c1;
  ASSERT_TRUE(c1.open(on("can1")).ok());
  EXPECT_EQ(c1.queryCtrlState(st), CanResult::kIoError);  // stopped
  EXPECT_EQ(c1.stats().last_errno, ENETDOWN);
  ASSERT_EQ(system("ip link set up can1"), 0);
  ASSERT_EQ(c1.queryCtrlState(st), CanResult::kOk);
  EXPECT_EQ(st, CtrlState::kErrorActive);
}

TEST(SocketCanController, RecoverSendsAWellFormedRestartRequest) {
  // A CAN netdev that is not bus-off answers IFLA_CAN_RESTART with EBUSY (a malformed
  // request would be EINVAL, a non-CAN device EOPNOTSUPP as on vcan): the latch clears.
  SocketCan c0;
  ASSERT_TRUE(c0.open(on("can0")).ok());
  injectError("can0", CAN_ERR_BUSOFF);  // local loopback of an error frame
  CanFrame in;
  CanResult r = CanResult::kWouldBlock;
  for (int i = 0; i < 1000; ++i) {
    r = c0.receive(in);
    if (r == CanResult::kOk && in.error) break;
    usleep(1000);
  }
  ASSERT_EQ(r, CanResult::kOk);
  ASSERT_TRUE(c0.stats().bus_off);
  EXPECT_EQ(c0.send(frame(1, 1)), CanResult::kBusOff);
  EXPECT_EQ(c0.recover(), CanResult::kOk);
  EXPECT_EQ(c0.lastRestartErrno(), EBUSY);
  EXPECT_FALSE(c0.stats().bus_off);
  EXPECT_EQ(c0.ctrlState(), CtrlState::kErrorActive);
  usleep(20000);
  while (c0.receive(in) == CanResult::kOk) {
  }
}

}  // namespace
}  // namespace wbc::hal::can
