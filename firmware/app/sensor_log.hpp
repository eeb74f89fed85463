// firmware/app — the sensor log: exactly what Controller::tick was given, tick by
// tick (hal::SensorData + OperatorCommand), plus what it answered
// (hal::ActuatorCommand, the mode after the tick) so a replay can prove it is the
// same run. Written by wbc-sim --record-sensors, read by wbc-timing.
//
// Room: start-up / host code (may allocate, std::string, std::FILE); never
// reached by the tick. No MuJoCo, no urdfdom: cross-compiles for the robot computer.
//
// File format, version 1. Little-endian, fields packed back to back in the order
// below (no padding; each field written by itself, so the layout does not depend
// on the compiler's struct layout). Every real number is an IEEE-754 binary64
// (double), whatever the firmware's Scalar is (a float build converts on read).
//
//   Header, kHeaderBytes = 512 bytes:
//     off   size  field
//       0     8   magic "WBCSLOG\0"
//       8     4   u32 version (= kVersion)
//      12     4   u32 header_bytes (= 512)
//      16     4   u32 record_bytes (= kRecordBytes)
//      20     4   u32 joints (= kNj = 12)
//      24     8   f64 dt_s: control period given to Controller::configure [s]
//      32     8   u64 tick_count: number of records that follow
//      40     8   u64 params_hash: FNV-1a 64 of the params file's bytes at recording time
//      48     1   u8  use_s3: 1 if the stack was S3 (--stack S3 overrides params.yaml)
//      49     1   u8  recorder_scalar_bytes: sizeof(Scalar) of the recording build (8 or 4)
//      50    14   reserved, zero
//      64    32   robot name, NUL-padded ("hyq", "anymal")
//      96   192   params file path as given at recording time, NUL-padded
//     288   224   free text: what was recorded (terrain, scenario, pushes), NUL-padded
//
//   Record k (kSensorLogRecordBytes = 1077 bytes each), tick k:
//     SensorData: f64 stamp; u32 seq; f64 q[12]; f64 qd[12]; f64 tau[12];
//                 u16 joint_status[12]; f64 joint_stamp[12];
//                 f64 imu_q[4] (w, x, y, z); f64 imu_omega[3]; f64 imu_acc[3];
//                 f64 imu_stamp; u16 imu_status
//     OperatorCommand (as handed to tick, after the sim's stamp / StandUp rewrite):
//                 f64 vx, vy, wz, roll, pitch, yaw, height; u8 gait; u8 mode; f64 stamp
//     ActuatorCommand (the answer): f64 stamp; f64 tau_ff[12]; f64 q_ref[12];
//                 f64 qd_ref[12]; f64 kp[12]; f64 kd[12]; u8 mode[12]
//     u8 controller mode after the tick (wbc::Mode)
//
// A file whose size is not header + tick_count * record_bytes is rejected (a
// truncated or appended file), as is any other version, magic or joint count.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "common/command.hpp"
#include "hal/hal.hpp"

namespace wbc::app {

inline constexpr std::uint32_t kSensorLogVersion = 1;
inline constexpr std::uint32_t kSensorLogHeaderBytes = 512;
/// Sizes of the three blocks of a record (see the table above) [bytes].
inline constexpr std::uint32_t kSensorLogSensorBytes =
    8 + 4 + 3 * 12 * 8 + 12 * 2 + 12 * 8 + (4 + 3 + 3 + 1) * 8 + 2;
inline constexpr std::uint32_t kSensorLogCommandBytes = 7 * 8 + 1 + 1 + 8;
inline constexpr std::uint32_t kSensorLogActuatorBytes = 8 + 5 * 12 * 8 + 12;
inline constexpr std::uint32_t kSensorLogRecordBytes =
    kSensorLogSensorBytes + kSensorLogCommandBytes + kSensorLogActuatorBytes + 1;
static_assert(kSensorLogRecordBytes == 1077, "record layout documented above");

/// Header contents (the fixed-size on-disk header, decoded).
struct SensorLogHeader {
  std::string robot;        ///< robot name (<= 31 characters)
  std::string params_file;  ///< params file path at recording time (<= 191)
  std::string description;  ///< free text (<= 223)
  double dt_s = 0.001;      ///< control period [s]
  std::uint64_t tick_count = 0;
  std::uint64_t params_hash = 0;  ///< fnv1a64 of the params file's bytes
  bool use_s3 = false;
  std::uint8_t recorder_scalar_bytes = 8;
};

/// One tick: the controller's inputs and its answer.
struct SensorLogRecord {
  hal::SensorData sensors{};
  OperatorCommand command{};
  hal::ActuatorCommand actuation{};
  std::uint8_t mode_after = 0;  ///< wbc::Mode after the tick
};

/// FNV-1a 64-bit hash of a byte string (params file identity in the header).
std::uint64_t fnv1a64(const std::string& bytes);
/// fnv1a64 of a file's contents; false (+ error) if it cannot be read.
bool hashFile(const std::string& path, std::uint64_t& hash, std::string& error);

/// Encodes / decodes one record to / from exactly kSensorLogRecordBytes bytes.
void encodeRecord(const SensorLogRecord& r, unsigned char* out);
void decodeRecord(const unsigned char* in, SensorLogRecord& r);

/// Writes a log to `path + ".part"` and renames it to `path` in commit(): a log
/// is either complete (tick_count in the header = records written) or absent.
class SensorLogWriter {
 public:
  SensorLogWriter() = default;
  SensorLogWriter(const SensorLogWriter&) = delete;
  SensorLogWriter& operator=(const SensorLogWriter&) = delete;
  ~SensorLogWriter();  ///< removes the .part file if commit() was not reached

  /// false + error if the file cannot be created or a header field is too long.
  bool open(const std::string& path, const SensorLogHeader& header, std::string& error);
  bool isOpen() const { return f_ != nullptr; }
  /// Appends one record (buffered). false on I/O error (then commit() fails too).
  bool append(const SensorLogRecord& r);
  /// Rewrites the header with the final tick count, closes and renames.
  bool commit(std::string& error);
  std::uint64_t count() const { return count_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_, part_;
  SensorLogHeader header_{};
  std::uint64_t count_ = 0;
  bool io_error_ = false;
};

/// A whole log in memory.
struct SensorLog {
  SensorLogHeader header{};
  std::vector<SensorLogRecord> records;
};

/// Reads and validates `path`. false + error naming the file and what is wrong
/// (missing, not a sensor log, wrong version / joint count, truncated, too long).
bool readSensorLog(const std::string& path, SensorLog& log, std::string& error);

/// Writes a whole log (header.tick_count is set from records). false + error.
bool writeSensorLog(const std::string& path, const SensorLog& log, std::string& error);

}  // namespace wbc::app
