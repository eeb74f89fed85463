// firmware/app/operator — the UDP operator command socket of the deployment
// binary: bound to 127.0.0.1 by default, non-blocking, every datagram decoded
// and validated (command_packet.hpp) and checked against the sequence rule;
// invalid packets are counted by reason and ignored.
//
// The command timeout: the OperatorCommand handed out carries the time of the
// last VALID packet as its stamp, so the controller's command watchdog
// (ControllerParams::command_timeout, age = sensor time - cmd.stamp) stops the
// robot walking when valid packets stop, whatever else arrives. timedOut()
// makes the same condition visible to the binary (log, operator display).
//
// Room: firmware/app (operator input; host + aarch64). std + POSIX sockets: no
// heap, no exceptions. open() at start-up; poll() once per tick, bounded.
#pragma once

#include <array>
#include <cstdint>

#include "common/command.hpp"
#include "operator/command_packet.hpp"

namespace wbc::op {

struct UdpCommandConfig {
  const char* address = "127.0.0.1";  ///< IPv4 address to bind (loopback by default)
  std::uint16_t port = 9870;          ///< UDP port [-]; 0 = any free port (tests)
  double timeout_s = 0.25;            ///< no valid packet for this long: timedOut() [s]
  CommandLimits limits{};
};

struct UdpCommandStats {
  std::uint64_t datagrams = 0;  ///< datagrams read
  std::uint64_t valid = 0;      ///< accepted packets
  std::uint64_t invalid = 0;    ///< rejected packets (sum of by_reason)
  std::array<std::uint64_t, static_cast<std::size_t>(PacketError::kCount)> by_reason{};
  std::uint64_t session_changes = 0;
  std::uint64_t timeouts = 0;  ///< transitions into timedOut()
  int last_errno = 0;
};

class UdpCommandSource {
 public:
  UdpCommandSource() = default;
  ~UdpCommandSource();
  UdpCommandSource(const UdpCommandSource&) = delete;
  UdpCommandSource& operator=(const UdpCommandSource&) = delete;

  /// Binds the socket. False with errno_out/reason on failure (bad address, port in use).
  bool open(const UdpCommandConfig& cfg, int& errno_out, const char*& reason);
  void close();
  /// The bound port (useful with port 0).
  std::uint16_t port() const { return port_; }

  /// Reads every pending datagram (at most kMaxPerPoll), keeps the newest valid one;
  /// its mode request is handed out by this call only (the safest of the call's
  /// packets, modePriority()), later calls say kNone until another packet asks.
  /// `now` [s] is the caller's clock (the controller's time base). Returns true if a
  /// valid packet arrived during this call. `out` is the last valid command, stamped
  /// with the `now` of its arrival (initially stamp = -inf: timed out from the start).
  bool poll(double now, OperatorCommand& out);
  /// True while no valid packet arrived for timeout_s (or none ever).
  bool timedOut(double now) const;
  const UdpCommandStats& stats() const { return stats_; }

  static constexpr int kMaxPerPoll = 64;

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  UdpCommandConfig cfg_{};
  SequenceGuard seq_{};
  UdpCommandStats stats_{};
  OperatorCommand last_{};
  bool have_valid_ = false;
  bool was_timed_out_ = true;
  ModeRequest pending_mode_ = ModeRequest::kNone;
};

/// Safety order of mode requests (damp 3 > stand down 2 > stand up 1 > none 0).
int modePriority(ModeRequest m);

}  // namespace wbc::op
