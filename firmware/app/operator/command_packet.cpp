// firmware/app/operator — UDP command packet codec (see command_packet.hpp).
//
// Room: firmware/app. std only; no heap, no exceptions.
#include "operator/command_packet.hpp"

#include <cmath>
#include <cstring>

namespace wbc::op {

namespace {
void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void putF(std::uint8_t* p, float f) {
  std::uint32_t v = 0;
  std::memcpy(&v, &f, 4);
  put32(p, v);
}
std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
float getF(const std::uint8_t* p) {
  const std::uint32_t v = get32(p);
  float f = 0;
  std::memcpy(&f, &v, 4);
  return f;
}
bool within(float x, float m) { return std::fabs(x) <= m; }
}  // namespace

const char* toString(PacketError e) {
  switch (e) {
    case PacketError::kOk:
      return "ok";
    case PacketError::kBadSize:
      return "bad_size";
    case PacketError::kBadMagic:
      return "bad_magic";
    case PacketError::kBadVersion:
      return "bad_version";
    case PacketError::kBadLength:
      return "bad_length";
    case PacketError::kBadCrc:
      return "bad_crc";
    case PacketError::kBadReserved:
      return "bad_reserved";
    case PacketError::kNotFinite:
      return "not_finite";
    case PacketError::kOutOfLimits:
      return "out_of_limits";
    case PacketError::kBadGait:
      return "bad_gait";
    case PacketError::kBadMode:
      return "bad_mode";
    case PacketError::kStaleSequence:
      return "stale_sequence";
    case PacketError::kCount:
      break;
  }
  return "unknown";
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

void encodePacket(const CommandPacket& p, std::array<std::uint8_t, kPacketSize>& out) {
  out.fill(0);
  std::uint8_t* b = out.data();
  put32(b + 0, kPacketMagic);
  put16(b + 4, kPacketVersion);
  put16(b + 6, static_cast<std::uint16_t>(kPacketSize));
  put32(b + 8, p.session);
  put32(b + 12, p.sequence);
  putF(b + 16, p.vx);
  putF(b + 20, p.vy);
  putF(b + 24, p.wz);
  putF(b + 28, p.roll);
  putF(b + 32, p.pitch);
  putF(b + 36, p.yaw);
  putF(b + 40, p.height);
  b[44] = p.gait;
  b[45] = p.mode;
  put32(b + 52, crc32(b, 52));
}

PacketError decodePacket(const std::uint8_t* b, std::size_t n, const CommandLimits& lim,
                         CommandPacket& out) {
  if (b == nullptr || n != kPacketSize) return PacketError::kBadSize;
  if (get32(b + 0) != kPacketMagic) return PacketError::kBadMagic;
  if (get16(b + 4) != kPacketVersion) return PacketError::kBadVersion;
  if (get16(b + 6) != kPacketSize) return PacketError::kBadLength;
  if (get32(b + 52) != crc32(b, 52)) return PacketError::kBadCrc;
  if (get16(b + 46) != 0 || get32(b + 48) != 0) return PacketError::kBadReserved;
  CommandPacket p;
  p.session = get32(b + 8);
  p.sequence = get32(b + 12);
  p.vx = getF(b + 16);
  p.vy = getF(b + 20);
  p.wz = getF(b + 24);
  p.roll = getF(b + 28);
  p.pitch = getF(b + 32);
  p.yaw = getF(b + 36);
  p.height = getF(b + 40);
  p.gait = b[44];
  p.mode = b[45];
  const float f[] = {p.vx, p.vy, p.wz, p.roll, p.pitch, p.yaw, p.height};
  for (float x : f)
    if (!std::isfinite(x)) return PacketError::kNotFinite;
  if (!within(p.vx, lim.vx_max) || !within(p.vy, lim.vy_max) || !within(p.wz, lim.wz_max) ||
      !within(p.roll, lim.roll_max) || !within(p.pitch, lim.pitch_max) ||
      !within(p.yaw, lim.yaw_offset_max))
    return PacketError::kOutOfLimits;
  if (p.height != 0 && !(p.height >= lim.height_min && p.height <= lim.height_max))
    return PacketError::kOutOfLimits;
  if (p.gait > static_cast<std::uint8_t>(Gait::kTrot)) return PacketError::kBadGait;
  if (p.mode > static_cast<std::uint8_t>(ModeRequest::kDamp)) return PacketError::kBadMode;
  out = p;
  return PacketError::kOk;
}

bool SequenceGuard::accept(std::uint32_t session, std::uint32_t sequence) {
  if (have_ && session == session_) {
    if (sequence <= last_) return false;
  } else if (have_) {
    ++session_changes_;
  }
  have_ = true;
  session_ = session;
  last_ = sequence;
  return true;
}

OperatorCommand toCommand(const CommandPacket& p, double stamp) {
  OperatorCommand c;
  c.vx = static_cast<Scalar>(p.vx);
  c.vy = static_cast<Scalar>(p.vy);
  c.wz = static_cast<Scalar>(p.wz);
  c.roll = static_cast<Scalar>(p.roll);
  c.pitch = static_cast<Scalar>(p.pitch);
  c.yaw = static_cast<Scalar>(p.yaw);
  c.height = static_cast<Scalar>(p.height);
  c.gait = static_cast<Gait>(p.gait);
  c.mode = static_cast<ModeRequest>(p.mode);
  c.stamp = stamp;
  return c;
}

}  // namespace wbc::op
