// hal/can — SocketCAN backend of CanIface: one CAN_RAW socket bound to one
// interface ("can0", "vcan1"), non-blocking, classic and CAN FD
// (CAN_RAW_FD_FRAMES when the interface MTU is CANFD_MTU; FD frames on a classic
// interface are refused with kInvalidFrame), kernel receive filters
// (CAN_RAW_FILTER), error frames (CAN_RAW_ERR_FILTER), kernel timestamps
// (SO_TIMESTAMPNS), kernel drop counts (SO_RXQ_OVFL). One object per bus;
// BusPoller (frame_socket.hpp) waits on several.
//
// Bus-off: an error frame with CAN_ERR_BUSOFF (see classifyError()), or the
// controller state bus-off reported by the kernel (queryCtrlState(), asked at open())
// latches BusStats::bus_off; send() then returns kBusOff until
// recover(), which asks the kernel to restart the controller (netlink
// IFLA_CAN_RESTART, needs CAP_NET_ADMIN) and clears the latch. The backend never
// restarts anything by itself.
//
// Room: hal (reached by the tick). std + Linux headers only: no heap, no
// exceptions, no RTTI. open()/recover() are start-up / operator actions, not tick code.
#pragma once

#include <cstdint>

#include "hal/can/frame_socket.hpp"

namespace wbc::hal::can {

struct SocketCanConfig {
  const char* ifname = "can0";          ///< interface name (< 16 bytes, IFNAMSIZ)
  bool fd_frames = true;                ///< use CAN FD if the interface can (MTU 72)
  bool require_fd = false;              ///< fail open() if the interface is classic only
  FilterList filters{};                 ///< count 0: every data frame (kernel default)
  std::uint32_t err_mask = kAllErrors;  ///< CAN_RAW_ERR_FILTER classes (0: no error frames)
  bool loopback = true;                 ///< CAN_RAW_LOOPBACK (other local sockets see our frames)
  bool recv_own = false;                ///< CAN_RAW_RECV_OWN_MSGS
  int rcvbuf_bytes = 0;                 ///< SO_RCVBUF [bytes]; 0 keeps the kernel default
};

class SocketCan final : public FrameSocketBus {
 public:
  SocketCan() = default;
  ~SocketCan() override;

  /// Opens and binds the socket. On failure: result kIoError (or kInvalidFrame for a
  /// bad config), errno and the failing step in `reason`; nothing stays open.
  OpenResult open(const SocketCanConfig& cfg);
  /// Restarts a bus-off controller (IFLA_CAN_RESTART) and clears the latch. Interfaces
  /// without a CAN controller (vcan: EOPNOTSUPP) and controllers that are no longer
  /// bus-off (EBUSY) only clear the latch. Any other failure (EPERM without
  /// CAP_NET_ADMIN) returns kIoError, errno in stats().last_errno, the latch stays.
  CanResult recover() override;
  /// Asks the kernel for the controller state (netlink IFLA_CAN_STATE). kOk with the
  /// state (bus-off also latches stats().bus_off); kIoError with last_errno
  /// EOPNOTSUPP for an interface without a CAN controller (vcan), ENETDOWN when the
  /// controller is stopped (interface down). open() asks once. Not for the tick path
  /// (a netlink round trip).
  CanResult queryCtrlState(CtrlState& out);
  int ifindex() const { return ifindex_; }
  /// MTU of the interface at open() [bytes]: 16 classic, 72 FD.
  int mtu() const { return mtu_; }
  /// errno of the last restart request (0: restarted, EOPNOTSUPP, EBUSY, ...).
  int lastRestartErrno() const { return restart_errno_; }

 private:
  int ifindex_ = 0;
  int mtu_ = 0;
  int restart_errno_ = 0;
};

}  // namespace wbc::hal::can
