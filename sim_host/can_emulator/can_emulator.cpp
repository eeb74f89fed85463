// sim_host/can_emulator — the joint-driver emulator (see can_emulator.hpp).
#include "can_emulator.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/params_yaml.hpp"
#include "hal/can/can_hal_imu.hpp"
#include "registry.hpp"

namespace wbc::sim::can_emu {

namespace {

using hal::can::CanFrame;
using hal::can::CanResult;
using hal::can::MitCodec;
using hal::can::MotorCommand;
using Clock = std::chrono::steady_clock;

std::size_t u(int i) { return static_cast<std::size_t>(i); }

struct Driver {
  int joint = -1;
  MitCodec codec;
  bool motor_mode = false;
  MotorCommand cmd{};      ///< last command (applied in motor mode)
  double zero = 0;         ///< set-zero offset of the motor encoder [rad]
  bool addressed = false;  ///< got a frame since the last step
  double t_applied = 0;    ///< motor torque applied in the last step [N m]
};

struct Pending {
  long release_tick;
  int bus;
  CanFrame frame;
};

/// Error frames are made by a CAN controller, never sent by a node (the transport's send()
/// refuses them), so the emulator, standing in for the firmware's controller, writes the
/// kernel's struct can_frame bytes of one (CAN_ERR_FLAG | class bits) straight to the
/// userspace socket, as a SocketCAN controller would deliver it.
bool sendErrorFrame(hal::can::UserspaceCan& bus, std::uint32_t err_class, int data3) {
  can_frame cf{};
  cf.can_id = CAN_ERR_FLAG | (err_class & CAN_ERR_MASK);
  cf.len = CAN_ERR_DLC;
  cf.data[3] = static_cast<std::uint8_t>(data3);
  return ::send(bus.pollFd(), &cf, sizeof cf, MSG_DONTWAIT | MSG_NOSIGNAL) ==
         static_cast<ssize_t>(sizeof cf);
}

double wallSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int runEmulator(const EmulatorConfig& cfg, EmulatorSummary& sum) {
  const auto wall0 = Clock::now();
  const hal::can::CanHalConfig& hc = cfg.hw.hal;
  // ---- the world, spawned in the nominal posture (as wbc-sim's spawn_nominal) ----
  const RobotModel* model = findRobotModel(cfg.robot.c_str());
  if (model == nullptr) {
    std::cerr << "wbc-can-emulator: unknown robot '" << cfg.robot << "'\n";
    return 2;
  }
  WorldConfig wc;
  wc.robot = cfg.robot;
  // The nominal posture of the robot's parameter file (the q_nominal the firmware stands
  // up to), as wbc-sim's spawn_nominal.
  ControllerParams params;
  const app::ParamsLoadResult pr = app::loadParams(cfg.params_path, params);
  if (!pr.ok) {
    std::cerr << "wbc-can-emulator: spawn posture: " << pr.error << "\n";
    return 2;
  }
  // Spawn in the nominal posture, or crouched (HFE, KFE 1.5x nominal, inside the limits;
  // wbc-sim's spawn_crouch). The World has no joint stops, so a robot left in damping
  // folds past its limits within ~0.3 s: the operator must ask for StandUp soon.
  for (int i = 0; i < kSimJoints; ++i) {
    double q = params.q_nominal[i];
    if (cfg.spawn_crouch && i % 3 != 0)
      q = std::clamp(1.5 * q, static_cast<double>(model->constants->q_min[u(i)]) + 0.05,
                     static_cast<double>(model->constants->q_max[u(i)]) - 0.05);
    wc.q_init[u(i)] = q;
  }
  wc.has_q_init = true;
  std::string err;
  std::unique_ptr<World> world = World::create(wc, err);
  if (!world) {
    std::cerr << "wbc-can-emulator: " << err << "\n";
    return 3;
  }
  const double dt = 1.0 / hc.loop_rate;
  const int substeps = static_cast<int>(std::lround(dt / world->timestep()));
  if (substeps < 1 || std::abs(substeps * world->timestep() - dt) > 1e-9) {
    std::cerr << "wbc-can-emulator: loop period " << dt
              << " s is not a multiple of the physics step\n";
    return 2;
  }

  // ---- buses: one listening unix socket per bus ----
  std::error_code ec;
  std::filesystem::create_directories(cfg.socket_dir, ec);
  std::vector<std::unique_ptr<hal::can::UserspaceCan>> bus;
  std::vector<std::string> paths;
  hal::can::BusPoller<hal::can::kMaxBuses> poller;
  for (int b = 0; b < hc.n_buses; ++b) {
    paths.push_back(cfg.socket_dir + "/" + cfg.hw.bus_name[u(b)] + ".sock");
    std::filesystem::remove(paths.back(), ec);
  }
  for (int b = 0; b < hc.n_buses; ++b) {
    bus.push_back(std::make_unique<hal::can::UserspaceCan>());
    hal::can::UserspaceCanConfig uc;
    uc.kind = hal::can::UserspaceCanConfig::Kind::kUnixListen;
    uc.path = paths[u(b)].c_str();
    uc.fd_frames = false;
    uc.name = cfg.hw.bus_name[u(b)].c_str();
    const hal::can::OpenResult r = bus.back()->open(uc);
    if (!r.ok()) {
      std::cerr << "wbc-can-emulator: cannot listen on " << paths[u(b)] << ": " << r.reason
                << " (errno " << r.err << ")\n";
      return 3;
    }
    poller.add(*bus.back());
  }
  std::cerr << "wbc-can-emulator: " << cfg.robot << ", " << hc.n_buses << " buses listening in "
            << cfg.socket_dir << "\n";

  // ---- drivers ----
  std::vector<Driver> drv(kNj);
  for (int j = 0; j < kNj; ++j) {
    const auto& m = hc.joints[u(j)];
    drv[u(j)].joint = j;
    drv[u(j)].codec = MitCodec(m.ranges, hc.buses[u(m.bus)].reply_id);
  }
  auto findDriver = [&](int b, std::uint32_t id) -> Driver* {
    for (int j = 0; j < kNj; ++j)
      if (hc.joints[u(j)].bus == b && hc.joints[u(j)].motor_id == id) return &drv[u(j)];
    return nullptr;
  };

  std::mt19937_64 rng(cfg.faults.seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::deque<Pending> pending;
  std::vector<bool> bus_dead(u(hc.n_buses), false);
  long tick = 0;
  int corrupt_kind = 0;
  std::uint16_t imu_seq = 0;
  bool seen_any = false, first_in_tick = false;
  Clock::time_point tick_first{}, last_frame = Clock::now(), last_tick_end{};
  std::ofstream log;
  if (!cfg.log_path.empty()) {
    log.open(cfg.log_path);
    log << "t,x,y,z,roll,pitch,yaw,vx_H,vy_H,wz,height,tilt\n";
  }
  GroundTruth gt = world->groundTruth();
  const double fall_height = 0.5 * gt.height;
  double svx = 0, svy = 0, swz = 0;

  auto sendTo = [&](int b, const CanFrame& f) {
    if (bus_dead[u(b)]) return;
    (void)bus[u(b)]->send(f);
  };

  // Worst wall-clock gap between two ticks' replies (the test harness's stall figure).
  auto noteTickGap = [&] {
    if (tick <= 1) return;
    if (const double gap = wallSince(last_tick_end); gap > sum.max_tick_gap) {
      sum.max_tick_gap = gap;
      sum.max_tick_gap_sim_time = world->time();
    }
  };

  for (;;) {
    if (world->time() >= cfg.duration - 1e-9) {
      sum.end_reason = "duration";
      break;
    }
    const long mask = poller.wait(0.0005);
    if (mask < 0) {
      std::cerr << "wbc-can-emulator: poll failed\n";
      return 3;
    }
    // ---- receive ----
    for (int b = 0; b < hc.n_buses; ++b) {
      for (int k = 0; k < 256; ++k) {
        CanFrame f;
        const CanResult r = bus[u(b)]->receive(f);
        if (r == CanResult::kInvalidFrame) {
          ++sum.invalid_in;
          continue;
        }
        if (r != CanResult::kOk) break;
        ++sum.frames_in;
        seen_any = true;
        last_frame = Clock::now();
        if (bus_dead[u(b)]) continue;  // a bus-off controller hears nothing
        Driver* d = f.error ? nullptr : findDriver(b, f.id);
        if (d == nullptr) continue;
        MotorCommand c;
        switch (d->codec.decodeCommandDriver(f, c)) {
          case MitCodec::DriverFrame::kCommand:
            d->cmd = c;
            ++sum.commands;
            break;
          case MitCodec::DriverFrame::kEnter:
            d->motor_mode = true;
            ++sum.specials;
            break;
          case MitCodec::DriverFrame::kExit:
            d->motor_mode = false;
            ++sum.specials;
            break;
          case MitCodec::DriverFrame::kZero: {
            const auto& m = hc.joints[u(d->joint)];
            d->zero = hal::can::motorFromJointPos(m, world->jointPos(d->joint));
            ++sum.specials;
            break;
          }
          case MitCodec::DriverFrame::kInvalid:
            ++sum.invalid_in;
            continue;
        }
        if (!d->addressed && !first_in_tick) {
          first_in_tick = true;
          tick_first = Clock::now();
        }
        d->addressed = true;
      }
    }
    for (int b = 0; b < hc.n_buses; ++b) {
      if (bus[u(b)]->peerDisconnects() > 0) {
        sum.end_reason = "firmware disconnected";
        // The time since the last tick counts as a gap too: a firmware that leaves normally
        // sent its last commands a tick ago, while an emulator that stopped serving ticks
        // until the firmware left (session 8's CI: ~124 ms, every reply missing for the
        // firmware's last 0.12 s) has no later tick whose gap would show it.
        noteTickGap();
        goto done;
      }
    }
    if (seen_any && wallSince(last_frame) > cfg.idle_exit) {
      sum.end_reason = "firmware idle";
      break;
    }
    // ---- tick complete? ----
    {
      bool complete = first_in_tick;
      for (int j = 0; j < kNj && complete; ++j)
        if (!bus_dead[u(hc.joints[u(j)].bus)] && !drv[u(j)].addressed) complete = false;
      const bool partial =
          first_in_tick && !complete && wallSince(tick_first) > cfg.partial_timeout;
      if (!complete && !partial) continue;
      if (partial) ++sum.partial_ticks;
    }
    // ---- the drivers' loop + physics for one control period ----
    {
      std::array<double, kSimJoints> tau{};
      for (int s = 0; s < substeps; ++s) {
        for (int j = 0; j < kNj; ++j) {
          Driver& d = drv[u(j)];
          const auto& m = hc.joints[u(j)];
          double tm = 0;
          if (d.motor_mode) {
            const double p = hal::can::motorFromJointPos(m, world->jointPos(j)) - d.zero;
            const double v = hal::can::motorFromJointVel(m, world->jointVel(j));
            tm = d.cmd.kp * (d.cmd.p_des - p) + d.cmd.kd * (d.cmd.v_des - v) + d.cmd.t_ff;
            if (!std::isfinite(tm)) tm = 0;
            tm = std::fmax(-m.ranges.t_max, std::fmin(m.ranges.t_max, tm));
          }
          double tj = hal::can::jointFromMotorTorque(m, tm);
          const double lim = world->effortLimit(j);
          tj = std::fmax(-lim, std::fmin(lim, tj));
          d.t_applied = hal::can::motorFromJointTorque(m, tj);
          tau[u(j)] = tj;
        }
        world->setJointTorques(tau);
        world->step();
      }
    }
    ++tick;
    ++sum.ticks;
    first_in_tick = false;
    const bool faults_on = world->time() >= cfg.faults.start;
    if (faults_on && cfg.faults.bus_off >= 0 && cfg.faults.bus_off < hc.n_buses &&
        !bus_dead[u(cfg.faults.bus_off)]) {
      if (!sendErrorFrame(*bus[u(cfg.faults.bus_off)], CAN_ERR_BUSOFF, 0))
        std::cerr << "wbc-can-emulator: could not deliver the bus-off error frame\n";
      bus_dead[u(cfg.faults.bus_off)] = true;
      ++sum.bus_off_injected;
    }
    // ---- replies ----
    for (int j = 0; j < kNj; ++j) {
      Driver& d = drv[u(j)];
      if (!d.addressed) continue;
      d.addressed = false;
      const auto& m = hc.joints[u(j)];
      const int b = m.bus;
      if (bus_dead[u(b)]) continue;
      if (faults_on && j == cfg.faults.silent_joint) {
        ++sum.silent_skipped;
        continue;
      }
      CanFrame f;
      const double p = hal::can::motorFromJointPos(m, world->jointPos(j)) - d.zero;
      const double v = hal::can::motorFromJointVel(m, world->jointVel(j));
      d.codec.encodeReplyDriver(m.motor_id, p, v, d.t_applied, f);
      if (faults_on && cfg.faults.drop > 0 && uni(rng) < cfg.faults.drop) {
        ++sum.dropped;
        continue;
      }
      if (faults_on && cfg.faults.corrupt > 0 && uni(rng) < cfg.faults.corrupt) {
        ++sum.corrupted;
        switch (corrupt_kind++ % 4) {
          case 0:
            f.len = 5;
            break;
          case 1:
            f.data[0] = static_cast<std::uint8_t>(f.data[0] ^ 0x40);
            break;
          case 2:
            f.id = 0x321;
            break;
          default:  // the reply was destroyed on the wire: the controller reports a CRC error
            if (!bus_dead[u(b)])
              (void)sendErrorFrame(*bus[u(b)], CAN_ERR_PROT, CAN_ERR_PROT_LOC_CRC_SEQ);
            continue;
        }
        sendTo(b, f);
        continue;
      }
      if (faults_on && cfg.faults.delay_prob > 0 && uni(rng) < cfg.faults.delay_prob) {
        ++sum.delayed;
        pending.push_back(Pending{tick + cfg.faults.delay_ticks, b, f});
        continue;
      }
      sendTo(b, f);
      ++sum.replies;
    }
    while (!pending.empty() && pending.front().release_tick <= tick) {
      sendTo(pending.front().bus, pending.front().frame);
      pending.pop_front();
    }
    // ---- IMU (rotated into B, as SimHal does) ----
    if (hc.imu.enabled && !bus_dead[u(hc.imu.bus)]) {
      double W_q_S[4], S_omega[3], S_acc[3];
      world->imuRaw(W_q_S, S_omega, S_acc);
      const auto& mnt = world->imuMount();
      const Eigen::Quaterniond B_q_S(mnt[0], mnt[1], mnt[2], mnt[3]);
      const Eigen::Quaterniond Wq(W_q_S[0], W_q_S[1], W_q_S[2], W_q_S[3]);
      const Eigen::Quaterniond W_q_B = (Wq * B_q_S.conjugate()).normalized();
      const Eigen::Vector3d w = B_q_S * Eigen::Vector3d(S_omega[0], S_omega[1], S_omega[2]);
      const Eigen::Vector3d a = B_q_S * Eigen::Vector3d(S_acc[0], S_acc[1], S_acc[2]);
      const double q4[4] = {W_q_B.w(), W_q_B.x(), W_q_B.y(), W_q_B.z()};
      const double w3[3] = {w[0], w[1], w[2]}, a3[3] = {a[0], a[1], a[2]};
      CanFrame fr[3];
      hal::can::imu::encode(hc.imu.base_id, q4, w3, a3, ++imu_seq, fr);
      for (auto& f : fr) sendTo(hc.imu.bus, f);
      sum.imu_frames += 3;
    }
    noteTickGap();
    last_tick_end = Clock::now();
    // ---- ground-truth metrics (never sent to the firmware) ----
    gt = world->groundTruth();
    const double t = world->time();
    const double cy = std::cos(gt.rpy[2]), sy = std::sin(gt.rpy[2]);
    const double hvx = cy * gt.W_v_base[0] + sy * gt.W_v_base[1];
    const double hvy = -sy * gt.W_v_base[0] + cy * gt.W_v_base[1];
    if (t >= cfg.stats_start && t <= cfg.stats_end) {
      svx += hvx;
      svy += hvy;
      swz += gt.W_omega_base[2];
      ++sum.stats_ticks;
      sum.tilt_max = std::max(sum.tilt_max, gt.tilt);
      sum.height_min = std::min(sum.height_min, gt.height);
    }
    if (t <= cfg.stats_end && !sum.fell &&
        (!std::isfinite(gt.height) || gt.height < fall_height || gt.tilt > cfg.fall_tilt ||
         gt.trunk_contact)) {
      sum.fell = true;
      sum.fall_time = t;
    }
    if (log.is_open() && tick % 10 == 0) {
      log << t << ',' << gt.W_p_base[0] << ',' << gt.W_p_base[1] << ',' << gt.W_p_base[2] << ','
          << gt.rpy[0] << ',' << gt.rpy[1] << ',' << gt.rpy[2] << ',' << hvx << ',' << hvy << ','
          << gt.W_omega_base[2] << ',' << gt.height << ',' << gt.tilt << '\n';
    }
  }
done:
  sum.sim_time = world->time();
  sum.wall_time = wallSince(wall0);
  if (sum.stats_ticks > 0) {
    sum.mean_vx = svx / static_cast<double>(sum.stats_ticks);
    sum.mean_vy = svy / static_cast<double>(sum.stats_ticks);
    sum.mean_wz = swz / static_cast<double>(sum.stats_ticks);
  }
  for (auto& b : bus) b->close();
  for (const auto& p : paths) std::filesystem::remove(p, ec);
  return 0;
}

bool writeSummaryJson(const std::string& path, const EmulatorConfig& cfg,
                      const EmulatorSummary& s) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) return false;
    char buf[4096];
    std::snprintf(
        buf, sizeof buf,
        "{\n  \"robot\": \"%s\",\n  \"end_reason\": \"%s\",\n  \"ticks\": %ld,\n"
        "  \"partial_ticks\": %ld,\n  \"sim_time_s\": %.6f,\n  \"wall_time_s\": %.3f,\n"
        "  \"fell\": %s,\n  \"fall_time_s\": %.4f,\n  \"stats_start_s\": %.3f,\n"
        "  \"stats_end_s\": %.3f,\n  \"stats_ticks\": %ld,\n  \"mean_vx\": %.6f,\n"
        "  \"mean_vy\": %.6f,\n  \"mean_wz\": %.6f,\n  \"tilt_max\": %.6f,\n"
        "  \"height_min\": %.6f,\n  \"frames_in\": %llu,\n  \"commands\": %llu,\n"
        "  \"specials\": %llu,\n  \"invalid_in\": %llu,\n  \"replies\": %llu,\n"
        "  \"dropped\": %llu,\n  \"delayed\": %llu,\n  \"corrupted\": %llu,\n"
        "  \"silent_skipped\": %llu,\n  \"bus_off_injected\": %llu,\n  \"imu_frames\": %llu,\n"
        "  \"max_tick_gap_s\": %.6f,\n  \"max_tick_gap_sim_time_s\": %.4f\n}\n",
        cfg.robot.c_str(), s.end_reason.c_str(), s.ticks, s.partial_ticks, s.sim_time, s.wall_time,
        s.fell ? "true" : "false", s.fall_time, cfg.stats_start,
        std::min(cfg.stats_end, s.sim_time), s.stats_ticks, s.mean_vx, s.mean_vy, s.mean_wz,
        s.tilt_max, s.height_min, static_cast<unsigned long long>(s.frames_in),
        static_cast<unsigned long long>(s.commands), static_cast<unsigned long long>(s.specials),
        static_cast<unsigned long long>(s.invalid_in), static_cast<unsigned long long>(s.replies),
        static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.delayed),
        static_cast<unsigned long long>(s.corrupted),
        static_cast<unsigned long long>(s.silent_skipped),
        static_cast<unsigned long long>(s.bus_off_injected),
        static_cast<unsigned long long>(s.imu_frames), s.max_tick_gap, s.max_tick_gap_sim_time);
    f << buf;
    if (!f) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return !ec;
}

}  // namespace wbc::sim::can_emu
