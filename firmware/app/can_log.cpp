// firmware/app — the candump -L CAN log (see can_log.hpp).
#include "app/can_log.hpp"

#include <linux/can.h>

#include <cmath>
#include <cstdlib>

namespace wbc::app {

using hal::can::CanFrame;
using hal::can::CanResult;

CanResult LoggingCanIface::send(const CanFrame& f) {
  const CanResult r = inner_.send(f);
  if (r == CanResult::kOk) {
    CanLogRecord rec;
    rec.stamp = clock_();
    rec.bus = bus_;
    rec.dir = 1;
    rec.frame = f;
    (void)ring_.push(rec);
  }
  return r;
}

CanResult LoggingCanIface::receive(CanFrame& out) {
  const CanResult r = inner_.receive(out);
  if (r == CanResult::kOk) {
    CanLogRecord rec;
    rec.stamp = out.stamp > 0 ? out.stamp : clock_();
    rec.bus = bus_;
    rec.dir = 0;
    rec.frame = out;
    (void)ring_.push(rec);
  }
  return r;
}

int formatCandumpLine(const CanLogRecord& r, double realtime_offset, const char* ifname, char* buf,
                      int size) {
  const double t = r.stamp + realtime_offset;
  long sec = static_cast<long>(std::floor(t));
  long usec = std::lround((t - static_cast<double>(sec)) * 1e6);
  if (usec >= 1000000) {
    ++sec;
    usec -= 1000000;
  }
  const CanFrame& f = r.frame;
  int n =
      std::snprintf(buf, static_cast<std::size_t>(size), "(%010ld.%06ld) %s ", sec, usec, ifname);
  auto put = [&](const char* fmt, unsigned v) {
    if (n < size) n += std::snprintf(buf + n, static_cast<std::size_t>(size - n), fmt, v);
  };
  if (f.error)
    put("%08X#", (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG);
  else if (f.extended)
    put("%08X#", f.id & CAN_EFF_MASK);
  else
    put("%03X#", f.id & CAN_SFF_MASK);
  if (f.fd) put("#%X", (f.brs ? CANFD_BRS : 0u));
  if (f.rtr && !f.fd) {
    if (n < size) n += std::snprintf(buf + n, static_cast<std::size_t>(size - n), "R");
  } else {
    for (int i = 0; i < f.len && i < CanFrame::kMaxFdLen; ++i)
      put("%02X", f.data[static_cast<std::size_t>(i)]);
  }
  if (n < size - 1) {
    buf[n++] = '\n';
    buf[n] = '\0';
  }
  return n;
}

namespace {
int hexval(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool parseCandumpLine(const std::string& line, CandumpLine& out, std::string& error) {
  CandumpLine r;
  if (line.size() < 4 || line[0] != '(') {
    error = "expected '(SECONDS.MICROS)' at the start";
    return false;
  }
  const auto close = line.find(')');
  if (close == std::string::npos) {
    error = "unterminated timestamp";
    return false;
  }
  char* end = nullptr;
  const std::string ts = line.substr(1, close - 1);
  r.time = std::strtod(ts.c_str(), &end);
  if (end == ts.c_str() || *end != '\0' || !std::isfinite(r.time)) {
    error = "bad timestamp '" + ts + "'";
    return false;
  }
  std::size_t p = close + 1;
  if (p >= line.size() || line[p] != ' ') {
    error = "expected ' IFNAME' after the timestamp";
    return false;
  }
  const auto sp = line.find(' ', p + 1);
  if (sp == std::string::npos) {
    error = "expected 'IFNAME ID#DATA'";
    return false;
  }
  r.ifname = line.substr(p + 1, sp - p - 1);
  const std::string fr = line.substr(sp + 1);
  const auto hash = fr.find('#');
  if (hash == std::string::npos || hash == 0) {
    error = "frame '" + fr + "' has no ID#";
    return false;
  }
  const std::string id = fr.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) {
    error = "id '" + id + "' is neither 3 nor 8 hex digits";
    return false;
  }
  unsigned long v = 0;
  for (char c : id) {
    const int h = hexval(c);
    if (h < 0) {
      error = "id '" + id + "' is not hex";
      return false;
    }
    v = (v << 4) | static_cast<unsigned long>(h);
  }
  CanFrame& f = r.frame;
  if (id.size() == 3) {
    if (v > CAN_SFF_MASK) {
      error = "standard id '" + id + "' above 0x7FF";
      return false;
    }
    f.id = static_cast<std::uint32_t>(v);
  } else if ((v & CAN_ERR_FLAG) != 0) {
    f.error = true;
    f.id = static_cast<std::uint32_t>(v & CAN_ERR_MASK);
  } else {
    f.extended = true;
    f.id = static_cast<std::uint32_t>(v & CAN_EFF_MASK);
  }
  std::string data = fr.substr(hash + 1);
  if (!data.empty() && data[0] == '#') {  // FD: flags nibble then data
    if (data.size() < 2 || hexval(data[1]) < 0) {
      error = "FD frame without its flags nibble";
      return false;
    }
    f.fd = true;
    f.brs = (hexval(data[1]) & CANFD_BRS) != 0;
    data = data.substr(2);
  } else if (data == "R" || (data.size() == 2 && data[0] == 'R')) {
    f.rtr = true;
    data.clear();
  }
  if (data.size() % 2 != 0) {
    error = "odd number of data hex digits";
    return false;
  }
  const std::size_t len = data.size() / 2;
  if (len > (f.fd ? 64u : 8u)) {
    error = "data longer than the frame allows";
    return false;
  }
  for (std::size_t i = 0; i < len; ++i) {
    const int a = hexval(data[2 * i]), b = hexval(data[2 * i + 1]);
    if (a < 0 || b < 0) {
      error = "data is not hex";
      return false;
    }
    f.data[i] = static_cast<std::uint8_t>((a << 4) | b);
  }
  f.len = static_cast<std::uint8_t>(len);
  out = r;
  return true;
}

}  // namespace wbc::app
