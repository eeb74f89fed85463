// tests/fuzz — libFuzzer target: the MIT-mode reply decoder (hal/can/mit_codec) and the
// CAN Hal's whole receive path (hal/can/can_hal: reply, IMU, error and foreign frames).
//
// Input: records of 17 bytes, [bus index byte][16 bytes of a kernel struct can_frame];
// each record is decoded by the transport's wire decoder (can_wire) like a received
// datagram, then
//  1. given to MitCodec::decodeReply: an accepted reply has finite values inside the
//     model's ranges, and its bit fields re-pack to the frame's bytes;
//  2. queued on that bus of a CAN Hal (5 buses, HyQ-like map) that is read once per 4
//     records, with a command written in between: SensorData stays finite, positions
//     inside the configured plausible range, status words only known bits, counters
//     consistent (no more replies used than frames given).
//
// Room: tests (fuzz). Host clang build only.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>

#include "hal/can/can_hal.hpp"
#include "hal/can/can_wire.hpp"
#include "hal/can/mit_codec.hpp"

using namespace wbc;
using namespace wbc::hal;
using namespace wbc::hal::can;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

double g_now = 1.0;
double fakeClock() { return g_now += 1e-5; }

/// A bus whose receive queue the fuzzer fills; during start-up it answers like a driver.
class FuzzBus final : public CanIface {
 public:
  bool answer = true;
  std::deque<CanFrame> rx;
  MitRanges ranges{12.5, 30, 500, 50, 160};
  CanResult send(const CanFrame& f) override {
    ++stats_.tx_frames;
    if (answer && f.len == 8) {
      CanFrame r;
      MitCodec(ranges, 0).encodeReplyDriver(static_cast<std::uint8_t>(f.id), 0.1, 0, 0, r);
      rx.push_back(r);
    }
    return CanResult::kOk;
  }
  CanResult receive(CanFrame& out) override {
    if (rx.empty()) return CanResult::kWouldBlock;
    out = rx.front();
    rx.pop_front();
    return CanResult::kOk;
  }
  const BusStats& stats() const override { return stats_; }
  void countTimeout() override { ++stats_.timeouts; }
  const char* name() const override { return "fuzz"; }

 private:
  BusStats stats_{};
};

constexpr std::uint16_t kKnownBits = 0x3F;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const MitRanges ranges{12.5, 30, 500, 50, 160};
  const MitCodec codec(ranges, 0);
  CanHalConfig cfg;
  cfg.n_buses = 5;
  for (int j = 0; j < kNj; ++j) {
    JointMapEntry& m = cfg.joints[static_cast<std::size_t>(j)];
    m.bus = j / 3;
    m.motor_id = static_cast<std::uint8_t>(1 + j % 3);
    m.direction = (j % 2) ? -1 : 1;
    m.gear = (j % 3 == 2) ? 1.5 : 1.0;
    m.offset = (j % 3 == 2) ? -1.5 : 0.0;
    m.ranges = ranges;
    m.tau_max = 150;
    m.q_min = -3;
    m.q_max = 3;
  }
  cfg.imu.enabled = true;
  cfg.imu.bus = 4;
  cfg.startup_timeout = 0.05;
  FuzzBus buses[5];
  CanIface* ptrs[5] = {&buses[0], &buses[1], &buses[2], &buses[3], &buses[4]};
  CanHal hal(cfg, ptrs, 5, &fakeClock);
  check(hal.configure() == HalResult::kOk);
  check(hal.activate() == HalResult::kOk);
  for (auto& b : buses) {
    b.answer = false;
    b.rx.clear();
  }
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kTorque);
  SensorData s;
  std::uint64_t frames_given = 0;
  const std::uint64_t replies0 = hal.stats().replies;
  int k = 0;
  for (std::size_t at = 0; at + 17 <= size; at += 17, ++k) {
    const int b = data[at] % 5;
    CanFrame f;
    if (decodeWire(data + at + 1, 16, false, f) != WireError::kOk) continue;
    f.stamp = g_now;
    MotorReply rep;
    const DecodeResult d = codec.decodeReply(f, rep);
    if (d == DecodeResult::kOk || d == DecodeResult::kOutOfRange) {
      check(std::isfinite(rep.p) && std::isfinite(rep.v) && std::isfinite(rep.t));
      check(std::fabs(rep.p) <= ranges.p_max + 1e-9 && std::fabs(rep.v) <= ranges.v_max + 1e-9 &&
            std::fabs(rep.t) <= ranges.t_max + 1e-9);
      check(f.len == kMitReplyLen);
      std::uint8_t again[6];
      mitPackReply(mitUnpackReply(f.data.data()), again);
      check(std::memcmp(again, f.data.data(), 6) == 0);
      check((d == DecodeResult::kOutOfRange) == (rep.p_saturated || rep.v_saturated));
    }
    buses[b].rx.push_back(f);
    ++frames_given;
    if (k % 4 == 3) {
      (void)hal.write(cmd);
      (void)hal.read(s);
      check(s.q.allFinite() && s.qd.allFinite() && s.tau.allFinite());
      check(s.imu.W_q_B.coeffs().allFinite() && s.imu.B_omega.allFinite());
      for (int j = 0; j < kNj; ++j) {
        check(s.q[j] >= -3 - 1e-9 && s.q[j] <= 3 + 1e-9);
        check((s.joint_status[static_cast<std::size_t>(j)] & ~kKnownBits) == 0);
      }
      check((s.imu.status & ~kKnownBits) == 0);
      check(hal.stats().replies - replies0 <= frames_given);
    }
  }
  (void)hal.deactivate();
  return 0;
}
