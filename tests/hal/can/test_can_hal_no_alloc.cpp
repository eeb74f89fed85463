// tests/hal/can — the CAN Hal's tick path (read + write, with replies, IMU frames, a
// missing reply, a corrupt frame and an error frame every few ticks) makes no heap
// allocation: global operator new/delete and malloc-family calls are counted
// (tests/common/alloc_guard) around the ticks and must stay at zero. The bus double is fixed-size
// (a ring), so any count is the Hal's.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "alloc_guard.hpp"
#include "hal/can/can_hal.hpp"
#include "hal/can/can_hal_imu.hpp"

namespace wbc::hal::can {
namespace {

double g_now = 10.0;
double fakeClock() { return g_now += 1e-6; }

/// Fixed-size bus with MIT drivers behind it (no heap).
class RingBus final : public CanIface {
 public:
  MitRanges ranges{12.5, 30, 500, 50, 160};
  int tick = 1;  // every driver answers during the start-up read
  CanResult send(const CanFrame& f) override {
    if (f.len == 8 && f.id >= 1 && f.id <= 3 && !(f.id == 2 && tick % 7 == 0)) {
      CanFrame r;
      MitCodec(ranges, 0).encodeReplyDriver(static_cast<std::uint8_t>(f.id), 0.05 * f.id, 0.1, 1,
                                            r);
      if (f.id == 3 && tick % 11 == 0) r.len = 5;  // corrupt
      push(r);
    }
    return CanResult::kOk;
  }
  CanResult receive(CanFrame& out) override {
    if (head_ == tail_) return CanResult::kWouldBlock;
    out = buf_[tail_++ % kN];
    return CanResult::kOk;
  }
  void push(const CanFrame& f) { buf_[head_++ % kN] = f; }
  const BusStats& stats() const override { return stats_; }
  void countTimeout() override { ++stats_.timeouts; }
  const char* name() const override { return "ring"; }

 private:
  static constexpr unsigned kN = 256;
  CanFrame buf_[kN];
  unsigned head_ = 0, tail_ = 0;
  BusStats stats_{};
};

TEST(CanHalNoAlloc, TickPathMakesNoHeapAllocation) {
  static RingBus buses[5];
  CanIface* ptrs[5] = {&buses[0], &buses[1], &buses[2], &buses[3], &buses[4]};
  CanHalConfig cfg;
  cfg.n_buses = 5;
  for (int j = 0; j < kNj; ++j) {
    JointMapEntry& m = cfg.joints[static_cast<std::size_t>(j)];
    m.bus = j / 3;
    m.motor_id = static_cast<std::uint8_t>(1 + j % 3);
    m.ranges = buses[0].ranges;
    m.tau_max = 150;
    m.q_min = -3;
    m.q_max = 3;
  }
  cfg.imu.enabled = true;
  cfg.imu.bus = 4;
  static CanHal hal(cfg, ptrs, 5, &fakeClock);
  ASSERT_EQ(hal.configure(), HalResult::kOk);
  ASSERT_EQ(hal.activate(), HalResult::kOk);
  static SensorData s;
  static ActuatorCommand cmd;
  cmd.setAll(JointMode::kTorque);
  long heap_calls = 0;
  {
    wbc::test::CountAllocations counting;
    for (int k = 0; k < 5000; ++k) {
      for (auto& b : buses) b.tick = k;
      const double q[4] = {1, 0, 0, 0}, w[3] = {0, 0, 0.1}, a[3] = {0, 0, 9.81};
      CanFrame imu_frames[3];
      imu::encode(0x7A0, q, w, a, static_cast<std::uint16_t>(k), imu_frames);
      for (auto& f : imu_frames) buses[4].push(f);
      if (k % 13 == 0) {
        CanFrame e;
        e.error = true;
        e.id = 0x4;  // CAN_ERR_CRTL
        e.len = 8;
        buses[1].push(e);
      }
      cmd.tau_ff.setConstant(k % 2 ? 5 : -5);
      (void)hal.write(cmd);
      g_now += 1e-3;
      (void)hal.read(s);
    }
    heap_calls = wbc::test::allocations() + wbc::test::frees();
  }
  EXPECT_EQ(heap_calls, 0);
  EXPECT_GT(hal.stats().replies, 5000u * 10u);
  EXPECT_GT(hal.stats().missing_replies, 0u);
  EXPECT_GT(hal.stats().wrong_length, 0u);
  EXPECT_GT(hal.stats().error_frames, 0u);
  EXPECT_GT(hal.stats().imu_samples, 4000u);
}

int* volatile g_escape = nullptr;

// The counter itself sees an allocation (so the test above can fail).
TEST(CanHalNoAlloc, CounterSeesAnAllocation) {
  long seen = 0;
  {
    wbc::test::CountAllocations counting;
    g_escape = new int(7);
    seen = wbc::test::allocations();
  }
  EXPECT_GE(seen, 1);
  delete g_escape;
}

}  // namespace
}  // namespace wbc::hal::can
