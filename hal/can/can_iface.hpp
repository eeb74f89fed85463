// hal/can — the narrow CAN transport interface every bus backend implements.
//
// Room: hal (reached by the tick). std + Linux headers only: no heap, no
// exceptions, no RTTI, fixed-size frames. In the spirit of ArduPilot's
// AP_HAL/CANIface.h: non-blocking send/receive of one frame, per-bus statistics.
//
// Backends (each in its own file of this folder):
//  - SocketCAN (CAN_RAW, classic and CAN FD) for the robot computer;
//  - a userspace transport carrying the identical `struct can_frame` /
//    `struct canfd_frame` bytes over a unix SOCK_SEQPACKET pair or loopback UDP,
//    for host tests where the kernel has no CAN (the joint-driver emulator).
// Protocol codecs (joint drivers) sit above this interface and never see a
// socket; the CAN Hal owns one CanIface per bus.
#pragma once

#include <array>
#include <cstdint>

namespace wbc::hal::can {

/// One CAN or CAN FD frame. Same fields as Linux's struct canfd_frame, plus a
/// receive timestamp. Classic frames carry at most 8 data bytes.
struct CanFrame {
  static constexpr std::uint8_t kMaxClassicLen = 8;
  static constexpr std::uint8_t kMaxFdLen = 64;

  std::uint32_t id = 0;   ///< 11-bit (standard) or 29-bit (extended) identifier
  bool extended = false;  ///< 29-bit identifier
  bool rtr = false;       ///< remote transmission request (classic only)
  bool error = false;     ///< error frame (id carries CAN_ERR_* class bits, data the details)
  bool fd = false;        ///< CAN FD frame (len up to 64, DLC-coded lengths only)
  bool brs = false;       ///< CAN FD bit-rate switch
  std::uint8_t len = 0;   ///< number of valid data bytes [0, 8] classic, [0, 64] FD
  std::array<std::uint8_t, kMaxFdLen> data{};  ///< payload; bytes past len are zero
  double stamp = 0;  ///< receive time [s] (kernel timestamp where available, else
                     ///< the backend's monotonic clock); 0 for frames to send
};

/// Named result of every CanIface call. Never an exception.
enum class CanResult : std::uint8_t {
  kOk = 0,
  kWouldBlock,    ///< send: the transmit queue is full; receive: no frame pending
  kInvalidFrame,  ///< the frame cannot be sent as given (len, id range, FD on a classic bus)
  kBusOff,        ///< the controller is bus-off (no traffic until recovered)
  kIoError,       ///< the OS call failed (errno in BusStats::last_errno)
  kNotOpen,       ///< the interface is not open
};

/// Human-readable name of a result ("ok", "would_block", ...). Static storage.
const char* toString(CanResult r);

/// Per-bus counters since open(). Monotonic; never reset silently.
struct BusStats {
  std::uint64_t tx_frames = 0;       ///< frames accepted for transmission
  std::uint64_t rx_frames = 0;       ///< data frames received (error frames excluded)
  std::uint64_t tx_dropped = 0;      ///< send() calls that returned kWouldBlock
  std::uint64_t error_frames = 0;    ///< error frames received
  std::uint64_t rx_invalid = 0;      ///< frames received that failed validation (bad len/flags)
  std::uint64_t timeouts = 0;        ///< reply deadlines missed (counted by the protocol layer)
  std::uint64_t bus_off_events = 0;  ///< transitions into bus-off
  std::uint64_t tx_invalid = 0;      ///< send() calls refused with kInvalidFrame
  std::uint64_t rx_overflow = 0;     ///< frames the OS dropped: receive queue full (SO_RXQ_OVFL)
  bool bus_off = false;              ///< currently bus-off
  int last_errno = 0;                ///< errno of the last kIoError (0 if none)
};

/// A CAN bus endpoint. Non-blocking: every call returns at once.
class CanIface {
 public:
  virtual ~CanIface() = default;
  CanIface() = default;
  CanIface(const CanIface&) = delete;
  CanIface& operator=(const CanIface&) = delete;

  /// Queues `frame` for transmission. kWouldBlock if the queue is full.
  virtual CanResult send(const CanFrame& frame) = 0;
  /// Takes the oldest pending frame into `out`. kWouldBlock if none.
  virtual CanResult receive(CanFrame& out) = 0;
  /// Counters of this bus.
  virtual const BusStats& stats() const = 0;
  /// Counts one missed reply deadline on this bus (the protocol layer knows the deadlines).
  virtual void countTimeout() = 0;
  /// Explicit recovery from bus-off (the only way out: a backend latches bus-off and
  /// never clears it by itself). kOk once the bus may carry traffic again. The default
  /// is for backends that have no bus-off state.
  virtual CanResult recover() { return CanResult::kOk; }
  /// Name of the bus for logs ("can0", "seqpacket:leg0"). Static or member storage.
  virtual const char* name() const = 0;
};

}  // namespace wbc::hal::can
