// firmware/app — wbc-canlog: decodes a candump -L CAN log (the firmware's --can-log, or
// can-utils' `candump -L` of the robot's buses) back to joint commands and replies, with
// the robot's hardware.yaml (bus device names, driver ids, directions, offsets, gears,
// actuator model ranges).
//
// Room: host/robot tool (start-up-style code: std library, yaml-cpp via the loader).
//
//   wbc-canlog --robot hyq [--hardware FILE] LOG [--csv OUT]
// CSV columns: time, ifname, kind, joint, a, b, c, d, e where kind is
//   command (a..e = q_ref [rad], qd_ref [rad/s], kp [N m/rad], kd [N m s/rad], tau_ff [N m],
//            joint side), enter / exit / zero (special frames), reply (a..c = q, qd, tau,
//            joint side), imu_quat / imu_gyro / imu_acc, error (a = class bits), other.
// A summary (frames per kind) goes to stderr. Exit: 0 ok, 2 bad input (a malformed line
// is reported with its number), 3 cannot write.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "app/can_log.hpp"
#include "app/hardware_yaml.hpp"
#include "hal/can/can_hal_imu.hpp"
#include "hal/can/mit_codec.hpp"
#include "registry.hpp"

using namespace wbc;
namespace can = wbc::hal::can;

int main(int argc, char** argv) {
  std::string robot = "hyq", hw_path, log_path, csv_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--robot" && i + 1 < argc)
      robot = argv[++i];
    else if (a == "--hardware" && i + 1 < argc)
      hw_path = argv[++i];
    else if (a == "--csv" && i + 1 < argc)
      csv_path = argv[++i];
    else if (!a.empty() && a[0] != '-' && log_path.empty())
      log_path = a;
    else {
      std::cerr << "wbc-canlog: bad argument '" << a
                << "'\nusage: wbc-canlog --robot NAME [--hardware FILE] LOG [--csv OUT]\n";
      return 2;
    }
  }
  const RobotModel* model = findRobotModel(robot.c_str());
  if (model == nullptr || log_path.empty()) {
    std::cerr << "wbc-canlog: need a known --robot and a LOG\n";
    return 2;
  }
  if (hw_path.empty()) hw_path = std::string(WBC_ROBOTS_DIR) + "/" + robot + "/hardware.yaml";
  app::HardwareConfig hw;
  const app::HardwareLoadResult hr = app::loadHardware(hw_path, *model->constants, hw);
  if (!hr.ok) {
    std::cerr << "wbc-canlog: " << hr.error << "\n";
    return 2;
  }
  std::map<std::string, int> bus_of;
  for (int b = 0; b < hw.hal.n_buses; ++b) bus_of[hw.device[static_cast<std::size_t>(b)]] = b;
  std::ifstream in(log_path);
  if (!in) {
    std::cerr << "wbc-canlog: " << log_path << ": cannot open\n";
    return 2;
  }
  std::FILE* out = nullptr;
  const std::string part = csv_path + ".part";
  if (!csv_path.empty()) {
    out = std::fopen(part.c_str(), "w");
    if (out == nullptr) {
      std::cerr << "wbc-canlog: cannot write " << part << "\n";
      return 3;
    }
    std::fprintf(out, "time,ifname,kind,joint,a,b,c,d,e\n");
  }
  std::map<std::string, long> count;
  std::string line, err;
  long lineno = 0;
  const auto& hc = hw.hal;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    app::CandumpLine cl;
    if (!app::parseCandumpLine(line, cl, err)) {
      std::cerr << "wbc-canlog: " << log_path << ":" << lineno << ": " << err << "\n";
      if (out != nullptr) {
        std::fclose(out);
        std::remove(part.c_str());
      }
      return 2;
    }
    const can::CanFrame& f = cl.frame;
    const auto bit = bus_of.find(cl.ifname);
    const int b = bit == bus_of.end() ? -1 : bit->second;
    const char* kind = "other";
    int joint = -1;
    double v[5] = {0, 0, 0, 0, 0};
    if (f.error) {
      kind = "error";
      v[0] = f.id;
    } else if (b >= 0) {
      if (hc.imu.enabled && b == hc.imu.bus && f.id >= hc.imu.base_id &&
          f.id <= hc.imu.base_id + 2 && f.len == 8) {
        const int k = static_cast<int>(f.id - hc.imu.base_id);
        static const char* names[] = {"imu_quat", "imu_gyro", "imu_acc"};
        static const double scale[] = {can::imu::kQuatScale, can::imu::kGyroScale,
                                       can::imu::kAccScale};
        kind = names[k];
        for (int i = 0; i < (k == 0 ? 4 : 3); ++i) v[i] = can::imu::get16(f, 2 * i) / scale[k];
      } else {
        for (int j = 0; j < kNj; ++j) {
          const auto& m = hc.joints[static_cast<std::size_t>(j)];
          if (m.bus != b) continue;
          const can::MitCodec codec(m.ranges, hc.buses[static_cast<std::size_t>(b)].reply_id);
          if (f.id == m.motor_id) {
            can::MotorCommand c;
            switch (codec.decodeCommandDriver(f, c)) {
              case can::MitCodec::DriverFrame::kCommand:
                kind = "command";
                v[0] = can::jointFromMotorPos(m, c.p_des);
                v[1] = can::jointFromMotorVel(m, c.v_des);
                v[2] = c.kp * m.gear * m.gear;
                v[3] = c.kd * m.gear * m.gear;
                v[4] = can::jointFromMotorTorque(m, c.t_ff);
                break;
              case can::MitCodec::DriverFrame::kEnter:
                kind = "enter";
                break;
              case can::MitCodec::DriverFrame::kExit:
                kind = "exit";
                break;
              case can::MitCodec::DriverFrame::kZero:
                kind = "zero";
                break;
              case can::MitCodec::DriverFrame::kInvalid:
                kind = "invalid_command";
                break;
            }
            joint = j;
            break;
          }
          can::MotorReply rep;
          const can::DecodeResult d = codec.decodeReply(f, rep);
          if ((d == can::DecodeResult::kOk || d == can::DecodeResult::kOutOfRange) &&
              rep.motor_id == m.motor_id) {
            kind = d == can::DecodeResult::kOk ? "reply" : "reply_out_of_range";
            joint = j;
            v[0] = can::jointFromMotorPos(m, rep.p);
            v[1] = can::jointFromMotorVel(m, rep.v);
            v[2] = can::jointFromMotorTorque(m, rep.t);
            break;
          }
        }
      }
    }
    ++count[kind];
    if (out != nullptr) {
      std::fprintf(out, "%.6f,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g\n", cl.time, cl.ifname.c_str(),
                   kind,
                   joint >= 0 ? model->constants->joint_names[static_cast<std::size_t>(joint)] : "",
                   v[0], v[1], v[2], v[3], v[4]);
    }
  }
  if (out != nullptr) {
    if (std::fclose(out) != 0 || std::rename(part.c_str(), csv_path.c_str()) != 0) {
      std::cerr << "wbc-canlog: cannot write " << csv_path << "\n";
      return 3;
    }
  }
  std::cerr << "wbc-canlog: " << lineno << " lines:";
  for (const auto& kv : count) std::cerr << " " << kv.first << " " << kv.second;
  std::cerr << "\n";
  return 0;
}
