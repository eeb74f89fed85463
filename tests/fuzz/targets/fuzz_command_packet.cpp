// tests/fuzz — libFuzzer target: the UDP operator command packet decoder
// (firmware/app/operator/command_packet). Any input: no crash, no UB; an accepted
// packet has every float finite and inside the limits, a known gait and mode, and
// re-encodes to exactly the input bytes. The input is also cut into 56-byte
// datagrams run through the decoder + sequence rule as a receiver would.
//
// Room: tests (fuzz). Host clang build only.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "operator/command_packet.hpp"

using namespace wbc::op;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
void checkAccepted(const CommandPacket& p, const CommandLimits& lim) {
  const float f[] = {p.vx, p.vy, p.wz, p.roll, p.pitch, p.yaw, p.height};
  for (float x : f) check(std::isfinite(x));
  check(std::fabs(p.vx) <= lim.vx_max && std::fabs(p.vy) <= lim.vy_max &&
        std::fabs(p.wz) <= lim.wz_max && std::fabs(p.roll) <= lim.roll_max &&
        std::fabs(p.pitch) <= lim.pitch_max && std::fabs(p.yaw) <= lim.yaw_offset_max);
  check(p.height == 0 || (p.height >= lim.height_min && p.height <= lim.height_max));
  check(p.gait <= 2 && p.mode <= 3);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const CommandLimits lim;
  CommandPacket p;
  if (decodePacket(data, size, lim, p) == PacketError::kOk) {
    checkAccepted(p, lim);
    std::array<std::uint8_t, kPacketSize> again;
    encodePacket(p, again);
    check(std::memcmp(again.data(), data, kPacketSize) == 0);
  }
  SequenceGuard seq;
  std::uint32_t last_seq = 0, last_session = 0;
  bool have = false;
  for (std::size_t at = 0; at + kPacketSize <= size; at += kPacketSize) {
    CommandPacket q;
    if (decodePacket(data + at, kPacketSize, lim, q) != PacketError::kOk) continue;
    checkAccepted(q, lim);
    if (seq.accept(q.session, q.sequence)) {
      check(!have || q.session != last_session || q.sequence > last_seq);
      have = true;
      last_session = q.session;
      last_seq = q.sequence;
    }
  }
  return 0;
}
