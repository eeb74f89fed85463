// hal/can — the userspace CAN transport: the identical struct can_frame /
// struct canfd_frame bytes (can_wire.hpp) over a unix SOCK_SEQPACKET socket
// (a socketpair, or a named socket: one end listens, the other connects) or
// over loopback UDP. Same CanIface semantics as SocketCAN: non-blocking, one
// frame per datagram, receive filters and the error-frame mask applied in
// userspace with the kernel's rules, error frames (injected by a peer such as
// the joint-driver emulator) counted and bus-off latched until recover().
// For host tests and the emulator: this machine's kernel has no CAN.
//
// Room: hal (reached by the tick). std + Linux headers only: no heap, no
// exceptions, no RTTI; open() may be called at start-up only.
#pragma once

#include <cstdint>

#include "hal/can/frame_socket.hpp"

namespace wbc::hal::can {

struct UserspaceCanConfig {
  enum class Kind : std::uint8_t {
    kAdoptFd = 0,  ///< an already connected SOCK_SEQPACKET descriptor (socketpair())
    kUnixListen,   ///< bind + listen on `path`; the first peer that connects is the bus
    kUnixConnect,  ///< connect to `path` (another process listens there)
    kUdp,          ///< bind 127.0.0.1:local_port, send to 127.0.0.1:remote_port
  };
  Kind kind = Kind::kUnixConnect;
  const char* path = nullptr;           ///< unix socket path (< 108 bytes)
  int fd = -1;                          ///< kAdoptFd: descriptor taken over (closed by this object)
  std::uint16_t local_port = 0;         ///< kUdp
  std::uint16_t remote_port = 0;        ///< kUdp
  bool fd_frames = true;                ///< carry CAN FD frames too (else FD frames are refused)
  FilterList filters{};                 ///< count 0: every data frame
  std::uint32_t err_mask = kAllErrors;  ///< error classes passed on (0: none)
  const char* name = nullptr;           ///< bus name for logs; default from the kind
};

/// Parses "unix-listen:PATH", "unix:PATH" or "udp:LOCAL_PORT:REMOTE_PORT" into `out`
/// (path points into `spec`, which must outlive `out`). False on a malformed spec.
bool parseUserspaceSpec(const char* spec, UserspaceCanConfig& out);

class UserspaceCan final : public FrameSocketBus {
 public:
  UserspaceCan() = default;
  ~UserspaceCan() override;

  OpenResult open(const UserspaceCanConfig& cfg);
  void close() override;
  int pollFd() const override { return fd_ >= 0 ? fd_ : listen_fd_; }
  /// Whether a listening end has a peer now.
  bool connected() const { return fd_ >= 0; }
  /// Peers that went away since open() (a listening end accepts the next one).
  std::uint64_t peerDisconnects() const { return peer_disconnects_; }

  /// Connects `a` and `b` with a socketpair (both FD-capable if `fd_frames`).
  static OpenResult makePair(UserspaceCan& a, UserspaceCan& b, bool fd_frames = true,
                             const char* name_a = "pair:a", const char* name_b = "pair:b");

 protected:
  bool opened() const override { return fd_ >= 0 || listen_fd_ >= 0; }
  bool ensureConnected() override;
  void onPeerClosed() override;

 private:
  OpenResult setup(int fd, const UserspaceCanConfig& cfg, bool seqpacket);
  int listen_fd_ = -1;
  bool listening_ = false;
  bool unlink_on_close_ = false;
  char path_[108] = {};
  std::uint64_t peer_disconnects_ = 0;
  bool peer_gone_ = false;
};

}  // namespace wbc::hal::can
