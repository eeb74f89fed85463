// hal/can — conversion between CanFrame and the kernel's struct can_frame /
// struct canfd_frame bytes, receive-filter matching and error-frame
// classification. The ONE place that knows the kernel layout: the SocketCAN
// backend and the userspace transport both go through it, so a frame on the
// userspace transport is byte-identical to one on a CAN_RAW socket.
//
// Room: hal (reached by the tick). std + Linux uapi headers only: no heap, no
// exceptions, no RTTI. Pure functions, no I/O.
//
// Layout (linux/can.h, host byte order): classic frame = 16 bytes (CAN_MTU):
// u32 can_id (EFF/RTR/ERR flags in bits 31/30/29), u8 len, u8 pad, u8 res0,
// u8 len8_dlc, u8 data[8]. FD frame = 72 bytes (CANFD_MTU): u32 can_id, u8 len,
// u8 flags (BRS/ESI/FDF), u8 res0, u8 res1, u8 data[64].
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can/can_iface.hpp"

namespace wbc::hal::can {

inline constexpr std::size_t kClassicMtu = 16;  ///< sizeof(struct can_frame) [bytes]
inline constexpr std::size_t kFdMtu = 72;       ///< sizeof(struct canfd_frame) [bytes]

/// Kernel bytes of one frame: `size` is kClassicMtu or kFdMtu.
struct WireFrame {
  std::array<std::uint8_t, kFdMtu> bytes{};
  std::size_t size = 0;  ///< [bytes]
};

/// Why received bytes are not a valid frame.
enum class WireError : std::uint8_t {
  kOk = 0,
  kBadSize,    ///< neither 16 (CAN_MTU) nor 72 (CANFD_MTU) bytes
  kBadLen,     ///< classic len > 8, FD len not a DLC length, bad len8_dlc
  kBadId,      ///< 11-bit frame with an identifier above 0x7FF
  kBadFlags,   ///< unknown FD flags, RTR or error flag on an FD frame
  kFdRefused,  ///< FD frame on a bus opened without FD
};

/// Name of a WireError ("ok", "bad_size", ...). Static storage.
const char* toString(WireError e);

/// True for the payload lengths a CAN FD DLC can code: 0..8, 12, 16, 20, 24, 32, 48, 64 [bytes].
bool isFdLength(std::uint8_t len);

/// Checks that `f` can be transmitted: identifier range, len (classic <= 8, FD a DLC
/// length), no RTR on FD, no BRS on classic, no error frames (the controller makes
/// those), FD only if `fd_allowed`. kOk or kInvalidFrame.
CanResult validateForSend(const CanFrame& f, bool fd_allowed);

/// CanFrame -> kernel bytes (classic: 16 bytes, FD: 72 bytes). kInvalidFrame (and
/// `out` untouched) if validateForSend() refuses the frame. Data past len is zero.
CanResult encodeWire(const CanFrame& f, bool fd_allowed, WireFrame& out);

/// Kernel bytes -> CanFrame (stamp left 0). Validates size, len, id and flags; data
/// past len is zeroed. `out` is written only when the result is kOk.
WireError decodeWire(const std::uint8_t* bytes, std::size_t n, bool fd_allowed, CanFrame& out);

/// One receive filter with the kernel's struct can_filter semantics (CAN_RAW_FILTER):
/// a frame passes when (can_id & mask) == (id & mask), or != with `invert`; can_id
/// and mask include the EFF/RTR flag bits (bit 31 / 30).
struct CanFilter {
  std::uint32_t id = 0;    ///< raw can_id to match (flags included)
  std::uint32_t mask = 0;  ///< raw can_mask (flags included)
  bool invert = false;     ///< CAN_INV_FILTER

  /// Matches exactly the 11-bit identifier `id` (data frames, not RTR).
  static CanFilter standard(std::uint32_t id, std::uint32_t id_mask = 0x7FF);
  /// Matches exactly the 29-bit identifier `id` (data frames, not RTR).
  static CanFilter extended(std::uint32_t id, std::uint32_t id_mask = 0x1FFFFFFF);
};

inline constexpr std::size_t kMaxFilters = 16;  ///< filters per bus

/// Fixed-size filter list. count == 0 means "accept every data frame" (the kernel default).
struct FilterList {
  std::array<CanFilter, kMaxFilters> f{};
  std::size_t count = 0;
  bool add(const CanFilter& filter);  ///< false when full
};

/// Raw kernel can_id (flags in the top bits) of a data or error frame.
std::uint32_t rawCanId(const CanFrame& f);

/// True if a data frame passes `filters` with the kernel's rule (any filter matches).
bool filtersAccept(const FilterList& filters, const CanFrame& f);

/// CAN controller error state (ISO 11898-1 fault confinement).
enum class CtrlState : std::uint8_t { kErrorActive = 0, kErrorWarning, kErrorPassive, kBusOff };
const char* toString(CtrlState s);

/// What one error frame says (linux/can/error.h). Class bits are in the id.
struct ErrorInfo {
  std::uint32_t classes = 0;      ///< CAN_ERR_* class bits (id & CAN_ERR_MASK)
  bool bus_off = false;           ///< CAN_ERR_BUSOFF
  bool restarted = false;         ///< CAN_ERR_RESTARTED (controller restarted)
  bool tx_timeout = false;        ///< CAN_ERR_TX_TIMEOUT
  bool lost_arbitration = false;  ///< CAN_ERR_LOSTARB
  bool no_ack = false;            ///< CAN_ERR_ACK
  bool bus_error = false;         ///< CAN_ERR_BUSERROR
  bool protocol = false;          ///< CAN_ERR_PROT (data[2..3] say which)
  bool transceiver = false;       ///< CAN_ERR_TRX
  bool rx_overflow = false;       ///< CAN_ERR_CRTL + CAN_ERR_CRTL_RX_OVERFLOW
  bool tx_overflow = false;       ///< CAN_ERR_CRTL + CAN_ERR_CRTL_TX_OVERFLOW
  bool has_state = false;         ///< the frame reports a controller state (below)
  CtrlState state = CtrlState::kErrorActive;
  bool has_counters = false;   ///< CAN_ERR_CNT: data[6], data[7] valid
  std::uint8_t tx_errors = 0;  ///< TX error counter
  std::uint8_t rx_errors = 0;  ///< RX error counter
};

/// Classifies an error frame (f.error must be true; otherwise returns an empty ErrorInfo).
ErrorInfo classifyError(const CanFrame& f);

}  // namespace wbc::hal::can
