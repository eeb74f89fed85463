#include "quadruped_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace wbc::codegen {

namespace {

/// Collects urdfdom's console_bridge messages so that a parse failure becomes
/// one line of ours instead of urdfdom's multi-line chatter on stderr.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

Eigen::Isometry3d toIso(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Same conversion as DART's DartLoader (quaternion as parsed by urdfdom).
  const Eigen::Quaterniond quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  T.linear() = quat.toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

/// Removes the rounding noise of rpy -> quaternion -> matrix (cos(pi/2) = 6e-17,
/// 1 - 2 * 0.5000000000000001): entries within 1e-15 of 0 or +-1 become exact,
/// so the generated code drops those multiplications. The change (< 1e-15) is
/// far below any tolerance and keeps the matrix orthonormal to rounding.
double snap(double x) {
  constexpr double kTol = 1e-15;
  if (std::abs(x) < kTol) return 0.0;
  if (std::abs(x - 1.0) < kTol) return 1.0;
  if (std::abs(x + 1.0) < kTol) return -1.0;
  return x;
}

Eigen::Matrix3d snapRotation(const Eigen::Matrix3d& R) { return R.unaryExpr(&snap); }

std::string fmtVec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

}  // namespace

double QuadrupedModel::totalMass() const {
  double m = 0.0;
  for (const Body& b : bodies) m += b.mass;
  return m;
}

Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double q) {
  return Eigen::AngleAxisd(q, axis).toRotationMatrix();
}

QuadrupedModel loadQuadruped(const std::string& path, const LoadOptions& opt) {
  auto fail = [&](const std::string& msg) -> ModelError { return ModelError(path + ": " + msg); };

  {
    std::ifstream probe(path);
    if (!probe) throw fail("cannot open file");
  }

  // Well-formedness first: tinyxml2 names the line, urdfdom only says
  // "Error parsing Element".
  {
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
      throw fail(std::string("malformed XML: ") + doc.ErrorStr());
    }
  }

  // urdfdom reports malformed XML, missing links/joints and several roots
  // through console_bridge; capture its first error as the message.
  CaptureHandler handler;
  console_bridge::useOutputHandler(&handler);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  console_bridge::restorePreviousOutputHandler();
  if (!urdf) {
    std::string why = handler.first_error.empty() ? "not a valid URDF" : handler.first_error;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw fail("URDF parser: " + why);
  }

  QuadrupedModel model;
  model.file = path;
  model.robot_name = urdf->getName();

  // urdfdom silently keeps the last parent of a link that is the child of two
  // joints; that is a closed kinematic loop, which a tree model cannot express.
  {
    std::map<std::string, std::string> parent_joint_of;
    for (const auto& [jname, joint] : urdf->joints_) {
      auto [it, inserted] = parent_joint_of.emplace(joint->child_link_name, jname);
      if (!inserted) {
        throw fail("kinematic loop: link '" + joint->child_link_name +
                   "' is the child of both joint '" + it->second + "' and joint '" + jname + "'");
      }
    }
  }

  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) throw fail("no root link");

  // Validate every link's inertial block before anything uses it.
  for (const auto& [lname, link] : urdf->links_) {
    if (!link->inertial) continue;
    const urdf::Inertial& in = *link->inertial;
    const double vals[] = {in.mass, in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz};
    for (double v : vals) {
      if (!std::isfinite(v)) throw fail("link '" + lname + "': non-finite inertial value");
    }
    if (in.mass < 0.0) {
      std::ostringstream s;
      s << "link '" << lname << "': negative mass " << in.mass << " kg";
      throw fail(s.str());
    }
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    const double scale = std::max(std::abs(ev.maxCoeff()), std::numeric_limits<double>::min());
    if (ev.minCoeff() < -1e-9 * scale) {
      std::ostringstream s;
      s << "link '" << lname << "': inertia is not positive semi-definite (principal moments "
        << ev.transpose() << " kg m^2)";
      throw fail(s.str());
    }
    // Principal moments of a physical body obey a + b >= c for every pair.
    const double tol = 1e-9 * scale;
    if (ev(0) + ev(1) < ev(2) - tol) {
      std::ostringstream s;
      s << "link '" << lname << "': principal moments " << ev.transpose()
        << " kg m^2 violate the triangle inequality (placeholder inertia?)";
      if (opt.strict) throw fail(s.str() + " [--strict]");
      model.warnings.push_back(path + ": warning: " + s.str());
    }
  }

  // Walk the tree: fixed joints merge links into the current body, revolute
  // (and continuous) joints start a new body. Everything else is rejected.
  struct RawBody {
    Body body;
    int parent = -1;
    std::vector<int> children;
    // Inertia accumulated about the body origin in body axes, and first moment.
    double mass = 0.0;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  };
  std::vector<RawBody> raw;
  std::map<std::string, std::pair<int, Eigen::Isometry3d>>
      link_place;  // link -> (body, T_body_link)
  std::vector<std::string> leaf_links;
  std::vector<std::string> actuated;

  std::function<void(const urdf::LinkConstSharedPtr&, int, const Eigen::Isometry3d&)> visit =
      [&](const urdf::LinkConstSharedPtr& link, int body, const Eigen::Isometry3d& T_bl) {
        link_place[link->name] = {body, T_bl};
        RawBody& rb = raw[static_cast<size_t>(body)];
        rb.body.merged.push_back(link->name);
        if (link->inertial) {
          const urdf::Inertial& in = *link->inertial;
          const Eigen::Isometry3d T_bi = T_bl * toIso(in.origin);
          Eigen::Matrix3d I;
          I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          const Eigen::Matrix3d I_b = T_bi.linear() * I * T_bi.linear().transpose();
          const Eigen::Vector3d c = T_bi.translation();
          rb.mass += in.mass;
          rb.h += in.mass * c;
          rb.J +=
              I_b + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
        }
        if (link->child_joints.empty()) leaf_links.push_back(link->name);
        for (const urdf::JointSharedPtr& joint : link->child_joints) {
          const urdf::LinkConstSharedPtr child = urdf->getLink(joint->child_link_name);
          const Eigen::Isometry3d T_bj = T_bl * toIso(joint->parent_to_joint_origin_transform);
          switch (joint->type) {
            case urdf::Joint::FIXED:
              visit(child, body, T_bj);
              break;
            case urdf::Joint::REVOLUTE:
            case urdf::Joint::CONTINUOUS: {
              const Eigen::Vector3d a(joint->axis.x, joint->axis.y, joint->axis.z);
              if (!(a.norm() > 1e-12)) {
                throw fail("joint '" + joint->name + "': zero-length axis");
              }
              RawBody nb;
              nb.parent = body;
              nb.body.link = child->name;
              nb.body.joint = joint->name;
              nb.body.P_R_J = snapRotation(T_bj.linear());
              nb.body.P_p_J = T_bj.translation();
              nb.body.axis = (a / a.norm()).unaryExpr(&snap);
              nb.body.continuous = joint->type == urdf::Joint::CONTINUOUS;
              if (nb.body.continuous) {
                nb.body.q_min = -std::numeric_limits<double>::infinity();
                nb.body.q_max = std::numeric_limits<double>::infinity();
              } else {
                if (!joint->limits)
                  throw fail("joint '" + joint->name + "': revolute without <limit>");
                nb.body.q_min = joint->limits->lower;
                nb.body.q_max = joint->limits->upper;
                if (!(nb.body.q_min <= nb.body.q_max)) {
                  throw fail("joint '" + joint->name + "': lower limit above upper limit");
                }
              }
              nb.body.effort = joint->limits ? joint->limits->effort : 0.0;
              nb.body.velocity = joint->limits ? joint->limits->velocity : 0.0;
              if (!(nb.body.effort > 0.0) || !(nb.body.velocity > 0.0)) {
                throw fail("joint '" + joint->name +
                           "': needs <limit> with effort > 0 and velocity > 0");
              }
              raw.push_back(nb);
              const int id = static_cast<int>(raw.size()) - 1;
              raw[static_cast<size_t>(body)].children.push_back(id);
              actuated.push_back(joint->name);
              visit(child, id, Eigen::Isometry3d::Identity());
              break;
            }
            case urdf::Joint::PRISMATIC:
              throw fail("joint '" + joint->name +
                         "': type 'prismatic' is not supported (legs are HAA/HFE/KFE revolute)");
            case urdf::Joint::FLOATING:
              throw fail("joint '" + joint->name +
                         "': type 'floating' is not supported (the root link is the floating base;"
                         " remove the world link)");
            case urdf::Joint::PLANAR:
              throw fail("joint '" + joint->name + "': type 'planar' is not supported");
            default:
              throw fail("joint '" + joint->name + "': unknown joint type");
          }
        }
      };
  raw.emplace_back();
  raw[0].body.link = root->name;
  visit(root, 0, Eigen::Isometry3d::Identity());

  if (actuated.size() != 12) {
    std::ostringstream s;
    s << "found " << actuated.size() << " actuated joints";
    if (!actuated.empty()) {
      s << " (";
      for (size_t i = 0; i < actuated.size(); ++i) s << (i ? ", " : "") << actuated[i];
      s << ")";
    }
    s << "; the quadruped target needs exactly 12 (4 legs x HAA, HFE, KFE)";
    throw fail(s.str());
  }

  // Finish body inertias: about the com, in body axes.
  for (RawBody& rb : raw) {
    rb.body.mass = rb.mass;
    if (rb.mass > 0.0) {
      rb.body.com = rb.h / rb.mass;
      const Eigen::Vector3d c = rb.body.com;
      rb.body.I_com =
          rb.J - rb.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    } else {
      rb.body.I_com = rb.J;
    }
  }
  // A moving subtree without mass makes M singular.
  std::function<double(int)> subtree_mass = [&](int b) {
    double m = raw[static_cast<size_t>(b)].mass;
    for (int c : raw[static_cast<size_t>(b)].children) m += subtree_mass(c);
    return m;
  };
  for (size_t b = 1; b < raw.size(); ++b) {
    if (!(subtree_mass(static_cast<int>(b)) > 0.0)) {
      throw fail("joint '" + raw[b].body.joint + "': the subtree it moves (from link '" +
                 raw[b].body.link + "') has zero total mass, M would be singular");
    }
  }

  // Feet: given, or the leaf links that hang below an actuated joint.
  std::array<std::string, 4> feet = opt.feet;
  const bool detect = feet[0].empty();
  if (detect) {
    std::vector<std::string> cands;
    for (const std::string& l : leaf_links) {
      if (link_place.at(l).first != 0) cands.push_back(l);
    }
    if (cands.size() != 4) {
      std::ostringstream s;
      s << "cannot detect the feet: " << cands.size() << " leaf links below actuated joints (";
      for (size_t i = 0; i < cands.size(); ++i) s << (i ? ", " : "") << cands[i];
      s << "); give them with --feet LF,RF,LH,RH";
      throw fail(s.str());
    }
    for (int i = 0; i < 4; ++i) feet[static_cast<size_t>(i)] = cands[static_cast<size_t>(i)];
  }

  // Each foot's chain up to the root must be exactly 3 actuated joints.
  std::array<std::array<int, 3>, 4> chains{};
  std::array<Eigen::Vector3d, 4> hip_xy{};
  for (size_t f = 0; f < 4; ++f) {
    auto it = link_place.find(feet[f]);
    if (it == link_place.end()) throw fail("foot link '" + feet[f] + "' not found");
    std::vector<int> up;
    for (int b = it->second.first; b != 0; b = raw[static_cast<size_t>(b)].parent) up.push_back(b);
    if (up.size() != 3) {
      std::ostringstream s;
      s << "foot link '" << feet[f] << "': " << up.size()
        << " actuated joints between it and the root, expected 3 (HAA, HFE, KFE)";
      throw fail(s.str());
    }
    chains[f] = {up[2], up[1], up[0]};
    hip_xy[f] = raw[static_cast<size_t>(up[2])].body.P_p_J;
  }
  std::set<int> used;
  for (const auto& c : chains) used.insert(c.begin(), c.end());
  if (used.size() != 12) {
    throw fail("the four foot chains share joints (feet '" + feet[0] + "', '" + feet[1] + "', '" +
               feet[2] + "', '" + feet[3] + "' are not on four separate legs)");
  }
  // Legs are classified by the hip position at zero angles: LF front-left, etc.
  auto legOf = [](const Eigen::Vector3d& p) { return (p.x() > 0 ? 0 : 2) + (p.y() > 0 ? 0 : 1); };
  if (detect) {
    std::array<int, 4> order{-1, -1, -1, -1};
    for (size_t f = 0; f < 4; ++f) {
      const int leg = legOf(hip_xy[f]);
      if (order[static_cast<size_t>(leg)] >= 0) {
        throw fail("cannot order the detected feet by hip position; give --feet LF,RF,LH,RH");
      }
      order[static_cast<size_t>(leg)] = static_cast<int>(f);
    }
    auto feet0 = feet;
    auto chains0 = chains;
    for (size_t leg = 0; leg < 4; ++leg) {
      feet[leg] = feet0[static_cast<size_t>(order[leg])];
      chains[leg] = chains0[static_cast<size_t>(order[leg])];
    }
  } else {
    static const char* kLeg[] = {"LF", "RF", "LH", "RH"};
    for (size_t leg = 0; leg < 4; ++leg) {
      const Eigen::Vector3d p = raw[static_cast<size_t>(chains[leg][0])].body.P_p_J;
      if (legOf(p) != static_cast<int>(leg)) {
        model.warnings.push_back(path + ": warning: foot '" + feet[leg] + "' given as " +
                                 kLeg[leg] + " but its hip is at " + fmtVec(p) +
                                 " in the base frame");
      }
    }
  }

  model.feet = feet;
  model.bodies[0] = raw[0].body;
  for (size_t leg = 0; leg < 4; ++leg) {
    for (size_t j = 0; j < 3; ++j) {
      const RawBody& rb = raw[static_cast<size_t>(chains[leg][j])];
      // The leg chain must be serial: each joint's parent is the previous body.
      const int expect_parent = j == 0 ? 0 : chains[leg][j - 1];
      if (rb.parent != expect_parent)
        throw fail("joint '" + rb.body.joint + "': leg is not a serial chain");
      model.bodies[1 + 3 * leg + j] = rb.body;
    }
    const auto& place = link_place.at(feet[leg]);
    model.foot_in_body[leg] = place.second.translation();
  }
  return model;
}

}  // namespace wbc::codegen
