// tests/fuzz — libFuzzer target: the receive path of the userspace CAN transport
// (hal/can/frame_socket.cpp + userspace_can.cpp) on real sockets. The input is cut
// into datagrams (first byte of each chunk = its length) written to one end of a
// SOCK_SEQPACKET pair; the other end's receive() must never crash, must return
// kOk only with a valid frame, count every malformed datagram in rx_invalid (and
// every datagram exactly once, error frames without class bits being filtered), and
// latch bus-off exactly when an accepted error frame says so.
//
// Room: tests (fuzz). Host clang build only.
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/can/userspace_can.hpp"

using namespace wbc::hal::can;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, sv) != 0) return 0;
  UserspaceCan bus;
  UserspaceCanConfig c;
  c.kind = UserspaceCanConfig::Kind::kAdoptFd;
  c.fd = sv[0];
  c.fd_frames = size > 0 && (data[0] & 1);
  if (!bus.open(c).ok()) std::abort();
  std::size_t at = size > 0 ? 1 : 0;
  int written = 0;
  int filtered = 0;  // error frames without class bits: no error mask passes them (kernel rule)
  while (at < size && written < 64) {
    const std::size_t n = data[at] < size - at - 1 ? data[at] : size - at - 1;
    if (n > 0 && send(sv[1], data + at + 1, n, 0) != static_cast<ssize_t>(n)) break;
    if (n > 0) {
      ++written;
      CanFrame d;
      if (decodeWire(data + at + 1, n, c.fd_frames, d) == WireError::kOk && d.error && d.id == 0)
        ++filtered;
    }
    at += n + 1;
  }
  bool saw_bus_off = false;
  int results = 0;
  for (int i = 0; i < 200; ++i) {
    CanFrame f;
    const CanResult r = bus.receive(f);
    if (r == CanResult::kWouldBlock) break;
    check(r == CanResult::kOk || r == CanResult::kInvalidFrame);
    ++results;
    if (r == CanResult::kOk) {
      check(f.len <= (f.fd ? 64 : 8));
      check(!f.fd || c.fd_frames);
      if (f.error && classifyError(f).bus_off) saw_bus_off = true;
    }
  }
  const BusStats& s = bus.stats();
  check(results == written - filtered);
  check(s.rx_frames + s.error_frames + s.rx_invalid ==
        static_cast<std::uint64_t>(written - filtered));
  check(s.bus_off == saw_bus_off);
  close(sv[1]);
  return 0;
}
