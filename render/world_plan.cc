#include "render/world_plan.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/base64.h"

namespace betty::render {

namespace {

using nlohmann::json;

// Reads the JSON with the place of every value, so that errors name it.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& at, const std::string& what) const {
    throw RenderInputError(file_ + ": " + (at.empty() ? "" : at + ": ") + what);
  }
  const json& member(const json& j, const std::string& at, const char* key) const {
    if (!j.is_object()) fail(at, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) fail(at, std::string("no ") + key);
    return *it;
  }
  double number(const json& j, const std::string& at) const {
    if (!j.is_number()) fail(at, "expected a number");
    double v = j.get<double>();
    if (!std::isfinite(v)) fail(at, "expected a finite number");
    return v;
  }
  std::string text(const json& j, const std::string& at) const {
    if (!j.is_string()) fail(at, "expected a string");
    return j.get<std::string>();
  }
  Eigen::Vector3d vec3(const json& j, const std::string& at) const {
    if (!j.is_array() || j.size() != 3) fail(at, "expected [x, y, z]");
    return {number(j[0], at + "[0]"), number(j[1], at + "[1]"), number(j[2], at + "[2]")};
  }
  Eigen::AlignedBox3d box(const json& j, const std::string& at) const {
    return {vec3(member(j, at, "min"), at + ".min"), vec3(member(j, at, "max"), at + ".max")};
  }
  Eigen::Isometry3d pose(const json& j, const std::string& at) const {
    Eigen::Vector3d p = vec3(member(j, at, "xyz"), at + ".xyz");
    const json& q = member(j, at, "quat_wxyz");
    if (!q.is_array() || q.size() != 4) fail(at + ".quat_wxyz", "expected [w, x, y, z]");
    Eigen::Quaterniond r(number(q[0], at), number(q[1], at), number(q[2], at), number(q[3], at));
    if (r.norm() < 0.5) fail(at + ".quat_wxyz", "not a rotation (its norm is far from 1)");
    r.normalize();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = r.toRotationMatrix();
    X.translation() = p;
    return X;
  }

  Shape shape(const json& j, const std::string& at) const {
    if (!j.is_object() || j.size() != 1) fail(at, "expected one shape");
    Shape s;
    const std::string& kind = j.begin().key();
    const json& v = j.begin().value();
    std::string in = at + "." + kind;
    if (kind == "box") {
      s.kind = Shape::Kind::kBox;
      s.size = vec3(member(v, in, "size"), in + ".size");
    } else if (kind == "sphere") {
      s.kind = Shape::Kind::kSphere;
      s.radius = number(member(v, in, "radius"), in + ".radius");
    } else if (kind == "cylinder" || kind == "capsule") {
      s.kind = kind == "cylinder" ? Shape::Kind::kCylinder : Shape::Kind::kCapsule;
      s.radius = number(member(v, in, "radius"), in + ".radius");
      s.length = number(member(v, in, "length"), in + ".length");
    } else if (kind == "mesh") {
      s.kind = Shape::Kind::kMesh;
      const json& vs = member(v, in, "vertices");
      const json& ts = member(v, in, "triangles");
      if (!vs.is_array() || !ts.is_array()) fail(in, "vertices and triangles must be lists");
      for (size_t i = 0; i < vs.size(); ++i)
        s.vertices.push_back(vec3(vs[i], in + ".vertices[" + std::to_string(i) + "]"));
      for (size_t i = 0; i < ts.size(); ++i) {
        std::string t = in + ".triangles[" + std::to_string(i) + "]";
        if (!ts[i].is_array() || ts[i].size() != 3) fail(t, "expected [a, b, c]");
        std::array<int, 3> tri;
        for (int k = 0; k < 3; ++k) {
          if (!ts[i][k].is_number_integer()) fail(t, "expected vertex indices");
          tri[k] = ts[i][k].get<int>();
          if (tri[k] < 0 || tri[k] >= static_cast<int>(s.vertices.size()))
            fail(t, "a vertex index out of range");
        }
        s.triangles.push_back(tri);
      }
    } else {
      fail(at, "unknown shape '" + kind + "' (known: box, sphere, cylinder, capsule, mesh)");
    }
    return s;
  }

  // A world: {"geometry": {"actor": ..., "bodies": [...]}}.
  WorldView world(const json& j, const std::string& at) const {
    const json& g = member(j, at, "geometry");
    std::string in = at + ".geometry";
    WorldView w;
    const json& a = member(g, in, "actor");
    w.actor.name = text(member(a, in + ".actor", "name"), in + ".actor.name");
    w.actor.X_WA = pose(member(a, in + ".actor", "pose"), in + ".actor.pose");
    w.actor.beak_tip = vec3(member(a, in + ".actor", "beak_tip"), in + ".actor.beak_tip");
    w.actor.head_radius = number(member(a, in + ".actor", "head_radius"), in + ".actor");
    w.actor.beak_radius = number(member(a, in + ".actor", "beak_radius"), in + ".actor");
    if (auto links = a.find("links"); links != a.end()) {
      const std::string at_links = in + ".actor.links";
      if (!links->is_array()) fail(at_links, "expected a list");
      for (size_t i = 0; i < links->size(); ++i) {
        const std::string l = at_links + "[" + std::to_string(i) + "]";
        BodyView v;
        v.name = text(member((*links)[i], l, "name"), l + ".name");
        v.X_WB = pose(member((*links)[i], l, "pose"), l + ".pose");
        v.shape = shape(member((*links)[i], l, "shape"), l + ".shape");
        w.actor.links.push_back(std::move(v));
      }
    }
    if (auto joints = a.find("joints"); joints != a.end()) {
      if (!joints->is_array()) fail(in + ".actor.joints", "expected a list");
      for (size_t i = 0; i < joints->size(); ++i)
        w.actor.joints.push_back(number((*joints)[i], in + ".actor.joints"));
    }
    const json& bodies = member(g, in, "bodies");
    if (!bodies.is_array()) fail(in + ".bodies", "expected a list");
    for (size_t i = 0; i < bodies.size(); ++i) {
      std::string b = in + ".bodies[" + std::to_string(i) + "]";
      BodyView v;
      v.name = text(member(bodies[i], b, "name"), b + ".name");
      v.X_WB = pose(member(bodies[i], b, "pose"), b + ".pose");
      const json& h = member(bodies[i], b, "held_by");
      if (!h.is_null()) v.held_by = text(h, b + ".held_by");
      v.shape = shape(member(bodies[i], b, "shape"), b + ".shape");
      if (auto f = bodies[i].find("frames"); f != bodies[i].end() && f->is_object()) {
        for (const auto& [name, p] : f->items()) v.frames[name] = vec3(p, b + ".frames." + name);
      }
      w.bodies.push_back(std::move(v));
    }
    return w;
  }

 private:
  std::string file_;
};

void check_same_bodies(const Reader& r, const WorldView& first, const WorldView& w,
                       const std::string& at) {
  bool same = first.bodies.size() == w.bodies.size();
  for (size_t i = 0; same && i < w.bodies.size(); ++i)
    same = first.bodies[i].name == w.bodies[i].name;
  if (!same) r.fail(at, "names other bodies than the first world");
}

// The scene, written once: the actor's region and the environment (its octree and named boxes).
// A world plan of an older betty has none: no environment is drawn.
void read_scene(const Reader& r, const json& j, WorldPlan& plan) {
  auto sc = j.find("scene");
  if (sc == j.end() || !sc->is_object() || !sc->contains("geometry")) return;
  const json& g = (*sc)["geometry"];
  if (auto a = g.find("actor"); a != g.end() && a->contains("region")) {
    const json& region = (*a)["region"];
    if (!region.is_array()) r.fail("scene.geometry.actor.region", "expected a list of boxes");
    for (size_t i = 0; i < region.size(); ++i)
      plan.region.push_back(
          r.box(region[i], "scene.geometry.actor.region[" + std::to_string(i) + "]"));
  }
  if (auto e = g.find("environment"); e != g.end()) {
    std::string at = "scene.geometry.environment";
    const json& tree = r.member(*e, at, "octree");
    std::string format = r.text(r.member(tree, at + ".octree", "format"), at + ".octree");
    if (format != "octomap-bt")
      r.fail(at + ".octree.format", "'" + format + "' is not known (known: octomap-bt)");
    try {
      plan.environment = decode_octree(
          decode_base64(r.text(r.member(tree, at + ".octree", "base64"), at + ".octree")));
    } catch (const RenderInputError& x) {
      r.fail(at + ".octree", x.what());
    }
    if (auto s = e->find("source"); s != e->end() && s->is_string()) plan.environment.source = *s;
    if (auto l = e->find("labels"); l != e->end() && l->is_array()) {
      for (size_t i = 0; i < l->size(); ++i) {
        std::string li = at + ".labels[" + std::to_string(i) + "]";
        plan.environment.labels.push_back(
            {r.text(r.member((*l)[i], li, "name"), li + ".name"), r.box((*l)[i], li)});
      }
    }
  }
}

}  // namespace

double Shape::bounding_radius() const {
  switch (kind) {
    case Kind::kBox:
      return size.norm() / 2;
    case Kind::kSphere:
      return radius;
    case Kind::kCylinder:
      return std::hypot(length / 2, radius);
    case Kind::kCapsule:
      return length / 2 + radius;
    case Kind::kMesh: {
      double r = 0;
      for (const auto& v : vertices) r = std::max(r, v.norm());
      return r;
    }
  }
  return 0;
}

Eigen::AlignedBox3d Shape::world_bounds(const Eigen::Isometry3d& X_WB) const {
  Eigen::AlignedBox3d b;
  switch (kind) {
    case Kind::kSphere:
      b.extend(X_WB.translation() - Eigen::Vector3d::Constant(radius));
      b.extend(X_WB.translation() + Eigen::Vector3d::Constant(radius));
      break;
    case Kind::kCylinder:
    case Kind::kCapsule: {
      // The axis' ends, grown by the radius: exact for a capsule, a little more for a cylinder.
      for (double x : {-length / 2, length / 2}) {
        Eigen::Vector3d p = X_WB * Eigen::Vector3d(x, 0, 0);
        b.extend(p - Eigen::Vector3d::Constant(radius));
        b.extend(p + Eigen::Vector3d::Constant(radius));
      }
      break;
    }
    case Kind::kBox:
      for (int c = 0; c < 8; ++c)
        b.extend(X_WB * Eigen::Vector3d((c & 1 ? 0.5 : -0.5) * size.x(),
                                        (c & 2 ? 0.5 : -0.5) * size.y(),
                                        (c & 4 ? 0.5 : -0.5) * size.z()));
      break;
    case Kind::kMesh:
      for (const Eigen::Vector3d& v : vertices) b.extend(X_WB * v);
      if (vertices.empty()) b.extend(X_WB.translation());
      break;
  }
  return b;
}

Eigen::AlignedBox3d Environment::bounds() const {
  Eigen::AlignedBox3d b;
  for (const VoxelBox& v : leaves) {
    Eigen::Vector3d lo(v.x, v.y, v.z);
    b.extend(lo * resolution);
    b.extend((lo + Eigen::Vector3d::Constant(v.size)) * resolution);
  }
  return b;
}

Eigen::AlignedBox3d WorldPlan::extent() const {
  Eigen::AlignedBox3d b = environment.bounds();
  for (const Eigen::AlignedBox3d& r : region) b.extend(r);
  auto add = [&](const WorldView& w) {
    Eigen::Vector3d h = Eigen::Vector3d::Constant(w.actor.head_radius);
    b.extend(w.actor.X_WA.translation() - h);
    b.extend(w.actor.X_WA.translation() + h);
    b.extend(w.actor.beak_tip);
    for (const BodyView& v : w.actor.links) b.extend(v.shape.world_bounds(v.X_WB));
    for (const BodyView& v : w.bodies) b.extend(v.shape.world_bounds(v.X_WB));
  };
  for (const Step& s : steps) {
    add(s.before);
    for (const WorldView& w : s.trajectory) add(w);
  }
  add(final);
  return b;
}

Environment decode_octree(std::string_view bytes) {
  // The header: "# Octomap OcTree binary file", comment lines, "id OcTree", "size N", "res R",
  // then "data" and the nodes.
  size_t at = 0;
  auto next_line = [&]() -> std::string_view {
    size_t end = bytes.find('\n', at);
    if (end == std::string_view::npos) throw RenderInputError("an OctoMap stream without data");
    std::string_view l = bytes.substr(at, end - at);
    at = end + 1;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    return l;
  };
  if (next_line().rfind("# Octomap OcTree binary file", 0) != 0)
    throw RenderInputError("not an OctoMap binary stream (a .bt file's bytes)");
  Environment env;
  for (std::string_view l = next_line(); l != "data"; l = next_line()) {
    if (l.empty() || l[0] == '#') continue;
    std::string key(l.substr(0, l.find(' ')));
    std::string value(l.size() > key.size() ? l.substr(key.size() + 1) : "");
    if (key == "id" && value != "OcTree")
      throw RenderInputError("an OctoMap stream of a " + value + ", not an OcTree");
    if (key == "res") {
      try {
        env.resolution = std::stod(value);
      } catch (...) {
      }
    }
  }
  if (!(env.resolution > 0) || !std::isfinite(env.resolution))
    throw RenderInputError("an OctoMap stream without a positive resolution");

  // Nodes, depth first: two bytes a node, two bits a child (bit 2i, bit 2i + 1): 01 free leaf,
  // 10 occupied leaf, 11 a node with children, which follow after all eight of its children's
  // bits. Child i lies at +x if i & 1, +y if i & 2, +z if i & 4. The root (depth 0) spans keys
  // 0 to 65535 a side, key 32768 being voxel index 0; a leaf at depth 16 is one voxel.
  constexpr int kDepth = 16;
  auto node = [&](auto&& self, int32_t x, int32_t y, int32_t z, int depth) -> void {
    if (at + 2 > bytes.size()) throw RenderInputError("an OctoMap stream that ends early");
    uint16_t bits = static_cast<uint8_t>(bytes[at]) | (static_cast<uint8_t>(bytes[at + 1]) << 8);
    at += 2;
    const int32_t half = int32_t{1} << (kDepth - depth - 1);
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < 8; ++i) {
        int code = (bits >> (2 * i)) & 3;
        int32_t cx = x + (i & 1 ? half : 0), cy = y + (i & 2 ? half : 0),
                cz = z + (i & 4 ? half : 0);
        if (pass == 0 && code == 2) env.leaves.push_back({cx, cy, cz, half});
        if (pass == 1 && code == 3) {
          if (depth + 1 >= kDepth)
            throw RenderInputError("an OctoMap stream deeper than 16 levels");
          self(self, cx, cy, cz, depth + 1);
        }
      }
    }
  };
  node(node, -32768, -32768, -32768, 0);
  return env;
}

WorldPlan parse_world_plan(std::string_view text, const std::string& file) {
  Reader r(file);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    r.fail("", std::string("not JSON: ") + e.what());
  }
  WorldPlan plan;
  plan.file = file;
  if (!j.is_object()) r.fail("", "expected a world plan (a JSON object)");
  if (auto d = j.find("domain"); d != j.end() && d->is_string()) plan.domain = *d;
  if (auto p = j.find("problem"); p != j.end() && p->is_string()) plan.problem = *p;
  if (auto c = j.find("cost"); c != j.end() && c->is_number_integer()) plan.cost = *c;
  if (auto c = j.find("final_caption"); c != j.end() && c->is_string()) plan.final_caption = *c;
  const json& steps = r.member(j, "", "steps");
  if (!steps.is_array()) r.fail("steps", "expected a list");
  for (size_t i = 0; i < steps.size(); ++i) {
    std::string at = "steps[" + std::to_string(i) + "]";
    Step s;
    s.action = r.text(r.member(steps[i], at, "action"), at + ".action");
    s.before = r.world(r.member(steps[i], at, "world"), at + ".world");
    if (auto t = steps[i].find("trajectory"); t != steps[i].end()) {
      if (!t->is_array()) r.fail(at + ".trajectory", "expected a list of worlds");
      for (size_t k = 0; k < t->size(); ++k)
        s.trajectory.push_back(r.world((*t)[k], at + ".trajectory[" + std::to_string(k) + "]"));
    }
    if (auto b = steps[i].find("blocked"); b != steps[i].end()) {
      if (!b->is_string()) r.fail(at + ".blocked", "expected a text");
      s.blocked = b->get<std::string>();
    }
    plan.steps.push_back(std::move(s));
  }
  plan.final = r.world(r.member(j, "", "final"), "final");
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    std::string at = "steps[" + std::to_string(i) + "]";
    check_same_bodies(r, plan.final, plan.steps[i].before, at + ".world");
    for (const WorldView& w : plan.steps[i].trajectory)
      check_same_bodies(r, plan.final, w, at + ".trajectory");
  }
  plan.beak_length = (plan.final.actor.beak_tip - plan.final.actor.X_WA.translation()).norm() -
                     plan.final.actor.head_radius;

  read_scene(r, j, plan);
  return plan;
}

WorldPlan read_world_plan(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RenderInputError(path + ": cannot read the world plan");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_world_plan(text.str(), path);
}

}  // namespace betty::render
