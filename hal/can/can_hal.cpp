// hal/can — the CAN Hal (see can_hal.hpp).
#include "hal/can/can_hal.hpp"

#include <linux/can/error.h>
#include <time.h>

#include <cmath>

#include "hal/can/can_hal_imu.hpp"

namespace wbc::hal::can {

namespace {

double monotonicNow() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void sleepSeconds(double s) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(s);
  ts.tv_nsec = static_cast<long>((s - static_cast<double>(ts.tv_sec)) * 1e9);
  nanosleep(&ts, nullptr);
}

std::size_t u(int i) { return static_cast<std::size_t>(i); }

}  // namespace

CanHal::CanHal(const CanHalConfig& cfg, CanIface* const* buses, int n_buses, ClockFn clock)
    : cfg_(cfg), clock_(clock != nullptr ? clock : &monotonicNow) {
  n_bus_ptrs_ = n_buses < 0 ? 0 : (n_buses > kMaxBuses ? kMaxBuses : n_buses);
  for (int b = 0; b < n_bus_ptrs_; ++b) bus_[u(b)] = buses[b];
}

double CanHal::now() const { return clock_(); }

void CanHal::resetState() {
  q_.fill(0);
  qd_.fill(0);
  tau_.fill(0);
  stamp_.fill(0);
  fresh_.fill(false);
  outstanding_.fill(0);
  out_of_range_.fill(false);
  ever_.fill(false);
  bus_off_.fill(false);
  error_seen_.fill(false);
  imu_q_ = {1, 0, 0, 0};
  imu_w_ = {0, 0, 0};
  imu_a_ = {0, 0, 0};
  imu_stamp_ = 0;
  imu_fresh_ = imu_have_q_ = false;
  enabled_ = false;
  startup_joint_ = -1;
}

HalResult CanHal::onConfigure() {
  check_ = checkConfig(cfg_);
  if (!check_.ok) return HalResult::kConfigError;
  if (n_bus_ptrs_ != cfg_.n_buses) return HalResult::kConfigError;
  for (int b = 0; b < cfg_.n_buses; ++b)
    if (bus_[u(b)] == nullptr) return HalResult::kConfigError;
  for (int j = 0; j < kNj; ++j) {
    const JointMapEntry& m = cfg_.joints[u(j)];
    codec_[u(j)] = MitCodec(m.ranges, cfg_.buses[u(m.bus)].reply_id);
  }
  stats_ = CanHalStats{};
  resetState();
  return HalResult::kOk;
}

void CanHal::markBusOff(int bus) {
  if (!bus_off_[u(bus)]) {
    bus_off_[u(bus)] = true;
    ++stats_.bus_off_events;
  }
}

bool CanHal::sendTo(int joint, const CanFrame& f) {
  const int b = cfg_.joints[u(joint)].bus;
  if (bus_off_[u(b)] && !deactivating_) return false;  // deactivate(): best effort on every bus
  const CanResult r = bus_[u(b)]->send(f);
  if (r == CanResult::kOk) {
    ++outstanding_[u(joint)];  // every frame to an MIT driver is answered once
    return true;
  }
  ++stats_.tx_failures;
  if (r == CanResult::kBusOff) markBusOff(b);
  return false;
}

void CanHal::sendMotor(int joint, const MotorCommand& c) {
  CanFrame f;
  (void)codec_[u(joint)].encodeCommand(cfg_.joints[u(joint)].motor_id, c, f);
  (void)sendTo(joint, f);
}

void CanHal::sendControl(int joint, ControlFrame c) {
  const MitCodec& codec = codec_[u(joint)];
  for (int k = 0; k < codec.controlFrameCount(c); ++k) {
    CanFrame f;
    if (codec.encodeControl(c, k, cfg_.joints[u(joint)].motor_id, f)) (void)sendTo(joint, f);
  }
}

void CanHal::handleImu(const CanFrame& f, double now) {
  const std::uint32_t k = f.id - cfg_.imu.base_id;
  if (k == 0) {
    for (int i = 0; i < 4; ++i) imu_q_[u(i)] = imu::get16(f, 2 * i) / imu::kQuatScale;
    imu_have_q_ = true;
  } else if (k == 1) {
    for (int i = 0; i < 3; ++i) imu_w_[u(i)] = imu::get16(f, 2 * i) / imu::kGyroScale;
    if (imu_have_q_) {
      imu_fresh_ = true;
      imu_stamp_ = now;
      ++stats_.imu_samples;
    }
  } else {
    for (int i = 0; i < 3; ++i) imu_a_[u(i)] = imu::get16(f, 2 * i) / imu::kAccScale;
  }
}

void CanHal::handleFrame(int bus, const CanFrame& f, double now) {
  if (f.error) {
    ++stats_.error_frames;
    error_seen_[u(bus)] = true;
    if ((f.id & CAN_ERR_BUSOFF) != 0) markBusOff(bus);
    return;
  }
  // Receive time: the frame's stamp when it is on our clock (the transport's monotonic
  // clock: 0 < t <= now), else now (none, or a kernel timestamp on CLOCK_REALTIME, which is
  // decades ahead). An old stamp is kept however old: the joint's age is what the
  // controller's sensor_timeout judges (it once became `now` past 1 s, so a frame held
  // through a long stall passed as fresh).
  double t = f.stamp;
  if (!(t > 0 && t <= now)) t = now;
  if (cfg_.imu.enabled && bus == cfg_.imu.bus && !f.extended && !f.rtr && !f.fd &&
      f.id >= cfg_.imu.base_id && f.id <= cfg_.imu.base_id + 2) {
    if (f.len != 8) {
      ++stats_.wrong_length;
      return;
    }
    handleImu(f, t);
    return;
  }
  if (f.id != cfg_.buses[u(bus)].reply_id || f.extended) {
    ++stats_.unexpected_frames;
    return;
  }
  // Which joint: the driver id in byte 0 among the drivers of this bus.
  int joint = -1;
  if (f.len >= 1) {
    for (int j = 0; j < kNj; ++j) {
      if (cfg_.joints[u(j)].bus == bus && cfg_.joints[u(j)].motor_id == f.data[0]) joint = j;
    }
  }
  const MitCodec& codec = joint >= 0 ? codec_[u(joint)] : codec_[0];
  MotorReply rep;
  const DecodeResult d = codec.decodeReply(f, rep);
  switch (d) {
    case DecodeResult::kBadFlags:
      ++stats_.bad_flags;
      return;
    case DecodeResult::kNotForUs:
      ++stats_.unexpected_frames;
      return;
    case DecodeResult::kWrongLength:
      ++stats_.wrong_length;
      return;
    case DecodeResult::kOk:
    case DecodeResult::kOutOfRange:
      break;
  }
  if (joint < 0) {
    ++stats_.wrong_id;
    return;
  }
  // None outstanding: an MIT driver answers each frame once, so this belongs to an earlier
  // tick and may be older than the data in hand (the tick's answer came first in this read).
  if (outstanding_[u(joint)] <= 0) {
    ++stats_.stale_replies;
    return;
  }
  --outstanding_[u(joint)];
  // The first reply since the last command is its answer however late it is read (the loop
  // woke late, or the transport held the frame): a driver's replies keep their order on one
  // bus, so it is the newest data there is, and its receive stamp says how old; the
  // controller's sensor_timeout judges that. Dropping it, as this Hal once did past
  // max_reply_age, threw away every answer after a late wake-up, so two in a row (CI,
  // session 6: 18 ms then 4 ms) aged the joints to 27 ms, past the 25 ms timeout, and
  // tripped damping while the IMU, read the same way, was fresh. (A frame that an emulator
  // delays past a newer one and that arrives first in a read is not told apart: not a CAN
  // bus's behaviour; tests/can_e2e's delay fault.)
  const bool read_late = now - t > cfg_.max_reply_age;
  const JointMapEntry& m = cfg_.joints[u(joint)];
  const double q = jointFromMotorPos(m, rep.p);
  if (d == DecodeResult::kOutOfRange || !(q >= m.q_min && q <= m.q_max)) {
    out_of_range_[u(joint)] = true;
    ++stats_.out_of_range;
    ++stats_.joint_out_of_range[u(joint)];
    return;
  }
  out_of_range_[u(joint)] = false;
  if (read_late) ++stats_.late_reads;
  q_[u(joint)] = q;
  qd_[u(joint)] = jointFromMotorVel(m, rep.v);
  tau_[u(joint)] = jointFromMotorTorque(m, rep.t);
  stamp_[u(joint)] = t;
  fresh_[u(joint)] = true;
  ever_[u(joint)] = true;
  ++stats_.replies;
}

void CanHal::drain(double now) {
  for (int b = 0; b < cfg_.n_buses; ++b) {
    CanIface* bus = bus_[u(b)];
    error_seen_[u(b)] = false;
    for (int k = 0; k < kMaxFramesPerRead; ++k) {
      CanFrame f;
      const CanResult r = bus->receive(f);
      if (r == CanResult::kOk) {
        handleFrame(b, f, now);
        continue;
      }
      if (r == CanResult::kInvalidFrame) {  // consumed and counted by the transport
        ++stats_.bad_flags;
        continue;
      }
      if (r == CanResult::kBusOff) markBusOff(b);
      break;
    }
    if (bus->stats().bus_off) markBusOff(b);
  }
}

void CanHal::discardQueued() {
  for (int b = 0; b < cfg_.n_buses; ++b) {
    for (int k = 0; k < kMaxDiscard; ++k) {
      CanFrame f;
      const CanResult r = bus_[u(b)]->receive(f);
      if (r != CanResult::kOk && r != CanResult::kInvalidFrame) break;
    }
  }
}

HalResult CanHal::onActivate() {
  resetState();
  // The explicit recovery path (deactivate, configure, activate) also clears a transport's
  // latched bus-off; a bus still bus-off after that fails the start-up below.
  for (int b = 0; b < cfg_.n_buses; ++b)
    if (bus_[u(b)]->stats().bus_off) (void)bus_[u(b)]->recover();
  // Whatever is queued predates this start-up (answers to deactivate()'s frames, a driver's
  // own frames): the first of them would pass as the answer to the start-up's first command
  // and its position would be checked instead of the driver's current one.
  discardQueued();
  const double t0 = clock_();
  MotorCommand zero;  // kp = kd = t_ff = 0: no torque, whatever mode the driver is in
  // Start-up step 1: read every position with the drivers in their rest mode.
  double last_send = -1;
  bool all = false;
  while (!all) {
    const double t = clock_();
    if (t - t0 > cfg_.startup_timeout) break;
    if (last_send < 0 || t - last_send > 0.01) {
      for (int j = 0; j < kNj; ++j)
        if (!ever_[u(j)]) sendMotor(j, zero);
      last_send = t;
    }
    sleepSeconds(2e-4);
    drain(clock_());
    all = true;
    for (int j = 0; j < kNj; ++j) all = all && ever_[u(j)] && !out_of_range_[u(j)];
  }
  for (int b = 0; b < cfg_.n_buses; ++b)
    if (bus_off_[u(b)]) {
      for (int j = 0; j < kNj; ++j)
        if (cfg_.joints[u(j)].bus == b) startup_joint_ = j;
      return HalResult::kHardwareFault;
    }
  for (int j = 0; j < kNj; ++j) {
    if (!ever_[u(j)] || out_of_range_[u(j)]) {
      startup_joint_ = j;
      return out_of_range_[u(j)] ? HalResult::kHardwareFault : HalResult::kTimeout;
    }
  }
  // Step 2: motor mode, in damping (hal.hpp: joints start in kDamping).
  for (int j = 0; j < kNj; ++j) sendControl(j, ControlFrame::kEnable);
  ActuatorCommand damp;
  damp.setAll(JointMode::kDamping);
  enabled_ = true;
  (void)onWrite(damp);
  return HalResult::kOk;
}

HalResult CanHal::onRead(SensorData& out) {
  const double now = clock_();
  ++stats_.reads;
  drain(now);
  bool missing = false;
  out.stamp = now;
  for (int j = 0; j < kNj; ++j) {
    std::uint16_t st = status::kOk;
    if (!fresh_[u(j)]) {
      st |= status::kStale;
      if (outstanding_[u(j)] > 0) {
        ++stats_.missing_replies;
        ++stats_.joint_missing[u(j)];
        bus_[u(cfg_.joints[u(j)].bus)]->countTimeout();
        missing = true;
      }
    }
    outstanding_[u(j)] = 0;  // this read closes the tick: later replies are late
    if (now - stamp_[u(j)] > cfg_.reply_deadline) {
      st |= status::kCommError;
      ++stats_.stale_flags;
    }
    if (out_of_range_[u(j)]) st |= status::kOutOfRange;
    const int b = cfg_.joints[u(j)].bus;
    if (bus_off_[u(b)]) st |= status::kDriverFault | status::kCommError;
    if (error_seen_[u(b)]) st |= status::kCommError;
    if (!enabled_) st |= status::kNotEnabled;
    out.q[j] = static_cast<Scalar>(q_[u(j)]);
    out.qd[j] = static_cast<Scalar>(qd_[u(j)]);
    out.tau[j] = static_cast<Scalar>(tau_[u(j)]);
    out.joint_status[u(j)] = st;
    out.joint_stamp[u(j)] = stamp_[u(j)];
    fresh_[u(j)] = false;
  }
  if (cfg_.imu.enabled) {
    std::uint16_t st = status::kOk;
    if (!imu_fresh_) {
      st |= status::kStale;
      ++stats_.imu_missing;
    }
    if (now - imu_stamp_ > cfg_.reply_deadline) st |= status::kCommError;
    if (bus_off_[u(cfg_.imu.bus)]) st |= status::kDriverFault | status::kCommError;
    out.imu.W_q_B = Quat(static_cast<Scalar>(imu_q_[0]), static_cast<Scalar>(imu_q_[1]),
                         static_cast<Scalar>(imu_q_[2]), static_cast<Scalar>(imu_q_[3]));
    out.imu.B_omega = Vec3(static_cast<Scalar>(imu_w_[0]), static_cast<Scalar>(imu_w_[1]),
                           static_cast<Scalar>(imu_w_[2]));
    out.imu.B_acc = Vec3(static_cast<Scalar>(imu_a_[0]), static_cast<Scalar>(imu_a_[1]),
                         static_cast<Scalar>(imu_a_[2]));
    out.imu.stamp = imu_stamp_;
    out.imu.status = st;
    imu_fresh_ = false;
  } else {
    // No IMU on CAN: the Hal cannot measure orientation; say so (the controller trips).
    out.imu.status = status::kStale | status::kCommError;
  }
  return missing ? HalResult::kTimeout : HalResult::kOk;
}

HalResult CanHal::onWrite(const ActuatorCommand& cmd) {
  for (int j = 0; j < kNj; ++j) {
    const JointMapEntry& m = cfg_.joints[u(j)];
    MotorCommand c;
    switch (cmd.mode[u(j)]) {
      case JointMode::kTorque: {
        double tau = cmd.tau_ff[j];
        if (tau > m.tau_max) tau = m.tau_max;
        if (tau < -m.tau_max) tau = -m.tau_max;
        c.p_des = motorFromJointPos(m, cmd.q_ref[j]);
        c.v_des = motorFromJointVel(m, cmd.qd_ref[j]);
        c.kp = motorFromJointGain(m, cmd.kp[j]);
        c.kd = motorFromJointGain(m, cmd.kd[j]);
        c.t_ff = motorFromJointTorque(m, tau);
        break;
      }
      case JointMode::kDamping:
        c.kd = motorFromJointGain(m, cfg_.kd_damp);
        break;
      case JointMode::kDisabled:
        break;
    }
    sendMotor(j, c);
  }
  return HalResult::kOk;
}

HalResult CanHal::onDeactivate() {
  deactivating_ = true;
  ActuatorCommand damp;
  damp.setAll(JointMode::kDamping);
  (void)onWrite(damp);
  for (int j = 0; j < kNj; ++j) sendControl(j, ControlFrame::kDisable);
  enabled_ = false;
  deactivating_ = false;
  return HalResult::kOk;
}

}  // namespace wbc::hal::can
