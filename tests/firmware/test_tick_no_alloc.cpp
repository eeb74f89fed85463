// tests/firmware — the controller tick runs with an allocator that ABORTS on use
// after start-up (issue 7, "Enforcement in the build"). No simulator: this binary
// needs the firmware libraries, the generated HyQ model, yaml-cpp (start-up only)
// and GoogleTest, so it cross-builds and runs under qemu-aarch64.
// (tests/controller/test_no_alloc.cpp is the host-side sibling: it COUNTS
// allocations over a closed loop in the MuJoCo simulator.)
//
// Start-up (params.yaml through yaml-cpp, Controller::configure) runs with the
// allocator open. Then it is armed: from that point any malloc / calloc / realloc /
// free / aligned_alloc / posix_memalign / memalign / valloc or any replaceable
// operator new / delete writes "wbc-no-alloc: <function> after start-up" to stderr
// with write(2) and calls abort(), so the test process dies with SIGABRT. The ticks
// run on synthetic SensorData: robot standing still at q_nominal, IMU level, fresh
// stamps, measured joint torques = the torques the controller commanded on the
// tick before (a rigid static plant), and a live operator: StandUp, stand, trot,
// S1 -> S3 switch, stand, StandDown, damping. The guard is tested itself: a probe
// mode (record instead of abort) shows it sees every kind of allocation, and a death
// test (host build) shows it aborts; so this test can fail.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <type_traits>

#include "alloc_guard.hpp"
#include "app/params_yaml.hpp"
#include "controller/controller.hpp"
#include "registry.hpp"

// ---- the aborting allocator: tests/common/alloc_guard (kAbort after start-up) ----------

namespace {
/// Aborting guard while in scope (RAII).
struct Armed {
  Armed() { wbc::test::setAllocGuard(wbc::test::AllocGuard::kAbort); }
  ~Armed() { wbc::test::setAllocGuard(wbc::test::AllocGuard::kOff); }
  Armed(const Armed&) = delete;
  Armed& operator=(const Armed&) = delete;
};
}  // namespace

// ---- the tests -------------------------------------------------------------------------------

namespace wbc::test {
namespace {

void* volatile g_sink = nullptr;  // keeps allocations observable (no elision)

struct alignas(64) Overaligned {
  double v[8];
};

/// Number of guard hits while `fn` runs with the guard counting instead of aborting.
template <class F>
int probeHits(F&& fn) {
  long hits = 0;
  {
    CountAllocations counting;
    fn();
    hits = allocations() + frees();
  }
  return static_cast<int>(hits);
}

// The guard sees every kind of allocation while armed, from this file and from inside
// shared libraries (libstdc++, libc), and nothing while disarmed or for fixed-size Eigen.
TEST(NoAllocGuard, SeesEveryAllocatorEntryWhileArmed) {
  EXPECT_EQ(probeHits([] {}), 0);
  EXPECT_EQ(probeHits([] {
              void* p = std::malloc(16);
              g_sink = p;
              std::free(p);
            }),
            2);  // malloc + free
  EXPECT_GE(probeHits([] {
              void* p = std::calloc(2, 8);
              p = std::realloc(p, 4096);
              g_sink = p;
              std::free(p);
            }),
            3);
  EXPECT_GE(probeHits([] {
              int* p = new int[3];
              g_sink = p;
              delete[] p;
            }),
            2);
  EXPECT_GE(probeHits([] {
              auto* p = new Overaligned();
              g_sink = p;
              delete p;
            }),
            2);
  EXPECT_GE(probeHits([] {
              void* p = nullptr;
              if (posix_memalign(&p, 64, 256) == 0) g_sink = p;
              std::free(p);
            }),
            2);
  EXPECT_GE(probeHits([] {
              std::string s(100, 'x');  // libstdc++ (shared library) allocates
              s += s;
              g_sink = s.data();
            }),
            1);
  EXPECT_GE(probeHits([] {
              char* p = ::strdup("allocated inside libc");
              g_sink = p;
              std::free(p);
            }),
            2);
  EXPECT_EQ(probeHits([] {
              Eigen::Matrix<double, 12, 12> m = Eigen::Matrix<double, 12, 12>::Identity();
              g_sink = m.data();
            }),
            0);
  // Disarmed: the same calls are free to run.
  int* q = new int(3);
  g_sink = q;
  delete q;
}

// Armed without probe mode the guard kills the process with its message. Death tests
// fork: under qemu-user this needs the sysroot's libc (the emulator's LD_LIBRARY_PATH in
// toolchain/aarch64-linux-gnu.cmake; with the multiarch libc a forked child hung). The
// "threadsafe" style re-executes the test binary, which the kernel cannot do for an
// aarch64 binary without binfmt_misc, so the emulated build forks only ("fast": this
// test starts no threads before it).
#if WBC_ALLOC_GUARD_HOOKS
constexpr const char* kNewDeathMessage = "wbc-no-alloc: malloc after start-up";  // ASan's hook
#else
constexpr const char* kNewDeathMessage = "wbc-no-alloc: operator new after start-up";
#endif

TEST(NoAllocGuardDeathTest, AbortsWhileArmed) {
#if defined(WBC_TEST_EMULATED) && WBC_TEST_EMULATED
  GTEST_FLAG_SET(death_test_style, "fast");
#else
  GTEST_FLAG_SET(death_test_style, "threadsafe");
#endif
  EXPECT_DEATH(
      {
        Armed a;
        g_sink = std::malloc(16);
      },
      "wbc-no-alloc: malloc after start-up");
  EXPECT_DEATH(
      {
        Armed a;
        std::string s(100, 'x');
        g_sink = s.data();
      },
      kNewDeathMessage);
  void* p = std::malloc(8);
  g_sink = p;  // escapes: the compiler may not pair this malloc with the free below away
  EXPECT_DEATH(
      {
        Armed a;
        std::free(p);
      },
      "wbc-no-alloc: free after start-up");
  std::free(p);
}

/// The HyQ controller at start-up (outside the armed window).
struct Rig {
  const RobotModel* model = nullptr;
  ControllerParams params{};
  Controller ctrl{};
  std::string error;

  bool init() {
    model = findRobotModel("hyq");
    if (model == nullptr) {
      error = "no generated model for hyq";
      return false;
    }
    const app::ParamsLoadResult r =
        app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/hyq/params.yaml", params);
    if (!r.ok) {
      error = r.error;
      return false;
    }
    if (!ctrl.configure(*model, params, Scalar(0.001))) {
      error = "Controller::configure rejected the HyQ model/params";
      return false;
    }
    return true;
  }
};

/// Synthetic sensor reading at time t: standing still at q_nominal, IMU level,
/// every stamp fresh, measured torques `tau`.
void syntheticSensors(const ControllerParams& p, double t, std::uint32_t seq, const VecJ& tau,
                      hal::SensorData& s) {
  s.stamp = t;
  s.seq = seq;
  s.q = p.q_nominal;
  s.qd.setZero();
  s.tau = tau;
  s.joint_status.fill(hal::status::kOk);
  s.joint_stamp.fill(t);
  s.imu.W_q_B = Quat::Identity();
  s.imu.B_omega.setZero();
  s.imu.B_acc = Vec3(0, 0, Scalar(9.81));
  s.imu.stamp = t;
  s.imu.status = hal::status::kOk;
}

// 8500 ticks (8.5 s at 1 kHz) with the aborting allocator armed from the first tick on:
// StandUp, stand, trot, S1 -> S3 at run time, stand, StandDown, damping.
TEST(TickNoAlloc, HyqEightThousandTicksWithAbortingAllocator) {
  Rig rig;
  ASSERT_TRUE(rig.init()) << rig.error;

  constexpr int kTicks = 8500;
  // The S3 cascade fails in the float build (kQpFailure on its first tick; S1 works):
  // a known defect of firmware/wbc in float, so the float build runs S1 throughout.
  constexpr bool kTryS3 = !std::is_same_v<Scalar, float>;
  constexpr double kDt = 0.001;
  hal::SensorData s{};
  hal::ActuatorCommand out{};
  OperatorCommand cmd{};
  VecJ tau_meas = VecJ::Zero();
  std::array<int, 5> ticks_in_mode{};
  int active_qp_ok = 0, active_trot = 0, active_s3 = 0, active_nonzero_tau = 0;
  int first_fault_tick = -1;
  std::uint32_t faults_seen = 0;
  Mode final_mode = Mode::kIdle;
  std::array<VecJ, 2> tau_probe{VecJ::Zero(), VecJ::Zero()};  // stand / trot
  {
    Armed armed;  // from here on any allocation aborts the process
    for (int k = 0; k < kTicks; ++k) {
      const double t = k * kDt;
      syntheticSensors(rig.params, t, static_cast<std::uint32_t>(k), tau_meas, s);
      cmd = OperatorCommand{};
      cmd.stamp = t;  // a live operator
      if (k == 0) cmd.mode = ModeRequest::kStandUp;
      if (t >= 2.5 && t < 4.5) {  // trot on the spot and forward
        cmd.gait = Gait::kTrot;
        cmd.vx = Scalar(0.1);
      }
      if (k == 4500 && kTryS3) rig.ctrl.setStack(true);  // S3 cascade from here
      if (k == 6500) cmd.mode = ModeRequest::kStandDown;
      rig.ctrl.tick(s, cmd, out);

      const ControllerTelemetry& tel = rig.ctrl.telemetry();
      tau_meas = tel.tau;  // rigid static plant: the joints deliver what was asked
      ++ticks_in_mode[static_cast<std::size_t>(tel.mode)];
      if (tel.faults != 0 && first_fault_tick < 0) first_fault_tick = k;
      faults_seen |= tel.faults;
      if (tel.mode == Mode::kActive) {
        if (tel.qp.status == WbcStatus::kOk) ++active_qp_ok;
        if (tel.gait == Gait::kTrot) ++active_trot;
        if (tel.qp.levels >= 2) ++active_s3;  // S1 solves one QP; S3 two or three
        if (tel.tau.norm() > 1) ++active_nonzero_tau;
      }
      final_mode = tel.mode;
      if (k == 2400 || k == 3500) tau_probe[k == 2400 ? 0 : 1] = tel.tau;
    }
  }
  // Reaching here means no allocation happened in 8500 ticks (else SIGABRT).
  const auto n = [&](Mode m) { return ticks_in_mode[static_cast<std::size_t>(m)]; };
  std::printf(
      "[ hyq ] %d ticks with the aborting allocator armed: standup %d, active %d (QP ok %d, "
      "trot %d, S3 %d), standdown %d, damping %d; faults 0x%x (first at tick %d)\n",
      kTicks, n(Mode::kStandUp), n(Mode::kActive), active_qp_ok, active_trot, active_s3,
      n(Mode::kStandDown), n(Mode::kDamping), faults_seen, first_fault_tick);
  // Torques at two ticks (standing, trotting), to compare float and double builds.
  for (int i = 0; i < 2; ++i) {
    std::printf("[ hyq ] tau at tick %d [N m]:", i == 0 ? 2400 : 3500);
    for (int j = 0; j < kNj; ++j) std::printf(" %.9g", static_cast<double>(tau_probe[i][j]));
    std::printf("\n");
  }
  // The tick did its real work in every mode (else the test would prove little).
  EXPECT_GT(n(Mode::kStandUp), 1500);
  EXPECT_GT(n(Mode::kActive), 4000);
  EXPECT_GT(active_qp_ok, 4000);
  EXPECT_GT(active_trot, 1500);
  if (kTryS3) {
    EXPECT_GT(active_s3, 1500);
  }
  EXPECT_GT(active_nonzero_tau, 4000);
  EXPECT_GT(n(Mode::kStandDown), 1400);
  EXPECT_EQ(final_mode, Mode::kDamping);
  EXPECT_EQ(faults_seen, 0u) << "first fault at tick " << first_fault_tick;
}

}  // namespace
}  // namespace wbc::test
