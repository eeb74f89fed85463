// sim_host — scenario parsing (see scenario.hpp).
#include "scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace wbc::sim {

namespace {

bool toNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

}  // namespace

bool parseGait(const std::string& s, Gait& out) {
  if (s == "stand")
    out = Gait::kStand;
  else if (s == "crawl")
    out = Gait::kCrawl;
  else if (s == "trot")
    out = Gait::kTrot;
  else
    return false;
  return true;
}

const char* gaitName(Gait g) {
  switch (g) {
    case Gait::kStand:
      return "stand";
    case Gait::kCrawl:
      return "crawl";
    case Gait::kTrot:
      return "trot";
  }
  return "unknown";
}

OperatorCommand Scenario::commandAt(double t) const {
  OperatorCommand c{};
  for (const CommandEvent& e : events) {
    if (e.t > t) break;
    c = e.cmd;
  }
  c.stamp = t;
  return c;
}

std::array<double, 3> Scenario::forceAt(double t) const {
  std::array<double, 3> f{};
  for (const Push& p : pushes) {
    if (t >= p.t && t < p.t + p.duration) {
      for (int i = 0; i < 3; ++i)
        f[static_cast<std::size_t>(i)] += p.W_f[static_cast<std::size_t>(i)];
    }
  }
  return f;
}

bool parseScenario(const std::string& text, const std::string& name, Scenario& out,
                   std::string& error) {
  out = Scenario{};
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  OperatorCommand current{};
  double last_t = 0;
  auto fail = [&](const std::string& msg) {
    error = name + ":" + std::to_string(lineno) + ": " + msg;
    return false;
  };
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    if (word == "duration") {
      std::string v;
      double d = 0;
      if (!(ls >> v) || !toNumber(v, d) || !std::isfinite(d) || d <= 0)
        return fail("'duration' needs a finite number > 0, got '" + v + "'");
      out.duration = d;
    } else if (word == "terrain") {
      if (!(ls >> out.terrain)) return fail("'terrain' needs a spec");
    } else if (word == "at" || word == "push" || word == "impulse") {
      std::string ts;
      double t = 0;
      if (!(ls >> ts) || !toNumber(ts, t) || !std::isfinite(t) || t < 0)
        return fail("'" + word + "' needs a finite time >= 0, got '" + ts + "'");
      Push push;
      push.t = t;
      std::array<double, 3> p{};
      std::string kv;
      while (ls >> kv) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) return fail("expected key=value, got '" + kv + "'");
        const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
        if (word == "at" && key == "gait") {
          if (!parseGait(val, current.gait))
            return fail("unknown gait '" + val + "' (known: stand, crawl, trot)");
          continue;
        }
        if (word == "at" && key == "mode") {
          if (val == "none")
            current.mode = ModeRequest::kNone;
          else if (val == "standup")
            current.mode = ModeRequest::kStandUp;
          else if (val == "standdown")
            current.mode = ModeRequest::kStandDown;
          else if (val == "damp")
            current.mode = ModeRequest::kDamp;
          else
            return fail("unknown mode '" + val + "' (known: none, standup, standdown, damp)");
          continue;
        }
        double v = 0;
        if (!toNumber(val, v)) return fail("value of '" + key + "' is not a number: '" + val + "'");
        if (!std::isfinite(v)) return fail("value of '" + key + "' is not finite: '" + val + "'");
        const auto s = static_cast<Scalar>(v);
        if (word == "at") {
          if (key == "vx")
            current.vx = s;
          else if (key == "vy")
            current.vy = s;
          else if (key == "wz")
            current.wz = s;
          else if (key == "roll")
            current.roll = s;
          else if (key == "pitch")
            current.pitch = s;
          else if (key == "yaw")
            current.yaw = s;
          else if (key == "height") {
            if (v < 0) return fail("'height' must be >= 0 (0 = nominal)");
            current.height = s;
          } else
            return fail("unknown key '" + key +
                        "' (known: vx vy wz roll pitch yaw height gait mode)");
        } else if (word == "push") {
          if (key == "fx")
            push.W_f[0] = v;
          else if (key == "fy")
            push.W_f[1] = v;
          else if (key == "fz")
            push.W_f[2] = v;
          else if (key == "dur")
            push.duration = v;
          else
            return fail("unknown key '" + key + "' (known: fx fy fz dur)");
        } else {
          if (key == "px")
            p[0] = v;
          else if (key == "py")
            p[1] = v;
          else if (key == "pz")
            p[2] = v;
          else if (key == "dur")
            push.duration = v;
          else
            return fail("unknown key '" + key + "' (known: px py pz dur)");
        }
      }
      if (word == "at") {
        if (t < last_t) return fail("time " + ts + " is before the previous 'at' line");
        last_t = t;
        out.events.push_back({t, current});
      } else {
        if (!(push.duration > 0)) return fail("'dur' must be > 0");
        if (word == "impulse")
          for (int i = 0; i < 3; ++i)
            push.W_f[static_cast<std::size_t>(i)] = p[static_cast<std::size_t>(i)] / push.duration;
        out.pushes.push_back(push);
      }
    } else {
      return fail("unknown statement '" + word + "' (known: duration, terrain, at, push, impulse)");
    }
  }
  return true;
}

bool loadScenario(const std::string& path, Scenario& out, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "cannot open scenario file '" + path + "'";
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return parseScenario(ss.str(), path, out, error);
}

}  // namespace wbc::sim
