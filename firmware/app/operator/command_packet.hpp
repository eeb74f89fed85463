// firmware/app/operator — the UDP operator command packet (version 1): a
// fixed-size little-endian binary packet with magic, version, length, session,
// sequence number and CRC-32, and its strict decoder. Shared by the firmware's
// UDP command socket, the `wbc-command` CLI and the fuzz target.
//
// Room: firmware/app (operator input; host + aarch64). std only: no heap, no
// exceptions; pure functions.
//
// Layout (56 bytes, little-endian, offsets in bytes):
//    0 u32 magic   0x43434257 ("WBCC")     4 u16 version (1)   6 u16 length (56)
//    8 u32 session (sender's id; a new session restarts the sequence)
//   12 u32 sequence (strictly increasing within a session)
//   16 f32 vx [m/s]   20 f32 vy [m/s]   24 f32 wz [rad/s]   (horizontal frame H)
//   28 f32 roll [rad] 32 f32 pitch [rad] 36 f32 yaw offset [rad]
//   40 f32 height [m] (0 = the robot's nominal height)
//   44 u8 gait (wbc::Gait)   45 u8 mode (wbc::ModeRequest)   46 u16 flags (0)
//   48 u32 reserved (0)      52 u32 CRC-32 (IEEE 802.3, zlib's) of bytes 0..51
// Every field is checked: magic, version, length, CRC, reserved zero, all floats
// finite and within CommandLimits, gait and mode known. A packet failing any
// check is rejected whole (never clamped, never partly applied).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "common/command.hpp"

namespace wbc::op {

inline constexpr std::uint32_t kPacketMagic = 0x43434257u;  ///< "WBCC" little-endian
inline constexpr std::uint16_t kPacketVersion = 1;
inline constexpr std::size_t kPacketSize = 56;  ///< [bytes]

/// What a valid packet may ask for. Defaults: the controller's defaults
/// (firmware/controller/params.hpp); the deployment binary fills them from the params.
struct CommandLimits {
  float vx_max = 0.6f;          ///< |vx| [m/s]
  float vy_max = 0.3f;          ///< |vy| [m/s]
  float wz_max = 0.6f;          ///< |wz| [rad/s]
  float roll_max = 0.2f;        ///< |roll| [rad]
  float pitch_max = 0.2f;       ///< |pitch| [rad]
  float yaw_offset_max = 0.3f;  ///< |yaw| [rad]
  float height_min = 0.3f;      ///< height, when not 0 [m]
  float height_max = 0.6f;      ///< [m]
};

/// The packet's content.
struct CommandPacket {
  std::uint32_t session = 0;
  std::uint32_t sequence = 0;
  float vx = 0, vy = 0, wz = 0;        ///< [m/s], [m/s], [rad/s]
  float roll = 0, pitch = 0, yaw = 0;  ///< [rad]
  float height = 0;                    ///< [m]; 0 = nominal
  std::uint8_t gait = 0;               ///< wbc::Gait
  std::uint8_t mode = 0;               ///< wbc::ModeRequest
};

enum class PacketError : std::uint8_t {
  kOk = 0,
  kBadSize,  ///< datagram is not 56 bytes
  kBadMagic,
  kBadVersion,
  kBadLength,  ///< length field is not 56
  kBadCrc,
  kBadReserved,  ///< flags or reserved field not zero
  kNotFinite,    ///< a float is NaN or infinite
  kOutOfLimits,  ///< a float outside CommandLimits
  kBadGait,
  kBadMode,
  kStaleSequence,  ///< sequence not above the last accepted one of the session (receiver)
  kCount
};
const char* toString(PacketError e);

/// CRC-32 (IEEE 802.3 polynomial, reflected, init and final xor 0xFFFFFFFF: zlib's crc32).
std::uint32_t crc32(const std::uint8_t* data, std::size_t n);

/// Writes `p` as 56 bytes (CRC filled in). Does not validate (tests send bad packets too).
void encodePacket(const CommandPacket& p, std::array<std::uint8_t, kPacketSize>& out);

/// Decodes and validates one datagram. `out` is written only on kOk.
PacketError decodePacket(const std::uint8_t* data, std::size_t n, const CommandLimits& limits,
                         CommandPacket& out);

/// Sequence rule of one receiver: strictly increasing within a session; another
/// session id starts over (counted).
class SequenceGuard {
 public:
  /// True if (session, sequence) may be accepted; updates the state when it is.
  bool accept(std::uint32_t session, std::uint32_t sequence);
  std::uint64_t sessionChanges() const { return session_changes_; }

 private:
  bool have_ = false;
  std::uint32_t session_ = 0;
  std::uint32_t last_ = 0;
  std::uint64_t session_changes_ = 0;
};

/// The OperatorCommand a valid packet asks for, stamped `stamp` [s].
OperatorCommand toCommand(const CommandPacket& p, double stamp);

}  // namespace wbc::op
