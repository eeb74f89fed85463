// tests/timing — the sensor log format (firmware/app/sensor_log.hpp): a write/read
// round trip reproduces every field bit for bit; the bytes on disk sit at the offsets
// the format table documents (read here by hand, not through the decoder); damaged
// files (truncated, trailing bytes, bad magic, other version, missing) are rejected
// with a message naming the file and the problem; an uncommitted writer leaves nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "app/sensor_log.hpp"

namespace wbc::app {
namespace {

std::string tmpPath(const char* name) {
  return std::string(::testing::TempDir()) + "/wbc_sensor_log_" + name;
}

std::vector<unsigned char> bytesOf(const std::string& path) {
  std::vector<unsigned char> b;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return b;
  unsigned char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) b.insert(b.end(), buf, buf + n);
  std::fclose(f);
  return b;
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

template <class T>
T at(const std::vector<unsigned char>& b, std::size_t off) {
  T v;
  std::memcpy(&v, b.data() + off, sizeof v);
  return v;
}

/// Record k with every field distinct and non-trivial (so a swapped or dropped field shows).
SensorLogRecord makeRecord(int k) {
  SensorLogRecord r;
  const double base = 1.0 + 0.001 * k;
  r.sensors.stamp = 0.001 * k + 1e-13;
  r.sensors.seq = static_cast<std::uint32_t>(k * 7 + 3);
  for (int j = 0; j < kNj; ++j) {
    r.sensors.q[j] = static_cast<Scalar>(base * (j + 1) * 0.1 + 1e-15 * j);
    r.sensors.qd[j] = static_cast<Scalar>(-base * (j + 2) * 0.3);
    r.sensors.tau[j] = static_cast<Scalar>(base * (j - 6) * 11.7);
    r.sensors.joint_status[static_cast<std::size_t>(j)] = static_cast<std::uint16_t>(j * 3 + k);
    r.sensors.joint_stamp[static_cast<std::size_t>(j)] = 0.001 * k - 1e-6 * j;
    r.actuation.tau_ff[j] = static_cast<Scalar>(base * j * -2.5);
    r.actuation.q_ref[j] = static_cast<Scalar>(0.01 * j + k);
    r.actuation.qd_ref[j] = static_cast<Scalar>(-0.02 * j);
    r.actuation.kp[j] = static_cast<Scalar>(100 + j);
    r.actuation.kd[j] = static_cast<Scalar>(3 + 0.5 * j);
    r.actuation.mode[static_cast<std::size_t>(j)] = static_cast<hal::JointMode>((j + k) % 3);
  }
  r.sensors.imu.W_q_B = Quat(0.9, 0.1 * base, -0.2, 0.3).normalized();
  r.sensors.imu.B_omega = Vec3(0.1, -0.2, 0.3 * base);
  r.sensors.imu.B_acc = Vec3(0.4, 0.5, 9.81 * base);
  r.sensors.imu.stamp = 0.001 * k - 2e-4;
  r.sensors.imu.status = static_cast<std::uint16_t>(0x5a00 + k);
  r.command.vx = static_cast<Scalar>(0.3 * base);
  r.command.vy = -0.1;
  r.command.wz = 0.2;
  r.command.roll = 0.01;
  r.command.pitch = -0.02;
  r.command.yaw = 0.03;
  r.command.height = 0.55;
  r.command.gait = static_cast<Gait>(k % 3);
  r.command.mode = static_cast<ModeRequest>(k % 4);
  r.command.stamp = 0.001 * k;
  r.actuation.stamp = 0.001 * k + 5e-7;
  r.mode_after = static_cast<std::uint8_t>(k % 5);
  return r;
}

SensorLogHeader makeHeader() {
  SensorLogHeader h;
  h.robot = "hyq";
  h.params_file = "/some/where/params.yaml";
  h.description = "unit test";
  h.dt_s = 0.002;
  h.params_hash = 0x0123456789abcdefull;
  h.use_s3 = true;
  h.recorder_scalar_bytes = 8;
  return h;
}

bool bitEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSame(const SensorLogRecord& a, const SensorLogRecord& b) {
  EXPECT_TRUE(bitEqual(a.sensors.stamp, b.sensors.stamp));
  EXPECT_EQ(a.sensors.seq, b.sensors.seq);
  for (int j = 0; j < kNj; ++j) {
    EXPECT_EQ(a.sensors.q[j], b.sensors.q[j]);
    EXPECT_EQ(a.sensors.qd[j], b.sensors.qd[j]);
    EXPECT_EQ(a.sensors.tau[j], b.sensors.tau[j]);
    EXPECT_EQ(a.sensors.joint_status[static_cast<std::size_t>(j)],
              b.sensors.joint_status[static_cast<std::size_t>(j)]);
    EXPECT_TRUE(bitEqual(a.sensors.joint_stamp[static_cast<std::size_t>(j)],
                         b.sensors.joint_stamp[static_cast<std::size_t>(j)]));
    EXPECT_EQ(a.actuation.tau_ff[j], b.actuation.tau_ff[j]);
    EXPECT_EQ(a.actuation.q_ref[j], b.actuation.q_ref[j]);
    EXPECT_EQ(a.actuation.qd_ref[j], b.actuation.qd_ref[j]);
    EXPECT_EQ(a.actuation.kp[j], b.actuation.kp[j]);
    EXPECT_EQ(a.actuation.kd[j], b.actuation.kd[j]);
    EXPECT_EQ(a.actuation.mode[static_cast<std::size_t>(j)],
              b.actuation.mode[static_cast<std::size_t>(j)]);
  }
  EXPECT_EQ(a.sensors.imu.W_q_B.coeffs(), b.sensors.imu.W_q_B.coeffs());
  EXPECT_EQ(a.sensors.imu.B_omega, b.sensors.imu.B_omega);
  EXPECT_EQ(a.sensors.imu.B_acc, b.sensors.imu.B_acc);
  EXPECT_TRUE(bitEqual(a.sensors.imu.stamp, b.sensors.imu.stamp));
  EXPECT_EQ(a.sensors.imu.status, b.sensors.imu.status);
  EXPECT_EQ(a.command.vx, b.command.vx);
  EXPECT_EQ(a.command.vy, b.command.vy);
  EXPECT_EQ(a.command.wz, b.command.wz);
  EXPECT_EQ(a.command.roll, b.command.roll);
  EXPECT_EQ(a.command.pitch, b.command.pitch);
  EXPECT_EQ(a.command.yaw, b.command.yaw);
  EXPECT_EQ(a.command.height, b.command.height);
  EXPECT_EQ(a.command.gait, b.command.gait);
  EXPECT_EQ(a.command.mode, b.command.mode);
  EXPECT_TRUE(bitEqual(a.command.stamp, b.command.stamp));
  EXPECT_TRUE(bitEqual(a.actuation.stamp, b.actuation.stamp));
  EXPECT_EQ(a.mode_after, b.mode_after);
}

constexpr int kTicks = 37;

std::string writeTestLog(const char* name) {
  SensorLog log;
  log.header = makeHeader();
  for (int k = 0; k < kTicks; ++k) log.records.push_back(makeRecord(k));
  const std::string p = tmpPath(name);
  std::string err;
  EXPECT_TRUE(writeSensorLog(p, log, err)) << err;
  return p;
}

TEST(SensorLog, RoundTripIsBitExact) {
  const std::string p = writeTestLog("roundtrip.wbclog");
  SensorLog back;
  std::string err;
  ASSERT_TRUE(readSensorLog(p, back, err)) << err;
  const SensorLogHeader h = makeHeader();
  EXPECT_EQ(back.header.robot, h.robot);
  EXPECT_EQ(back.header.params_file, h.params_file);
  EXPECT_EQ(back.header.description, h.description);
  EXPECT_EQ(back.header.dt_s, h.dt_s);
  EXPECT_EQ(back.header.params_hash, h.params_hash);
  EXPECT_EQ(back.header.use_s3, h.use_s3);
  EXPECT_EQ(back.header.tick_count, static_cast<std::uint64_t>(kTicks));
  ASSERT_EQ(back.records.size(), static_cast<std::size_t>(kTicks));
  for (int k = 0; k < kTicks; ++k) {
    SCOPED_TRACE(k);
    expectSame(back.records[static_cast<std::size_t>(k)], makeRecord(k));
  }
}

TEST(SensorLog, BytesSitAtTheDocumentedOffsets) {
  const std::string p = writeTestLog("layout.wbclog");
  const std::vector<unsigned char> b = bytesOf(p);
  ASSERT_EQ(b.size(), 512u + kTicks * 1077u);
  EXPECT_EQ(std::memcmp(b.data(), "WBCSLOG\0", 8), 0);
  EXPECT_EQ(at<std::uint32_t>(b, 8), 1u);      // version
  EXPECT_EQ(at<std::uint32_t>(b, 12), 512u);   // header bytes
  EXPECT_EQ(at<std::uint32_t>(b, 16), 1077u);  // record bytes
  EXPECT_EQ(at<std::uint32_t>(b, 20), 12u);    // joints
  EXPECT_EQ(at<double>(b, 24), 0.002);         // dt
  EXPECT_EQ(at<std::uint64_t>(b, 32), static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(at<std::uint64_t>(b, 40), 0x0123456789abcdefull);
  EXPECT_EQ(b[48], 1);  // use_s3
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 64)), "hyq");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 96)), "/some/where/params.yaml");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 288)), "unit test");
  // Record 5: stamp first, seq after it, q[0] after that; the OperatorCommand block
  // starts at 510 (vx), the ActuatorCommand block at 576, mode_after is the last byte.
  const std::size_t r5 = 512 + 5 * 1077;
  const SensorLogRecord m = makeRecord(5);
  EXPECT_EQ(at<double>(b, r5), m.sensors.stamp);
  EXPECT_EQ(at<std::uint32_t>(b, r5 + 8), m.sensors.seq);
  EXPECT_EQ(at<double>(b, r5 + 12), static_cast<double>(m.sensors.q[0]));
  EXPECT_EQ(at<std::uint16_t>(b, r5 + 12 + 36 * 8), m.sensors.joint_status[0]);
  EXPECT_EQ(at<double>(b, r5 + 12 + 36 * 8 + 24), m.sensors.joint_stamp[0]);
  EXPECT_EQ(at<double>(b, r5 + 510), static_cast<double>(m.command.vx));
  EXPECT_EQ(b[r5 + 510 + 56], static_cast<unsigned char>(m.command.gait));
  EXPECT_EQ(at<double>(b, r5 + 576), m.actuation.stamp);
  EXPECT_EQ(at<double>(b, r5 + 584), static_cast<double>(m.actuation.tau_ff[0]));
  EXPECT_EQ(b[r5 + 1076], m.mode_after);
}

void expectRejected(const std::string& path, const std::string& what) {
  SensorLog log;
  std::string err;
  EXPECT_FALSE(readSensorLog(path, log, err));
  EXPECT_NE(err.find(path), std::string::npos) << err;
  EXPECT_NE(err.find(what), std::string::npos) << err;
}

TEST(SensorLog, DamagedFilesAreRejectedByName) {
  const std::string p = writeTestLog("good.wbclog");
  const std::vector<unsigned char> good = bytesOf(p);
  auto variant = [&](const char* name, std::vector<unsigned char> b) {
    const std::string q = tmpPath(name);
    writeBytes(q, b);
    return q;
  };
  std::vector<unsigned char> b = good;
  b.resize(good.size() - 100);
  expectRejected(variant("truncated.wbclog", b), "truncated");
  b = good;
  b.resize(300);
  expectRejected(variant("short.wbclog", b), "header");
  b = good;
  b.push_back(0);
  expectRejected(variant("trailing.wbclog", b), "trailing data");
  b = good;
  b[0] = 'X';
  expectRejected(variant("magic.wbclog", b), "not a sensor log");
  b = good;
  b[8] = 2;
  expectRejected(variant("version.wbclog", b), "format version 2");
  b = good;
  b[20] = 13;
  expectRejected(variant("joints.wbclog", b), "13 joints");
  expectRejected(tmpPath("does_not_exist.wbclog"), "cannot read");
}

TEST(SensorLog, UncommittedWriterLeavesNothing) {
  const std::string p = tmpPath("uncommitted.wbclog");
  std::remove(p.c_str());
  {
    SensorLogWriter w;
    std::string err;
    ASSERT_TRUE(w.open(p, makeHeader(), err)) << err;
    ASSERT_TRUE(w.append(makeRecord(0)));
  }  // destroyed without commit (a run that failed)
  EXPECT_FALSE(std::ifstream(p).good());
  EXPECT_FALSE(std::ifstream(p + ".part").good());
}

TEST(SensorLog, HeaderFieldsAreChecked) {
  SensorLogWriter w;
  std::string err;
  SensorLogHeader h = makeHeader();
  h.robot = std::string(40, 'r');
  EXPECT_FALSE(w.open(tmpPath("badheader.wbclog"), h, err));
  EXPECT_NE(err.find("robot name"), std::string::npos) << err;
  h = makeHeader();
  h.dt_s = 0;
  EXPECT_FALSE(w.open(tmpPath("badheader.wbclog"), h, err));
  EXPECT_NE(err.find("dt"), std::string::npos) << err;
}

TEST(SensorLog, Fnv1a64KnownValues) {
  // Reference values of the FNV-1a 64-bit hash (Fowler/Noll/Vo test vectors).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
}

}  // namespace
}  // namespace wbc::app
