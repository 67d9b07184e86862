#include "geometry/arm.h"

#include <ceres/ceres.h>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "geometry/overloaded.h"

namespace betty::geometry {

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

namespace {

using detail::Overloaded;

bool has_limits(const ArmJoint& j) {
  return j.type != JointType::kContinuous;
}

// URDF's cylinders lie along their frame's z, betty's along x: the betty shape frame S sits in
// the URDF geometry frame C turned by -90 degrees about y, which takes S's x onto C's z.
Eigen::Isometry3d urdf_cylinder_to_betty() {
  Eigen::Isometry3d X_CS = Eigen::Isometry3d::Identity();
  X_CS.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return X_CS;
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

// urdfdom reports through console_bridge, whose output handler is one per process: while a file
// is parsed its messages are collected here (and never reach the console), under a lock.
class Capture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR &&
        std::find(errors.begin(), errors.end(), text) == errors.end())
      errors.push_back(text);
  }
  std::vector<std::string> errors;
};
std::mutex console_bridge_lock;

urdf::ModelInterfaceSharedPtr parse_capturing(const std::string& text,
                                              std::vector<std::string>& errors) {
  std::lock_guard<std::mutex> guard(console_bridge_lock);
  Capture capture;
  {
    // The previous handler and level come back however the parse ends.
    struct Restore {
      console_bridge::LogLevel level = console_bridge::getLogLevel();
      ~Restore() {
        console_bridge::setLogLevel(level);
        console_bridge::restorePreviousOutputHandler();
      }
    } restore;
    console_bridge::useOutputHandler(&capture);
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
    try {
      urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
      errors = std::move(capture.errors);
      return model;
    } catch (const std::exception& e) {
      capture.errors.push_back(e.what());
    }
  }
  errors = std::move(capture.errors);
  return nullptr;
}

// The reader of one URDF text: its messages name the file and, where the element is known, its
// line and column.
class UrdfReader {
 public:
  UrdfReader(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  Arm read(const ArmOptions& options) {
    TiXmlDocument xml;
    xml.Parse(text_.c_str());
    if (xml.Error())
      throw ArmError(file_ + ":" + std::to_string(xml.ErrorRow()) + ":" +
                     std::to_string(xml.ErrorCol()) + ": error: malformed XML: " + xml.ErrorDesc());
    std::vector<std::string> errors;
    urdf::ModelInterfaceSharedPtr model = parse_capturing(text_, errors);
    // urdfdom drops what it cannot read (an unknown geometry) with only a message: any error
    // message makes the file unusable, never a quietly smaller robot.
    if (!model || !errors.empty()) {
      std::string what;
      for (const std::string& e : errors) what += (what.empty() ? "" : "; ") + e;
      if (what.empty()) what = "urdfdom could not read it";
      throw ArmError(where_named(errors) + ": error: not a usable URDF: " + what);
    }
    model_ = model.get();
    return build(options);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ArmError(file_ + ": error: " + what);
  }
  [[noreturn]] void fail_at(const char* element, const std::string& name,
                            const std::string& what) const {
    throw ArmError(where(element, name) + ": error: " + what);
  }

  // file:line:column of the element <element name="name" ...>, or the file alone.
  std::string where(const char* element, const std::string& name) const {
    static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
    const std::string quoted = std::regex_replace(name, special, R"(\$&)");
    const std::regex re(std::string("<") + element + R"(\b[^>]*\bname\s*=\s*["'])" + quoted +
                        R"(["'])");
    std::smatch m;
    if (!std::regex_search(text_, m, re)) return file_;
    const size_t at = m.position(0);
    const size_t line = 1 + std::count(text_.begin(), text_.begin() + at, '\n');
    const size_t line_start = text_.rfind('\n', at);
    const size_t column = line_start == std::string::npos ? at + 1 : at - line_start;
    return file_ + ":" + std::to_string(line) + ":" + std::to_string(column);
  }

  // Where the first element that urdfdom's messages name ("Joint [elbow] ...", "child link [c] of
  // joint [j]") is declared.
  std::string where_named(const std::vector<std::string>& messages) const {
    static const std::regex named(R"((link|joint)\s*\[([^\]]*)\])", std::regex::icase);
    for (const std::string& message : messages) {
      for (auto it = std::sregex_iterator(message.begin(), message.end(), named);
           it != std::sregex_iterator(); ++it) {
        std::string kind = (*it)[1];
        std::transform(kind.begin(), kind.end(), kind.begin(), ::tolower);
        const std::string at = where(kind.c_str(), (*it)[2]);
        if (at != file_) return at;
      }
    }
    return file_;
  }

  std::string link_names() const {
    std::vector<urdf::LinkSharedPtr> links;
    model_->getLinks(links);
    std::vector<std::string> names;
    for (const auto& l : links) names.push_back(l->name);
    std::sort(names.begin(), names.end());
    std::string out;
    for (size_t i = 0; i < names.size() && i < 12; ++i) out += (i ? ", " : "") + names[i];
    if (names.size() > 12) out += ", ...";
    return out;
  }

  urdf::LinkConstSharedPtr link(const std::string& name, const char* role) const {
    urdf::LinkConstSharedPtr l = model_->getLink(name);
    if (!l)
      fail("no link named '" + name + "' for the " + role + " (the links: " + link_names() + ")");
    return l;
  }

  // Every leaf below `l` (l itself if it has no children).
  static void leaves(const urdf::LinkConstSharedPtr& l, std::vector<std::string>& out) {
    if (l->child_links.empty()) out.push_back(l->name);
    for (const auto& c : l->child_links) leaves(c, out);
  }

  Arm build(const ArmOptions& options) {
    const urdf::LinkConstSharedPtr base =
        options.base_link.empty() ? model_->getRoot() : link(options.base_link, "base");
    if (!base) fail("the URDF has no root link");
    urdf::LinkConstSharedPtr gripper;
    if (options.gripper_link.empty()) {
      std::vector<std::string> ends;
      leaves(base, ends);
      if (ends.size() != 1) {
        std::string list;
        for (const std::string& e : ends) list += (list.empty() ? "" : ", ") + e;
        fail("the links below the base link " + base->name + " end in " +
             std::to_string(ends.size()) + " leaves (" + list + "): name the gripper link");
      }
      gripper = model_->getLink(ends.front());
    } else {
      gripper = link(options.gripper_link, "gripper");
    }
    // The path from the base down to the gripper.
    std::vector<urdf::LinkConstSharedPtr> path{gripper};
    while (path.back() != base) {
      urdf::LinkConstSharedPtr parent = path.back()->getParent();
      if (!parent)
        fail("the gripper link " + gripper->name + " is not below the base link " + base->name);
      path.push_back(parent);
    }
    std::reverse(path.begin(), path.end());
    for (const auto& l : path) on_path_.insert(l->name);

    arm_.name = model_->getName();
    arm_.source = file_;
    arm_.X_WB = options.X_WB;
    arm_.links.push_back(base->name);
    // X_CL: the URDF link's frame in the frame of the arm link it is folded into.
    Eigen::Isometry3d X_CL = Eigen::Isometry3d::Identity();
    add_link(*base, X_CL);
    for (size_t k = 1; k < path.size(); ++k) {
      const urdf::Joint& j = *path[k]->parent_joint;
      const Eigen::Isometry3d X_origin = to_eigen(j.parent_to_joint_origin_transform);
      if (j.type == urdf::Joint::FIXED) {
        X_CL = X_CL * X_origin;
      } else {
        arm_.joints.push_back(joint(j, X_CL * X_origin));
        arm_.links.push_back(path[k]->name);
        X_CL = Eigen::Isometry3d::Identity();
      }
      add_link(*path[k], X_CL);
    }
    if (arm_.joints.empty())
      fail("no moving joint between the base link " + base->name + " and the gripper link " +
           gripper->name);
    arm_.gripper.name = gripper->name;
    arm_.gripper.link = static_cast<int>(arm_.links.size()) - 1;
    arm_.gripper.X_LG = X_CL * options.X_LG;
    arm_.gripper.approach_G = options.approach_G;
    validate(arm_);
    return std::move(arm_);
  }

  ArmJoint joint(const urdf::Joint& j, const Eigen::Isometry3d& X_PJ) const {
    ArmJoint out;
    out.name = j.name;
    out.X_PJ = X_PJ;
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
        out.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        out.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
      default:
        fail_at("joint", j.name,
                "joint " + j.name + " is " +
                    (j.type == urdf::Joint::FLOATING ? "floating"
                     : j.type == urdf::Joint::PLANAR ? "planar"
                                                     : "of an unknown type") +
                    ": an arm's joints are revolute, continuous, prismatic or fixed");
    }
    if (j.mimic) fail_at("joint", j.name, "joint " + j.name + " mimics another: not supported");
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-9)) fail_at("joint", j.name, "joint " + j.name + " has a zero axis");
    out.axis = axis.normalized();
    if (has_limits(out)) {
      if (!j.limits)
        fail_at("joint", j.name,
                "joint " + j.name + " (" + joint_type_name(out.type) +
                    ") has no limits: give <limit lower=... upper=.../>");
      if (!(j.limits->lower < j.limits->upper))
        fail_at("joint", j.name,
                "joint " + j.name + " has limits [" + std::to_string(j.limits->lower) + ", " +
                    std::to_string(j.limits->upper) +
                    "] that leave it no motion: give lower < upper (a joint that does not "
                    "move is a fixed one)");
      out.lower = j.limits->lower;
      out.upper = j.limits->upper;
    }
    return out;
  }

  // The collision shapes of URDF link l, whose frame is X_CL in the current arm link's, and of
  // every link hanging off it by fixed joints (they move with it).
  void add_link(const urdf::Link& l, const Eigen::Isometry3d& X_CL) {
    const int at = static_cast<int>(arm_.links.size()) - 1;
    for (const auto& c : l.collision_array) {
      if (!c || !c->geometry)
        fail_at("link", l.name, "link " + l.name + " has a collision element without geometry");
      const urdf::Geometry& g = *c->geometry;
      Eigen::Isometry3d X_LS = X_CL * to_eigen(c->origin);
      Shape shape;
      switch (g.type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(g);
          shape = Box{Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)};
          break;
        }
        case urdf::Geometry::SPHERE:
          shape = Sphere{static_cast<const urdf::Sphere&>(g).radius};
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(g);
          shape = Cylinder{cyl.radius, cyl.length};
          X_LS = X_LS * urdf_cylinder_to_betty();
          break;
        }
        case urdf::Geometry::MESH:
          fail_at("link", l.name,
                  "link " + l.name + " has mesh collision geometry (" +
                      static_cast<const urdf::Mesh&>(g).filename +
                      "): not supported by the URDF reader yet; give boxes, spheres or cylinders");
        default:
          fail_at("link", l.name, "link " + l.name + " has a collision geometry of unknown type");
      }
      arm_.shapes.push_back({at, std::move(shape), X_LS});
    }
    for (const auto& j : l.child_joints) {
      if (on_path_.count(j->child_link_name)) continue;
      if (j->type != urdf::Joint::FIXED)
        fail_at("joint", j->name,
                "joint " + j->name + " joins link " + j->child_link_name + " to link " + l.name +
                    " and moves: the links from the base to the gripper must be a serial chain, "
                    "and only fixed joints may branch off it or follow the gripper link");
      add_link(*model_->getLink(j->child_link_name),
               X_CL * to_eigen(j->parent_to_joint_origin_transform));
    }
  }

  const std::string& text_;
  const std::string& file_;
  const urdf::ModelInterface* model_ = nullptr;
  std::set<std::string> on_path_;
  Arm arm_;
};

}  // namespace

void validate(const Arm& arm) {
  const std::string who = (arm.source.empty() ? "arm " + arm.name : arm.source) + ": error: ";
  auto fail = [&](const std::string& what) { throw ArmError(who + what); };
  if (arm.links.size() != arm.joints.size() + 1)
    fail(std::to_string(arm.links.size()) + " links for " + std::to_string(arm.joints.size()) +
         " joints (a chain has one link more than joints)");
  for (const ArmJoint& j : arm.joints) {
    if (std::abs(j.axis.norm() - 1) > 1e-6)
      fail("joint " + j.name + "'s axis is not a unit vector");
    if (has_limits(j) && !(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower < j.upper))
      fail("joint " + j.name + " needs finite limits lower < upper");
    if (!has_limits(j) && (std::isfinite(j.lower) || std::isfinite(j.upper)))
      fail("joint " + j.name + " is continuous and has limits");
  }
  for (const LinkShape& s : arm.shapes) {
    if (s.link < 0 || s.link >= static_cast<int>(arm.links.size()))
      fail("a shape on link " + std::to_string(s.link) + ", which does not exist");
    const bool positive =
        std::visit(Overloaded{[](const Box& b) { return (b.size.array() > 0).all(); },
                              [](const Sphere& s) { return s.radius > 0; },
                              [](const Cylinder& c) { return c.radius > 0 && c.length > 0; },
                              [](const Capsule& c) { return c.radius > 0 && c.length >= 0; },
                              [](const Mesh& m) { return !m.triangles.empty(); }},
                   s.shape);
    if (!positive)
      fail("a " + std::string(shape_kind(s.shape)) + " on link " + arm.links[s.link] +
           " has a size that is not positive");
  }
  if (arm.gripper.link < 0 || arm.gripper.link >= static_cast<int>(arm.links.size()))
    fail("the gripper is on link " + std::to_string(arm.gripper.link) + ", which does not exist");
  if (std::abs(arm.gripper.approach_G.norm() - 1) > 1e-6)
    fail("the gripper's approach axis is not a unit vector");
}

Arm read_urdf_text(const std::string& text, const std::string& file, const ArmOptions& options) {
  return UrdfReader(text, file).read(options);
}

Arm read_urdf(const std::string& file, const ArmOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw ArmError(file + ": error: the URDF file does not exist");
  if (std::filesystem::is_directory(file, ec))
    throw ArmError(file + ": error: is a folder, not a URDF file");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) throw ArmError(file + ": error: cannot read the URDF file");
  return read_urdf_text(text.str(), file, options);
}

std::vector<Eigen::Isometry3d> link_poses(const Arm& arm, const Eigen::VectorXd& q) {
  if (q.size() != arm.dof())
    throw ArmError("link_poses: " + std::to_string(q.size()) + " joint values for an arm of " +
                   std::to_string(arm.dof()));
  std::vector<Eigen::Isometry3d> X_WL(arm.links.size());
  link_poses(arm, q.data(), X_WL.data());
  return X_WL;
}

Eigen::Isometry3d gripper_pose(const Arm& arm, const Eigen::VectorXd& q) {
  if (q.size() != arm.dof())
    throw ArmError("gripper_pose: " + std::to_string(q.size()) + " joint values for an arm of " +
                   std::to_string(arm.dof()));
  return gripper_pose(arm, q.data());
}

Eigen::VectorXd middle_configuration(const Arm& arm) {
  Eigen::VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const ArmJoint& j = arm.joints[i];
    q[i] = has_limits(j) ? (j.lower + j.upper) / 2 : 0;
  }
  return q;
}

Eigen::VectorXd configuration_at(const Arm& arm, const Eigen::VectorXd& u) {
  if (u.size() != arm.dof())
    throw ArmError("configuration_at: " + std::to_string(u.size()) + " fractions for an arm of " +
                   std::to_string(arm.dof()));
  Eigen::VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const ArmJoint& j = arm.joints[i];
    q[i] = has_limits(j) ? j.lower + u[i] * (j.upper - j.lower) : -M_PI + 2 * M_PI * u[i];
  }
  return q;
}

std::vector<Eigen::VectorXd> random_configurations(const Arm& arm, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd fractions(arm.dof());
  for (int k = 0; k < n; ++k) {
    for (double& f : fractions) f = u(rng);
    out.push_back(configuration_at(arm, fractions));
  }
  return out;
}

bool within_limits(const Arm& arm, const Eigen::VectorXd& q, double slack) {
  if (q.size() != arm.dof()) return false;
  for (int i = 0; i < arm.dof(); ++i) {
    const ArmJoint& j = arm.joints[i];
    if (has_limits(j) && !(q[i] >= j.lower - slack && q[i] <= j.upper + slack)) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Inverse kinematics

bool IkOptions::valid(std::string* error) const {
  auto no = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(position_tolerance > 0)) return no("position_tolerance must be > 0");
  if (!(angle_tolerance > 0)) return no("angle_tolerance must be > 0");
  if (!(orientation_weight > 0)) return no("orientation_weight must be > 0");
  if (starts < 1) return no("starts must be at least 1");
  if (max_iterations < 1) return no("max_iterations must be at least 1");
  if (max_solutions < 0) return no("max_solutions must be >= 0 (0: all)");
  if (!(distinct > 0)) return no("distinct must be > 0");
  return true;
}

namespace {

// One cost functor per constraint, on q as one parameter block (ceres::DynamicAutoDiffCostFunction,
// as the arm's joint count is known only at run time).
constexpr int kJetStride = 8;

// The grasp point at its target: 3 residuals, m.
struct PositionResidual {
  const Arm& arm;
  Eigen::Vector3d p_WG;
  template <typename T>
  bool operator()(T const* const* q, T* r) const {
    const Isometry3<T> X_WG = gripper_pose(arm, q[0]);
    for (int k = 0; k < 3; ++k) r[k] = X_WG.translation()[k] - T(p_WG[k]);
    return true;
  }
};

// Axes of G along target directions in W: 3 residuals per axis, R_WG(q) axis_G - target_W,
// times `scale`. For one axis (the approach) their norm is 2 sin(angle / 2); for G's three unit
// axes against the columns of a target R_WG they are the entries of R_WG(q) - R_WG*, whose norm is
// 2 sqrt(2) sin(angle / 2) for a turn by the angle about any axis (the scale takes 1 / sqrt(2)).
// Either way the residuals read as the angle times the weight (m per rad) for small errors; the
// skew part of R*^T R alone would vanish at a half turn.
struct DirectionResidual {
  const Arm& arm;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> axes;  // (axis in G, target in W)
  double scale;
  template <typename T>
  bool operator()(T const* const* q, T* r) const {
    const Isometry3<T> X_WG = gripper_pose(arm, q[0]);
    for (const auto& [axis_G, target_W] : axes) {
      const Eigen::Matrix<T, 3, 1> a = X_WG.linear() * axis_G.template cast<T>();
      for (int k = 0; k < 3; ++k) *r++ = T(scale) * (a[k] - T(target_W[k]));
    }
    return true;
  }
};

template <typename Functor>
ceres::CostFunction* cost(Functor* f, int dof, int residuals) {
  auto* c = new ceres::DynamicAutoDiffCostFunction<Functor, kJetStride>(f);
  c->AddParameterBlock(dof);
  c->SetNumResiduals(residuals);
  return c;
}

// Stops a solve as soon as the target is met far within the tolerances.
class ReachedCallback : public ceres::IterationCallback {
 public:
  explicit ReachedCallback(double cost) : cost_(cost) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return s.cost <= cost_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  double cost_;
};

// The radical inverse of n in base b: the Halton sequence's coordinate (deterministic, spread).
double radical_inverse(int b, int n) {
  double f = 1, r = 0;
  for (; n > 0; n /= b) {
    f /= b;
    r += f * (n % b);
  }
  return r;
}

int nth_prime(int n) {
  int found = 0;
  for (int p = 2;; ++p) {
    bool prime = true;
    for (int d = 2; d * d <= p; ++d) prime = prime && p % d != 0;
    if (prime && found++ == n) return p;
  }
}

double joint_difference(const ArmJoint& j, double a, double b) {
  return has_limits(j) ? a - b : std::remainder(a - b, 2 * M_PI);
}

double max_difference(const Arm& arm, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double m = 0;
  for (int i = 0; i < arm.dof(); ++i)
    m = std::max(m, std::abs(joint_difference(arm.joints[i], a[i], b[i])));
  return m;
}

// The starts: the seed (held within the limits), the middle of the limits, then points of a
// Halton sequence over the limits (continuous joints over [-pi, pi]); none twice.
std::vector<Eigen::VectorXd> ik_starts(const Arm& arm, const Eigen::VectorXd& seed,
                                       const IkOptions& options) {
  std::vector<Eigen::VectorXd> out;
  auto add = [&](const Eigen::VectorXd& q) {
    for (const Eigen::VectorXd& o : out)
      if (max_difference(arm, o, q) < options.distinct) return;
    out.push_back(q);
  };
  Eigen::VectorXd held = seed;
  for (int i = 0; i < arm.dof(); ++i)
    if (has_limits(arm.joints[i]))
      held[i] = std::clamp(seed[i], arm.joints[i].lower, arm.joints[i].upper);
  add(held);
  // The seed with a continuous joint half a turn round: a target whose roll about such a joint
  // is half a turn from the seed's leaves the seed at a saddle of the orientation residuals
  // (their gradient along the joint is zero there), where the solve stops.
  for (int i = 0; i < arm.dof() && static_cast<int>(out.size()) < options.starts; ++i) {
    if (arm.joints[i].type != JointType::kContinuous) continue;
    Eigen::VectorXd turned = held;
    turned[i] += M_PI;
    add(turned);
  }
  if (static_cast<int>(out.size()) < options.starts) add(middle_configuration(arm));
  for (int n = 1; static_cast<int>(out.size()) < options.starts && n < 64 * options.starts; ++n) {
    Eigen::VectorXd u(arm.dof());
    for (int i = 0; i < arm.dof(); ++i) u[i] = radical_inverse(nth_prime(i), n);
    add(configuration_at(arm, u));
  }
  return out;
}

}  // namespace

IkResult solve_ik(const Arm& arm, const IkTarget& target, const Eigen::VectorXd& seed,
                  const IkOptions& options) {
  std::string why;
  if (!options.valid(&why)) throw ArmError("solve_ik: invalid options: " + why);
  if (seed.size() != arm.dof())
    throw ArmError("solve_ik: a seed of " + std::to_string(seed.size()) +
                   " joint values for an arm of " + std::to_string(arm.dof()));
  if (target.approach_W && target.R_WG)
    throw ArmError("solve_ik: give the approach axis or the whole orientation, not both");
  if (target.approach_W && std::abs(target.approach_W->norm() - 1) > 1e-6)
    throw ArmError("solve_ik: the approach axis is not a unit vector");
  if (target.R_WG && !(target.R_WG->transpose() * *target.R_WG).isIdentity(1e-6))
    throw ArmError("solve_ik: R_WG is not a rotation");
  if (target.R_WG && !(target.R_WG->determinant() > 0))
    throw ArmError("solve_ik: R_WG is not a rotation");

  const int n = arm.dof();
  const double w = options.orientation_weight;
  const bool oriented = target.approach_W || target.R_WG;
  // Stop a solve once every residual is a hundredth of its tolerance.
  const double good =
      0.01 * std::min(options.position_tolerance, oriented ? w * options.angle_tolerance : 1e9);
  ReachedCallback reached(0.5 * good * good);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  so.callbacks.push_back(&reached);

  // The errors FK gives at q.
  auto errors = [&](const Eigen::VectorXd& q) {
    const Eigen::Isometry3d X_WG = gripper_pose(arm, q);
    const double position = (X_WG.translation() - target.p_WG).norm();
    double angle = 0;
    if (target.approach_W) {
      const Eigen::Vector3d a = X_WG.linear() * arm.gripper.approach_G;
      angle = std::acos(std::clamp(a.dot(*target.approach_W), -1.0, 1.0));
    } else if (target.R_WG) {
      angle = Eigen::AngleAxisd(target.R_WG->transpose() * X_WG.linear()).angle();
    }
    return std::pair{position, angle};
  };

  IkResult result;
  for (const Eigen::VectorXd& start : ik_starts(arm, seed, options)) {
    Eigen::VectorXd q = start;
    ceres::Problem problem;
    problem.AddResidualBlock(cost(new PositionResidual{arm, target.p_WG}, n, 3), nullptr, q.data());
    if (target.approach_W) {
      auto* f = new DirectionResidual{arm, {{arm.gripper.approach_G, *target.approach_W}}, w};
      problem.AddResidualBlock(cost(f, n, 3), nullptr, q.data());
    }
    if (target.R_WG) {
      auto* f = new DirectionResidual{arm, {}, w / std::sqrt(2.0)};
      for (int k = 0; k < 3; ++k)
        f->axes.emplace_back(Eigen::Vector3d::Unit(k), target.R_WG->col(k));
      problem.AddResidualBlock(cost(f, n, 9), nullptr, q.data());
    }
    for (int i = 0; i < n; ++i) {
      if (!has_limits(arm.joints[i])) continue;
      problem.SetParameterLowerBound(q.data(), i, arm.joints[i].lower);
      problem.SetParameterUpperBound(q.data(), i, arm.joints[i].upper);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    ++result.solves;
    const int iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    result.iterations += iterations;

    for (int i = 0; i < n; ++i)
      if (!has_limits(arm.joints[i])) q[i] = seed[i] + std::remainder(q[i] - seed[i], 2 * M_PI);
    const auto [position, angle] = errors(q);
    if (!(position <= options.position_tolerance) || !(angle <= options.angle_tolerance) ||
        !within_limits(arm, q))
      continue;
    bool known = false;
    for (const IkSolution& s : result.solutions)
      known = known || max_difference(arm, s.q, q) < options.distinct;
    if (known) continue;
    IkSolution s;
    s.q = q;
    s.position_error = position;
    s.angle_error = oriented ? angle : 0;
    s.residual = std::hypot(position, w * s.angle_error);
    s.distance = (q - seed).norm();
    s.iterations = iterations;
    result.solutions.push_back(std::move(s));
    if (options.max_solutions > 0 &&
        static_cast<int>(result.solutions.size()) >= options.max_solutions)
      break;
  }
  const double step = 0.1 * options.position_tolerance;
  std::stable_sort(result.solutions.begin(), result.solutions.end(),
                   [step](const IkSolution& a, const IkSolution& b) {
                     const double ra = std::floor(a.residual / step);
                     const double rb = std::floor(b.residual / step);
                     return ra != rb ? ra < rb : a.distance < b.distance;
                   });
  return result;
}

// ---------------------------------------------------------------------------------------------
// Collision

std::vector<Collision> arm_collisions(const Arm& arm, const Collider& collider, const Scene& scene,
                                      const WorldState& s, const Eigen::VectorXd& q,
                                      const ArmCollisionRequest& request) {
  const std::vector<LinkShape>& built = collider.link_shapes();
  bool same = built.size() == arm.shapes.size();
  for (size_t k = 0; same && k < built.size(); ++k) same = built[k].link == arm.shapes[k].link;
  if (!same) throw ArmError("arm_collisions: the collider was not built with this arm's shapes");
  const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, q);
  const double tolerance = request.tolerance >= 0 ? request.tolerance : scene.tolerances.contact;
  std::vector<Collision> out;
  // Records a collision; true when the search should stop.
  auto collides = [&](Piece a, const Eigen::Isometry3d& X_Wa, Piece b,
                      const Eigen::Isometry3d& X_Wb) {
    const std::optional<Overlap> o = collider.overlap(a, X_Wa, b, X_Wb, false);
    if (!o || !(o->depth > tolerance)) return false;
    out.push_back({a, b, -o->depth});
    return request.stop_at_first;
  };
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // The scene's rules, or (a collider built with the arm's shapes for a scene whose actor is no
  // arm) the same rules for this arm.
  std::optional<ContactRules> own;
  if (!scene.arm) own.emplace(arm);
  const ContactRules& rules = own ? *own : collider.contacts();
  for (size_t k = 0; k < arm.shapes.size(); ++k) {
    const Piece a = Piece::link_shape(static_cast<int>(k));
    const int link = arm.shapes[k].link;
    const Eigen::Isometry3d& X_WL_a = X_WL[link];
    if (!request.gripper && link == arm.gripper.link) continue;
    const Piece environment = Piece::environment();
    if (request.environment && collider.has_environment() && !rules.may_touch(a, environment, s) &&
        collides(a, X_WL_a, environment, I))
      return out;
    if (request.bodies) {
      for (size_t b = 0; b < s.bodies.size(); ++b) {
        const Piece body = Piece::of_body(s, static_cast<int>(b));
        if (rules.may_touch(a, body, s)) continue;
        if (collides(a, X_WL_a, body, s.bodies[b].X_WB)) return out;
      }
    }
    if (request.self) {
      for (size_t k2 = k + 1; k2 < arm.shapes.size(); ++k2) {
        const int link2 = arm.shapes[k2].link;
        const Piece other = Piece::link_shape(static_cast<int>(k2));
        if (rules.may_touch(a, other, s)) continue;
        // (Without the gripper's shapes: none of them either way.)
        if (!request.gripper && link2 == arm.gripper.link) continue;
        if (collides(a, X_WL_a, other, X_WL[link2])) return out;
      }
    }
  }
  return out;
}

std::string piece_name(const Arm& arm, const Collider& collider, const Scene& scene, Piece p) {
  if (p.kind == Piece::kLink) return "link " + arm.links.at(arm.shapes.at(p.shape).link);
  return collider.name(p, scene);
}

}  // namespace betty::geometry
