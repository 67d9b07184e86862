#include "geometry/scene.h"

#include <octomap/octomap.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "geometry/arm.h"
#include "geometry/overloaded.h"
#include "geometry/quiet_stderr.h"

namespace betty::geometry {

namespace {

using detail::Overloaded;

constexpr uint8_t kFormat = 1;  // first byte of every encoded world

void put32(std::string& out, int32_t v) {
  uint32_t u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
}

int32_t get32(std::string_view in, size_t& at) {
  if (at + 4 > in.size()) throw std::invalid_argument("world bytes end early");
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i)
    u |= static_cast<uint32_t>(static_cast<uint8_t>(in[at + i])) << (8 * i);
  at += 4;
  return static_cast<int32_t>(u);
}

int32_t quantise(double v, double quantum) {
  double q = std::round(v / quantum);
  if (!(std::abs(q) < 2.0e9)) throw std::invalid_argument("a pose is too far out to encode");
  return static_cast<int32_t>(q);
}

void put_pose(std::string& out, const Eigen::Isometry3d& X, const Tolerances& t) {
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  // q and -q are one rotation: keep w >= 0 (and, at w == 0, the first non-zero part positive).
  double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (double v : c) {
    if (std::abs(v) < 0.5 * t.angle_quantum) continue;
    if (v < 0) q.coeffs() = -q.coeffs();
    break;
  }
  for (int i = 0; i < 3; ++i) put32(out, quantise(X.translation()[i], t.position_quantum));
  put32(out, quantise(q.w(), t.angle_quantum));
  put32(out, quantise(q.x(), t.angle_quantum));
  put32(out, quantise(q.y(), t.angle_quantum));
  put32(out, quantise(q.z(), t.angle_quantum));
}

Eigen::Isometry3d get_pose(std::string_view in, size_t& at, const Tolerances& t) {
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = get32(in, at) * t.position_quantum;
  double w = get32(in, at) * t.angle_quantum;
  double x = get32(in, at) * t.angle_quantum;
  double y = get32(in, at) * t.angle_quantum;
  double z = get32(in, at) * t.angle_quantum;
  Eigen::Quaterniond q(w, x, y, z);
  if (q.norm() < 0.5) throw std::invalid_argument("world bytes hold no rotation");
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p;
  return X;
}

nlohmann::json pose_json(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.rotation());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  auto r = [](double v) { return std::round(v * 1e6) / 1e6; };
  return {{"xyz", {r(X.translation().x()), r(X.translation().y()), r(X.translation().z())}},
          {"quat_wxyz", {r(q.w()), r(q.x()), r(q.y()), r(q.z())}}};
}

nlohmann::json shape_json(const Shape& shape) {
  return std::visit(
      Overloaded{[](const Box& b) -> nlohmann::json {
                   return {{"box", {{"size", {b.size.x(), b.size.y(), b.size.z()}}}}};
                 },
                 [](const Sphere& s) -> nlohmann::json {
                   return {{"sphere", {{"radius", s.radius}}}};
                 },
                 [](const Cylinder& c) -> nlohmann::json {
                   return {{"cylinder", {{"radius", c.radius}, {"length", c.length}}}};
                 },
                 [](const Capsule& c) -> nlohmann::json {
                   return {{"capsule", {{"radius", c.radius}, {"length", c.length}}}};
                 },
                 [](const Mesh& m) -> nlohmann::json {
                   nlohmann::json v = nlohmann::json::array(), f = nlohmann::json::array();
                   for (const auto& p : m.vertices) v.push_back({p.x(), p.y(), p.z()});
                   for (const auto& t : m.triangles) f.push_back({t.x(), t.y(), t.z()});
                   return {{"mesh", {{"file", m.file}, {"vertices", v}, {"triangles", f}}}};
                 }},
      shape);
}

nlohmann::json box_json(const Eigen::AlignedBox3d& b) {
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}},
          {"max", {b.max().x(), b.max().y(), b.max().z()}}};
}

std::string base64(std::string_view bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 2]);
    out.push_back(kDigits[(v >> 18) & 63]);
    out.push_back(kDigits[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? kDigits[v & 63] : '=');
  }
  return out;
}

}  // namespace

double half_length_x(const Shape& shape) {
  return std::visit(Overloaded{[](const Box& b) { return b.size.x() / 2; },
                               [](const Sphere& s) { return s.radius; },
                               [](const Cylinder& c) { return c.length / 2; },
                               [](const Capsule& c) { return c.length / 2 + c.radius; },
                               [](const Mesh& m) {
                                 double h = 0;
                                 for (const auto& v : m.vertices) h = std::max(h, std::abs(v.x()));
                                 return h;
                               }},
                    shape);
}

double half_height_z(const Shape& shape) {
  return std::visit(Overloaded{[](const Box& b) { return b.size.z() / 2; },
                               [](const Sphere& s) { return s.radius; },
                               [](const Cylinder& c) { return c.radius; },
                               [](const Capsule& c) { return c.radius; },
                               [](const Mesh& m) {
                                 double h = 0;
                                 for (const auto& v : m.vertices) h = std::max(h, v.z());
                                 return h;
                               }},
                    shape);
}

double bounding_radius(const Shape& shape) {
  return std::visit(Overloaded{[](const Box& b) { return b.size.norm() / 2; },
                               [](const Sphere& s) { return s.radius; },
                               [](const Cylinder& c) { return std::hypot(c.length / 2, c.radius); },
                               [](const Capsule& c) { return c.length / 2 + c.radius; },
                               [](const Mesh& m) {
                                 double r = 0;
                                 for (const auto& v : m.vertices) r = std::max(r, v.norm());
                                 return r;
                               }},
                    shape);
}

const char* shape_kind(const Shape& shape) {
  static const char* const kNames[] = {"box", "sphere", "cylinder", "capsule", "mesh"};
  return kNames[shape.index()];
}

Eigen::Vector3d Body::frame(const std::string& name, int form) const {
  const auto& in = form == kBent && bent ? bent->frames : frames;
  auto it = in.find(name);
  if (it == in.end())
    throw std::out_of_range("body '" + this->name + "' has no frame '" + name + "'");
  return it->second;
}

struct Environment::Merged {
  std::once_flag once;
  std::vector<Eigen::AlignedBox3d> boxes;
};

std::shared_ptr<Environment::Merged> Environment::make_merged() {
  return std::make_shared<Merged>();
}

namespace {

// The occupied leaves of `tree`, per size: runs along x merged, the runs into rectangles along y.
std::vector<Eigen::AlignedBox3d> merge_leaves(const octomap::OcTree& tree) {
  std::vector<Eigen::AlignedBox3d> boxes;
  const unsigned depth = tree.getTreeDepth();
  if (!tree.getRoot()) return boxes;
  // (depth, z, y, x), x y z counting nodes of that depth's size from the tree's lower corner,
  // found by a descent (with octomap's leaf iterator the merge took 0.6 s for a 4 x 5 m table of
  // 5 mm leaves, 0.13 s so).
  std::vector<std::array<int, 4>> leaves;
  struct Entry {
    const octomap::OcTreeNode* node;
    int x, y, z;
    unsigned d;
  };
  std::vector<Entry> stack{{tree.getRoot(), 0, 0, 0, 0}};
  while (!stack.empty()) {
    const Entry e = stack.back();
    stack.pop_back();
    if (e.d == depth || !tree.nodeHasChildren(e.node)) {
      if (tree.isNodeOccupied(e.node)) leaves.push_back({static_cast<int>(e.d), e.z, e.y, e.x});
      continue;
    }
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(e.node, i)) continue;
      stack.push_back({tree.getNodeChild(e.node, i), 2 * e.x + static_cast<int>(i & 1),
                       2 * e.y + static_cast<int>((i >> 1) & 1),
                       2 * e.z + static_cast<int>((i >> 2) & 1), e.d + 1});
    }
  }
  std::sort(leaves.begin(), leaves.end());
  struct Run {
    int d, z, y, x, n, rows;
  };
  std::vector<Run> runs;
  for (size_t i = 0; i < leaves.size();) {
    size_t j = i + 1;
    while (j < leaves.size() && leaves[j][0] == leaves[i][0] && leaves[j][1] == leaves[i][1] &&
           leaves[j][2] == leaves[i][2] && leaves[j][3] == leaves[j - 1][3] + 1)
      ++j;
    runs.push_back(
        {leaves[i][0], leaves[i][1], leaves[i][2], leaves[i][3], static_cast<int>(j - i), 1});
    i = j;
  }
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    return std::tie(a.d, a.z, a.x, a.n, a.y) < std::tie(b.d, b.z, b.x, b.n, b.y);
  });
  // The lower corner of node (x, y, z) of depth d: the tree's lower corner is 2^(depth-1) leaves
  // below the origin on every axis.
  const double res = tree.getResolution();
  const int half = 1 << (depth - 1);
  for (size_t i = 0; i < runs.size();) {
    Run r = runs[i];
    size_t j = i + 1;
    while (j < runs.size() && runs[j].d == r.d && runs[j].z == r.z && runs[j].x == r.x &&
           runs[j].n == r.n && runs[j].y == r.y + r.rows) {
      ++r.rows;
      ++j;
    }
    const double size = res * (1 << (depth - r.d));
    const Eigen::Vector3d lo =
        Eigen::Vector3d(r.x, r.y, r.z) * size - Eigen::Vector3d::Constant(half * res);
    boxes.emplace_back(lo, lo + Eigen::Vector3d(r.n * size, r.rows * size, size));
    i = j;
  }
  return boxes;
}

}  // namespace

const std::vector<Eigen::AlignedBox3d>& Environment::merged_boxes() const {
  Merged& m = *cache_.merged;
  std::call_once(m.once, [this, &m] {
    if (tree) m.boxes = merge_leaves(*tree);
  });
  return m.boxes;
}

std::vector<Eigen::AlignedBox3d> Environment::occupied_boxes() const {
  std::vector<Eigen::AlignedBox3d> out;
  if (!tree) return out;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    double h = it.getSize() / 2;
    Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    out.emplace_back(c - Eigen::Vector3d::Constant(h), c + Eigen::Vector3d::Constant(h));
  }
  return out;
}

int Scene::body_index(std::string_view name) const {
  auto it = std::lower_bound(bodies.begin(), bodies.end(), name,
                             [](const Body& b, std::string_view n) { return b.name < n; });
  return it != bodies.end() && it->name == name ? static_cast<int>(it - bodies.begin()) : -1;
}

void move_actor(WorldState& s, const Eigen::Isometry3d& X_WA) {
  Eigen::Isometry3d delta = X_WA * s.X_WA.inverse();
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    if (held_by_actor(s, static_cast<int>(b))) s.bodies[b].X_WB = delta * s.bodies[b].X_WB;
  }
  s.X_WA = X_WA;
}

int root_holder(const WorldState& s, int b) {
  int at = b;
  for (size_t guard = 0; s.bodies[at].holder >= 0 && guard <= s.bodies.size(); ++guard)
    at = s.bodies[at].holder;
  if (s.bodies[at].holder == BodyState::kActor) return BodyState::kActor;
  return at == b ? BodyState::kFree : at;
}

bool held_by_actor(const WorldState& s, int b) {
  return root_holder(s, b) == BodyState::kActor;
}

std::string encode(const Scene& scene, const WorldState& s) {
  std::string out;
  out.reserve(1 + 28 * (1 + s.bodies.size()) + 4 * s.bodies.size());
  out.push_back(static_cast<char>(kFormat));
  put_pose(out, s.X_WA, scene.tolerances);
  if (s.q.size() != scene.initial.q.size())
    throw std::invalid_argument("a world without the arm's joints (or a crow's with joints)");
  for (Eigen::Index i = 0; i < s.q.size(); ++i) put32(out, quantise(s.q[i], kJointQuantum));
  for (size_t i = 0; i < s.bodies.size(); ++i) {
    const BodyState& b = s.bodies[i];
    put32(out, b.holder);
    put_pose(out, b.X_WB, scene.tolerances);
    // A byte for the form, only for a body that can bend (other worlds keep their bytes).
    if (scene.bodies[i].bent) out.push_back(static_cast<char>(b.form));
  }
  return out;
}

WorldState decode(const Scene& scene, std::string_view bytes) {
  if (bytes.empty() || static_cast<uint8_t>(bytes[0]) != kFormat)
    throw std::invalid_argument("not a world of this geometry plugin");
  size_t at = 1;
  WorldState s;
  s.X_WA = get_pose(bytes, at, scene.tolerances);
  if (scene.arm) {
    s.q.resize(static_cast<Eigen::Index>(scene.initial.q.size()));
    for (Eigen::Index i = 0; i < s.q.size(); ++i) s.q[i] = get32(bytes, at) * kJointQuantum;
  }
  s.bodies.resize(scene.bodies.size());
  for (size_t i = 0; i < s.bodies.size(); ++i) {
    BodyState& b = s.bodies[i];
    b.holder = get32(bytes, at);
    if (b.holder < BodyState::kActor || b.holder >= static_cast<int>(scene.bodies.size()))
      throw std::invalid_argument("world bytes name a holder that does not exist");
    b.X_WB = get_pose(bytes, at, scene.tolerances);
    if (scene.bodies[i].bent) {
      if (at >= bytes.size()) throw std::invalid_argument("world bytes end early");
      b.form = static_cast<uint8_t>(bytes[at++]);
      if (b.form != Body::kStraight && b.form != Body::kBent)
        throw std::invalid_argument("world bytes name a form that does not exist");
    }
  }
  if (at != bytes.size()) throw std::invalid_argument("world bytes are longer than a world");
  return s;
}

WorldState quantised(const Scene& scene, const WorldState& s) {
  return decode(scene, encode(scene, s));
}

std::string describe_json(const Scene& scene, const WorldState& s) {
  nlohmann::json bodies = nlohmann::json::array();
  for (size_t b = 0; b < scene.bodies.size(); ++b) {
    const BodyState& st = s.bodies[b];
    std::string holder = st.holder == BodyState::kFree    ? ""
                         : st.holder == BodyState::kActor ? scene.actor.name
                                                          : scene.bodies[st.holder].name;
    const Body& body_b = scene.bodies[b];
    const bool bent = st.form == Body::kBent && body_b.bent;
    nlohmann::json frames = nlohmann::json::object();
    for (const auto& [name, p] : bent ? body_b.bent->frames : body_b.frames)
      frames[name] = {p.x(), p.y(), p.z()};
    nlohmann::json body = {{"name", scene.bodies[b].name},
                           {"pose", pose_json(world_pose(scene, s, static_cast<int>(b)))},
                           {"held_by", holder.empty() ? nlohmann::json() : nlohmann::json(holder)},
                           {"shape", shape_json(body_b.shape_in(st.form))},
                           {"frames", frames}};
    if (body_b.bent) body["form"] = bent ? "bent" : "straight";
    bodies.push_back(body);
  }
  const Crow& c = scene.actor;
  nlohmann::json actor = {{"name", c.name},
                          {"kind", c.is_arm() ? "arm" : "crow"},
                          {"pose", pose_json(s.X_WA)},
                          {"head_radius", c.is_arm() ? 0.0 : c.head_radius},
                          {"beak_length", c.is_arm() ? 0.0 : c.beak_length},
                          {"beak_radius", c.is_arm() ? 0.0 : c.beak_radius}};
  if (scene.arm && s.q.size() == scene.arm->dof()) {
    // The arm: its joints, and every link shape where they put it.
    const Arm& arm = *scene.arm;
    nlohmann::json joints = nlohmann::json::array(), links = nlohmann::json::array();
    for (Eigen::Index i = 0; i < s.q.size(); ++i) joints.push_back(std::round(s.q[i] * 1e6) / 1e6);
    const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, s.q);
    for (const LinkShape& l : arm.shapes)
      links.push_back({{"name", arm.links[l.link]},
                       {"pose", pose_json(X_WL[l.link] * l.X_LS)},
                       {"shape", shape_json(l.shape)}});
    actor["joints"] = joints;
    actor["links"] = links;
  }
  Eigen::Vector3d tip = s.X_WA * c.grasp_point_A();
  actor["beak_tip"] = {std::round(tip.x() * 1e6) / 1e6, std::round(tip.y() * 1e6) / 1e6,
                       std::round(tip.z() * 1e6) / 1e6};
  return nlohmann::json{{"actor", actor}, {"bodies", bodies}}.dump();
}

std::string describe_scene_json(const Scene& scene) {
  const Crow& c = scene.actor;
  nlohmann::json region = nlohmann::json::array();
  for (const Eigen::AlignedBox3d& b : c.region) region.push_back(box_json(b));
  nlohmann::json out = {{"actor",
                         {{"name", c.name},
                          {"kind", c.is_arm() ? "arm" : "crow"},
                          {"head_radius", c.head_radius},
                          {"beak_length", c.beak_length},
                          {"beak_radius", c.beak_radius},
                          {"region", region}}},
                        {"tolerances", {{"contact", scene.tolerances.contact}}}};
  if (scene.arm) {
    nlohmann::json joints = nlohmann::json::array();
    for (const ArmJoint& j : scene.arm->joints)
      joints.push_back(
          {{"name", j.name},
           {"type", joint_type_name(j.type)},
           {"lower", std::isfinite(j.lower) ? nlohmann::json(j.lower) : nlohmann::json()},
           {"upper", std::isfinite(j.upper) ? nlohmann::json(j.upper) : nlohmann::json()}});
    out["actor"]["arm"] = {{"robot", scene.arm->name},
                           {"urdf", scene.arm->source},
                           {"base", pose_json(scene.arm->X_WB)},
                           {"joints", joints}};
  }
  const Environment* env = scene.environment.get();
  if (env && env->tree) {
    // The binary OctoMap stream (max-likelihood occupancy, two bits a node): compact and exact,
    // written once however many steps the plan has.
    std::ostringstream bt;
    {
      const QuietStderr quiet;  // OctoMap's "Writing ... nodes" line
      env->tree->writeBinaryConst(bt);
    }
    nlohmann::json labels = nlohmann::json::array();
    for (const Environment::Label& l : env->labels) {
      nlohmann::json label = box_json(l.box);
      label["name"] = l.name;
      labels.push_back(label);
    }
    out["environment"] = {{"source", env->source},
                          {"resolution", env->resolution},
                          {"occupied_leaves", env->occupied_leaves},
                          {"labels", labels},
                          {"octree", {{"format", "octomap-bt"}, {"base64", base64(bt.str())}}}};
  }
  return out.dump();
}

}  // namespace betty::geometry
