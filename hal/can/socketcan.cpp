// hal/can — SocketCAN backend (see socketcan.hpp).
//
// Room: hal. std + Linux headers; no heap, no exceptions.
#include "hal/can/socketcan.hpp"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace wbc::hal::can {

namespace {

/// Appends one rtattr to a netlink message buffer; false when it does not fit.
bool addAttr(nlmsghdr* n, std::size_t cap, unsigned short type, const void* data, std::size_t len) {
  const std::size_t at = NLMSG_ALIGN(n->nlmsg_len);
  const std::size_t need = RTA_SPACE(len);
  if (at + need > cap) return false;
  rtattr* a = reinterpret_cast<rtattr*>(reinterpret_cast<char*>(n) + at);
  a->rta_type = type;
  a->rta_len = static_cast<unsigned short>(RTA_LENGTH(len));
  if (len > 0) std::memcpy(reinterpret_cast<char*>(a) + RTA_LENGTH(0), data, len);
  n->nlmsg_len = static_cast<std::uint32_t>(at + need);
  return true;
}
rtattr* nestStart(nlmsghdr* n, std::size_t cap, unsigned short type) {
  rtattr* a = reinterpret_cast<rtattr*>(reinterpret_cast<char*>(n) + NLMSG_ALIGN(n->nlmsg_len));
  return addAttr(n, cap, type, nullptr, 0) ? a : nullptr;
}
void nestEnd(nlmsghdr* n, rtattr* a) {
  a->rta_len = static_cast<unsigned short>(reinterpret_cast<char*>(n) + n->nlmsg_len -
                                           reinterpret_cast<char*>(a));
}

/// RTM_NEWLINK {IFLA_LINKINFO {KIND "can", DATA {IFLA_CAN_RESTART 1}}}: 0 or an errno.
int netlinkRestart(int ifindex) {
  const int s = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (s < 0) return errno;
  alignas(nlmsghdr) char buf[256] = {};
  nlmsghdr* n = reinterpret_cast<nlmsghdr*>(buf);
  n->nlmsg_len = NLMSG_LENGTH(sizeof(ifinfomsg));
  n->nlmsg_type = RTM_NEWLINK;
  n->nlmsg_flags = NLM_F_REQUEST | NLM_F_ACK;
  n->nlmsg_seq = 1;
  ifinfomsg* ifi = reinterpret_cast<ifinfomsg*>(buf + NLMSG_LENGTH(0));
  ifi->ifi_family = AF_UNSPEC;
  ifi->ifi_index = ifindex;
  const std::uint32_t one = 1;
  rtattr* info = nestStart(n, sizeof buf, IFLA_LINKINFO);
  bool ok = info != nullptr && addAttr(n, sizeof buf, IFLA_INFO_KIND, "can", 4);
  rtattr* data = ok ? nestStart(n, sizeof buf, IFLA_INFO_DATA) : nullptr;
  ok = data != nullptr && addAttr(n, sizeof buf, IFLA_CAN_RESTART, &one, sizeof one);
  if (!ok) {
    ::close(s);
    return EMSGSIZE;
  }
  nestEnd(n, data);
  nestEnd(n, info);
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  if (::sendto(s, buf, n->nlmsg_len, 0, reinterpret_cast<sockaddr*>(&kernel), sizeof kernel) < 0) {
    const int e = errno;
    ::close(s);
    return e;
  }
  timeval tv{1, 0};  // the kernel answers at once; never hang an operator action
  setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  alignas(nlmsghdr) char reply[1024];
  const ssize_t r = ::recv(s, reply, sizeof reply, 0);
  const int recv_err = errno;
  ::close(s);
  if (r < 0) return recv_err;
  const nlmsghdr* h = reinterpret_cast<const nlmsghdr*>(reply);
  if (static_cast<std::size_t>(r) < NLMSG_LENGTH(sizeof(nlmsgerr)) ||
      h->nlmsg_len < NLMSG_LENGTH(sizeof(nlmsgerr)) || h->nlmsg_type != NLMSG_ERROR)
    return EPROTO;
  const nlmsgerr* e = reinterpret_cast<const nlmsgerr*>(reply + NLMSG_LENGTH(0));
  return -e->error;  // 0 = acknowledged
}
/// Finds attribute `type` in [p, p + len) (rtattr list); nullptr if absent or malformed.
const rtattr* findAttr(const char* p, std::size_t len, unsigned short type) {
  std::size_t at = 0;
  while (at + sizeof(rtattr) <= len) {
    rtattr a{};
    std::memcpy(&a, p + at, sizeof a);
    if (a.rta_len < sizeof(rtattr) || at + a.rta_len > len) return nullptr;
    if (a.rta_type == type) return reinterpret_cast<const rtattr*>(p + at);
    at += RTA_ALIGN(a.rta_len);
  }
  return nullptr;
}
const char* attrData(const rtattr* a) { return reinterpret_cast<const char*>(a) + RTA_LENGTH(0); }
std::size_t attrLen(const rtattr* a) { return a->rta_len - RTA_LENGTH(0); }

/// RTM_GETLINK of `ifindex`: IFLA_LINKINFO/IFLA_INFO_DATA/IFLA_CAN_STATE. 0 and the
/// state, or an errno (EOPNOTSUPP: not a CAN controller, e.g. vcan).
int netlinkCanState(int ifindex, std::uint32_t& state) {
  const int s = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (s < 0) return errno;
  alignas(nlmsghdr) char req[NLMSG_SPACE(sizeof(ifinfomsg))] = {};
  nlmsghdr* n = reinterpret_cast<nlmsghdr*>(req);
  n->nlmsg_len = NLMSG_LENGTH(sizeof(ifinfomsg));
  n->nlmsg_type = RTM_GETLINK;
  n->nlmsg_flags = NLM_F_REQUEST;
  n->nlmsg_seq = 2;
  ifinfomsg* ifi = reinterpret_cast<ifinfomsg*>(req + NLMSG_LENGTH(0));
  ifi->ifi_family = AF_UNSPEC;
  ifi->ifi_index = ifindex;
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  if (::sendto(s, req, n->nlmsg_len, 0, reinterpret_cast<sockaddr*>(&kernel), sizeof kernel) < 0) {
    const int e = errno;
    ::close(s);
    return e;
  }
  timeval tv{1, 0};
  setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  alignas(nlmsghdr) static thread_local char reply[32768];  // a link message with stats
  const ssize_t r = ::recv(s, reply, sizeof reply, 0);
  const int recv_err = errno;
  ::close(s);
  if (r < 0) return recv_err;
  const nlmsghdr* h = reinterpret_cast<const nlmsghdr*>(reply);
  if (static_cast<std::size_t>(r) < NLMSG_LENGTH(0) || h->nlmsg_len > static_cast<std::size_t>(r))
    return EPROTO;
  if (h->nlmsg_type == NLMSG_ERROR) {
    if (h->nlmsg_len < NLMSG_LENGTH(sizeof(nlmsgerr))) return EPROTO;
    const nlmsgerr* e = reinterpret_cast<const nlmsgerr*>(reply + NLMSG_LENGTH(0));
    return e->error != 0 ? -e->error : EPROTO;
  }
  if (h->nlmsg_type != RTM_NEWLINK || h->nlmsg_len < NLMSG_LENGTH(sizeof(ifinfomsg))) return EPROTO;
  const std::size_t attrs_at = NLMSG_LENGTH(0) + NLMSG_ALIGN(sizeof(ifinfomsg));
  const rtattr* info = findAttr(reply + attrs_at, h->nlmsg_len - attrs_at, IFLA_LINKINFO);
  if (info == nullptr) return EOPNOTSUPP;
  const rtattr* kind = findAttr(attrData(info), attrLen(info), IFLA_INFO_KIND);
  if (kind == nullptr || attrLen(kind) < 3 || std::memcmp(attrData(kind), "can", 3) != 0 ||
      (attrLen(kind) > 3 && attrData(kind)[3] != '\0'))
    return EOPNOTSUPP;  // vcan, vxcan: no controller
  const rtattr* data = findAttr(attrData(info), attrLen(info), IFLA_INFO_DATA);
  if (data == nullptr) return EOPNOTSUPP;
  const rtattr* st = findAttr(attrData(data), attrLen(data), IFLA_CAN_STATE);
  if (st == nullptr || attrLen(st) < sizeof(std::uint32_t)) return EOPNOTSUPP;
  std::memcpy(&state, attrData(st), sizeof state);
  return 0;
}
}  // namespace

SocketCan::~SocketCan() { close(); }

CanResult SocketCan::queryCtrlState(CtrlState& out) {
  if (!opened()) return CanResult::kNotOpen;
  std::uint32_t st = 0;
  const int err = netlinkCanState(ifindex_, st);
  if (err != 0) {
    stats_.last_errno = err;
    return CanResult::kIoError;
  }
  switch (st) {
    case CAN_STATE_ERROR_ACTIVE:
      out = CtrlState::kErrorActive;
      return CanResult::kOk;
    case CAN_STATE_ERROR_WARNING:
      out = CtrlState::kErrorWarning;
      return CanResult::kOk;
    case CAN_STATE_ERROR_PASSIVE:
      out = CtrlState::kErrorPassive;
      return CanResult::kOk;
    case CAN_STATE_BUS_OFF:
      out = CtrlState::kBusOff;
      if (!stats_.bus_off) ++stats_.bus_off_events;
      stats_.bus_off = true;  // latched like an error frame's report
      state_ = CtrlState::kBusOff;
      return CanResult::kOk;
    default:  // stopped (interface down) or sleeping
      stats_.last_errno = ENETDOWN;
      return CanResult::kIoError;
  }
}

OpenResult SocketCan::open(const SocketCanConfig& cfg) {
  close();
  if (cfg.ifname == nullptr || cfg.ifname[0] == '\0' || std::strlen(cfg.ifname) >= IFNAMSIZ)
    return OpenResult{CanResult::kInvalidFrame, EINVAL, "interface name empty or too long"};
  if (cfg.filters.count > kMaxFilters)
    return OpenResult{CanResult::kInvalidFrame, EINVAL, "too many filters"};
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0)
    return openFailure(-1, "socket(PF_CAN, SOCK_RAW, CAN_RAW): kernel without CAN?", errno);
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, cfg.ifname, std::strlen(cfg.ifname));
  if (::ioctl(s, SIOCGIFINDEX, &ifr) != 0)
    return openFailure(s, "SIOCGIFINDEX: no such interface", errno);
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(s, SIOCGIFMTU, &ifr) != 0) return openFailure(s, "SIOCGIFMTU", errno);
  const int mtu = ifr.ifr_mtu;
  const bool fd_capable = mtu == static_cast<int>(CANFD_MTU);
  if (cfg.require_fd && !fd_capable)
    return openFailure(s, "interface is not CAN FD capable (MTU 16)", EOPNOTSUPP);
  const bool use_fd = cfg.fd_frames && fd_capable;
  const int on = 1;
  const int off = 0;
  if (use_fd && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
    return openFailure(s, "setsockopt(CAN_RAW_FD_FRAMES)", errno);
  if (cfg.filters.count > 0) {
    can_filter k[kMaxFilters];
    for (std::size_t i = 0; i < cfg.filters.count; ++i) {
      k[i].can_id = cfg.filters.f[i].id | (cfg.filters.f[i].invert ? CAN_INV_FILTER : 0u);
      k[i].can_mask = cfg.filters.f[i].mask;
    }
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, k,
                   static_cast<socklen_t>(sizeof(can_filter) * cfg.filters.count)) != 0)
      return openFailure(s, "setsockopt(CAN_RAW_FILTER)", errno);
  }
  const can_err_mask_t err_mask = cfg.err_mask & CAN_ERR_MASK;
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0)
    return openFailure(s, "setsockopt(CAN_RAW_ERR_FILTER)", errno);
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_LOOPBACK, cfg.loopback ? &on : &off, sizeof on) != 0)
    return openFailure(s, "setsockopt(CAN_RAW_LOOPBACK)", errno);
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, cfg.recv_own ? &on : &off, sizeof on) != 0)
    return openFailure(s, "setsockopt(CAN_RAW_RECV_OWN_MSGS)", errno);
  if (setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
    return openFailure(s, "setsockopt(SO_TIMESTAMPNS)", errno);
  if (setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0)
    return openFailure(s, "setsockopt(SO_RXQ_OVFL)", errno);
  if (cfg.rcvbuf_bytes > 0 &&
      setsockopt(s, SOL_SOCKET, SO_RCVBUF, &cfg.rcvbuf_bytes, sizeof cfg.rcvbuf_bytes) != 0)
    return openFailure(s, "setsockopt(SO_RCVBUF)", errno);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    return openFailure(s, "bind(AF_CAN)", errno);
  fd_ = s;
  ifindex_ = ifindex;
  mtu_ = mtu;
  fd_frames_ = use_fd;
  soft_filter_ = false;  // the kernel filters
  filters_ = cfg.filters;
  err_mask_ = err_mask;
  stats_ = BusStats{};
  state_ = CtrlState::kErrorActive;
  have_ovfl_ = false;
  last_ovfl_ = 0;
  restart_errno_ = 0;
  setName("", cfg.ifname);
  // a controller that is bus-off already at start-up is latched too (vcan has no state)
  CtrlState st = CtrlState::kErrorActive;
  if (queryCtrlState(st) == CanResult::kOk) state_ = st;
  stats_.last_errno = 0;
  return OpenResult{};
}

CanResult SocketCan::recover() {
  if (!opened()) return CanResult::kNotOpen;
  if (!stats_.bus_off) return CanResult::kOk;
  restart_errno_ = netlinkRestart(ifindex_);
  if (restart_errno_ == 0 || restart_errno_ == EOPNOTSUPP || restart_errno_ == EBUSY)
    return FrameSocketBus::recover();
  stats_.last_errno = restart_errno_;
  return CanResult::kIoError;
}

}  // namespace wbc::hal::can
