// firmware/app/operator — UDP command socket (see udp_command.hpp).
//
// Room: firmware/app. std + POSIX sockets; no heap, no exceptions.
#include "operator/udp_command.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <limits>

namespace wbc::op {

int modePriority(ModeRequest m) {
  // several packets in one poll: the safest request wins (damp > stand down > stand up)
  switch (m) {
    case ModeRequest::kDamp:
      return 3;
    case ModeRequest::kStandDown:
      return 2;
    case ModeRequest::kStandUp:
      return 1;
    case ModeRequest::kNone:
      break;
  }
  return 0;
}

UdpCommandSource::~UdpCommandSource() { close(); }

void UdpCommandSource::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool UdpCommandSource::open(const UdpCommandConfig& cfg, int& errno_out, const char*& reason) {
  close();
  errno_out = 0;
  reason = "ok";
  if (!(cfg.timeout_s > 0) || !std::isfinite(cfg.timeout_s)) {
    errno_out = EINVAL;
    reason = "timeout_s must be a positive number of seconds";
    return false;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(cfg.port);
  if (cfg.address == nullptr || inet_pton(AF_INET, cfg.address, &a.sin_addr) != 1) {
    errno_out = EINVAL;
    reason = "address is not an IPv4 address (a.b.c.d)";
    return false;
  }
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (s < 0) {
    errno_out = errno;
    reason = "socket(AF_INET, SOCK_DGRAM)";
    return false;
  }
  if (::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    errno_out = errno;
    reason = "bind(address:port): port in use or address not local";
    ::close(s);
    return false;
  }
  socklen_t len = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  fd_ = s;
  port_ = ntohs(a.sin_port);
  cfg_ = cfg;
  seq_ = SequenceGuard{};
  stats_ = UdpCommandStats{};
  last_ = OperatorCommand{};
  last_.stamp = -std::numeric_limits<double>::infinity();
  have_valid_ = false;
  was_timed_out_ = true;
  pending_mode_ = ModeRequest::kNone;
  return true;
}

bool UdpCommandSource::poll(double now, OperatorCommand& out) {
  bool fresh = false;
  for (int i = 0; fd_ >= 0 && i < kMaxPerPoll; ++i) {
    std::uint8_t buf[kPacketSize + 1];  // one byte more: an oversized datagram is seen as such
    const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK) stats_.last_errno = errno;
      break;
    }
    ++stats_.datagrams;
    CommandPacket p;
    PacketError e = decodePacket(buf, static_cast<std::size_t>(n), cfg_.limits, p);
    if (e == PacketError::kOk && !seq_.accept(p.session, p.sequence))
      e = PacketError::kStaleSequence;
    if (e != PacketError::kOk) {
      ++stats_.invalid;
      ++stats_.by_reason[static_cast<std::size_t>(e)];
      continue;
    }
    ++stats_.valid;
    const ModeRequest keep = pending_mode_;
    last_ = toCommand(p, now);
    pending_mode_ = modePriority(last_.mode) >= modePriority(keep) ? last_.mode : keep;
    have_valid_ = true;
    fresh = true;
  }
  stats_.session_changes = seq_.sessionChanges();
  const bool t = timedOut(now);
  if (t && !was_timed_out_) ++stats_.timeouts;
  was_timed_out_ = t;
  out = last_;
  out.mode = pending_mode_;  // a mode request is an event: handed out once
  pending_mode_ = ModeRequest::kNone;
  if (t) {  // a stale command says "stand still"; its old stamp keeps the watchdog firing
    out.vx = out.vy = out.wz = 0;
    out.mode = ModeRequest::kNone;
  }
  return fresh;
}

bool UdpCommandSource::timedOut(double now) const {
  return !have_valid_ || !(now - last_.stamp <= cfg_.timeout_s);
}

}  // namespace wbc::op
