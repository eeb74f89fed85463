// sim_host — the run loop, metrics, CSV log and summaries (see runner.hpp).
#include "runner.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <thread>
#include <vector>

#include "robot_params.hpp"
#include "sim_controller.hpp"
#if WBC_HAVE_ROBOTS
#include "registry.hpp"
#endif

namespace wbc::sim {

namespace {

constexpr const char* kLegs[kSimFeet] = {"LF", "RF", "LH", "RH"};

/// A CSV file written to "<path>.partial" and renamed to <path> by commit();
/// removed if never committed: a log is either complete or absent.
class CsvLog {
 public:
  ~CsvLog() { abort(); }
  bool open(const std::string& path) {
    path_ = path;
    tmp_ = path + ".partial";
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (f_ != nullptr) std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
    return f_ != nullptr;
  }
  bool isOpen() const { return f_ != nullptr; }
  void name(const std::string& n) {
    if (!line_.empty()) line_ += ',';
    line_ += n;
  }
  void value(double v) {
    if (!line_.empty()) line_ += ',';
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);  // shortest round-trip: deterministic
    line_.append(buf, r.ptr);
  }
  void endLine() {
    line_ += '\n';
    std::fwrite(line_.data(), 1, line_.size(), f_);
    line_.clear();
  }
  bool commit() {
    if (f_ == nullptr) return false;
    const bool ok = std::fflush(f_) == 0 && std::ferror(f_) == 0;
    std::fclose(f_);
    f_ = nullptr;
    if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      std::remove(tmp_.c_str());
      return false;
    }
    return true;
  }
  void abort() {
    if (f_ != nullptr) {
      std::fclose(f_);
      f_ = nullptr;
      std::remove(tmp_.c_str());
    }
  }

 private:
  std::FILE* f_ = nullptr;
  std::string path_, tmp_, line_;
};

struct Acc {  // running sums over the stats window
  long n = 0;
  double vx = 0, vy = 0, wz = 0, cvx = 0, cvy = 0, cwz = 0;
  double evx2 = 0, evy2 = 0, ewz2 = 0, eroll2 = 0, epitch2 = 0, ev = 0;
  double h = 0, h2 = 0, hmin = 1e9, hmax = -1e9, tilt_max = 0;
};

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

RunSummary runSim(const RunConfig& cfg, std::ostream& out, std::ostream& err) {
  RunSummary sum;
  auto failWith = [&](int code, const std::string& msg) {
    sum.exit_code = code;
    sum.error = msg;
    err << "wbc-sim: error: " << msg << "\n";
    return sum;
  };
  if (!(cfg.duration > 0) || !std::isfinite(cfg.duration))
    return failWith(2, "--duration must be a finite number > 0");
  if (cfg.log_every < 1) return failWith(2, "--log-every must be >= 1");

  // Model and controller first (cheap checks before building the world).
  const RobotModel* model = nullptr;
#if WBC_HAVE_ROBOTS
  model = findRobotModel(cfg.world.robot.c_str());
#endif
  std::string error;
  auto controller = makeController(cfg.controller, error);
  if (!controller) return failWith(2, error);

  WorldConfig wcfg = cfg.world;
  if (model != nullptr && model->constants != nullptr) {
    // Foot bodies by the code generator's foot names (published descriptions name them
    // lf_foot.. / LF_FOOT..; ours LF_foot..).
    for (int k = 0; k < kSimFeet; ++k)
      if (wcfg.foot_bodies[static_cast<std::size_t>(k)].empty())
        wcfg.foot_bodies[static_cast<std::size_t>(k)] =
            model->constants->foot_names[static_cast<std::size_t>(k)];
  }
  if (cfg.spawn_nominal && model != nullptr && model->constants != nullptr && !wcfg.has_q_init) {
    // The nominal posture of the robot's parameter file (the same q_nominal the
    // controller stands up to).
    ControllerParams params;
    if (!loadRobotParams(cfg.world.robot, cfg.params_file, params, error))
      return failWith(2, "spawn in the nominal posture: " + error);
    for (int i = 0; i < kSimJoints; ++i) {
      double q = params.q_nominal[i];
      const auto k = static_cast<std::size_t>(i);
      if (cfg.spawn_crouch && i % 3 != 0) {
        q = std::clamp(1.5 * q, static_cast<double>(model->constants->q_min[k]) + 0.05,
                       static_cast<double>(model->constants->q_max[k]) - 0.05);
      }
      wcfg.q_init[k] = q;
    }
    wcfg.has_q_init = true;
  }
  auto world = World::create(wcfg, error);
  if (!world) return failWith(2, error);

  SimHalConfig hcfg = cfg.hal;
  SimHal hal(*world, hcfg);
  if (hal.configure() != hal::HalResult::kOk)
    return failWith(2,
                    "bad HAL configuration (control period must be a multiple of the physics "
                    "timestep, kd_damp >= 0, encoder bits 0..40)");
  if (hal.activate() != hal::HalResult::kOk) return failWith(3, "SimHal activate failed");

  hal::SensorData sensors;
  if (hal.read(sensors) != hal::HalResult::kOk) return failWith(3, "SimHal read failed");
  ControllerContext ctx;
  ctx.robot = cfg.world.robot.c_str();
  ctx.model = model;
  ctx.control_period = hcfg.control_period;
  ctx.stack = cfg.stack.c_str();
  ctx.params_file = cfg.params_file.c_str();
  ctx.sensor_log = cfg.sensor_log_path.c_str();
  char description[224];
  std::snprintf(description, sizeof description,
                "wbc-sim terrain=%s scenario=%s stack=%s seed=%llu duration=%g pushes=%zu",
                cfg.world.terrain.text.empty() ? "flat" : cfg.world.terrain.text.c_str(),
                cfg.scenario_path.empty() ? "-" : cfg.scenario_path.c_str(), cfg.stack.c_str(),
                static_cast<unsigned long long>(cfg.world.seed), cfg.duration,
                cfg.scenario.pushes.size());
  ctx.run_description = description;
  if (!cfg.sensor_log_path.empty() && cfg.controller != "wbc")
    return failWith(2, "--record-sensors needs --controller wbc (it records Controller::tick)");
  if (!controller->reset(ctx, sensors, error)) return failWith(2, error);

  CsvLog log;
  if (!cfg.log_path.empty() && !log.open(cfg.log_path))
    return failWith(2, "cannot write log '" + cfg.log_path + "'");
  const int ntel = controller->telemetryCount();
  if (log.isOpen()) {
    for (const char* n : {"t",
                          "gt_x",
                          "gt_y",
                          "gt_z",
                          "gt_qw",
                          "gt_qx",
                          "gt_qy",
                          "gt_qz",
                          "gt_roll",
                          "gt_pitch",
                          "gt_yaw",
                          "gt_vx",
                          "gt_vy",
                          "gt_vz",
                          "gt_wx",
                          "gt_wy",
                          "gt_wz",
                          "gt_height",
                          "gt_height_feet",
                          "gt_tilt",
                          "gt_trunk_contact",
                          "gt_com_x",
                          "gt_com_y",
                          "gt_com_z"})
      log.name(n);
    for (const char* leg : kLegs)
      for (const char* f : {"_x", "_y", "_z", "_fx", "_fy", "_fz", "_contact"})
        log.name(std::string("gt_") + leg + f);
    for (const char* pre : {"q_", "qd_", "tau_"})
      for (int i = 0; i < kSimJoints; ++i) log.name(std::string(pre) + World::jointName(i));
    for (const char* n : {"imu_qw",   "imu_qx",   "imu_qy",    "imu_qz",  "imu_gx",     "imu_gy",
                          "imu_gz",   "imu_ax",   "imu_ay",    "imu_az",  "cmd_vx",     "cmd_vy",
                          "cmd_wz",   "cmd_roll", "cmd_pitch", "cmd_yaw", "cmd_height", "cmd_gait",
                          "cmd_mode", "push_fx",  "push_fy",   "push_fz"})
      log.name(n);
    for (const char* pre : {"act_mode_", "act_tauff_", "act_qref_", "applied_"})
      for (int i = 0; i < kSimJoints; ++i) log.name(std::string(pre) + World::jointName(i));
    for (int i = 0; i < ntel; ++i) log.name(controller->telemetryName(i));
    log.endLine();
  }

  const long nticks = std::lround(cfg.duration / hcfg.control_period);
  const double t_stats = std::min(cfg.stats_start, cfg.duration / 2);
  sum.stats_start = t_stats;
  GroundTruth gt = world->groundTruth();
  const double fall_height = cfg.fall_height >= 0 ? cfg.fall_height : 0.5 * gt.height;
  const auto p0 = gt.W_p_base;
  auto prev_p = p0;
  Acc acc;
  hal::ActuatorCommand act;
  const auto wall0 = std::chrono::steady_clock::now();
  const double sim0 = world->time();
  const long progress_every = (cfg.progress && cfg.duration >= 5) ? std::max(1L, nticks / 10) : 0;
  long k = 0;
  for (; k < nticks; ++k) {
    if (k > 0 && hal.read(sensors) != hal::HalResult::kOk) return failWith(3, "SimHal read failed");
    const double t = sensors.stamp;
    const OperatorCommand cmd = cfg.scenario.commandAt(t);
    controller->tick(sensors, cmd, act);
    (void)hal.write(act);  // an invalid command is replaced by damping inside the HAL
    gt = world->groundTruth();
    const auto push = cfg.scenario.forceAt(t);

    if (log.isOpen() && k % cfg.log_every == 0) {
      log.value(t);
      for (double v : gt.W_p_base) log.value(v);
      for (double v : gt.W_q_base) log.value(v);
      for (double v : gt.rpy) log.value(v);
      for (double v : gt.W_v_base) log.value(v);
      for (double v : gt.W_omega_base) log.value(v);
      log.value(gt.height);
      log.value(gt.height_feet);
      log.value(gt.tilt);
      log.value(gt.trunk_contact ? 1 : 0);
      for (double v : gt.W_p_com) log.value(v);
      for (int f = 0; f < kSimFeet; ++f) {
        for (double v : gt.W_p_foot[static_cast<std::size_t>(f)]) log.value(v);
        for (double v : gt.W_f_foot[static_cast<std::size_t>(f)]) log.value(v);
        log.value(gt.contact[static_cast<std::size_t>(f)] ? 1 : 0);
      }
      for (int i = 0; i < kSimJoints; ++i) log.value(sensors.q[i]);
      for (int i = 0; i < kSimJoints; ++i) log.value(sensors.qd[i]);
      for (int i = 0; i < kSimJoints; ++i) log.value(sensors.tau[i]);
      const auto& imu = sensors.imu;
      for (double v : {imu.W_q_B.w(), imu.W_q_B.x(), imu.W_q_B.y(), imu.W_q_B.z()}) log.value(v);
      for (int i = 0; i < 3; ++i) log.value(imu.B_omega[i]);
      for (int i = 0; i < 3; ++i) log.value(imu.B_acc[i]);
      for (double v : {cmd.vx, cmd.vy, cmd.wz, cmd.roll, cmd.pitch, cmd.yaw, cmd.height})
        log.value(v);
      log.value(static_cast<int>(cmd.gait));
      log.value(static_cast<int>(cmd.mode));
      for (double v : push) log.value(v);
      for (int i = 0; i < kSimJoints; ++i)
        log.value(static_cast<int>(act.mode[static_cast<std::size_t>(i)]));
      for (int i = 0; i < kSimJoints; ++i) log.value(act.tau_ff[i]);
      for (int i = 0; i < kSimJoints; ++i) log.value(act.q_ref[i]);
      for (double v : hal.appliedTorque()) log.value(v);
      for (int i = 0; i < ntel; ++i) log.value(controller->telemetryValue(i));
      log.endLine();
    }

    // Metrics (ground truth only; nothing here reaches the controller).
    sum.distance += std::hypot(gt.W_p_base[0] - prev_p[0], gt.W_p_base[1] - prev_p[1]);
    prev_p = gt.W_p_base;
    sum.tilt_max_run = std::max(sum.tilt_max_run, gt.tilt);
    if (t >= t_stats) {
      const double cy = std::cos(gt.rpy[2]), sy = std::sin(gt.rpy[2]);
      const double hvx = cy * gt.W_v_base[0] + sy * gt.W_v_base[1];
      const double hvy = -sy * gt.W_v_base[0] + cy * gt.W_v_base[1];
      const double wz = gt.W_omega_base[2];
      ++acc.n;
      acc.vx += hvx;
      acc.vy += hvy;
      acc.wz += wz;
      acc.cvx += cmd.vx;
      acc.cvy += cmd.vy;
      acc.cwz += cmd.wz;
      acc.evx2 += (hvx - cmd.vx) * (hvx - cmd.vx);
      acc.evy2 += (hvy - cmd.vy) * (hvy - cmd.vy);
      acc.ewz2 += (wz - cmd.wz) * (wz - cmd.wz);
      acc.ev += std::hypot(hvx - cmd.vx, hvy - cmd.vy);
      const double er = wrapAngle(gt.rpy[0] - cmd.roll), ep = wrapAngle(gt.rpy[1] - cmd.pitch);
      acc.eroll2 += er * er;
      acc.epitch2 += ep * ep;
      acc.h += gt.height;
      acc.h2 += gt.height * gt.height;
      acc.hmin = std::min(acc.hmin, gt.height);
      acc.hmax = std::max(acc.hmax, gt.height);
      acc.tilt_max = std::max(acc.tilt_max, gt.tilt);
    }
    if (!std::isfinite(gt.height) || gt.height < fall_height || gt.tilt > cfg.fall_tilt ||
        gt.trunk_contact) {
      sum.fell = true;
      sum.fall_time = t;
      sum.fall_reason = !std::isfinite(gt.height) ? "simulation diverged"
                        : gt.trunk_contact        ? "trunk touched the ground"
                        : gt.height < fall_height ? "trunk below fall height"
                                                  : "trunk tilt past limit";
      ++k;
      break;
    }

    world->setBaseForce(push);
    hal.advance();

    if (cfg.realtime) {
      std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(world->time() - sim0));
    }
    if (progress_every > 0 && (k + 1) % progress_every == 0) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "wbc-sim: t = %.1f / %.1f s, height %.3f m, %.1fx real time\n", world->time(),
                    cfg.duration, gt.height, (world->time() - sim0) / std::max(wall, 1e-9));
      err << buf;
    }
  }
  sum.ticks = k;
  sum.sim_time = world->time() - sim0;
  sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  sum.realtime_factor = sum.sim_time / std::max(sum.wall_time, 1e-9);
  sum.displacement_x = gt.W_p_base[0] - p0[0];
  sum.displacement_y = gt.W_p_base[1] - p0[1];
  if (acc.n > 0) {
    const double n = static_cast<double>(acc.n);
    sum.mean_vx = acc.vx / n;
    sum.mean_vy = acc.vy / n;
    sum.mean_wz = acc.wz / n;
    sum.cmd_mean_vx = acc.cvx / n;
    sum.cmd_mean_vy = acc.cvy / n;
    sum.cmd_mean_wz = acc.cwz / n;
    sum.vx_rmse = std::sqrt(acc.evx2 / n);
    sum.vy_rmse = std::sqrt(acc.evy2 / n);
    sum.wz_rmse = std::sqrt(acc.ewz2 / n);
    sum.v_err_mean = acc.ev / n;
    sum.roll_rmse = std::sqrt(acc.eroll2 / n);
    sum.pitch_rmse = std::sqrt(acc.epitch2 / n);
    sum.height_mean = acc.h / n;
    sum.height_std = std::sqrt(std::max(0.0, acc.h2 / n - sum.height_mean * sum.height_mean));
    sum.height_min = acc.hmin;
    sum.height_max = acc.hmax;
    sum.tilt_max = acc.tilt_max;
  }
  sum.height_final = gt.height;
  sum.tilt_final = gt.tilt;
  sum.exit_code = sum.fell ? 1 : 0;

  const mjData* d = world->data();
  for (int w :
       {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL, mjWARN_BADQACC, mjWARN_BADQVEL, mjWARN_BADQPOS}) {
    if (d->warning[w].number > 0)
      err << "wbc-sim: warning: MuJoCo warning " << w << " raised " << d->warning[w].number
          << " times (see mjtWarning in mjdata.h)\n";
  }
  if (log.isOpen() && !log.commit()) return failWith(3, "cannot finish log '" + cfg.log_path + "'");
  if (!controller->finish(error)) return failWith(3, error);

  char buf[512];
  out << "wbc-sim summary: robot " << cfg.world.robot << ", controller " << cfg.controller
      << ", terrain " << (cfg.world.terrain.text.empty() ? "flat" : cfg.world.terrain.text)
      << ", seed " << cfg.world.seed << "\n";
  std::snprintf(buf, sizeof(buf),
                "  simulated %.3f s in %.2f s wall (%.1fx real time), %ld ticks\n", sum.sim_time,
                sum.wall_time, sum.realtime_factor, sum.ticks);
  out << buf;
  if (sum.fell) {
    std::snprintf(buf, sizeof(buf), "  FALL at t = %.3f s: %s\n", sum.fall_time,
                  sum.fall_reason.c_str());
  } else {
    std::snprintf(buf, sizeof(buf), "  fall: no\n");
  }
  out << buf;
  std::snprintf(buf, sizeof(buf),
                "  distance %.3f m (dx %.3f m, dy %.3f m); stats from t = %.2f s\n", sum.distance,
                sum.displacement_x, sum.displacement_y, sum.stats_start);
  out << buf;
  std::snprintf(buf, sizeof(buf),
                "  velocity in H: achieved vx %.3f vy %.3f m/s wz %.3f rad/s | command vx %.3f vy "
                "%.3f wz %.3f\n",
                sum.mean_vx, sum.mean_vy, sum.mean_wz, sum.cmd_mean_vx, sum.cmd_mean_vy,
                sum.cmd_mean_wz);
  out << buf;
  std::snprintf(buf, sizeof(buf),
                "  tracking RMSE: vx %.3f vy %.3f m/s, wz %.3f rad/s, roll %.4f pitch %.4f rad; "
                "mean |v - v_cmd| %.3f m/s\n",
                sum.vx_rmse, sum.vy_rmse, sum.wz_rmse, sum.roll_rmse, sum.pitch_rmse,
                sum.v_err_mean);
  out << buf;
  std::snprintf(
      buf, sizeof(buf),
      "  height: mean %.4f std %.4f min %.4f max %.4f final %.4f m; tilt max %.4f final %.4f rad "
      "(max from t = 0: %.4f)\n",
      sum.height_mean, sum.height_std, sum.height_min, sum.height_max, sum.height_final,
      sum.tilt_max, sum.tilt_final, sum.tilt_max_run);
  out << buf;
  return sum;
}

bool writeJson(const std::string& path, const RunConfig& cfg, const RunSummary& s) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream f(tmp);
    if (!f) return false;
    auto str = [](const std::string& v) {
      std::string o = "\"";
      for (char c : v) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
      }
      return o + "\"";
    };
    auto num = [](double v) {
      if (!std::isfinite(v)) return std::string("null");
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof(buf), v);
      return std::string(buf, r.ptr);
    };
    f << "{\n"
      << "  \"robot\": " << str(cfg.world.robot) << ",\n"
      << "  \"controller\": " << str(cfg.controller) << ",\n"
      << "  \"terrain\": " << str(cfg.world.terrain.text.empty() ? "flat" : cfg.world.terrain.text)
      << ",\n"
      << "  \"seed\": " << cfg.world.seed << ",\n"
      << "  \"exit_code\": " << s.exit_code << ",\n"
      << "  \"duration_s\": " << num(cfg.duration) << ",\n"
      << "  \"sim_time_s\": " << num(s.sim_time) << ",\n"
      << "  \"wall_time_s\": " << num(s.wall_time) << ",\n"
      << "  \"realtime_factor\": " << num(s.realtime_factor) << ",\n"
      << "  \"ticks\": " << s.ticks << ",\n"
      << "  \"fell\": " << (s.fell ? "true" : "false") << ",\n"
      << "  \"fall_time_s\": " << num(s.fall_time) << ",\n"
      << "  \"fall_reason\": " << str(s.fall_reason) << ",\n"
      << "  \"stats_start_s\": " << num(s.stats_start) << ",\n"
      << "  \"distance_m\": " << num(s.distance) << ",\n"
      << "  \"displacement_x_m\": " << num(s.displacement_x) << ",\n"
      << "  \"displacement_y_m\": " << num(s.displacement_y) << ",\n"
      << "  \"mean_vx_mps\": " << num(s.mean_vx) << ",\n"
      << "  \"mean_vy_mps\": " << num(s.mean_vy) << ",\n"
      << "  \"mean_wz_radps\": " << num(s.mean_wz) << ",\n"
      << "  \"cmd_mean_vx_mps\": " << num(s.cmd_mean_vx) << ",\n"
      << "  \"cmd_mean_vy_mps\": " << num(s.cmd_mean_vy) << ",\n"
      << "  \"cmd_mean_wz_radps\": " << num(s.cmd_mean_wz) << ",\n"
      << "  \"vx_rmse_mps\": " << num(s.vx_rmse) << ",\n"
      << "  \"vy_rmse_mps\": " << num(s.vy_rmse) << ",\n"
      << "  \"wz_rmse_radps\": " << num(s.wz_rmse) << ",\n"
      << "  \"v_err_mean_mps\": " << num(s.v_err_mean) << ",\n"
      << "  \"roll_rmse_rad\": " << num(s.roll_rmse) << ",\n"
      << "  \"pitch_rmse_rad\": " << num(s.pitch_rmse) << ",\n"
      << "  \"height_mean_m\": " << num(s.height_mean) << ",\n"
      << "  \"height_std_m\": " << num(s.height_std) << ",\n"
      << "  \"height_min_m\": " << num(s.height_min) << ",\n"
      << "  \"height_max_m\": " << num(s.height_max) << ",\n"
      << "  \"height_final_m\": " << num(s.height_final) << ",\n"
      << "  \"tilt_max_rad\": " << num(s.tilt_max) << ",\n"
      << "  \"tilt_max_run_rad\": " << num(s.tilt_max_run) << ",\n"
      << "  \"tilt_final_rad\": " << num(s.tilt_final) << "\n"
      << "}\n";
    if (!f) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace wbc::sim
