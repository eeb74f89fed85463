// hal/can — common part of the socket-backed CanIface backends (SocketCAN and the
// userspace transport): non-blocking send/recv of kernel frame bytes, kernel
// receive timestamps, error-frame bookkeeping with latched bus-off, statistics.
//
// Room: hal (reached by the tick). std + Linux headers only: no heap, no
// exceptions, no RTTI. send()/receive() are one system call each (plus at most
// kMaxSkipPerReceive discarded frames), never block.
//
// Time: CanFrame::stamp is CLOCK_MONOTONIC [s]. The kernel's SO_TIMESTAMPNS
// stamp is CLOCK_REALTIME; it is moved onto the monotonic clock with the
// realtime-monotonic offset sampled at the receive call (error: the time between
// the two clock reads, well below 1 us).
#pragma once

#include <sys/socket.h>

#include <cstddef>
#include <cstdint>

#include "hal/can/can_iface.hpp"
#include "hal/can/can_wire.hpp"

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40  // Linux value (asm-generic/socket.h); older libc headers lack it
#endif

namespace wbc::hal::can {

/// What open() of a socket backend says: a named result, the errno and a reason.
struct OpenResult {
  CanResult result = CanResult::kOk;
  int err = 0;                ///< errno of the failing call (0 if none)
  const char* reason = "ok";  ///< which step failed (static storage)
  bool ok() const { return result == CanResult::kOk; }
};

/// Closes `fd` (if >= 0) and returns the kIoError result of a failed open step.
OpenResult openFailure(int fd, const char* reason, int err);

/// Error frames pass to the caller only if their class bits intersect this mask.
inline constexpr std::uint32_t kAllErrors = 0x1FFFFFFFu;  ///< CAN_ERR_MASK

class FrameSocketBus : public CanIface {
 public:
  ~FrameSocketBus() override;

  CanResult send(const CanFrame& frame) override;
  /// Returns data frames and error frames (frame.error). An invalid frame is consumed,
  /// counted in rx_invalid and reported as kInvalidFrame (call again for the next);
  /// frames refused by a software filter are skipped (at most kMaxSkipPerReceive).
  CanResult receive(CanFrame& out) override;
  const BusStats& stats() const override { return stats_; }
  void countTimeout() override { ++stats_.timeouts; }
  const char* name() const override { return name_; }
  /// Clears the latched bus-off (backends may first restart the controller).
  CanResult recover() override;

  /// open() succeeded and close() was not called (a listening end may still wait for its peer).
  bool isOpen() const { return opened(); }
  /// Whether FD frames may be sent and are accepted on receive.
  bool fdEnabled() const { return fd_frames_; }
  /// Controller error state as last reported by an error frame.
  CtrlState ctrlState() const { return state_; }
  /// The last error frame's classification.
  const ErrorInfo& lastError() const { return last_error_; }
  /// The descriptor to wait on with poll(2) (POLLIN), -1 when closed.
  virtual int pollFd() const { return fd_; }
  virtual void close();

  static constexpr int kMaxSkipPerReceive = 64;

 protected:
  FrameSocketBus() = default;
  void setName(const char* prefix, const char* what);
  virtual bool opened() const { return fd_ >= 0; }
  /// Hook before each send/receive (the listening userspace end accepts its peer here).
  virtual bool ensureConnected() { return fd_ >= 0; }
  /// Hook when the peer closed a connected socket (recv returned 0).
  virtual void onPeerClosed() {}
  /// A kernel's ENOBUFS/EAGAIN on send is "queue full", everything else an I/O error.
  CanResult ioFailure(int err);

  int fd_ = -1;
  bool fd_frames_ = false;
  bool peer_close_on_eof_ = false;  ///< a 0-byte read means the peer closed (SOCK_SEQPACKET)
  bool soft_filter_ = false;        ///< apply filters_/err_mask_ in userspace (no kernel filter)
  FilterList filters_{};
  std::uint32_t err_mask_ = kAllErrors;
  BusStats stats_{};
  CtrlState state_ = CtrlState::kErrorActive;
  ErrorInfo last_error_{};
  std::uint32_t last_ovfl_ = 0;  ///< last SO_RXQ_OVFL counter value seen
  bool have_ovfl_ = false;
  char name_[48] = "closed";

 private:
  void noteError(const CanFrame& f);
};

/// Waits on up to N buses at once with poll(2). Fixed-size, no heap.
template <std::size_t N>
class BusPoller {
 public:
  /// Adds a bus; false when full. The bus must outlive the poller.
  bool add(FrameSocketBus& bus) {
    if (count_ >= N) return false;
    bus_[count_++] = &bus;
    return true;
  }
  /// Waits up to `timeout_s` [s] (0: just look) for any bus to have a frame pending.
  /// Returns a bit mask (bit i: bus i readable), 0 on timeout, -1 on a poll error.
  long wait(double timeout_s);
  std::size_t size() const { return count_; }
  FrameSocketBus& bus(std::size_t i) { return *bus_[i]; }

 private:
  FrameSocketBus* bus_[N] = {};
  std::size_t count_ = 0;
};

/// poll(2) over `n` descriptors; bit i of the result set if fds[i] is readable.
long pollReadable(const int* fds, std::size_t n, double timeout_s);

template <std::size_t N>
long BusPoller<N>::wait(double timeout_s) {
  static_assert(N <= 63, "one bit per bus in a long");
  int fds[N > 0 ? N : 1];
  for (std::size_t i = 0; i < count_; ++i) fds[i] = bus_[i]->pollFd();
  return pollReadable(fds, count_, timeout_s);
}

/// CLOCK_MONOTONIC now [s].
double monotonicNow();

}  // namespace wbc::hal::can
