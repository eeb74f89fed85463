// sim_host — MuJoCo world construction and stepping (see world.hpp).
#include "world.hpp"

#include <stdlib.h>  // mkdtemp
#include <unistd.h>  // rmdir, unlink

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#ifndef WBC_ROBOTS_DIR
#define WBC_ROBOTS_DIR "robots"
#endif
#ifndef WBC_SHARED_MODELS_DIR
#define WBC_SHARED_MODELS_DIR ""
#endif

namespace wbc::sim {

namespace {

constexpr const char* kLegs[kSimFeet] = {"LF", "RF", "LH", "RH"};
constexpr const char* kJoints[3] = {"HAA", "HFE", "KFE"};
constexpr std::array<const char*, kSimJoints> kJointNames = {
    "LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
    "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

bool readFile(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

bool writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return static_cast<bool>(f);
}

/// A temp directory removed (with its files) on scope exit.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/wbc-sim-XXXXXX";
    if (mkdtemp(tmpl) != nullptr) path = tmpl;
  }
  ~TempDir() {
    if (!path.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  }
};

/// The URDF's root link: the first <link> that is no joint's child.
std::string rootLink(const std::string& urdf) {
  std::set<std::string> children;
  const std::regex child_re(R"(<child\s+link\s*=\s*"([^"]+)\")");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), child_re);
       it != std::sregex_iterator(); ++it)
    children.insert((*it)[1].str());
  const std::regex link_re(R"(<link\s+name\s*=\s*"([^"]+)\")");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), link_re);
       it != std::sregex_iterator(); ++it)
    if (!children.count((*it)[1].str())) return (*it)[1].str();
  return "";
}

/// Effort limit [N m] of joint `name` in the URDF text, or -1 if absent. The URDF
/// attribute `effort` only (as urdfdom and the code generator read it), not extensions
/// such as the published ANYmal B's `command_effort="40"` before its `effort="80"`.
double urdfEffort(const std::string& urdf, const std::string& name) {
  const std::string key = "<joint name=\"" + name + "\"";
  const auto start = urdf.find(key);
  if (start == std::string::npos) return -1;
  const auto end = urdf.find("</joint>", start);
  const std::string body =
      urdf.substr(start, end == std::string::npos ? std::string::npos : end - start);
  std::smatch m;
  if (!std::regex_search(body, m, std::regex(R"(\beffort\s*=\s*"([^"]+)\")"))) return -1;
  // The string must outlive `e`, which points into it (a temporary m[1].str() did not:
  // ASan, stack-use-after-scope).
  const std::string text = m[1].str();
  char* e = nullptr;
  const double v = std::strtod(text.c_str(), &e);
  return (e != nullptr && *e == '\0' && std::isfinite(v)) ? v : -1;
}

/// Inserts `what` after the first occurrence of `anchor` (false if absent).
bool insertAfter(std::string& s, const std::string& anchor, const std::string& what) {
  const auto p = s.find(anchor);
  if (p == std::string::npos) return false;
  s.insert(p + anchor.size(), what);
  return true;
}

bool insertBefore(std::string& s, const std::string& anchor, const std::string& what) {
  const auto p = s.rfind(anchor);
  if (p == std::string::npos) return false;
  s.insert(p, what);
  return true;
}

/// Published descriptions (issue 8) that have no robots/<name>/<name>.urdf: the
/// unmodified URDF under WBC_SHARED_MODELS_DIR (robots/CMakeLists.txt).
struct PublishedRobot {
  const char* name;
  const char* urdf;  ///< relative to WBC_SHARED_MODELS_DIR
};
constexpr PublishedRobot kPublished[] = {{"pub_hyq", "hyq/hyq.urdf"},
                                         {"pub_anymal_b", "anymal_b/anymal_b.urdf"}};

/// Removes every `<tag ...>...</tag>` element whose text contains `needle`
/// (all of them if `needle` is empty).
void stripElements(std::string& s, const std::string& tag, const std::string& needle) {
  const std::string open = "<" + tag;
  const std::string close = "</" + tag + ">";
  std::size_t pos = 0;
  while ((pos = s.find(open, pos)) != std::string::npos) {
    const char next = pos + open.size() < s.size() ? s[pos + open.size()] : '\0';
    if (next != ' ' && next != '>' && next != '\n' && next != '\t') {
      pos += open.size();
      continue;
    }
    const auto end = s.find(close, pos);
    if (end == std::string::npos) return;
    const auto stop = end + close.size();
    if (needle.empty() || s.substr(pos, stop - pos).find(needle) != std::string::npos) {
      s.erase(pos, stop - pos);
    } else {
      pos = stop;
    }
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The URDF names of the 12 leg joints, in kJointNames order, by the matching
/// rule: a revolute/continuous joint whose lower-cased name starts with the leg
/// prefix and '_' ("lf_", "rf_", "lh_", "rh_") and contains "haa", "hfe" or "kfe"
/// after it. Our LF_HAA and the published lf_haa_joint / LF_HAA both match. Each
/// slot must match exactly one joint. False with `error` otherwise.
bool matchLegJoints(const std::string& urdf, std::array<std::string, kSimJoints>& names,
                    std::string& error) {
  std::array<int, kSimJoints> count{};
  const std::regex joint_re(
      R"re(<joint\s+name\s*=\s*"([^"]+)"\s+type\s*=\s*"(revolute|continuous)")re");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint_re);
       it != std::sregex_iterator(); ++it) {
    const std::string n = (*it)[1].str();
    const std::string l = lower(n);
    for (int k = 0; k < kSimFeet; ++k) {
      if (l.rfind(lower(kLegs[k]) + "_", 0) != 0) continue;
      for (int j = 0; j < 3; ++j) {
        if (l.find(lower(kJoints[j]), 3) == std::string::npos) continue;
        const auto slot = static_cast<std::size_t>(3 * k + j);
        names[slot] = n;
        ++count[slot];
      }
    }
  }
  for (std::size_t i = 0; i < kSimJoints; ++i) {
    if (count[i] != 1) {
      error = std::string("URDF: ") + std::to_string(count[i]) + " joints match leg joint " +
              kJointNames[i] + " (rule: case-insensitive '<leg>_' prefix + haa/hfe/kfe)";
      return false;
    }
  }
  return true;
}

void quatMul(const double a[4], const double b[4], double out[4]) {
  double r[4];
  mju_mulQuat(r, a, b);
  for (int i = 0; i < 4; ++i) out[i] = r[i];
}

}  // namespace

const char* World::jointName(int i) { return kJointNames[static_cast<std::size_t>(i)]; }

std::unique_ptr<World> World::create(const WorldConfig& cfg, std::string& error) {
  // 1. Locate and read the URDF.
  std::string path = cfg.urdf;
  if (path.empty()) {
    const std::string dir = cfg.robots_dir.empty() ? WBC_ROBOTS_DIR : cfg.robots_dir;
    if (cfg.robot.empty() || cfg.robot.find('/') != std::string::npos) {
      error = "bad robot name '" + cfg.robot + "'";
      return nullptr;
    }
    path = dir + "/" + cfg.robot + "/" + cfg.robot + ".urdf";
    if (!std::filesystem::exists(path)) {
      for (const auto& p : kPublished)
        if (cfg.robot == p.name && std::string(WBC_SHARED_MODELS_DIR) != "")
          path = std::string(WBC_SHARED_MODELS_DIR) + "/" + p.urdf;
    }
    if (!std::filesystem::exists(path)) {
      std::string known;
      std::error_code ec;
      for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        const auto n = e.path().filename().string();
        if (std::filesystem::exists(e.path() / (n + ".urdf")))
          known += (known.empty() ? "" : ", ") + n;
      }
      error = "unknown robot '" + cfg.robot + "' (no " + path + "; known: " + known + ")";
      return nullptr;
    }
  }
  std::string urdf;
  if (!readFile(path, urdf)) {
    error = "cannot read URDF '" + path + "'";
    return nullptr;
  }
  const std::string root = rootLink(urdf);
  const auto robot_tag = urdf.find("<robot");
  const auto robot_tag_end = robot_tag == std::string::npos ? robot_tag : urdf.find('>', robot_tag);
  if (root.empty() || robot_tag_end == std::string::npos) {
    error = "URDF '" + path + "' has no <robot> element or no root link";
    return nullptr;
  }
  // Meshes are not part of the published descriptions (models/README.md): drop
  // the visual elements and the mesh collision geometries (so MuJoCo loads no
  // file), and the Gazebo extensions. No-op for this project's URDFs (no meshes).
  stripElements(urdf, "visual", "");
  stripElements(urdf, "collision", "<mesh");
  stripElements(urdf, "gazebo", "");
  std::array<std::string, kSimJoints> joint_names;
  if (!matchLegJoints(urdf, joint_names, error)) {
    error = "'" + path + "': " + error;
    return nullptr;
  }
  for (int i = 0; i < kSimJoints; ++i) {
    if (urdfEffort(urdf, joint_names[static_cast<std::size_t>(i)]) <= 0) {
      error = std::string("URDF '") + path + "': joint " +
              joint_names[static_cast<std::size_t>(i)] +
              " missing or without a positive effort limit";
      return nullptr;
    }
  }
  // 2. Free-floating copy -> MuJoCo -> MJCF text.
  TempDir tmp;
  if (tmp.path.empty()) {
    error = "cannot create a temp directory";
    return nullptr;
  }
  // balanceinertia: the physics needs physical inertias; MuJoCo replaces only a
  // body's diagonal that violates the triangle inequality (by its mean). This
  // project's URDFs have none (their MJCF is unchanged); the published ones have
  // placeholders (models/README.md), which the controller's model keeps as they are.
  std::string floating = urdf;
  floating.insert(robot_tag_end + 1,
                  "\n  <mujoco><compiler discardvisual=\"true\" fusestatic=\"false\" "
                  "balanceinertia=\"true\"/></mujoco>\n  <link name=\"world\"/>\n"
                  "  <joint name=\"floating_base\" type=\"floating\"><parent link=\"world\"/>"
                  "<child link=\"" +
                      root + "\"/><origin xyz=\"0 0 1\" rpy=\"0 0 0\"/></joint>\n");
  const std::string urdf_tmp = tmp.path + "/robot.urdf";
  const std::string mjcf_tmp = tmp.path + "/robot.xml";
  const std::string world_tmp = tmp.path + "/world.xml";
  char err[1024] = "";
  if (!writeFile(urdf_tmp, floating)) {
    error = "cannot write " + urdf_tmp;
    return nullptr;
  }
  mjModel* robot_model = mj_loadXML(urdf_tmp.c_str(), nullptr, err, sizeof(err));
  if (robot_model == nullptr) {
    error = "MuJoCo cannot compile URDF '" + path + "': " + err;
    return nullptr;
  }
  const int saved = mj_saveLastXML(mjcf_tmp.c_str(), robot_model, err, sizeof(err));
  mj_deleteModel(robot_model);
  std::string xml;
  if (!saved || !readFile(mjcf_tmp, xml)) {
    error = std::string("MuJoCo cannot save the robot as MJCF: ") + err;
    return nullptr;
  }

  // 3. Edit the MJCF.
  auto w = std::unique_ptr<World>(new World());
  w->terrain_ = std::make_unique<Terrain>(cfg.terrain, cfg.seed, cfg.friction);
  bool ok = !xml.empty();
  const auto comp = xml.find("<compiler");
  ok = ok && comp != std::string::npos;
  if (ok) {
    const auto comp_end = xml.find("/>", comp);
    xml.insert(comp_end, " inertiafromgeom=\"false\"");
    const auto line_end = xml.find('\n', comp);
    xml.insert(line_end + 1,
               "  <option timestep=\"" + num(cfg.timestep) +
                   "\" integrator=\"Euler\" solver=\"Newton\" iterations=\"" +
                   std::to_string(cfg.solver_iterations) + "\" tolerance=\"1e-10\" cone=\"" +
                   (cfg.elliptic_cone ? "elliptic" : "pyramidal") + "\" impratio=\"" +
                   num(cfg.impratio) + "\" noslip_iterations=\"" +
                   std::to_string(cfg.noslip_iterations) + "\" gravity=\"0 0 -9.81\"/>\n");
  }
  const std::regex size_re(R"(<size[^>]*/>)");
  xml = std::regex_replace(xml, size_re, "<size njmax=\"500\" nconmax=\"200\"/>",
                           std::regex_constants::format_first_only);
  const std::string geom_default =
      "<geom contype=\"2\" conaffinity=\"1\" condim=\"3\" friction=\"" + num(cfg.friction) +
      " 0.005 0.0001\" solref=\"" + num(cfg.solref_timeconst) + " 1\"/>";
  if (xml.find("<default/>") != std::string::npos) {
    xml.replace(xml.find("<default/>"), 10, "<default>" + geom_default + "</default>");
  } else {
    ok = ok && insertAfter(xml, "<default>", geom_default);
  }
  // IMU site at the URDF's imu_link (or the base origin).
  const std::regex imu_re("<body name=\"imu_link\"([^>]*?)/>");
  if (std::regex_search(xml, imu_re)) {
    xml = std::regex_replace(xml, imu_re,
                             "<body name=\"imu_link\"$1><site name=\"imu_site\"/></body>",
                             std::regex_constants::format_first_only);
  } else {
    std::smatch m;
    const std::regex base_re("<body name=\"" + root + "\"[^>]*>");
    if (std::regex_search(xml, m, base_re)) {
      xml.insert(static_cast<std::size_t>(m.position(0) + m.length(0)),
                 "<site name=\"imu_site\"/>");
    } else {
      ok = false;
    }
  }
  const std::string asset = w->terrain_->assetXml();
  if (!asset.empty())
    ok = ok && insertBefore(xml, "<worldbody>", "  <asset>\n" + asset + "  </asset>\n");
  ok = ok && insertAfter(xml, "<worldbody>\n",
                         "    <light pos=\"0 0 5\" dir=\"0 0 -1\" directional=\"true\"/>\n" +
                             w->terrain_->worldXml());
  std::string tail = "  <actuator>\n";
  for (int i = 0; i < kSimJoints; ++i) {
    const std::string n = joint_names[static_cast<std::size_t>(i)];
    const double eff = urdfEffort(urdf, n);
    tail += "    <motor name=\"" + std::string(kJointNames[static_cast<std::size_t>(i)]) +
            "\" joint=\"" + n + "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"" + num(-eff) +
            " " + num(eff) + "\"/>\n";
  }
  tail +=
      "  </actuator>\n  <sensor>\n    <framequat name=\"imu_quat\" objtype=\"site\" "
      "objname=\"imu_site\"/>\n"
      "    <gyro name=\"imu_gyro\" site=\"imu_site\"/>\n"
      "    <accelerometer name=\"imu_acc\" site=\"imu_site\"/>\n  </sensor>\n";
  ok = ok && insertBefore(xml, "</mujoco>", tail);
  if (!ok) {
    error = "unexpected MJCF layout from MuJoCo's URDF importer (" + path + ")";
    return nullptr;
  }
  w->mjcf_ = xml;

  // 4. Compile the world.
  if (!writeFile(world_tmp, xml)) {
    error = "cannot write " + world_tmp;
    return nullptr;
  }
  w->m_ = mj_loadXML(world_tmp.c_str(), nullptr, err, sizeof(err));
  if (w->m_ == nullptr) {
    error = "MuJoCo cannot compile the world built from '" + path + "': " + err;
    return nullptr;
  }
  w->d_ = mj_makeData(w->m_);
  mjModel* m = w->m_;

  // Name lookups.
  w->base_body_ = mj_name2id(m, mjOBJ_BODY, root.c_str());
  for (int i = 0; i < kSimJoints; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, joint_names[static_cast<std::size_t>(i)].c_str());
    if (j < 0 || m->jnt_type[j] != mjJNT_HINGE) {
      error = std::string("joint ") + joint_names[static_cast<std::size_t>(i)] +
              " is not a hinge in the model";
      return nullptr;
    }
    w->qpos_adr_[static_cast<std::size_t>(i)] = m->jnt_qposadr[j];
    w->dof_adr_[static_cast<std::size_t>(i)] = m->jnt_dofadr[j];
    w->effort_[static_cast<std::size_t>(i)] = m->actuator_ctrlrange[2 * i + 1];
  }
  for (int k = 0; k < kSimFeet; ++k) {
    const std::string& given = cfg.foot_bodies[static_cast<std::size_t>(k)];
    const std::string n = given.empty() ? std::string(kLegs[k]) + "_foot" : given;
    const int b = mj_name2id(m, mjOBJ_BODY, n.c_str());
    int g = -1;
    for (int gi = 0; gi < m->ngeom && b >= 0; ++gi)
      if (m->geom_bodyid[gi] == b) g = gi;
    if (b < 0 || g < 0) {
      error = "robot has no foot body '" + n + "' with a collision geometry";
      return nullptr;
    }
    w->foot_body_[static_cast<std::size_t>(k)] = b;
    w->foot_geom_[static_cast<std::size_t>(k)] = g;
  }
  for (int gi = 0; gi < m->ngeom; ++gi)
    if (m->geom_bodyid[gi] == w->base_body_) w->trunk_geom_ = gi;
  w->imu_site_ = mj_name2id(m, mjOBJ_SITE, "imu_site");
  w->sens_quat_ = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "imu_quat")];
  w->sens_gyro_ = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "imu_gyro")];
  w->sens_acc_ = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "imu_acc")];
  if (w->terrain_->hasHeightfield()) {
    const auto& hd = w->terrain_->hfieldData();
    for (std::size_t i = 0; i < hd.size(); ++i) m->hfield_data[i] = hd[i];
  }

  // Initial state: nominal joints, base level, lowest foot `spawn_clearance` above the terrain.
  mjData* d = w->d_;
  mj_resetData(m, d);
  for (int i = 0; i < kSimJoints; ++i)
    d->qpos[w->qpos_adr_[static_cast<std::size_t>(i)]] =
        cfg.has_q_init ? cfg.q_init[static_cast<std::size_t>(i)] : 0.0;
  d->qpos[0] = d->qpos[1] = 0;
  d->qpos[2] = 1.0;
  mj_kinematics(m, d);
  double lift = -1e9;
  for (int k = 0; k < kSimFeet; ++k) {
    const double* p = d->xpos + 3 * w->foot_body_[static_cast<std::size_t>(k)];
    const double r = m->geom_size[3 * w->foot_geom_[static_cast<std::size_t>(k)]];
    lift = std::max(lift, w->terrain_->height(p[0], p[1]) + r + cfg.spawn_clearance - p[2]);
  }
  d->qpos[2] += lift;
  mj_forward(m, d);
  // IMU mount: B_q_S = conj(W_q_B) * W_q_S.
  double qb_conj[4], qs[4];
  mju_negQuat(qb_conj, d->xquat + 4 * w->base_body_);
  mju_mat2Quat(qs, d->site_xmat + 9 * w->imu_site_);
  double bqs[4];
  quatMul(qb_conj, qs, bqs);
  for (int i = 0; i < 4; ++i) w->B_q_S_[static_cast<std::size_t>(i)] = bqs[i];
  return w;
}

World::~World() {
  if (d_ != nullptr) mj_deleteData(d_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

void World::setJointTorques(const std::array<double, kSimJoints>& tau) {
  for (int i = 0; i < kSimJoints; ++i) d_->ctrl[i] = tau[static_cast<std::size_t>(i)];
}

void World::setBaseForce(const std::array<double, 3>& W_f) {
  double* f = d_->xfrc_applied + 6 * base_body_;
  for (int i = 0; i < 3; ++i) f[i] = W_f[static_cast<std::size_t>(i)];
}

void World::step() {
  // Invariant: mj_step1 (or mj_forward) has run on the current state.
  mj_step2(m_, d_);
  captureContacts();  // forces of the step just taken
  mj_step1(m_, d_);   // positions, velocities, gyro/framequat of the new state
}

void World::captureContacts() {
  foot_force_ = {};
  foot_contact_ = {};
  trunk_contact_ = false;
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    int foot = -1;
    double sign = 1;  // contact force acts from geom1 on geom2 along the frame's x (normal)
    for (int k = 0; k < kSimFeet; ++k) {
      if (con.geom2 == foot_geom_[static_cast<std::size_t>(k)]) foot = k;
      if (con.geom1 == foot_geom_[static_cast<std::size_t>(k)]) {
        foot = k;
        sign = -1;
      }
    }
    if (con.geom1 == trunk_geom_ || con.geom2 == trunk_geom_) trunk_contact_ = true;
    if (foot < 0) continue;
    double f_c[6];
    mj_contactForce(m_, d_, c, f_c);
    // Contact frame rows are the axes (normal first); world force = frame^T * f.
    double f_w[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < 3; ++i) f_w[i] += con.frame[3 * r + i] * f_c[r];
    auto& acc = foot_force_[static_cast<std::size_t>(foot)];
    for (int i = 0; i < 3; ++i) acc[static_cast<std::size_t>(i)] += sign * f_w[i];
    if (f_c[0] > 1e-6) foot_contact_[static_cast<std::size_t>(foot)] = true;
  }
}

void World::imuRaw(double W_q_S[4], double S_omega[3], double S_acc[3]) const {
  for (int i = 0; i < 4; ++i) W_q_S[i] = d_->sensordata[sens_quat_ + i];
  for (int i = 0; i < 3; ++i) {
    S_omega[i] = d_->sensordata[sens_gyro_ + i];
    S_acc[i] = d_->sensordata[sens_acc_ + i];
  }
}

GroundTruth World::groundTruth() const {
  GroundTruth g;
  g.time = d_->time;
  const double* p = d_->xpos + 3 * base_body_;
  const double* q = d_->xquat + 4 * base_body_;
  const double* R = d_->xmat + 9 * base_body_;
  for (int i = 0; i < 3; ++i) g.W_p_base[static_cast<std::size_t>(i)] = p[i];
  for (int i = 0; i < 4; ++i) g.W_q_base[static_cast<std::size_t>(i)] = q[i];
  // Free joint: qvel[0..2] linear velocity in W, qvel[3..5] angular velocity in B.
  for (int i = 0; i < 3; ++i) g.W_v_base[static_cast<std::size_t>(i)] = d_->qvel[i];
  for (int i = 0; i < 3; ++i) {
    double s = 0;
    for (int j = 0; j < 3; ++j) s += R[3 * i + j] * d_->qvel[3 + j];
    g.W_omega_base[static_cast<std::size_t>(i)] = s;
  }
  // ZYX Euler angles from R (row-major).
  g.rpy[0] = std::atan2(R[7], R[8]);
  g.rpy[1] = std::asin(std::clamp(-R[6], -1.0, 1.0));
  g.rpy[2] = std::atan2(R[3], R[0]);
  g.tilt = std::acos(std::clamp(R[8], -1.0, 1.0));
  g.height = p[2] - terrain_->height(p[0], p[1]);
  for (int k = 0; k < kSimFeet; ++k) {
    const double* f = d_->xpos + 3 * foot_body_[static_cast<std::size_t>(k)];
    for (int i = 0; i < 3; ++i)
      g.W_p_foot[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = f[i];
  }
  double zf = 0;
  int nc = 0;
  for (int k = 0; k < kSimFeet; ++k) {
    if (foot_contact_[static_cast<std::size_t>(k)]) {
      zf += g.W_p_foot[static_cast<std::size_t>(k)][2];
      ++nc;
    }
  }
  g.height_feet = nc > 0 ? p[2] - zf / nc : std::numeric_limits<double>::quiet_NaN();
  g.W_f_foot = foot_force_;
  g.contact = foot_contact_;
  g.trunk_contact = trunk_contact_;
  // subtree_com of the base body: the free-floating robot's whole CoM (mj_comPos).
  const double* c = d_->subtree_com + 3 * base_body_;
  for (int i = 0; i < 3; ++i) g.W_p_com[static_cast<std::size_t>(i)] = c[i];
  return g;
}

void World::refresh() {
  mj_forward(m_, d_);
  captureContacts();
}

void World::setBaseState(const std::array<double, 3>& W_p, const std::array<double, 4>& W_q,
                         const std::array<double, 3>& W_v, const std::array<double, 3>& B_omega) {
  for (int i = 0; i < 3; ++i) d_->qpos[i] = W_p[static_cast<std::size_t>(i)];
  for (int i = 0; i < 4; ++i) d_->qpos[3 + i] = W_q[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i) d_->qvel[i] = W_v[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i) d_->qvel[3 + i] = B_omega[static_cast<std::size_t>(i)];
  refresh();
}

void World::setJointState(const std::array<double, kSimJoints>& q,
                          const std::array<double, kSimJoints>& qd) {
  for (int i = 0; i < kSimJoints; ++i) {
    d_->qpos[qpos_adr_[static_cast<std::size_t>(i)]] = q[static_cast<std::size_t>(i)];
    d_->qvel[dof_adr_[static_cast<std::size_t>(i)]] = qd[static_cast<std::size_t>(i)];
  }
  refresh();
}

}  // namespace wbc::sim
