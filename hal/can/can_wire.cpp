// hal/can — CanFrame <-> kernel frame bytes, filters, error classification.
//
// Room: hal (reached by the tick). std + Linux uapi headers; no heap, no exceptions.
#include "hal/can/can_wire.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstring>

namespace wbc::hal::can {

static_assert(sizeof(struct can_frame) == kClassicMtu, "struct can_frame layout");
static_assert(sizeof(struct canfd_frame) == kFdMtu, "struct canfd_frame layout");
static_assert(offsetof(struct canfd_frame, data) == 8, "canfd_frame data offset");

const char* toString(CanResult r) {
  switch (r) {
    case CanResult::kOk:
      return "ok";
    case CanResult::kWouldBlock:
      return "would_block";
    case CanResult::kInvalidFrame:
      return "invalid_frame";
    case CanResult::kBusOff:
      return "bus_off";
    case CanResult::kIoError:
      return "io_error";
    case CanResult::kNotOpen:
      return "not_open";
  }
  return "unknown";
}

const char* toString(WireError e) {
  switch (e) {
    case WireError::kOk:
      return "ok";
    case WireError::kBadSize:
      return "bad_size";
    case WireError::kBadLen:
      return "bad_len";
    case WireError::kBadId:
      return "bad_id";
    case WireError::kBadFlags:
      return "bad_flags";
    case WireError::kFdRefused:
      return "fd_refused";
  }
  return "unknown";
}

const char* toString(CtrlState s) {
  switch (s) {
    case CtrlState::kErrorActive:
      return "error_active";
    case CtrlState::kErrorWarning:
      return "error_warning";
    case CtrlState::kErrorPassive:
      return "error_passive";
    case CtrlState::kBusOff:
      return "bus_off";
  }
  return "unknown";
}

bool isFdLength(std::uint8_t len) {
  if (len <= 8) return true;
  switch (len) {
    case 12:
    case 16:
    case 20:
    case 24:
    case 32:
    case 48:
    case 64:
      return true;
    default:
      return false;
  }
}

CanResult validateForSend(const CanFrame& f, bool fd_allowed) {
  if (f.error) return CanResult::kInvalidFrame;  // error frames come from the controller
  if (f.extended ? f.id > CAN_EFF_MASK : f.id > CAN_SFF_MASK) return CanResult::kInvalidFrame;
  if (f.fd) {
    if (!fd_allowed || f.rtr || !isFdLength(f.len)) return CanResult::kInvalidFrame;
  } else {
    if (f.brs || f.len > CanFrame::kMaxClassicLen) return CanResult::kInvalidFrame;
  }
  return CanResult::kOk;
}

std::uint32_t rawCanId(const CanFrame& f) {
  std::uint32_t id = f.id & (f.error ? CAN_ERR_MASK : (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
  if (f.extended) id |= CAN_EFF_FLAG;
  if (f.rtr) id |= CAN_RTR_FLAG;
  if (f.error) id |= CAN_ERR_FLAG;
  return id;
}

CanResult encodeWire(const CanFrame& f, bool fd_allowed, WireFrame& out) {
  if (validateForSend(f, fd_allowed) != CanResult::kOk) return CanResult::kInvalidFrame;
  out.bytes.fill(0);
  const std::uint32_t can_id = rawCanId(f);
  if (f.fd) {
    struct canfd_frame k {};
    k.can_id = can_id;
    k.len = f.len;
    k.flags = f.brs ? CANFD_BRS : 0;
    std::memcpy(k.data, f.data.data(), f.len);
    std::memcpy(out.bytes.data(), &k, sizeof k);
    out.size = kFdMtu;
  } else {
    struct can_frame k {};
    k.can_id = can_id;
    k.len = f.len;
    if (!f.rtr) std::memcpy(k.data, f.data.data(), f.len);  // an RTR frame carries no data
    std::memcpy(out.bytes.data(), &k, sizeof k);
    out.size = kClassicMtu;
  }
  return CanResult::kOk;
}

WireError decodeWire(const std::uint8_t* bytes, std::size_t n, bool fd_allowed, CanFrame& out) {
  if (bytes == nullptr || (n != kClassicMtu && n != kFdMtu)) return WireError::kBadSize;
  CanFrame f{};
  std::uint32_t can_id = 0;
  std::memcpy(&can_id, bytes, sizeof can_id);
  f.extended = (can_id & CAN_EFF_FLAG) != 0;
  f.rtr = (can_id & CAN_RTR_FLAG) != 0;
  f.error = (can_id & CAN_ERR_FLAG) != 0;
  if (f.error) {
    f.id = can_id & CAN_ERR_MASK;
  } else if (f.extended) {
    f.id = can_id & CAN_EFF_MASK;
  } else {
    // an 11-bit frame must not carry bits 11..28 (the kernel would never produce it)
    if ((can_id & CAN_EFF_MASK) > CAN_SFF_MASK) return WireError::kBadId;
    f.id = can_id & CAN_SFF_MASK;
  }
  if (n == kFdMtu) {
    if (!fd_allowed) return WireError::kFdRefused;
    struct canfd_frame k {};
    std::memcpy(&k, bytes, sizeof k);
    if (f.rtr || f.error) return WireError::kBadFlags;  // FD has no RTR; error frames are classic
    if ((k.flags & ~(CANFD_BRS | CANFD_ESI | CANFD_FDF)) != 0) return WireError::kBadFlags;
    if (!isFdLength(k.len)) return WireError::kBadLen;
    f.fd = true;
    f.brs = (k.flags & CANFD_BRS) != 0;
    f.len = k.len;
    std::memcpy(f.data.data(), k.data, k.len);
  } else {
    struct can_frame k {};
    std::memcpy(&k, bytes, sizeof k);
    if (k.len > CAN_MAX_DLEN) return WireError::kBadLen;
    // len8_dlc (9..15) is only meaningful with an 8-byte payload
    if (k.len8_dlc != 0 && (k.len != CAN_MAX_DLEN || k.len8_dlc <= CAN_MAX_DLEN))
      return WireError::kBadLen;
    f.len = k.len;
    if (!f.rtr) std::memcpy(f.data.data(), k.data, k.len);
  }
  out = f;
  return WireError::kOk;
}

CanFilter CanFilter::standard(std::uint32_t id, std::uint32_t id_mask) {
  // EFF and RTR bits in the mask: only 11-bit data frames match
  return CanFilter{id & CAN_SFF_MASK, (id_mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG,
                   false};
}

CanFilter CanFilter::extended(std::uint32_t id, std::uint32_t id_mask) {
  return CanFilter{(id & CAN_EFF_MASK) | CAN_EFF_FLAG,
                   (id_mask & CAN_EFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG, false};
}

bool FilterList::add(const CanFilter& filter) {
  if (count >= f.size()) return false;
  f[count++] = filter;
  return true;
}

bool filtersAccept(const FilterList& filters, const CanFrame& frame) {
  if (filters.count == 0) return true;
  const std::uint32_t can_id = rawCanId(frame);
  for (std::size_t i = 0; i < filters.count; ++i) {
    const CanFilter& k = filters.f[i];
    // net/can/af_can.c: the ERR flag is never part of the comparison of data frames
    const std::uint32_t mask = k.mask & ~CAN_ERR_FLAG;
    const bool eq = (can_id & mask) == (k.id & mask);
    if (eq != k.invert) return true;
  }
  return false;
}

ErrorInfo classifyError(const CanFrame& f) {
  ErrorInfo e{};
  if (!f.error) return e;
  e.classes = f.id & CAN_ERR_MASK;
  e.bus_off = (e.classes & CAN_ERR_BUSOFF) != 0;
  e.restarted = (e.classes & CAN_ERR_RESTARTED) != 0;
  e.tx_timeout = (e.classes & CAN_ERR_TX_TIMEOUT) != 0;
  e.lost_arbitration = (e.classes & CAN_ERR_LOSTARB) != 0;
  e.no_ack = (e.classes & CAN_ERR_ACK) != 0;
  e.bus_error = (e.classes & CAN_ERR_BUSERROR) != 0;
  e.protocol = (e.classes & CAN_ERR_PROT) != 0;
  e.transceiver = (e.classes & CAN_ERR_TRX) != 0;
  if ((e.classes & CAN_ERR_CRTL) != 0) {
    const std::uint8_t c = f.data[1];
    e.rx_overflow = (c & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
    e.tx_overflow = (c & CAN_ERR_CRTL_TX_OVERFLOW) != 0;
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      e.has_state = true;
      e.state = CtrlState::kErrorPassive;
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      e.has_state = true;
      e.state = CtrlState::kErrorWarning;
    } else if ((c & CAN_ERR_CRTL_ACTIVE) != 0) {
      e.has_state = true;
      e.state = CtrlState::kErrorActive;
    }
  }
  if (e.restarted) {  // drivers send RESTARTED once the controller is error-active again
    e.has_state = true;
    e.state = CtrlState::kErrorActive;
  }
  if (e.bus_off) {  // bus-off dominates whatever else the frame says
    e.has_state = true;
    e.state = CtrlState::kBusOff;
  }
  if ((e.classes & CAN_ERR_CNT) != 0) {
    e.has_counters = true;
    e.tx_errors = f.data[6];
    e.rx_errors = f.data[7];
  }
  return e;
}

}  // namespace wbc::hal::can
