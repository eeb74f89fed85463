// hal/can — the CAN Hal: the controller's wbc::hal::Hal over MIT-mode joint drivers.
//
// Room: hal (reached by the tick). std + Linux headers only: no heap, no exceptions, no
// RTTI, fixed-size state. The buses (CanIface, hal/can/can_iface.hpp) are owned by the
// caller (SocketCAN on the robot, the userspace transport in host tests); the codec is the
// MIT one (hal/can/mit_codec.hpp) behind the JointCodec interface.
//
// One tick:
//   read():  drains every bus (at most kMaxFramesPerRead frames each), decodes replies and
//            IMU frames, then fills SensorData. Per joint:
//              - a fresh reply since the last read(): q, qd, tau, joint_stamp updated;
//              - no reply to the last command: counted (missing reply, CanIface::
//                countTimeout), kStale; older than reply_deadline also kCommError;
//              - a reply when none is outstanding (an MIT driver answers every frame
//                exactly once, so it belongs to an earlier tick): stale, counted, not used;
//              - an answer that sat in the queue longer than max_reply_age (the loop woke
//                late): counted as a late read, used with its receive stamp (joint_stamp
//                carries its age to the controller's sensor_timeout; past reply_deadline
//                it is also kCommError, not kStale);
//              - a position/velocity code at the end of its range, or a position outside
//                the joint's plausible range: kOutOfRange (value not used);
//              - its bus bus-off: kDriverFault | kCommError (latched until deactivate(),
//                configure(), activate(): recovery is explicit);
//              - an error frame on its bus this tick: kCommError.
//            The controller's rule (firmware/controller checkSensors) then trips damping:
//            at once on kDriverFault / kOutOfRange, and when a joint's data is older than
//            its sensor_timeout.
//   write(): one MIT command per driver: kTorque -> (q_ref, qd_ref, kp, kd, tau_ff) mapped
//            to the motor side (tau_ff clamped to the joint effort limit); kDamping -> kp 0,
//            kd = kd_damp from THIS config (never from the command), refs 0; kDisabled ->
//            all zero (no torque).
// Start-up (activate()): frames queued before it are dropped; every driver gets a zero command (kp
// = kd = t_ff = 0) while it is still in its rest mode and must answer with a plausible position
// within startup_timeout; only then are the drivers put in motor mode (FF..FC), in damping.
// deactivate(): damping, then exit motor mode (FF..FD).
//
// Faults are counted in CanHalStats (monotonic; reset only by configure()).
#pragma once

#include <array>
#include <cstdint>

#include "hal/can/can_iface.hpp"
#include "hal/can/joint_map.hpp"
#include "hal/can/mit_codec.hpp"
#include "hal/hal.hpp"

namespace wbc::hal::can {

/// Counters of everything that went wrong (and right). Monotonic since configure().
struct CanHalStats {
  std::uint64_t reads = 0;              ///< read() calls
  std::uint64_t replies = 0;            ///< replies decoded and used
  std::uint64_t missing_replies = 0;    ///< commands without a reply by the next read()
  std::uint64_t stale_flags = 0;        ///< joint-ticks flagged kCommError (older than deadline)
  std::uint64_t stale_replies = 0;      ///< replies when none was outstanding: dropped
  std::uint64_t late_reads = 0;         ///< answers older than max_reply_age when read():
                                        ///< used, with their receive stamp
  std::uint64_t out_of_range = 0;       ///< replies with a value out of range
  std::uint64_t wrong_id = 0;           ///< replies from a driver id not configured on the bus
  std::uint64_t wrong_length = 0;       ///< reply-id frames with the wrong length
  std::uint64_t bad_flags = 0;          ///< extended/RTR/FD frames on a bus of classic drivers
  std::uint64_t unexpected_frames = 0;  ///< frames with an id neither reply nor IMU
  std::uint64_t error_frames = 0;       ///< error frames received
  std::uint64_t bus_off_events = 0;     ///< buses that went bus-off
  std::uint64_t tx_failures = 0;        ///< send() calls that did not return kOk
  std::uint64_t imu_samples = 0;        ///< complete IMU samples
  std::uint64_t imu_missing = 0;        ///< read() calls without a new IMU sample
  std::array<std::uint32_t, kNj> joint_missing{};       ///< missing replies per joint
  std::array<std::uint32_t, kNj> joint_out_of_range{};  ///< out-of-range replies per joint
};

class CanHal final : public Hal {
 public:
  static constexpr int kMaxFramesPerRead = 64;  ///< per bus per read() (bounded work)
  static constexpr int kMaxDiscard = 4096;      ///< per bus, frames dropped by activate()
  /// Monotonic clock [s]; nullptr = CLOCK_MONOTONIC.
  using ClockFn = double (*)();

  /// `buses[b]` serves CanHalConfig::buses[b]; every pointer must outlive the Hal.
  CanHal(const CanHalConfig& cfg, CanIface* const* buses, int n_buses, ClockFn clock = nullptr);

  const CanHalConfig& config() const { return cfg_; }
  const CanHalStats& stats() const { return stats_; }
  /// Result of the config check of the last configure() (loads per bus, first problem).
  const ConfigCheck& configCheck() const { return check_; }
  /// Joint that made activate() fail (no answer / implausible position), or -1.
  int startupFaultJoint() const { return startup_joint_; }
  bool busOff(int bus) const { return bus_off_[static_cast<std::size_t>(bus)]; }
  /// Time on the Hal clock [s].
  double now() const;

 protected:
  HalResult onConfigure() override;
  HalResult onActivate() override;
  HalResult onRead(SensorData& out) override;
  HalResult onWrite(const ActuatorCommand& cmd) override;
  HalResult onDeactivate() override;

 private:
  void resetState();
  void drain(double now);
  void discardQueued();  ///< activate(): drops every frame queued before the start-up
  void handleFrame(int bus, const CanFrame& f, double now);
  void handleImu(const CanFrame& f, double now);
  bool sendTo(int joint, const CanFrame& f);
  void sendMotor(int joint, const MotorCommand& c);
  void sendControl(int joint, ControlFrame c);
  void markBusOff(int bus);

  CanHalConfig cfg_{};
  std::array<CanIface*, kMaxBuses> bus_{};
  int n_bus_ptrs_ = 0;
  ClockFn clock_ = nullptr;
  std::array<MitCodec, kNj> codec_{};
  ConfigCheck check_{};
  CanHalStats stats_{};

  // per joint
  std::array<double, kNj> q_{}, qd_{}, tau_{}, stamp_{};
  std::array<bool, kNj> fresh_{};         ///< reply since the last read()
  std::array<int, kNj> outstanding_{};    ///< frames sent since the last read() without a reply
  std::array<bool, kNj> out_of_range_{};  ///< last reply out of range
  std::array<bool, kNj> ever_{};          ///< any reply since activate()
  bool enabled_ = false;                  ///< drivers in motor mode
  bool deactivating_ = false;             ///< in onDeactivate(): send even on latched buses
  // per bus
  std::array<bool, kMaxBuses> bus_off_{};
  std::array<bool, kMaxBuses> error_seen_{};
  // IMU
  std::array<double, 4> imu_q_{1, 0, 0, 0};
  std::array<double, 3> imu_w_{}, imu_a_{};
  double imu_stamp_ = 0;
  bool imu_fresh_ = false, imu_have_q_ = false;
  int startup_joint_ = -1;
};

}  // namespace wbc::hal::can
