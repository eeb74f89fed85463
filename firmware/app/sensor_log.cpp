// firmware/app — sensor log reader / writer (format in sensor_log.hpp). Start-up /
// host code: std::string, std::vector and stdio are fine here.
#include "app/sensor_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace wbc::app {

namespace {

constexpr char kMagic[8] = {'W', 'B', 'C', 'S', 'L', 'O', 'G', '\0'};
constexpr std::size_t kRobotOff = 64, kRobotLen = 32;
constexpr std::size_t kParamsOff = 96, kParamsLen = 192;
constexpr std::size_t kDescOff = 288, kDescLen = 224;
static_assert(kDescOff + kDescLen == kSensorLogHeaderBytes, "header layout");

// Little-endian encoding, field by field. The targets (x86-64, aarch64 Linux) are
// little-endian; a big-endian build would need byte swaps here.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "sensor log assumes little-endian");

struct Out {
  unsigned char* p;
  template <class T>
  void put(T v) {
    std::memcpy(p, &v, sizeof v);
    p += sizeof v;
  }
  void f64(double v) { put<double>(v); }
  void vec(const VecJ& v) {
    for (int i = 0; i < kNj; ++i) f64(static_cast<double>(v[i]));
  }
};

struct In {
  const unsigned char* p;
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    return v;
  }
  double f64() { return get<double>(); }
  void vec(VecJ& v) {
    for (int i = 0; i < kNj; ++i) v[i] = static_cast<Scalar>(f64());
  }
};

void encodeHeader(const SensorLogHeader& h, unsigned char* b) {
  std::memset(b, 0, kSensorLogHeaderBytes);
  std::memcpy(b, kMagic, 8);
  Out o{b + 8};
  o.put<std::uint32_t>(kSensorLogVersion);
  o.put<std::uint32_t>(kSensorLogHeaderBytes);
  o.put<std::uint32_t>(kSensorLogRecordBytes);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(kNj));
  o.f64(h.dt_s);
  o.put<std::uint64_t>(h.tick_count);
  o.put<std::uint64_t>(h.params_hash);
  o.put<std::uint8_t>(h.use_s3 ? 1 : 0);
  o.put<std::uint8_t>(h.recorder_scalar_bytes);
  // NUL-padded fixed fields (memset above); checkHeaderFields refuses longer strings, and the
  // copy is bounded here too, so a caller that skipped it cannot write past a field.
  std::memcpy(b + kRobotOff, h.robot.data(), std::min(h.robot.size(), kRobotLen - 1));
  std::memcpy(b + kParamsOff, h.params_file.data(), std::min(h.params_file.size(), kParamsLen - 1));
  std::memcpy(b + kDescOff, h.description.data(), std::min(h.description.size(), kDescLen - 1));
}

std::string fixedString(const unsigned char* b, std::size_t n) {
  std::size_t len = 0;
  while (len < n && b[len] != 0) ++len;
  return std::string(reinterpret_cast<const char*>(b), len);
}

/// Whole file into `out` with stdio (istreambuf_iterator trips -Wnull-dereference in GCC 12).
bool readAll(const std::string& path, std::string& out, int& err) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    err = errno;
    return false;
  }
  out.clear();
  char buf[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const bool ok = std::ferror(f) == 0;
  err = ok ? 0 : EIO;
  std::fclose(f);
  return ok;
}

bool checkHeaderFields(const SensorLogHeader& h, std::string& error) {
  if (h.robot.empty() || h.robot.size() >= kRobotLen) {
    error = "robot name '" + h.robot + "' must have 1.." + std::to_string(kRobotLen - 1) +
            " characters";
    return false;
  }
  if (h.params_file.size() >= kParamsLen) {
    error = "params file path longer than " + std::to_string(kParamsLen - 1) + " characters";
    return false;
  }
  if (h.description.size() >= kDescLen) {
    error = "description longer than " + std::to_string(kDescLen - 1) + " characters";
    return false;
  }
  if (!(h.dt_s > 0 && h.dt_s < 1)) {
    error = "dt " + std::to_string(h.dt_s) + " s is not in (0, 1)";
    return false;
  }
  return true;
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

bool hashFile(const std::string& path, std::uint64_t& hash, std::string& error) {
  std::string s;
  int e = 0;
  if (!readAll(path, s, e)) {
    error = "cannot read '" + path + "': " + std::strerror(e);
    return false;
  }
  hash = fnv1a64(s);
  return true;
}

void encodeRecord(const SensorLogRecord& r, unsigned char* out) {
  Out o{out};
  const hal::SensorData& s = r.sensors;
  o.f64(s.stamp);
  o.put<std::uint32_t>(s.seq);
  o.vec(s.q);
  o.vec(s.qd);
  o.vec(s.tau);
  for (int i = 0; i < kNj; ++i) o.put<std::uint16_t>(s.joint_status[static_cast<std::size_t>(i)]);
  for (int i = 0; i < kNj; ++i) o.f64(s.joint_stamp[static_cast<std::size_t>(i)]);
  o.f64(static_cast<double>(s.imu.W_q_B.w()));
  o.f64(static_cast<double>(s.imu.W_q_B.x()));
  o.f64(static_cast<double>(s.imu.W_q_B.y()));
  o.f64(static_cast<double>(s.imu.W_q_B.z()));
  for (int i = 0; i < 3; ++i) o.f64(static_cast<double>(s.imu.B_omega[i]));
  for (int i = 0; i < 3; ++i) o.f64(static_cast<double>(s.imu.B_acc[i]));
  o.f64(s.imu.stamp);
  o.put<std::uint16_t>(s.imu.status);
  const OperatorCommand& c = r.command;
  for (Scalar v : {c.vx, c.vy, c.wz, c.roll, c.pitch, c.yaw, c.height})
    o.f64(static_cast<double>(v));
  o.put<std::uint8_t>(static_cast<std::uint8_t>(c.gait));
  o.put<std::uint8_t>(static_cast<std::uint8_t>(c.mode));
  o.f64(c.stamp);
  const hal::ActuatorCommand& a = r.actuation;
  o.f64(a.stamp);
  o.vec(a.tau_ff);
  o.vec(a.q_ref);
  o.vec(a.qd_ref);
  o.vec(a.kp);
  o.vec(a.kd);
  for (int i = 0; i < kNj; ++i)
    o.put<std::uint8_t>(static_cast<std::uint8_t>(a.mode[static_cast<std::size_t>(i)]));
  o.put<std::uint8_t>(r.mode_after);
}

void decodeRecord(const unsigned char* in, SensorLogRecord& r) {
  In d{in};
  hal::SensorData& s = r.sensors;
  s.stamp = d.f64();
  s.seq = d.get<std::uint32_t>();
  d.vec(s.q);
  d.vec(s.qd);
  d.vec(s.tau);
  for (int i = 0; i < kNj; ++i)
    s.joint_status[static_cast<std::size_t>(i)] = d.get<std::uint16_t>();
  for (int i = 0; i < kNj; ++i) s.joint_stamp[static_cast<std::size_t>(i)] = d.f64();
  const double qw = d.f64(), qx = d.f64(), qy = d.f64(), qz = d.f64();
  s.imu.W_q_B = Quat(static_cast<Scalar>(qw), static_cast<Scalar>(qx), static_cast<Scalar>(qy),
                     static_cast<Scalar>(qz));
  for (int i = 0; i < 3; ++i) s.imu.B_omega[i] = static_cast<Scalar>(d.f64());
  for (int i = 0; i < 3; ++i) s.imu.B_acc[i] = static_cast<Scalar>(d.f64());
  s.imu.stamp = d.f64();
  s.imu.status = d.get<std::uint16_t>();
  OperatorCommand& c = r.command;
  for (Scalar* v : {&c.vx, &c.vy, &c.wz, &c.roll, &c.pitch, &c.yaw, &c.height})
    *v = static_cast<Scalar>(d.f64());
  c.gait = static_cast<Gait>(d.get<std::uint8_t>());
  c.mode = static_cast<ModeRequest>(d.get<std::uint8_t>());
  c.stamp = d.f64();
  hal::ActuatorCommand& a = r.actuation;
  a.stamp = d.f64();
  d.vec(a.tau_ff);
  d.vec(a.q_ref);
  d.vec(a.qd_ref);
  d.vec(a.kp);
  d.vec(a.kd);
  for (int i = 0; i < kNj; ++i)
    a.mode[static_cast<std::size_t>(i)] = static_cast<hal::JointMode>(d.get<std::uint8_t>());
  r.mode_after = d.get<std::uint8_t>();
}

SensorLogWriter::~SensorLogWriter() {
  if (f_ != nullptr) {
    std::fclose(f_);
    std::remove(part_.c_str());
  }
}

bool SensorLogWriter::open(const std::string& path, const SensorLogHeader& header,
                           std::string& error) {
  if (!checkHeaderFields(header, error)) {
    error = "sensor log '" + path + "': " + error;
    return false;
  }
  path_ = path;
  part_ = path + ".part";
  f_ = std::fopen(part_.c_str(), "wb");
  if (f_ == nullptr) {
    error = "cannot create sensor log '" + part_ + "': " + std::strerror(errno);
    return false;
  }
  header_ = header;
  header_.tick_count = 0;
  count_ = 0;
  io_error_ = false;
  unsigned char b[kSensorLogHeaderBytes];
  encodeHeader(header_, b);
  if (std::fwrite(b, 1, sizeof b, f_) != sizeof b) io_error_ = true;
  return true;
}

bool SensorLogWriter::append(const SensorLogRecord& r) {
  if (f_ == nullptr) return false;
  unsigned char b[kSensorLogRecordBytes];
  encodeRecord(r, b);
  if (std::fwrite(b, 1, sizeof b, f_) != sizeof b) io_error_ = true;
  ++count_;
  return !io_error_;
}

bool SensorLogWriter::commit(std::string& error) {
  if (f_ == nullptr) {
    error = "sensor log '" + path_ + "' is not open";
    return false;
  }
  header_.tick_count = count_;
  unsigned char b[kSensorLogHeaderBytes];
  encodeHeader(header_, b);
  if (std::fseek(f_, 0, SEEK_SET) != 0 || std::fwrite(b, 1, sizeof b, f_) != sizeof b)
    io_error_ = true;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (io_error_ || !closed) {
    std::remove(part_.c_str());
    error = "write error on sensor log '" + part_ + "' (disk full?)";
    return false;
  }
  if (std::rename(part_.c_str(), path_.c_str()) != 0) {
    error = "cannot rename '" + part_ + "' to '" + path_ + "': " + std::strerror(errno);
    std::remove(part_.c_str());
    return false;
  }
  return true;
}

bool readSensorLog(const std::string& path, SensorLog& log, std::string& error) {
  std::string bytes;
  int e = 0;
  if (!readAll(path, bytes, e)) {
    error = "sensor log '" + path + "': cannot read (" + std::strerror(e) + ")";
    return false;
  }
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  auto fail = [&](const std::string& what) {
    error = "sensor log '" + path + "': " + what;
    return false;
  };
  if (bytes.size() < kSensorLogHeaderBytes)
    return fail("only " + std::to_string(bytes.size()) + " bytes, shorter than the " +
                std::to_string(kSensorLogHeaderBytes) + "-byte header (truncated or not a log)");
  if (std::memcmp(b, kMagic, 8) != 0) return fail("not a sensor log (bad magic)");
  In d{b + 8};
  const auto version = d.get<std::uint32_t>();
  const auto header_bytes = d.get<std::uint32_t>();
  const auto record_bytes = d.get<std::uint32_t>();
  const auto joints = d.get<std::uint32_t>();
  if (version != kSensorLogVersion)
    return fail("format version " + std::to_string(version) + ", this build reads version " +
                std::to_string(kSensorLogVersion));
  if (header_bytes != kSensorLogHeaderBytes || record_bytes != kSensorLogRecordBytes)
    return fail("header/record size " + std::to_string(header_bytes) + "/" +
                std::to_string(record_bytes) + " bytes, expected " +
                std::to_string(kSensorLogHeaderBytes) + "/" +
                std::to_string(kSensorLogRecordBytes));
  if (joints != static_cast<std::uint32_t>(kNj))
    return fail(std::to_string(joints) + " joints, the firmware has " + std::to_string(kNj));
  SensorLogHeader h;
  h.dt_s = d.f64();
  h.tick_count = d.get<std::uint64_t>();
  h.params_hash = d.get<std::uint64_t>();
  h.use_s3 = d.get<std::uint8_t>() != 0;
  h.recorder_scalar_bytes = d.get<std::uint8_t>();
  h.robot = fixedString(b + kRobotOff, kRobotLen);
  h.params_file = fixedString(b + kParamsOff, kParamsLen);
  h.description = fixedString(b + kDescOff, kDescLen);
  if (!(h.dt_s > 0 && h.dt_s < 1)) return fail("dt " + std::to_string(h.dt_s) + " s out of range");
  if (h.robot.empty()) return fail("no robot name in the header");
  const std::uint64_t body = bytes.size() - kSensorLogHeaderBytes;
  if (body % kSensorLogRecordBytes != 0 || body / kSensorLogRecordBytes != h.tick_count)
    return fail("header says " + std::to_string(h.tick_count) + " ticks (" +
                std::to_string(h.tick_count * kSensorLogRecordBytes) + " bytes of records), the " +
                "file has " + std::to_string(body) + " bytes after the header (" +
                (body < h.tick_count * kSensorLogRecordBytes ? "truncated" : "trailing data") +
                ")");
  if (h.tick_count == 0) return fail("no ticks recorded");
  log.header = h;
  log.records.resize(h.tick_count);
  for (std::uint64_t k = 0; k < h.tick_count; ++k)
    decodeRecord(b + kSensorLogHeaderBytes + k * kSensorLogRecordBytes, log.records[k]);
  return true;
}

bool writeSensorLog(const std::string& path, const SensorLog& log, std::string& error) {
  SensorLogWriter w;
  if (!w.open(path, log.header, error)) return false;
  for (const SensorLogRecord& r : log.records)
    if (!w.append(r)) break;
  return w.commit(error);
}

}  // namespace wbc::app
