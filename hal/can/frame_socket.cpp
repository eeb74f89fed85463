// hal/can — socket-backed CanIface common part (see frame_socket.hpp).
//
// Room: hal (reached by the tick). std + Linux headers; no heap, no exceptions.
#include "hal/can/frame_socket.hpp"

#include <errno.h>
#include <linux/can.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace wbc::hal::can {

OpenResult openFailure(int fd, const char* reason, int err) {
  if (fd >= 0) ::close(fd);
  return OpenResult{CanResult::kIoError, err, reason};
}

double monotonicNow() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

static double realtimeNow() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

FrameSocketBus::~FrameSocketBus() { close(); }

void FrameSocketBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void FrameSocketBus::setName(const char* prefix, const char* what) {
  std::snprintf(name_, sizeof name_, "%s%s", prefix, what);
}

CanResult FrameSocketBus::ioFailure(int err) {
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
    ++stats_.tx_dropped;
    return CanResult::kWouldBlock;
  }
  stats_.last_errno = err;
  return CanResult::kIoError;
}

CanResult FrameSocketBus::send(const CanFrame& frame) {
  if (!opened()) return CanResult::kNotOpen;
  if (!ensureConnected()) {  // a listening userspace end without a peer: nobody takes it
    ++stats_.tx_dropped;
    return CanResult::kWouldBlock;
  }
  if (stats_.bus_off) return CanResult::kBusOff;
  WireFrame w;
  if (encodeWire(frame, fd_frames_, w) != CanResult::kOk) {
    ++stats_.tx_invalid;
    return CanResult::kInvalidFrame;
  }
  const ssize_t n = ::send(fd_, w.bytes.data(), w.size, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n < 0) {
    const int err = errno;
    if (err == EPIPE || err == ECONNRESET) {
      onPeerClosed();
      if (fd_ < 0) {  // a listening end lost its peer: nobody on the bus to take the frame
        ++stats_.tx_dropped;
        return CanResult::kWouldBlock;
      }
    }
    return ioFailure(err);
  }
  if (static_cast<std::size_t>(n) != w.size) {  // datagram sockets never send part of one
    stats_.last_errno = EMSGSIZE;
    return CanResult::kIoError;
  }
  ++stats_.tx_frames;
  return CanResult::kOk;
}

void FrameSocketBus::noteError(const CanFrame& f) {
  ++stats_.error_frames;
  last_error_ = classifyError(f);
  if (last_error_.has_state) {
    if (last_error_.state == CtrlState::kBusOff) {
      if (!stats_.bus_off) ++stats_.bus_off_events;
      stats_.bus_off = true;  // latched: only recover() clears it
      state_ = CtrlState::kBusOff;
    } else if (!stats_.bus_off) {
      state_ = last_error_.state;  // a RESTARTED frame does not clear the latch
    }
  }
}

CanResult FrameSocketBus::recover() {
  stats_.bus_off = false;
  state_ = CtrlState::kErrorActive;
  return opened() ? CanResult::kOk : CanResult::kNotOpen;
}

CanResult FrameSocketBus::receive(CanFrame& out) {
  if (!opened()) return CanResult::kNotOpen;
  if (!ensureConnected()) return CanResult::kWouldBlock;
  for (int attempt = 0; attempt < kMaxSkipPerReceive; ++attempt) {
    alignas(8) std::uint8_t buf[kFdMtu + 8];  // one byte more than a frame: detect oversize
    iovec iov{buf, sizeof buf};
    alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl;
    msg.msg_controllen = sizeof ctrl;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK) return CanResult::kWouldBlock;
      if (err == ECONNREFUSED) {  // UDP: the peer's port is closed; no frame to take
        stats_.last_errno = err;
        return CanResult::kWouldBlock;
      }
      if (err == ECONNRESET) onPeerClosed();
      stats_.last_errno = err;
      return CanResult::kIoError;
    }
    if (n == 0 && peer_close_on_eof_) {  // SOCK_SEQPACKET: the peer closed
      onPeerClosed();
      if (fd_ < 0) {  // a listening end takes the next peer, if one is waiting
        if (ensureConnected()) continue;
        return CanResult::kWouldBlock;
      }
      stats_.last_errno = ECONNRESET;
      return CanResult::kIoError;
    }
    const double mono = monotonicNow();
    double stamp = mono;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        const double real = static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
        stamp = real - (realtimeNow() - mono);  // realtime -> monotonic (header comment)
      } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        if (have_ovfl_ && drops != last_ovfl_) stats_.rx_overflow += drops - last_ovfl_;
        if (!have_ovfl_ && drops != 0) stats_.rx_overflow += drops;
        have_ovfl_ = true;
        last_ovfl_ = drops;
      }
    }
    if ((msg.msg_flags & MSG_TRUNC) != 0 || n == 0) {
      ++stats_.rx_invalid;
      return CanResult::kInvalidFrame;
    }
    CanFrame f;
    if (decodeWire(buf, static_cast<std::size_t>(n), fd_frames_, f) != WireError::kOk) {
      ++stats_.rx_invalid;
      return CanResult::kInvalidFrame;
    }
    f.stamp = stamp;
    if (f.error) {
      if (soft_filter_ && (f.id & err_mask_) == 0) continue;
      noteError(f);
      out = f;
      return CanResult::kOk;
    }
    if (soft_filter_ && !filtersAccept(filters_, f)) continue;
    ++stats_.rx_frames;
    out = f;
    return CanResult::kOk;
  }
  return CanResult::kWouldBlock;  // only filtered-out frames were pending so far
}

long pollReadable(const int* fds, std::size_t n, double timeout_s) {
  constexpr std::size_t kMax = 63;
  if (n > kMax) return -1;
  pollfd p[kMax];
  for (std::size_t i = 0; i < n; ++i) p[i] = pollfd{fds[i], POLLIN, 0};
  const int timeout_ms = timeout_s <= 0 ? 0 : static_cast<int>(timeout_s * 1e3 + 0.999);
  const int r = ::poll(p, n, timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : -1;
  long mask = 0;
  for (std::size_t i = 0; i < n; ++i)
    if ((p[i].revents & (POLLIN | POLLERR | POLLHUP)) != 0) mask |= 1L << i;
  return mask;
}

}  // namespace wbc::hal::can
