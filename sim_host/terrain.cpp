// sim_host — terrains (see terrain.hpp for the spec syntax).
#include "terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

namespace wbc::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Splits "a,b,c" into numbers; false if any field is not a finite number.
bool parseNumbers(const std::string& s, std::vector<double>& out) {
  out.clear();
  if (s.empty()) return false;
  std::stringstream ss(s);
  std::string field;
  while (std::getline(ss, field, ',')) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || end == field.c_str() || *end != '\0' || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return !out.empty();
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

}  // namespace

bool parseTerrain(const std::string& text, TerrainSpec& out, std::string& error) {
  out = TerrainSpec{};
  out.text = text;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string args = colon == std::string::npos ? "" : text.substr(colon + 1);
  std::vector<double> v;
  auto bad = [&](const char* usage) {
    error = "bad terrain '" + text + "': expected " + usage;
    return false;
  };
  if (kind == "flat") {
    if (colon != std::string::npos) return bad("'flat' (no arguments)");
    out.type = TerrainType::kFlat;
    return true;
  }
  if (kind == "slope") {
    if (!parseNumbers(args, v) || v.size() != 1 || std::abs(v[0]) >= 60)
      return bad("slope:DEG with |DEG| < 60");
    out.type = TerrainType::kSlope;
    out.slope_rad = v[0] * kPi / 180.0;
    return true;
  }
  if (kind == "heightfield") {
    if (!parseNumbers(args, v) || v.size() < 2 || v.size() > 3 || v[0] < 0 || v[0] > 1 ||
        v[1] < 0.01 || v[1] > 1)
      return bad("heightfield:AMP,RES[,SEED] with 0 <= AMP <= 1 m, 0.01 <= RES <= 1 m");
    out.type = TerrainType::kHeightfield;
    out.amplitude = v[0];
    out.resolution = v[1];
    if (v.size() == 3) {
      if (v[2] < 0 || v[2] != std::floor(v[2])) return bad("an integer SEED >= 0");
      out.has_seed = true;
      out.seed = static_cast<std::uint64_t>(v[2]);
    }
    return true;
  }
  if (kind == "steps") {
    if (!parseNumbers(args, v) || v.size() < 2 || v.size() > 3 || v[0] <= 0 || v[0] > 0.5 ||
        v[1] < 0.05 || v[1] > 5)
      return bad("steps:H,W[,N] with 0 < H <= 0.5 m, 0.05 <= W <= 5 m, 1 <= N <= 100");
    out.type = TerrainType::kSteps;
    out.step_height = v[0];
    out.step_width = v[1];
    if (v.size() == 3) {
      if (v[2] < 1 || v[2] > 100 || v[2] != std::floor(v[2])) return bad("1 <= N <= 100");
      out.step_count = static_cast<int>(v[2]);
    }
    return true;
  }
  if (kind == "boxes") {
    if (!parseNumbers(args, v) || v.size() > 3 || v[0] <= 0 || v[0] > 0.5)
      return bad("boxes:HMAX[,SIZE[,SEED]] with 0 < HMAX <= 0.5 m, 0.05 <= SIZE <= 2 m");
    out.type = TerrainType::kBoxes;
    out.amplitude = v[0];
    if (v.size() >= 2) {
      if (v[1] < 0.05 || v[1] > 2) return bad("0.05 <= SIZE <= 2 m");
      out.box_size = v[1];
    }
    if (v.size() == 3) {
      if (v[2] < 0 || v[2] != std::floor(v[2])) return bad("an integer SEED >= 0");
      out.has_seed = true;
      out.seed = static_cast<std::uint64_t>(v[2]);
    }
    return true;
  }
  if (kind == "step") {
    if (!parseNumbers(args, v) || v.size() > 2 || v[0] == 0 || std::abs(v[0]) > 0.5 ||
        (v.size() == 2 && (v[1] < 0.2 || v[1] > 9)))
      return bad("step:H[,X0] with 0 < |H| <= 0.5 m, 0.2 <= X0 <= 9 m");
    out.type = TerrainType::kStep;
    out.step_height = v[0];
    if (v.size() == 2) out.x0 = v[1];
    return true;
  }
  if (kind == "ramp") {
    if (!parseNumbers(args, v) || v.size() > 3 || v[0] == 0 || std::abs(v[0]) >= 45 ||
        (v.size() >= 2 && (v[1] < 0.2 || v[1] > 9)) || (v.size() == 3 && (v[2] < 0.5 || v[2] > 20)))
      return bad("ramp:DEG[,X0[,LEN]] with 0 < |DEG| < 45, 0.2 <= X0 <= 9 m, 0.5 <= LEN <= 20 m");
    out.type = TerrainType::kRamp;
    out.slope_rad = v[0] * kPi / 180.0;
    out.x0 = v.size() >= 2 ? v[1] : 0.8;
    if (v.size() == 3) out.run = v[2];
    return true;
  }
  error = "unknown terrain '" + text +
          "' (known: flat, slope:DEG, heightfield:AMP,RES[,SEED], steps:H,W[,N], "
          "boxes:HMAX[,SIZE[,SEED]], step:H[,X0], ramp:DEG[,X0[,LEN]])";
  return false;
}

Terrain::Terrain(const TerrainSpec& spec, std::uint64_t run_seed, double friction)
    : spec_(spec), friction_(friction) {
  // Own RNG stream for the terrain, independent of the sensor-noise stream.
  std::mt19937_64 rng((spec.has_seed ? spec.seed : run_seed) ^ 0x7e44a1d5c0ffee11ull);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  if (spec_.type == TerrainType::kHeightfield) {
    n_ = static_cast<int>(std::lround(2 * half_ / spec_.resolution)) + 1;
    hdata_.assign(static_cast<std::size_t>(n_) * n_, 0.0f);
    for (int r = 0; r < n_; ++r) {
      for (int c = 0; c < n_; ++c) {
        const double x = -half_ + 2 * half_ * c / (n_ - 1);
        const double y = -half_ + 2 * half_ * r / (n_ - 1);
        double h = uni(rng);
        // Flat (and at its lowest) around the spawn point, blending to random by 1.2 m.
        const double d = std::hypot(x, y);
        const double w = std::clamp((d - 0.8) / 0.4, 0.0, 1.0);
        hdata_[static_cast<std::size_t>(r) * n_ + c] = static_cast<float>(w * h);
      }
    }
  } else if (spec_.type == TerrainType::kBoxes) {
    bx_ = static_cast<int>(std::floor(8.0 / spec_.box_size));
    by_ = static_cast<int>(std::floor(4.0 / spec_.box_size));
    box_h_.resize(static_cast<std::size_t>(bx_) * by_);
    for (double& h : box_h_) h = spec_.amplitude * uni(rng);
  }
}

std::string Terrain::assetXml() const {
  if (spec_.type != TerrainType::kHeightfield) return "";
  // size = (radius_x, radius_y, elevation_z, base_z); elevation data set after compiling.
  const double zmax = std::max(spec_.amplitude, 1e-4);
  return "    <hfield name=\"terrain_hf\" nrow=\"" + std::to_string(n_) + "\" ncol=\"" +
         std::to_string(n_) + "\" size=\"" + num(half_) + " " + num(half_) + " " + num(zmax) +
         " 0.1\"/>\n";
}

std::string Terrain::worldXml() const {
  const std::string common = " contype=\"1\" conaffinity=\"2\" condim=\"3\" friction=\"" +
                             num(friction_) + " 0.005 0.0001\"";
  const std::string plane = "    <geom name=\"floor\" type=\"plane\" size=\"0 0 0.05\"" + common;
  std::string xml;
  switch (spec_.type) {
    case TerrainType::kFlat:
      xml = plane + "/>\n";
      break;
    case TerrainType::kSlope:
      // A plane rotated about y by -slope: normal (-sin a, 0, cos a), z = x tan a.
      xml = plane + " euler=\"0 " + num(-spec_.slope_rad) + " 0\"/>\n";
      break;
    case TerrainType::kHeightfield:
      xml = "    <geom name=\"terrain\" type=\"hfield\" hfield=\"terrain_hf\"" + common + "/>\n";
      break;
    case TerrainType::kSteps: {
      xml = plane + "/>\n";
      const double x0 = 1.0, hw = 3.0;
      for (int k = 0; k <= spec_.step_count; ++k) {
        const bool landing = k == spec_.step_count;
        const double len = landing ? 3.0 : spec_.step_width;
        const double top = spec_.step_height * (landing ? spec_.step_count : k + 1);
        const double xc = x0 + spec_.step_width * k + len / 2;
        xml += "    <geom name=\"step" + std::to_string(k) + "\" type=\"box\" size=\"" +
               num(len / 2) + " " + num(hw) + " " + num(top / 2) + "\" pos=\"" + num(xc) + " 0 " +
               num(top / 2) + "\"" + common + "/>\n";
      }
      break;
    }
    case TerrainType::kStep: {
      // Up: a block of height H from X0 on. Down: a platform of |H| up to X0 (the floor
      // plane is the lower level).
      xml = plane + "/>\n";
      const double h = std::abs(spec_.step_height), len = 10.0;
      const double xc = spec_.step_height > 0 ? spec_.x0 + len / 2 : spec_.x0 - len / 2;
      xml += "    <geom name=\"step\" type=\"box\" size=\"" + num(len / 2) + " 3 " + num(h / 2) +
             "\" pos=\"" + num(xc) + " 0 " + num(h / 2) + "\"" + common + "/>\n";
      break;
    }
    case TerrainType::kRamp: {
      // Upper level H = LEN tan|a| on the high side, the floor plane on the low side, and the
      // incline as a thick box whose top face runs from (X0, z0) to (X0 + LEN, z1).
      xml = plane + "/>\n";
      const double a = spec_.slope_rad, H = spec_.run * std::tan(std::abs(a)), len = 10.0;
      const double x1 = spec_.x0 + spec_.run;
      const double xc_plat = a > 0 ? x1 + len / 2 : spec_.x0 - len / 2;
      xml += "    <geom name=\"ramp_top\" type=\"box\" size=\"" + num(len / 2) + " 3 " +
             num(H / 2) + "\" pos=\"" + num(xc_plat) + " 0 " + num(H / 2) + "\"" + common + "/>\n";
      const double half_len = spec_.run / std::cos(a) / 2, half_t = 0.05;
      // Box centre: midpoint of the top face moved half a thickness along -normal.
      const double xm = spec_.x0 + spec_.run / 2, zm = H / 2;
      const double nx = -std::sin(a), nz = std::cos(a);  // normal of z = x tan(a)
      xml += "    <geom name=\"ramp\" type=\"box\" size=\"" + num(half_len) + " 3 " + num(half_t) +
             "\" pos=\"" + num(xm - half_t * nx) + " 0 " + num(zm - half_t * nz) + "\" euler=\"0 " +
             num(-a) + " 0\"" + common + "/>\n";
      break;
    }
    case TerrainType::kBoxes: {
      xml = plane + "/>\n";
      const double s = spec_.box_size;
      for (int j = 0; j < by_; ++j) {
        for (int i = 0; i < bx_; ++i) {
          const double h = box_h_[static_cast<std::size_t>(j) * bx_ + i];
          if (h < 1e-3) continue;
          const double xc = 1.0 + s * (i + 0.5), yc = -2.0 + s * (j + 0.5);
          xml += "    <geom name=\"box" + std::to_string(j * bx_ + i) + "\" type=\"box\" size=\"" +
                 num(s / 2) + " " + num(s / 2) + " " + num(h / 2) + "\" pos=\"" + num(xc) + " " +
                 num(yc) + " " + num(h / 2) + "\"" + common + "/>\n";
        }
      }
      break;
    }
  }
  return xml;
}

double Terrain::height(double x, double y) const {
  switch (spec_.type) {
    case TerrainType::kFlat:
      return 0;
    case TerrainType::kSlope:
      return x * std::tan(spec_.slope_rad);
    case TerrainType::kHeightfield: {
      const double step = 2 * half_ / (n_ - 1);
      const double u = std::clamp((x + half_) / step, 0.0, n_ - 1.0);
      const double w = std::clamp((y + half_) / step, 0.0, n_ - 1.0);
      const int c = std::min(static_cast<int>(u), n_ - 2),
                r = std::min(static_cast<int>(w), n_ - 2);
      const double fu = u - c, fw = w - r;
      auto at = [&](int rr, int cc) {
        return static_cast<double>(hdata_[static_cast<std::size_t>(rr) * n_ + cc]);
      };
      // Two triangles per cell split along the (r, c)-(r+1, c+1) diagonal, as MuJoCo's
      // heightfield prisms are.
      const double z =
          fu >= fw
              ? at(r, c) + fu * (at(r, c + 1) - at(r, c)) + fw * (at(r + 1, c + 1) - at(r, c + 1))
              : at(r, c) + fw * (at(r + 1, c) - at(r, c)) + fu * (at(r + 1, c + 1) - at(r + 1, c));
      return z * std::max(spec_.amplitude, 1e-4);
    }
    case TerrainType::kSteps: {
      const double k = std::floor((x - 1.0) / spec_.step_width);
      if (k < 0 || x > 1.0 + spec_.step_width * spec_.step_count + 3.0) return 0;
      return spec_.step_height * std::min(k + 1, static_cast<double>(spec_.step_count));
    }
    case TerrainType::kStep: {
      const double h = std::abs(spec_.step_height);
      const bool upper = spec_.step_height > 0 ? x >= spec_.x0 : x < spec_.x0;
      return upper && std::abs(y) <= 3 ? h : 0;
    }
    case TerrainType::kRamp: {
      if (std::abs(y) > 3) return 0;
      const double a = spec_.slope_rad, H = spec_.run * std::tan(std::abs(a));
      const double u = std::clamp((x - spec_.x0) / spec_.run, 0.0, 1.0);
      return a > 0 ? H * u : H * (1 - u);
    }
    case TerrainType::kBoxes: {
      const double s = spec_.box_size;
      const int i = static_cast<int>(std::floor((x - 1.0) / s));
      const int j = static_cast<int>(std::floor((y + 2.0) / s));
      if (i < 0 || j < 0 || i >= bx_ || j >= by_) return 0;
      return box_h_[static_cast<std::size_t>(j) * bx_ + i];
    }
  }
  return 0;
}

}  // namespace wbc::sim
