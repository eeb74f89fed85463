// hal/can — userspace CAN transport (see userspace_can.hpp).
//
// Room: hal. std + Linux headers; no heap, no exceptions.
#include "hal/can/userspace_can.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace wbc::hal::can {

namespace {
OpenResult bad(const char* reason) { return OpenResult{CanResult::kInvalidFrame, EINVAL, reason}; }

bool setNonblocking(int fd) {
  const int fl = fcntl(fd, F_GETFL, 0);
  return fl >= 0 && fcntl(fd, F_SETFL, fl | O_NONBLOCK) == 0;
}

bool unixAddress(const char* path, sockaddr_un& a) {
  if (path == nullptr) return false;
  const std::size_t n = std::strlen(path);
  if (n == 0 || n >= sizeof a.sun_path) return false;
  a = sockaddr_un{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, path, n);
  return true;
}

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}
}  // namespace

bool parseUserspaceSpec(const char* spec, UserspaceCanConfig& out) {
  if (spec == nullptr) return false;
  auto starts = [&](const char* p) { return std::strncmp(spec, p, std::strlen(p)) == 0; };
  if (starts("unix-listen:")) {
    out.kind = UserspaceCanConfig::Kind::kUnixListen;
    out.path = spec + std::strlen("unix-listen:");
    return out.path[0] != '\0' && std::strlen(out.path) < sizeof(sockaddr_un{}.sun_path);
  }
  if (starts("unix:")) {
    out.kind = UserspaceCanConfig::Kind::kUnixConnect;
    out.path = spec + std::strlen("unix:");
    return out.path[0] != '\0' && std::strlen(out.path) < sizeof(sockaddr_un{}.sun_path);
  }
  if (starts("udp:")) {
    const char* p = spec + 4;
    char* end = nullptr;
    errno = 0;
    const long local = std::strtol(p, &end, 10);
    if (errno != 0 || end == p || *end != ':' || local <= 0 || local > 65535) return false;
    p = end + 1;
    const long remote = std::strtol(p, &end, 10);
    if (errno != 0 || end == p || *end != '\0' || remote <= 0 || remote > 65535) return false;
    out.kind = UserspaceCanConfig::Kind::kUdp;
    out.local_port = static_cast<std::uint16_t>(local);
    out.remote_port = static_cast<std::uint16_t>(remote);
    return true;
  }
  return false;
}

UserspaceCan::~UserspaceCan() { close(); }

void UserspaceCan::close() {
  FrameSocketBus::close();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
  if (unlink_on_close_) ::unlink(path_);
  unlink_on_close_ = false;
  listening_ = false;
}

OpenResult UserspaceCan::setup(int fd, const UserspaceCanConfig& cfg, bool seqpacket) {
  fd_frames_ = cfg.fd_frames;
  soft_filter_ = true;
  filters_ = cfg.filters;
  err_mask_ = cfg.err_mask;
  peer_close_on_eof_ = seqpacket;
  stats_ = BusStats{};
  peer_gone_ = false;
  state_ = CtrlState::kErrorActive;
  have_ovfl_ = false;
  last_ovfl_ = 0;
  if (fd >= 0) {
    const int one = 1;
    // kernel receive timestamps and queue-overflow counts, as on a CAN_RAW socket
    setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
    setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  }
  return OpenResult{};
}

OpenResult UserspaceCan::open(const UserspaceCanConfig& cfg) {
  close();
  using Kind = UserspaceCanConfig::Kind;
  if (cfg.filters.count > kMaxFilters) return bad("too many filters");
  switch (cfg.kind) {
    case Kind::kAdoptFd: {
      if (cfg.fd < 0) return bad("kAdoptFd without a descriptor");
      int type = 0;
      socklen_t len = sizeof type;
      if (getsockopt(cfg.fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0)
        return openFailure(-1, "getsockopt(SO_TYPE) of the adopted descriptor", errno);
      if (type != SOCK_SEQPACKET) return bad("adopted descriptor is not SOCK_SEQPACKET");
      if (!setNonblocking(cfg.fd)) return openFailure(-1, "fcntl(O_NONBLOCK)", errno);
      fd_ = cfg.fd;
      setup(fd_, cfg, true);
      setName("seqpacket:", cfg.name ? cfg.name : "fd");
      return OpenResult{};
    }
    case Kind::kUnixListen: {
      sockaddr_un a{};
      if (!unixAddress(cfg.path, a)) return bad("unix socket path empty or too long");
      const int s = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (s < 0) return openFailure(-1, "socket(AF_UNIX, SOCK_SEQPACKET)", errno);
      struct stat st {};
      // a stale socket file from an earlier run is replaced; any other file is not touched
      if (lstat(cfg.path, &st) == 0) {
        if (!S_ISSOCK(st.st_mode)) return openFailure(s, "path exists and is not a socket", EEXIST);
        ::unlink(cfg.path);
      }
      if (::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
        return openFailure(s, "bind(unix socket path)", errno);
      if (::listen(s, 1) != 0) return openFailure(s, "listen()", errno);
      listen_fd_ = s;
      listening_ = true;
      unlink_on_close_ = true;
      std::memcpy(path_, a.sun_path, sizeof path_);
      setup(-1, cfg, true);
      setName("unix-listen:", cfg.name ? cfg.name : cfg.path);
      return OpenResult{};
    }
    case Kind::kUnixConnect: {
      sockaddr_un a{};
      if (!unixAddress(cfg.path, a)) return bad("unix socket path empty or too long");
      const int s = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
      if (s < 0) return openFailure(-1, "socket(AF_UNIX, SOCK_SEQPACKET)", errno);
      if (::connect(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
        return openFailure(s, "connect(unix socket path): is the other end listening?", errno);
      if (!setNonblocking(s)) return openFailure(s, "fcntl(O_NONBLOCK)", errno);
      fd_ = s;
      setup(fd_, cfg, true);
      setName("unix:", cfg.name ? cfg.name : cfg.path);
      return OpenResult{};
    }
    case Kind::kUdp: {
      if (cfg.local_port == 0 || cfg.remote_port == 0) return bad("udp ports must be 1..65535");
      const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (s < 0) return openFailure(-1, "socket(AF_INET, SOCK_DGRAM)", errno);
      const sockaddr_in local = loopback(cfg.local_port);
      const sockaddr_in remote = loopback(cfg.remote_port);
      if (::bind(s, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0)
        return openFailure(s, "bind(127.0.0.1:local_port)", errno);
      if (::connect(s, reinterpret_cast<const sockaddr*>(&remote), sizeof remote) != 0)
        return openFailure(s, "connect(127.0.0.1:remote_port)", errno);
      fd_ = s;
      setup(fd_, cfg, false);
      setName("udp:", cfg.name ? cfg.name : "loopback");
      return OpenResult{};
    }
  }
  return bad("unknown transport kind");
}

bool UserspaceCan::ensureConnected() {
  if (fd_ >= 0) return true;
  if (!listening_ || listen_fd_ < 0) return false;
  const int s = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (s < 0) return false;  // no peer yet (EAGAIN) or a failed accept: try again next call
  fd_ = s;
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  return true;
}

void UserspaceCan::onPeerClosed() {
  if (listening_) {  // the listening end waits for the next peer
    ++peer_disconnects_;
    FrameSocketBus::close();
  } else if (!peer_gone_) {
    ++peer_disconnects_;
    peer_gone_ = true;
  }
}

OpenResult UserspaceCan::makePair(UserspaceCan& a, UserspaceCan& b, bool fd_frames,
                                  const char* name_a, const char* name_b) {
  int sv[2] = {-1, -1};
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) != 0)
    return openFailure(-1, "socketpair(AF_UNIX, SOCK_SEQPACKET)", errno);
  UserspaceCanConfig c;
  c.kind = UserspaceCanConfig::Kind::kAdoptFd;
  c.fd_frames = fd_frames;
  c.fd = sv[0];
  c.name = name_a;
  OpenResult r = a.open(c);
  if (!r.ok()) {
    ::close(sv[0]);
    ::close(sv[1]);
    return r;
  }
  c.fd = sv[1];
  c.name = name_b;
  r = b.open(c);
  if (!r.ok()) {
    a.close();
    ::close(sv[1]);
  }
  return r;
}

}  // namespace wbc::hal::can
