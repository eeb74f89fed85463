// wbc-sim — command-line runner for the MuJoCo host simulator. See README.md
// ("Simulator (wbc-sim)") and `wbc-sim --help`.
//
// Exit codes: 0 run completed, 1 the robot fell, 2 bad input, 3 runtime error.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "runner.hpp"
#include "sim_controller.hpp"

namespace {

using wbc::sim::RunConfig;

const char* kUsage =
    "usage: wbc-sim [options]\n"
    "  --robot NAME            robot (robots/NAME/NAME.urdf): hyq (default), anymal;\n"
    "                          pub_hyq, pub_anymal_b (../shared/models, when built with them)\n"
    "  --urdf FILE             simulate this URDF instead of the robot's own\n"
    "  --terrain SPEC          flat | slope:DEG | heightfield:AMP,RES[,SEED] | steps:H,W[,N] |\n"
    "                          boxes:HMAX[,SIZE[,SEED]]   (m, deg; default flat)\n"
    "  --duration S            simulated time [s] (default 10, or the scenario's)\n"
    "  --scenario FILE         command schedule (see README); excludes the command flags below\n"
    "  --gait stand|crawl|trot, --vx, --vy [m/s], --wz [rad/s], --height [m, 0 = nominal],\n"
    "  --roll, --pitch, --yaw [rad]   constant operator command\n"
    "  --push T:FX,FY,FZ:DUR   force [N] in W on the trunk during [T, T+DUR) [s] (repeatable)\n"
    "  --controller NAME       controller (default stand; known: %s)\n"
    "  --stack S1|S3           whole-body controller stack (default S1)\n"
    "  --params FILE           controller parameter file (passed to the controller)\n"
    "  --seed N                seed of the terrain and sensor-noise streams (default 1)\n"
    "  --log FILE.csv          CSV log (ground truth, sensors, command, actuation, telemetry)\n"
    "  --log-every N           log every N-th control tick (default 1)\n"
    "  --json FILE             JSON summary (keys in README)\n"
    "  --record-sensors FILE   binary log of every tick's controller inputs and answer\n"
    "                          (firmware/app/sensor_log.hpp; --controller wbc; for wbc-timing)\n"
    "  --fast | --realtime     as fast as possible (default) or paced to wall-clock time\n"
    "  --quiet                 no progress lines\n"
    "  --friction MU           Coulomb friction (default 0.8)\n"
    "  --timestep S            physics step [s] (default 0.001)\n"
    "  --control-period S      control period [s], multiple of the timestep (default 0.001)\n"
    "  --pyramidal             pyramidal friction cone (default elliptic)\n"
    "  --noslip N              noslip iterations (default 0)\n"
    "  --impratio R            friction-to-normal impedance ratio (default 100)\n"
    "  --encoder-bits N, --qd-noise SD, --tau-noise SD, --gyro-noise SD, --gyro-bias X,Y,Z,\n"
    "  --gyro-bias-walk SD, --acc-noise SD, --ori-noise SD   sensor models (all off by default)\n"
    "  --kd-damp KD            damping-mode gain of the drivers [N m s/rad] (default 4)\n"
    "  --fall-height M         base height counted as a fall [m] (default half the spawn height)\n"
    "  --fall-tilt RAD         trunk tilt counted as a fall [rad] (default 0.8)\n"
    "  --stats-start S         metrics window start [s] (default 1)\n"
    "  --spawn nominal|crouch|straight  initial joint posture (default nominal; crouch: legs\n"
    "                          folded, for the stand-up phase; straight: zero angles)\n"
    "  --save-mjcf FILE        write the compiled world's MJCF and exit\n"
    "exit: 0 completed, 1 fell, 2 bad input, 3 runtime error\n";

int bad(const std::string& msg) {
  std::cerr << "wbc-sim: error: " << msg << "\n";
  return 2;
}

bool number(const char* s, double& v) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  v = std::strtod(s, &end);
  return *end == '\0' && std::isfinite(v);
}

bool numbers(const std::string& s, double* v, int n) {
  std::size_t pos = 0;
  for (int i = 0; i < n; ++i) {
    const auto c = s.find(',', pos);
    const std::string f = s.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
    if (!number(f.c_str(), v[i])) return false;
    if (i < n - 1 && c == std::string::npos) return false;
    if (i == n - 1 && c != std::string::npos) return false;
    pos = c + 1;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  RunConfig cfg;
  std::string terrain = "flat", scenario_path, save_mjcf;
  bool terrain_given = false, duration_given = false, command_flags = false;
  wbc::OperatorCommand cmd{};
  std::vector<wbc::sim::Push> pushes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&](const char*& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    const char* v = nullptr;
    double x = 0;
    auto num = [&](double& dst) {
      if (!val(v)) return bad(a + " needs a value") == 0;
      if (!number(v, dst)) return bad(a + ": '" + v + "' is not a finite number") == 0;
      return true;
    };
    auto cmdnum = [&](wbc::Scalar& dst) {
      if (!num(x)) return false;
      dst = static_cast<wbc::Scalar>(x);
      command_flags = true;
      return true;
    };
    if (a == "--help" || a == "-h") {
      std::printf(kUsage, wbc::sim::controllerNames().c_str());
      return 0;
    } else if (a == "--robot") {
      if (!val(v)) return bad("--robot needs a value");
      cfg.world.robot = v;
    } else if (a == "--urdf") {
      if (!val(v)) return bad("--urdf needs a value");
      cfg.world.urdf = v;
    } else if (a == "--terrain") {
      if (!val(v)) return bad("--terrain needs a value");
      terrain = v;
      terrain_given = true;
    } else if (a == "--duration") {
      if (!num(cfg.duration)) return 2;
      duration_given = true;
    } else if (a == "--scenario") {
      if (!val(v)) return bad("--scenario needs a value");
      scenario_path = v;
    } else if (a == "--gait") {
      if (!val(v) || !wbc::sim::parseGait(v, cmd.gait))
        return bad("--gait needs stand, crawl or trot");
      command_flags = true;
    } else if (a == "--vx") {
      if (!cmdnum(cmd.vx)) return 2;
    } else if (a == "--vy") {
      if (!cmdnum(cmd.vy)) return 2;
    } else if (a == "--wz") {
      if (!cmdnum(cmd.wz)) return 2;
    } else if (a == "--height") {
      if (!cmdnum(cmd.height)) return 2;
      if (cmd.height < 0) return bad("--height must be >= 0 (0 = nominal)");
    } else if (a == "--roll") {
      if (!cmdnum(cmd.roll)) return 2;
    } else if (a == "--pitch") {
      if (!cmdnum(cmd.pitch)) return 2;
    } else if (a == "--yaw") {
      if (!cmdnum(cmd.yaw)) return 2;
    } else if (a == "--push") {
      if (!val(v)) return bad("--push needs T:FX,FY,FZ:DUR");
      const std::string s = v;
      const auto c1 = s.find(':'), c2 = s.rfind(':');
      wbc::sim::Push p;
      double f[3];
      if (c1 == std::string::npos || c2 == c1 || !number(s.substr(0, c1).c_str(), p.t) ||
          !numbers(s.substr(c1 + 1, c2 - c1 - 1), f, 3) ||
          !number(s.substr(c2 + 1).c_str(), p.duration) || p.t < 0 || p.duration <= 0)
        return bad("--push '" + s + "': expected T:FX,FY,FZ:DUR with T >= 0, DUR > 0");
      p.W_f = {f[0], f[1], f[2]};
      pushes.push_back(p);
    } else if (a == "--controller") {
      if (!val(v)) return bad("--controller needs a value");
      cfg.controller = v;
    } else if (a == "--stack") {
      if (!val(v) || (std::strcmp(v, "S1") != 0 && std::strcmp(v, "S3") != 0))
        return bad("--stack needs S1 or S3");
      cfg.stack = v;
    } else if (a == "--params") {
      if (!val(v)) return bad("--params needs a value");
      cfg.params_file = v;
    } else if (a == "--seed") {
      if (!num(x)) return 2;
      if (x < 0 || x != std::floor(x)) return bad("--seed needs an integer >= 0");
      cfg.world.seed = static_cast<std::uint64_t>(x);
    } else if (a == "--log") {
      if (!val(v)) return bad("--log needs a value");
      cfg.log_path = v;
    } else if (a == "--log-every") {
      if (!num(x)) return 2;
      if (x < 1 || x != std::floor(x)) return bad("--log-every needs an integer >= 1");
      cfg.log_every = static_cast<int>(x);
    } else if (a == "--record-sensors") {
      if (!val(v)) return bad("--record-sensors needs a value");
      cfg.sensor_log_path = v;
    } else if (a == "--json") {
      if (!val(v)) return bad("--json needs a value");
      cfg.json_path = v;
    } else if (a == "--fast") {
      cfg.realtime = false;
    } else if (a == "--realtime") {
      cfg.realtime = true;
    } else if (a == "--quiet") {
      cfg.progress = false;
    } else if (a == "--friction") {
      if (!num(cfg.world.friction)) return 2;
      if (cfg.world.friction <= 0) return bad("--friction must be > 0");
    } else if (a == "--timestep") {
      if (!num(cfg.world.timestep)) return 2;
      if (cfg.world.timestep < 1e-5 || cfg.world.timestep > 0.01)
        return bad("--timestep must be in [1e-5, 0.01] s");
      cfg.world.solref_timeconst = std::max(cfg.world.solref_timeconst, 2 * cfg.world.timestep);
    } else if (a == "--control-period") {
      if (!num(cfg.hal.control_period)) return 2;
      if (cfg.hal.control_period <= 0) return bad("--control-period must be > 0");
    } else if (a == "--pyramidal") {
      cfg.world.elliptic_cone = false;
    } else if (a == "--impratio") {
      if (!num(cfg.world.impratio)) return 2;
      if (cfg.world.impratio < 1 || cfg.world.impratio > 1000)
        return bad("--impratio must be in [1, 1000]");
    } else if (a == "--noslip") {
      if (!num(x)) return 2;
      if (x < 0 || x > 1000 || x != std::floor(x)) return bad("--noslip needs an integer 0..1000");
      cfg.world.noslip_iterations = static_cast<int>(x);
    } else if (a == "--encoder-bits") {
      if (!num(x)) return 2;
      if (x < 0 || x > 40 || x != std::floor(x))
        return bad("--encoder-bits needs an integer 0..40");
      cfg.hal.noise.encoder_bits = static_cast<int>(x);
    } else if (a == "--qd-noise" || a == "--tau-noise" || a == "--gyro-noise" ||
               a == "--gyro-bias-walk" || a == "--acc-noise" || a == "--ori-noise" ||
               a == "--kd-damp") {
      if (!num(x)) return 2;
      if (x < 0) return bad(a + " must be >= 0");
      auto& n = cfg.hal.noise;
      (a == "--qd-noise"         ? n.qd_noise
       : a == "--tau-noise"      ? n.tau_noise
       : a == "--gyro-noise"     ? n.gyro_noise
       : a == "--gyro-bias-walk" ? n.gyro_bias_walk
       : a == "--acc-noise"      ? n.acc_noise
       : a == "--ori-noise"      ? n.orientation_noise
                                 : cfg.hal.kd_damp) = x;
    } else if (a == "--gyro-bias") {
      double b[3];
      if (!val(v) || !numbers(v, b, 3)) return bad("--gyro-bias needs X,Y,Z [rad/s]");
      cfg.hal.noise.gyro_bias = {b[0], b[1], b[2]};
    } else if (a == "--fall-height") {
      if (!num(cfg.fall_height)) return 2;
    } else if (a == "--fall-tilt") {
      if (!num(cfg.fall_tilt)) return 2;
    } else if (a == "--stats-start") {
      if (!num(cfg.stats_start)) return 2;
    } else if (a == "--spawn") {
      if (!val(v)) return bad("--spawn needs nominal, crouch or straight");
      const std::string sp = v;
      if (sp != "nominal" && sp != "crouch" && sp != "straight")
        return bad("--spawn needs nominal, crouch or straight, got '" + sp + "'");
      cfg.spawn_nominal = sp != "straight";
      cfg.spawn_crouch = sp == "crouch";
    } else if (a == "--save-mjcf") {
      if (!val(v)) return bad("--save-mjcf needs a value");
      save_mjcf = v;
    } else {
      return bad("unknown option '" + a + "' (see --help)");
    }
  }

  if (!scenario_path.empty()) {
    if (command_flags) return bad("--scenario and the constant-command flags exclude each other");
    std::string err;
    if (!wbc::sim::loadScenario(scenario_path, cfg.scenario, err)) return bad(err);
    cfg.scenario_path = scenario_path;
    if (!terrain_given && !cfg.scenario.terrain.empty()) terrain = cfg.scenario.terrain;
    if (!duration_given && cfg.scenario.duration > 0) cfg.duration = cfg.scenario.duration;
  } else {
    cfg.scenario.events.push_back({0.0, cmd});
  }
  for (const auto& p : pushes) cfg.scenario.pushes.push_back(p);
  std::string err;
  if (!wbc::sim::parseTerrain(terrain, cfg.world.terrain, err)) return bad(err);
  cfg.hal.seed = cfg.world.seed;

  if (!save_mjcf.empty()) {
    auto world = wbc::sim::World::create(cfg.world, err);
    if (!world) return bad(err);
    std::ofstream f(save_mjcf);
    f << world->mjcf();
    return f ? 0 : bad("cannot write '" + save_mjcf + "'");
  }

  const wbc::sim::RunSummary s = wbc::sim::runSim(cfg, std::cout, std::cerr);
  if (s.exit_code >= 2) return s.exit_code;
  if (!cfg.json_path.empty() && !wbc::sim::writeJson(cfg.json_path, cfg, s)) {
    std::cerr << "wbc-sim: error: cannot write JSON '" << cfg.json_path << "'\n";
    return 3;
  }
  return s.exit_code;
}
