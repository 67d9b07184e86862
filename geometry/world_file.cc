#include "geometry/world_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <octomap/octomap.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "geometry/arm.h"
#include "geometry/collision.h"

namespace betty::geometry {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string fmt(const Eigen::Vector3d& v) {
  return "(" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + ")";
}

class Reader {
 public:
  Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    fail(at.Mark(), what);
  }
  [[noreturn]] void fail(const YAML::Mark& m, const std::string& what) const {
    std::string where = path_;
    if (m.line >= 0) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
    throw WorldFileError(where + ": error: " + what);
  }

  // The keys of a map, each checked against `allowed`.
  void expect_map(const YAML::Node& n, const std::string& what,
                  std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(n, what + " must be a map");
    for (const auto& kv : n) {
      std::string key = kv.first.as<std::string>();
      bool ok =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, "unknown key '" + key + "' in " + what + " (expected one of: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a number");
    try {
      double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, what + " must be finite");
      return v;
    } catch (const YAML::BadConversion&) {
      fail(n, what + " must be a number, not '" + n.Scalar() + "'");
    }
  }
  double positive(const YAML::Node& n, const std::string& what) const {
    double v = number(n, what);
    if (!(v > 0)) fail(n, what + " must be positive");
    return v;
  }
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, what + " must be a list of three numbers");
    return {number(n[0], what), number(n[1], what), number(n[2], what)};
  }
  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a string");
    return n.Scalar();
  }
  const YAML::Node need(const YAML::Node& map, const char* key, const std::string& what) const {
    YAML::Node v = map[key];
    if (!v) fail(map, what + " needs '" + key + "'");
    return v;
  }

  // {xyz: [x, y, z], rpy: [roll, pitch, yaw]}: rotation Rz(yaw) Ry(pitch) Rx(roll).
  Eigen::Isometry3d pose(const YAML::Node& n, const std::string& what) const {
    expect_map(n, what, {"xyz", "rpy"});
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = vec3(need(n, "xyz", what), what + " xyz");
    if (n["rpy"]) {
      Eigen::Vector3d r = vec3(n["rpy"], what + " rpy");
      X.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
    }
    return X;
  }

  Eigen::AlignedBox3d box(const YAML::Node& n, const std::string& what) const {
    expect_map(n, what, {"name", "min", "max"});
    Eigen::Vector3d lo = vec3(need(n, "min", what), what + " min");
    Eigen::Vector3d hi = vec3(need(n, "max", what), what + " max");
    if ((hi.array() < lo.array()).any()) fail(n, what + ": max must not be below min");
    return {lo, hi};
  }

  std::string resolve(const std::string& file) const {
    std::filesystem::path p(file);
    if (p.is_absolute()) return file;
    return (std::filesystem::path(path_).parent_path() / p).string();
  }

  Mesh mesh(const YAML::Node& n, const std::string& what) const {
    expect_map(n, what, {"file", "scale"});
    YAML::Node f = need(n, "file", what);
    Mesh m;
    m.file = text(f, what + " file");
    double scale = n["scale"] ? positive(n["scale"], what + " scale") : 1.0;
    std::string full = resolve(m.file);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(full, ec))
      fail(f, "mesh file " + full + " does not exist");
    Assimp::Importer importer;
    const aiScene* sc =
        importer.ReadFile(full, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!sc || !sc->HasMeshes())
      fail(f, "cannot read the mesh " + full + ": " + importer.GetErrorString());
    for (unsigned i = 0; i < sc->mNumMeshes; ++i) {
      const aiMesh* am = sc->mMeshes[i];
      int base = static_cast<int>(m.vertices.size());
      for (unsigned v = 0; v < am->mNumVertices; ++v)
        m.vertices.emplace_back(scale * am->mVertices[v].x, scale * am->mVertices[v].y,
                                scale * am->mVertices[v].z);
      for (unsigned t = 0; t < am->mNumFaces; ++t) {
        if (am->mFaces[t].mNumIndices != 3) continue;
        const unsigned* ix = am->mFaces[t].mIndices;
        m.triangles.emplace_back(base + ix[0], base + ix[1], base + ix[2]);
      }
    }
    if (m.triangles.empty()) fail(f, "the mesh " + full + " has no triangles");
    return m;
  }

  Shape shape(const YAML::Node& body, const std::string& what) const {
    int count = 0;
    Shape s = Sphere{0};
    for (const char* kind : {"box", "sphere", "cylinder", "capsule", "mesh"}) {
      YAML::Node n = body[kind];
      if (!n) continue;
      ++count;
      std::string w = what + " " + kind;
      if (std::string(kind) == "box") {
        expect_map(n, w, {"size"});
        Eigen::Vector3d size = vec3(need(n, "size", w), w + " size");
        if ((size.array() <= 0).any()) fail(n["size"], w + " size must be positive");
        s = Box{size};
      } else if (std::string(kind) == "sphere") {
        expect_map(n, w, {"radius"});
        s = Sphere{positive(need(n, "radius", w), w + " radius")};
      } else if (std::string(kind) == "mesh") {
        s = mesh(n, w);
      } else {
        expect_map(n, w, {"radius", "length"});
        double r = positive(need(n, "radius", w), w + " radius");
        double l = positive(need(n, "length", w), w + " length");
        if (std::string(kind) == "cylinder") {
          s = Cylinder{r, l};
        } else {
          s = Capsule{r, l};
        }
      }
    }
    if (count != 1)
      fail(body, what + " needs exactly one shape: box, sphere, cylinder, capsule or mesh");
    return s;
  }

  std::string path_;
};

void voxelise(Reader& r, const YAML::Node& boxes, double resolution, octomap::OcTree& tree,
              std::vector<Environment::Label>& labels) {
  if (!boxes.IsSequence()) r.fail(boxes, "environment boxes must be a list");
  int index = 0;
  for (const YAML::Node& b : boxes) {
    std::string what = "environment box " + std::to_string(++index);
    Eigen::AlignedBox3d box = r.box(b, what);
    if (b["name"]) labels.push_back({r.text(b["name"], what + " name"), box});
    // The voxels whose centres lie in the box (centres sit at (k + 1/2) * resolution).
    Eigen::Vector3d lo = ((box.min().array() / resolution) - 0.5).ceil();
    Eigen::Vector3d hi = ((box.max().array() / resolution) - 0.5).floor();
    double count = 1;
    for (int i = 0; i < 3; ++i) count *= std::max(0.0, hi[i] - lo[i] + 1);
    if (count == 0)
      r.fail(b,
             what + " is thinner than the resolution " + fmt(resolution) + " m and holds no voxel");
    if (count > 2e7)
      r.fail(b,
             what + " would be " + fmt(count) + " voxels; use a coarser resolution or an octomap");
    for (double x = lo.x(); x <= hi.x(); ++x)
      for (double y = lo.y(); y <= hi.y(); ++y)
        for (double z = lo.z(); z <= hi.z(); ++z)
          tree.updateNode(octomap::point3d((x + 0.5) * resolution, (y + 0.5) * resolution,
                                           (z + 0.5) * resolution),
                          true, true);
  }
}

Scene read(const YAML::Node& root, const std::string& path,
           const std::vector<std::string>& objects) {
  Reader r(path);
  Scene scene;
  scene.file = path;
  r.expect_map(root, "the world",
               {"environment", "actor", "bodies", "tolerances", "outcomes", "motion", "notes"});

  if (YAML::Node t = root["tolerances"]) {
    r.expect_map(t, "tolerances", {"contact", "position-quantum", "angle-quantum"});
    if (t["contact"]) scene.tolerances.contact = r.positive(t["contact"], "tolerances contact");
    if (t["position-quantum"])
      scene.tolerances.position_quantum = r.positive(t["position-quantum"], "position-quantum");
    if (t["angle-quantum"])
      scene.tolerances.angle_quantum = r.positive(t["angle-quantum"], "angle-quantum");
    if (scene.tolerances.position_quantum * 4 > scene.tolerances.contact)
      r.fail(t, "position-quantum must be at most a quarter of the contact tolerance");
    if (scene.tolerances.angle_quantum > 0.01) r.fail(t, "angle-quantum must be at most 0.01");
  }
  if (YAML::Node k = root["outcomes"]) {
    double v = r.number(k, "outcomes");
    if (v < 1 || v > 32 || v != std::floor(v))
      r.fail(k, "outcomes must be a whole number from 1 to 32");
    scene.refine.max_outcomes = static_cast<int>(v);
  }
  if (YAML::Node m = root["motion"]) {
    scene.refine.motion = r.text(m, "motion");
    if (scene.refine.motion != "plan" && scene.refine.motion != "require" &&
        scene.refine.motion != "off")
      r.fail(m, "motion must be plan, require or off");
  }

  auto env = std::make_shared<Environment>();
  if (YAML::Node e = root["environment"]) {
    r.expect_map(e, "environment", {"resolution", "octomap", "boxes"});
    if (e["octomap"] && e["boxes"]) r.fail(e, "environment takes an octomap or boxes, not both");
    if (YAML::Node f = e["octomap"]) {
      std::string file = r.resolve(r.text(f, "environment octomap"));
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec))
        r.fail(f, "octomap file " + file + " does not exist");
      std::shared_ptr<octomap::OcTree> tree;
      if (file.size() > 3 && file.substr(file.size() - 3) == ".bt") {
        tree = std::make_shared<octomap::OcTree>(0.1);
        if (!tree->readBinary(file)) r.fail(f, "cannot read the octomap " + file);
      } else {
        std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(file));
        auto* t = dynamic_cast<octomap::OcTree*>(any.get());
        if (!t) r.fail(f, "cannot read the octomap " + file + " (a .bt or an .ot OcTree file)");
        any.release();
        tree.reset(t);
      }
      if (e["resolution"]) r.fail(e["resolution"], "an octomap file has its own resolution");
      env->resolution = tree->getResolution();
      env->source = file;
      env->tree = tree;
    } else if (YAML::Node b = e["boxes"]) {
      double res =
          r.positive(r.need(e, "resolution", "environment with boxes"), "environment resolution");
      auto tree = std::make_shared<octomap::OcTree>(res);
      voxelise(r, b, res, *tree, env->labels);
      tree->updateInnerOccupancy();
      tree->prune();
      env->resolution = res;
      env->source = "voxelised from " + std::to_string(b.size()) + " box(es)";
      env->tree = tree;
    }
    if (env->tree) {
      for (auto it = env->tree->begin_leafs(), end = env->tree->end_leafs(); it != end; ++it)
        if (env->tree->isNodeOccupied(*it)) ++env->occupied_leaves;
    }
  }
  scene.environment = env;

  std::set<std::string> known;
  for (const std::string& o : objects) known.insert(lower(o));
  auto check_name = [&](const YAML::Node& at, const std::string& name, const char* what) {
    if (!known.empty() && !known.count(name))
      r.fail(at, std::string(what) + " '" + name + "' is not an object of the problem");
  };

  YAML::Node a = r.need(root, "actor", "the world");
  Crow& crow = scene.actor;
  const std::string kind = a.IsMap() && a["kind"] ? r.text(a["kind"], "actor kind") : "crow";
  if (kind != "crow" && kind != "arm")
    r.fail(a["kind"], "actor kind '" + kind + "' is not known (known: crow, arm)");
  YAML::Node pose;  // where a collision of the actor in the initial world points
  if (kind == "crow") {
    r.expect_map(a, "actor",
                 {"name", "kind", "head-radius", "beak-length", "beak-radius", "pose", "region"});
  } else {
    r.expect_map(a, "actor",
                 {"name", "kind", "urdf", "base", "gripper-link", "joints", "region"});
    crow.kind = Crow::Kind::kArm;
    crow.name = "arm";
  }
  if (a["name"]) {
    crow.name = lower(r.text(a["name"], "actor name"));
    check_name(a["name"], crow.name, "actor");
  }
  if (a["head-radius"]) crow.head_radius = r.positive(a["head-radius"], "actor head-radius");
  if (a["beak-length"]) crow.beak_length = r.positive(a["beak-length"], "actor beak-length");
  if (a["beak-radius"]) crow.beak_radius = r.positive(a["beak-radius"], "actor beak-radius");
  if (crow.beak_radius * 2 > crow.head_radius + crow.beak_length)
    r.fail(a, "the actor's beak is thicker than it is long");
  YAML::Node region = r.need(a, "region", "actor");
  if (!region.IsSequence() || region.size() == 0)
    r.fail(region, "actor region must be a list of boxes");
  int k = 0;
  for (const YAML::Node& b : region)
    crow.region.push_back(r.box(b, "actor region box " + std::to_string(++k)));
  if (crow.is_arm()) {
    // The arm: its URDF, its base, its initial joints; the hand's pose is where they put it.
    YAML::Node urdf = r.need(a, "urdf", "arm actor");
    ArmOptions options;
    options.X_WB = r.pose(r.need(a, "base", "arm actor"), "arm base");
    if (a["gripper-link"]) options.gripper_link = r.text(a["gripper-link"], "arm gripper-link");
    std::string file = r.resolve(r.text(urdf, "arm urdf"));
    std::shared_ptr<Arm> arm;
    try {
      arm = std::make_shared<Arm>(read_urdf(file, options));
    } catch (const ArmError& e) {
      r.fail(urdf, e.what());
    }
    pose = r.need(a, "joints", "arm actor");
    if (!pose.IsSequence() || static_cast<int>(pose.size()) != arm->dof())
      r.fail(pose, "arm joints must be a list of " + std::to_string(arm->dof()) +
                       " joint positions (rad or m), in the chain's order");
    Eigen::VectorXd q(arm->dof());
    for (int i = 0; i < arm->dof(); ++i) {
      const ArmJoint& j = arm->joints[i];
      q[i] = r.number(pose[i], "arm joint " + j.name);
      if (q[i] < j.lower || q[i] > j.upper)
        r.fail(pose[i], "arm joint " + j.name + " at " + fmt(q[i]) + " is outside its limits [" +
                            fmt(j.lower) + ", " + fmt(j.upper) + "]");
    }
    scene.initial.q = q;
    scene.initial.X_WA = gripper_pose(*arm, q);
    scene.arm = std::move(arm);
  } else {
    pose = r.need(a, "pose", "actor");
    scene.initial.X_WA = r.pose(pose, "actor pose");
  }
  Eigen::Vector3d head = scene.initial.X_WA.translation();
  bool inside = std::any_of(crow.region.begin(), crow.region.end(),
                            [&](const Eigen::AlignedBox3d& b) { return b.contains(head); });
  if (!inside)
    r.fail(pose, std::string("the actor's ") + (crow.is_arm() ? "grasp frame" : "head") + " at " +
                     fmt(head) + " is outside its region");

  std::map<std::string, YAML::Node> body_nodes;
  if (YAML::Node bodies = root["bodies"]) {
    if (!bodies.IsMap()) r.fail(bodies, "bodies must be a map from names to bodies");
    for (const auto& kv : bodies) {
      std::string name = lower(kv.first.as<std::string>());
      std::string what = "body '" + name + "'";
      if (body_nodes.count(name)) r.fail(kv.first, what + " is declared twice");
      if (name == crow.name) r.fail(kv.first, what + " has the actor's name");
      check_name(kv.first, name, "body");
      const YAML::Node& n = kv.second;
      r.expect_map(
          n, what,
          {"box", "sphere", "cylinder", "capsule", "mesh", "pose", "frames", "bent", "needs-hook"});
      Body body;
      body.name = name;
      // A shape and its frames: the body's own, or those of its bent form.
      auto form = [&](const YAML::Node& node, const std::string& w, Shape& shape,
                      std::map<std::string, Eigen::Vector3d>& frames) {
        shape = r.shape(node, w);
        double h = half_length_x(shape);
        frames["handle"] = Eigen::Vector3d(-h, 0, 0);
        frames["tip"] = Eigen::Vector3d(h, 0, 0);
        if (YAML::Node f = node["frames"]) {
          if (!f.IsMap()) r.fail(f, w + " frames must be a map from names to points");
          for (const auto& fr : f) {
            std::string fname = lower(fr.first.as<std::string>());
            frames[fname] = r.vec3(fr.second, w + " frame '" + fname + "'");
          }
        }
        if (!frames.count("hook")) frames["hook"] = Eigen::Vector3d(0, 0, half_height_z(shape));
        for (const auto& [fname, p] : frames) {
          if (p.norm() > bounding_radius(shape) * 1.5 + 0.01)
            r.fail(node["frames"] ? node["frames"] : node,
                   w + " frame '" + fname + "' at " + fmt(p) + " lies far outside the body");
        }
      };
      form(n, what, body.shape, body.frames);
      if (YAML::Node b = n["bent"]) {
        // The form `bend` gives it: a shape and frames of their own.
        std::string w = what + " bent form";
        if (!b.IsMap()) r.fail(b, w + " must be a map: a shape and frames");
        r.expect_map(b, w, {"box", "sphere", "cylinder", "capsule", "mesh", "frames"});
        body.bent.emplace();
        form(b, w, body.bent->shape, body.bent->frames);
      }
      if (YAML::Node h = n["needs-hook"]) {
        if (!h.IsScalar() || (h.Scalar() != "true" && h.Scalar() != "false"))
          r.fail(h, what + " needs-hook must be true or false");
        body.needs_hook = h.Scalar() == "true";
      }
      BodyState st;
      st.X_WB = r.pose(r.need(n, "pose", what), what + " pose");
      body_nodes[name] = n;
      scene.bodies.push_back(std::move(body));
      scene.initial.bodies.push_back(st);
    }
  }
  // Bodies in name order, so that the world bytes do not depend on the file's order.
  std::vector<size_t> order(scene.bodies.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return scene.bodies[x].name < scene.bodies[y].name; });
  std::vector<Body> bodies;
  std::vector<BodyState> states;
  for (size_t i : order) {
    bodies.push_back(std::move(scene.bodies[i]));
    states.push_back(scene.initial.bodies[i]);
  }
  scene.bodies = std::move(bodies);
  scene.initial.bodies = std::move(states);
  scene.initial = quantised(scene, scene.initial);

  Collider collider(scene);
  for (const Collision& c : collider.collisions(scene, scene.initial)) {
    // Point at the body that collides (the later one in the file if both are bodies).
    Piece p = c.b.kind == Piece::kBody ? c.b : c.a;
    YAML::Node at = p.kind == Piece::kBody ? body_nodes[scene.bodies[p.body].name]["pose"] : pose;
    r.fail(at, collider.name(c.a, scene) + " and " + collider.name(c.b, scene) +
                   " are in collision in the initial world (overlap " + fmt(-c.distance * 1000) +
                   " mm, tolerance " + fmt(scene.tolerances.contact * 1000) + " mm)");
  }
  return scene;
}

}  // namespace

Scene read_world_text(const std::string& text, const std::string& path,
                      const std::vector<std::string>& objects) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Reader(path).fail(e.mark, "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw WorldFileError(path + ":1:1: error: the world file is empty");
  try {
    return read(root, path, objects);
  } catch (const YAML::Exception& e) {
    Reader(path).fail(e.mark, e.msg);
  }
}

Scene read_world_file(const std::string& path, const std::vector<std::string>& objects) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw WorldFileError(path + ": error: the world file is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorldFileError(path + ": error: cannot read the world file");
  std::stringstream ss;
  ss << in.rdbuf();
  return read_world_text(ss.str(), path, objects);
}

}  // namespace betty::geometry
