// Reading an arm from URDF (geometry/urdf.h) through Debian's urdfdom, whose types and console
// messages stay here.
#include "geometry/urdf.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include "geometry/overloaded.h"

namespace betty::geometry {

namespace {

using detail::Overloaded;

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
      // The world bytes hold joint positions in steps of kJointQuantum as 32-bit integers.
      const double held = kJointQuantum * 1e9;
      if (!(std::abs(j.limits->lower) <= held && std::abs(j.limits->upper) <= held)) {
        std::ostringstream o;
        o << "joint " << j.name << " has limits [" << j.limits->lower << ", " << j.limits->upper
          << "] beyond what the world bytes hold (+-" << held << " rad or m)";
        fail_at("joint", j.name, o.str());
      }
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

}  // namespace betty::geometry
