#include "geometry/world_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <octomap/octomap.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "geometry/arm.h"
#include "geometry/collision.h"
#include "geometry/octomap_file.h"
#include "geometry/physics.h"
#include "geometry/urdf.h"
#include "geometry/world_schema.h"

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

// Reads a world file's YAML against the schema (geometry/world_schema.h): a key's type, range,
// default and help come from its row there, and every error names the file:line:column.
class Reader {
 public:
  Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    fail(at.Mark(), what);
  }
  // file:line:column of a node, for a warning.
  std::string where(const YAML::Node& at) const {
    const YAML::Mark m = at.Mark();
    std::string w = path_;
    if (m.line >= 0) w += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
    return w;
  }
  [[noreturn]] void fail(const YAML::Mark& m, const std::string& what) const {
    std::string where = path_;
    if (m.line >= 0) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
    throw WorldFileError(where + ": error: " + what);
  }

  // n is a map of the section's keys (`what` names it in messages), with its required ones.
  void section(const YAML::Node& n, const char* section, const std::string& what) const {
    const std::vector<const WorldKey*> keys = world_section(section);
    if (!n.IsMap()) fail(n, what + " must be a map");
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (find_world_key(section, key)) continue;
      std::string list;
      for (const WorldKey* k : keys) list += (list.empty() ? "" : ", ") + std::string(k->key);
      fail(kv.first, "unknown key '" + key + "' in " + what + " (expected one of: " + list + ")");
    }
    for (const WorldKey* k : keys)
      if (k->required && !n[k->key]) fail(n, what + " needs '" + k->key + "': " + k->help);
  }

  // The key's value in map n, or a null node where it is absent.
  YAML::Node get(const YAML::Node& n, const char* section, const char* key) const {
    row(section, key);
    return n[key];
  }

  // A number: the key's value in n, checked against its row, or its default.
  double number(const YAML::Node& n, const char* section, const char* key,
                const std::string& what) const {
    const WorldKey& k = row(section, key);
    const YAML::Node v = n[key];
    if (!v) return fallback(k);
    return number_in(v, k, named(what, key));
  }
  int integer(const YAML::Node& n, const char* section, const char* key,
              const std::string& what) const {
    const WorldKey& k = row(section, key);
    const YAML::Node v = n[key];
    const double x = v ? number_in(v, k, named(what, key)) : fallback(k);
    if (x != std::floor(x)) fail(v, must(k, named(what, key), v));
    return static_cast<int>(x);
  }
  std::string text(const YAML::Node& n, const char* section, const char* key,
                   const std::string& what) const {
    const WorldKey& k = row(section, key);
    const YAML::Node v = n[key];
    if (!v) return k.fallback;
    if (!v.IsScalar()) fail(v, must(k, named(what, key), v));
    if (k.value == WorldValue::kChoice) {
      const std::string c = "," + std::string(k.choices) + ",";
      if (c.find("," + v.Scalar() + ",") == std::string::npos)
        fail(v, must(k, named(what, key), v));
    }
    return v.Scalar();
  }
  bool boolean(const YAML::Node& n, const char* section, const char* key,
               const std::string& what) const {
    const WorldKey& k = row(section, key);
    const YAML::Node v = n[key];
    const std::string t = v ? (v.IsScalar() ? v.Scalar() : "") : k.fallback;
    if (t != "true" && t != "false") fail(v, must(k, named(what, key), v));
    return t == "true";
  }
  // A file named by the key, resolved against the world file's folder; "" where absent.
  std::string file(const YAML::Node& n, const char* section, const char* key,
                   const std::string& what) const {
    const std::string f = text(n, section, key, what);
    if (f.empty()) return f;
    std::filesystem::path p(f);
    if (p.is_absolute()) return f;
    return (std::filesystem::path(path_).parent_path() / p).string();
  }
  Eigen::Vector3d point(const YAML::Node& n, const char* section, const char* key,
                        const std::string& what) const {
    const WorldKey& k = row(section, key);
    const YAML::Node v = n[key];
    if (!v) return point_in(YAML::Load(k.fallback), k, named(what, key));
    return point_in(v, k, named(what, key));
  }
  // A number within k's range.
  double number_in(const YAML::Node& v, const WorldKey& k, const std::string& what) const {
    if (!v.IsScalar()) fail(v, must(k, what, v));
    double x = 0;
    try {
      x = v.as<double>();
    } catch (const YAML::BadConversion&) {
      fail(v, must(k, what, v));
    }
    const bool below = k.lo_open ? !(x > k.lo) : !(x >= k.lo);
    if (!std::isfinite(x) || below || !(x <= k.hi)) fail(v, must(k, what, v));
    return x;
  }
  // Three numbers, each within k's range (a frame's point: any three numbers).
  Eigen::Vector3d point_in(const YAML::Node& v, const WorldKey& k, const std::string& what) const {
    if (!v.IsSequence() || v.size() != 3) fail(v, must(k, what, v));
    return {number_in(v[0], k, what), number_in(v[1], k, what), number_in(v[2], k, what)};
  }

  // The world bytes hold positions as 32-bit multiples of the position quantum: a place in the
  // world (a pose's xyz, a box's corner) must lie within +-extent() of the origin, half of that.
  void set_position_quantum(double quantum) { extent_ = 1e9 * quantum; }
  double extent() const { return extent_; }
  Eigen::Vector3d place(const YAML::Node& n, const char* section, const char* key,
                        const std::string& what) const {
    const Eigen::Vector3d p = point(n, section, key, what);
    if (!(p.cwiseAbs().maxCoeff() <= extent_))
      fail(n[key],
           named(what, key) + " " + fmt(p) + " lies beyond +-" + fmt(extent_) +
               " m of the origin, farther than the world bytes hold at a position quantum of " +
               fmt(extent_ / 1e9) + " m (tolerances: position-quantum)");
    return p;
  }

  // A pose (section pose): rotation Rz(yaw) Ry(pitch) Rx(roll).
  Eigen::Isometry3d pose(const YAML::Node& n, const std::string& what) const {
    section(n, "pose", what);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = place(n, "pose", "xyz", what);
    if (!n["rpy"]) return X;  // (the default, no rotation)
    const Eigen::Vector3d r = point(n, "pose", "rpy", what);
    X.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return X;
  }
  // An axis-aligned box (section box).
  Eigen::AlignedBox3d box(const YAML::Node& n, const std::string& what) const {
    section(n, "box", what);
    const Eigen::Vector3d lo = place(n, "box", "min", what);
    const Eigen::Vector3d hi = place(n, "box", "max", what);
    if ((hi.array() < lo.array()).any()) fail(n, what + ": max must not be below min");
    return {lo, hi};
  }
  // A list of boxes, the key's value.
  std::vector<Eigen::AlignedBox3d> boxes(const YAML::Node& list, const std::string& what) const {
    if (!list.IsSequence() || list.size() == 0) fail(list, what + " must be a list of boxes");
    std::vector<Eigen::AlignedBox3d> out;
    for (const YAML::Node& b : list)
      out.push_back(box(b, what + " box " + std::to_string(out.size() + 1)));
    return out;
  }

  const std::string& path() const { return path_; }

  const WorldBudget budget;
  // What the world has taken of its budget so far.
  mutable double voxels = 0;
  mutable uint64_t triangles = 0;

 private:
  double extent_ = 1e9 * Tolerances{}.position_quantum;
  // "<what> <key>", or the key alone at the top level (what "").
  static std::string named(const std::string& what, const char* key) {
    return what.empty() ? std::string(key) : what + " " + key;
  }
  static const WorldKey& row(const char* section, const char* key) {
    const WorldKey* k = find_world_key(section, key);
    if (!k) throw std::logic_error(std::string("no key ") + key + " in section " + section);
    return *k;
  }
  // "<what> must be <the value's description>[, not '<given>']; <key>: <help>"
  static std::string must(const WorldKey& k, const std::string& what, const YAML::Node& given) {
    std::string out = what + " must be " + world_value_text(k);
    if (given && given.IsScalar()) out += ", not '" + given.Scalar() + "'";
    return out + "; " + k.key + ": " + k.help;
  }
  double fallback(const WorldKey& k) const {
    if (!*k.fallback) throw std::logic_error(std::string("no default for ") + k.key);
    return std::stod(k.fallback);
  }
  std::string path_;
};

Mesh read_mesh(const Reader& r, const YAML::Node& n, const std::string& what) {
  r.section(n, "shape mesh", what);
  Mesh m;
  m.file = r.text(n, "shape mesh", "file", what);
  const double scale = r.number(n, "shape mesh", "scale", what);
  const std::string full = r.file(n, "shape mesh", "file", what);
  const YAML::Node f = n["file"];
  std::error_code ec;
  if (std::filesystem::is_directory(full, ec)) r.fail(f, "mesh file " + full + " is a directory");
  if (!std::filesystem::is_regular_file(full, ec))
    r.fail(f, "mesh file " + full + " does not exist");
  const uintmax_t bytes = std::filesystem::file_size(full, ec);
  if (!ec && bytes > r.budget.mesh_file_bytes)
    r.fail(f, "mesh file " + full + " is " + std::to_string(bytes) + " bytes, more than the " +
                  std::to_string(r.budget.mesh_file_bytes) +
                  " a mesh file may have; simplify the mesh (a collision shape needs few "
                  "triangles)");
  Assimp::Importer importer;
  const aiScene* sc =
      importer.ReadFile(full, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!sc || !sc->HasMeshes()) {
    const std::string why = importer.GetErrorString();
    // Assimp catches what its reader throws, betty's memory limit too.
    if (why.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
    r.fail(f, "cannot read the mesh " + full + ": " +
                  (why.empty() ? std::string(sc ? "it holds no mesh"
                                                : "assimp reads no mesh from it (OBJ, STL, PLY, "
                                                  "DAE, ... by its extension and content)")
                               : why));
  }
  uint64_t faces = 0;
  for (unsigned i = 0; i < sc->mNumMeshes; ++i) faces += sc->mMeshes[i]->mNumFaces;
  r.triangles += faces;
  if (r.triangles > r.budget.triangles)
    r.fail(f, "the mesh " + full + " has " + std::to_string(faces) +
                  " triangles, which bring the world's meshes to " + std::to_string(r.triangles) +
                  ", more than a world's " + std::to_string(r.budget.triangles) +
                  "; simplify the mesh (a collision shape needs few triangles)");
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
  if (m.triangles.empty()) r.fail(f, "the mesh " + full + " has no triangles");
  return m;
}

// The one shape of a body or of its bent form (`section`: body or bent).
Shape read_shape(const Reader& r, const YAML::Node& body, const char* section,
                 const std::string& what) {
  int count = 0;
  Shape s = Sphere{0};
  for (const char* kind : {"box", "sphere", "cylinder", "capsule", "mesh"}) {
    const YAML::Node n = r.get(body, section, kind);
    if (!n) continue;
    ++count;
    const std::string w = what + " " + kind;
    const std::string shape = std::string("shape ") + kind;
    const char* sec = shape.c_str();
    if (std::string(kind) == "mesh") {
      s = read_mesh(r, n, w);
      continue;
    }
    r.section(n, sec, w);
    if (std::string(kind) == "box") {
      s = Box{r.point(n, sec, "size", w)};
    } else if (std::string(kind) == "sphere") {
      s = Sphere{r.number(n, sec, "radius", w)};
    } else if (std::string(kind) == "cylinder") {
      s = Cylinder{r.number(n, sec, "radius", w), r.number(n, sec, "length", w)};
    } else {
      s = Capsule{r.number(n, sec, "radius", w), r.number(n, sec, "length", w)};
    }
  }
  if (count != 1)
    r.fail(body, what + " needs exactly one shape: box, sphere, cylinder, capsule or mesh");
  return s;
}

// A shape and its frames: a body's own, or those of its bent form (`section`: body or bent).
void read_form(const Reader& r, const YAML::Node& node, const char* section,
               const std::string& what, Shape& shape,
               std::map<std::string, Eigen::Vector3d>& frames) {
  shape = read_shape(r, node, section, what);
  const double h = half_length_x(shape);
  frames["handle"] = Eigen::Vector3d(-h, 0, 0);
  frames["tip"] = Eigen::Vector3d(h, 0, 0);
  const YAML::Node f = r.get(node, section, "frames");
  if (f) {
    if (!f.IsMap()) r.fail(f, what + " frames must be a map from names to points");
    const WorldKey any_point{.section = section,
                             .key = "frames",
                             .value = WorldValue::kPoint,
                             .help = find_world_key(section, "frames")->help};
    for (const auto& fr : f) {
      const std::string fname = lower(fr.first.as<std::string>());
      frames[fname] = r.point_in(fr.second, any_point, what + " frame '" + fname + "'");
    }
  }
  if (!frames.count("hook")) frames["hook"] = Eigen::Vector3d(0, 0, half_height_z(shape));
  for (const auto& [fname, p] : frames) {
    if (p.norm() > bounding_radius(shape) * 1.5 + 0.01)
      r.fail(f ? f : node,
             what + " frame '" + fname + "' at " + fmt(p) + " lies far outside the body");
  }
}

void read_physics(const Reader& r, const YAML::Node& root, Scene& scene) {
  const YAML::Node p = r.get(root, "world", "physics");
  if (!p) return;
  r.section(p, "physics", "physics");
  PhysicsOptions& o = scene.physics;
  o.settle = r.boolean(p, "physics", "settle", "physics");
  const std::string initial = r.text(p, "physics", "initial", "physics");
  o.initial = initial == "refuse" ? PhysicsOptions::Initial::kRefuse
              : initial == "keep" ? PhysicsOptions::Initial::kKeep
                                  : PhysicsOptions::Initial::kSettle;
  o.friction = r.number(p, "physics", "friction", "physics");
}

void read_tolerances(const Reader& r, const YAML::Node& root, Scene& scene) {
  const YAML::Node t = r.get(root, "world", "tolerances");
  if (!t) return;
  r.section(t, "tolerances", "tolerances");
  Tolerances& tol = scene.tolerances;
  tol.contact = r.number(t, "tolerances", "contact", "tolerances");
  tol.position_quantum = r.number(t, "tolerances", "position-quantum", "tolerances");
  tol.angle_quantum = r.number(t, "tolerances", "angle-quantum", "tolerances");
  if (tol.position_quantum * 4 > tol.contact)
    r.fail(t, "position-quantum must be at most a quarter of the contact tolerance");
}

// An OcTree filled box by box: every voxel whose centre lies in a box gets one occupied hit per
// box that holds it, as OcTree::updateNode(point, true) voxel by voxel gives it, so that the tree
// after updateInnerOccupancy() and prune() is the same; but where a node's whole cube lies in
// the box it takes the hit as one (pruned) leaf, so that time and memory go with the boxes'
// surfaces, not their volumes (a 3 m x 2 m table 5 cm thick at 5 mm: 2.4 million voxels).
class BoxTree : public octomap::OcTree {
 public:
  explicit BoxTree(double resolution) : OcTree(resolution) {}

  // The voxels with keys in [lo, hi] (inclusive, per axis).
  void add(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) {
    bool created = false;
    if (!root) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      created = true;
    }
    add(root, created, 0, {0, 0, 0}, lo, hi);
  }

 private:
  using Base = std::array<unsigned, 3>;
  static bool meets(const Base& base, unsigned size, const octomap::OcTreeKey& lo,
                    const octomap::OcTreeKey& hi) {
    for (int i = 0; i < 3; ++i)
      if (base[i] + size - 1 < lo[i] || base[i] > hi[i]) return false;
    return true;
  }
  static bool inside(const Base& base, unsigned size, const octomap::OcTreeKey& lo,
                     const octomap::OcTreeKey& hi) {
    for (int i = 0; i < 3; ++i)
      if (base[i] < lo[i] || base[i] + size - 1 > hi[i]) return false;
    return true;
  }
  // `node` covers the keys base .. base + size - 1 (size = 2^(16 - depth)) and meets the box;
  // `created`: it did not exist before this box (a node without children then is no leaf yet).
  void add(octomap::OcTreeNode* node, bool created, unsigned depth, const Base& base,
           const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) {
    const unsigned size = 1u << (tree_depth - depth);
    if (!nodeHasChildren(node) && inside(base, size, lo, hi)) {
      updateNodeLogOdds(node, prob_hit_log);
      return;
    }
    if (!nodeHasChildren(node) && !created) expandNode(node);  // a uniform leaf, split
    const unsigned half = size / 2;
    for (unsigned c = 0; c < 8; ++c) {
      const Base b = {base[0] + (c & 1 ? half : 0), base[1] + (c & 2 ? half : 0),
                      base[2] + (c & 4 ? half : 0)};
      if (!meets(b, half, lo, hi)) continue;
      const bool fresh = !nodeChildExists(node, c);
      if (fresh) createNodeChild(node, c);
      add(getNodeChild(node, c), fresh, depth + 1, b, lo, hi);
    }
  }
};

void voxelise(const Reader& r, const YAML::Node& boxes, double resolution, BoxTree& tree,
              std::vector<Environment::Label>& labels) {
  if (!boxes.IsSequence()) r.fail(boxes, "environment boxes must be a list");
  int index = 0;
  for (const YAML::Node& b : boxes) {
    std::string what = "environment box " + std::to_string(++index);
    Eigen::AlignedBox3d box = r.box(b, what);
    if (b["name"]) labels.push_back({r.text(b, "box", "name", what), box});
    // The voxels whose centres lie in the box (centres sit at (k + 1/2) * resolution).
    Eigen::Vector3d lo = ((box.min().array() / resolution) - 0.5).ceil();
    Eigen::Vector3d hi = ((box.max().array() / resolution) - 0.5).floor();
    Eigen::Vector3d n = (hi - lo).array() + 1;
    if ((n.array() <= 0).any())
      r.fail(b,
             what + " is thinner than the resolution " + fmt(resolution) + " m and holds no voxel");
    // The nodes a box takes go with its surface.
    const double surface = 2 * (n.x() * n.y() + n.y() * n.z() + n.x() * n.z());
    r.voxels += surface;
    if (r.voxels > r.budget.voxels)
      r.fail(b, what + " would bring the environment boxes to " + fmt(r.voxels) +
                    " voxels on their surfaces, more than a world's " + fmt(r.budget.voxels) +
                    "; use a coarser resolution or an octomap");
    octomap::OcTreeKey key_lo, key_hi;
    auto centre = [&](const Eigen::Vector3d& k) {
      return octomap::point3d((k.x() + 0.5) * resolution, (k.y() + 0.5) * resolution,
                              (k.z() + 0.5) * resolution);
    };
    if (!tree.coordToKeyChecked(centre(lo), key_lo) || !tree.coordToKeyChecked(centre(hi), key_hi))
      r.fail(b, what + " reaches beyond what the octree can hold at " + fmt(resolution) +
                    " m voxels (" + fmt(tree.getResolution() * 32768) +
                    " m either way of the origin)");
    tree.add(key_lo, key_hi);
  }
}

std::shared_ptr<octomap::OcTree> read_octomap(const Reader& r, const YAML::Node& e) {
  const YAML::Node f = e["octomap"];
  const std::string file = r.file(e, "environment", "octomap", "environment");
  std::string why;
  OctomapLimits limits;
  limits.max_bytes = r.budget.octomap_file_bytes;
  limits.max_nodes = r.budget.octomap_nodes;
  std::shared_ptr<octomap::OcTree> tree = read_octomap_file(file, limits, &why);
  if (!tree) r.fail(f, "octomap file " + file + " " + why);
  return tree;
}

std::shared_ptr<const Environment> read_environment(const Reader& r, const YAML::Node& root) {
  auto env = std::make_shared<Environment>();
  const YAML::Node e = r.get(root, "world", "environment");
  if (!e) return env;
  r.section(e, "environment", "environment");
  if (e["octomap"] && e["boxes"]) r.fail(e, "environment takes an octomap or boxes, not both");
  if (e["octomap"]) {
    if (e["resolution"]) r.fail(e["resolution"], "an octomap file has its own resolution");
    env->tree = read_octomap(r, e);
    env->resolution = env->tree->getResolution();
    env->source = r.file(e, "environment", "octomap", "environment");
  } else if (const YAML::Node b = e["boxes"]) {
    if (!e["resolution"]) r.fail(e, "environment with boxes needs 'resolution'");
    const double res = r.number(e, "environment", "resolution", "environment");
    auto tree = std::make_shared<BoxTree>(res);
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
  return env;
}

// The names the bodies and the actor must be among (empty: any).
class ObjectNames {
 public:
  ObjectNames(const Reader& r, const std::vector<std::string>& objects) : r_(r) {
    for (const std::string& o : objects) known_.insert(lower(o));
  }
  void check(const YAML::Node& at, const std::string& name, const char* what) const {
    if (!known_.empty() && !known_.count(name))
      r_.fail(at, std::string(what) + " '" + name + "' is not an object of the problem");
  }

 private:
  const Reader& r_;
  std::set<std::string> known_;
};

// A crow: its sizes and rest pose. Returns the node a collision of the actor points at.
YAML::Node read_crow(const Reader& r, const YAML::Node& a, Scene& scene) {
  Crow& crow = scene.actor;
  crow.head_radius = r.number(a, "actor", "head-radius", "actor");
  crow.beak_length = r.number(a, "actor", "beak-length", "actor");
  crow.beak_radius = r.number(a, "actor", "beak-radius", "actor");
  if (crow.beak_radius * 2 > crow.head_radius + crow.beak_length)
    r.fail(a, "the actor's beak is thicker than it is long");
  scene.initial.X_WA = r.pose(a["pose"], "actor pose");
  return a["pose"];
}

// An arm: its URDF, its base, its initial joints; the hand's pose is where they put it. Returns
// the node a collision of the actor points at.
YAML::Node read_arm(const Reader& r, const YAML::Node& a, Scene& scene) {
  const char* sec = "arm actor";
  ArmOptions options;
  options.X_WB = r.pose(a["base"], "arm base");
  options.gripper_link = r.text(a, sec, "gripper-link", "arm");
  std::shared_ptr<Arm> arm;
  try {
    arm = std::make_shared<Arm>(read_urdf(r.file(a, sec, "urdf", "arm"), options));
  } catch (const ArmError& e) {
    r.fail(a["urdf"], e.what());
  }
  const YAML::Node joints = a["joints"];
  if (!joints.IsSequence() || static_cast<int>(joints.size()) != arm->dof())
    r.fail(joints, "arm joints must be a list of " + std::to_string(arm->dof()) +
                       " joint positions (rad or m), in the chain's order");
  Eigen::VectorXd q(arm->dof());
  const WorldKey any{.section = sec,
                     .key = "joints",
                     .value = WorldValue::kNumber,
                     .help = find_world_key(sec, "joints")->help};
  for (int i = 0; i < arm->dof(); ++i) {
    const ArmJoint& j = arm->joints[i];
    const YAML::Node v = joints[i];
    q[i] = r.number_in(v, any, "arm joint " + j.name);
    if (!(std::abs(q[i]) <= kJointQuantum * 1e9))
      r.fail(v, "arm joint " + j.name + " at " + fmt(q[i]) +
                    " is beyond what the world bytes hold (+-" + fmt(kJointQuantum * 1e9) +
                    " rad or m)");
    if (q[i] < j.lower || q[i] > j.upper)
      r.fail(v, "arm joint " + j.name + " at " + fmt(q[i]) + " is outside its limits [" +
                    fmt(j.lower) + ", " + fmt(j.upper) + "]");
  }
  scene.initial.q = q;
  scene.initial.X_WA = gripper_pose(*arm, q);
  scene.arm = std::move(arm);
  return joints;
}

// The actor: a crow or an arm, its name and its region; the head (grasp frame) in the region.
// Returns the node a collision of the actor in the initial world points at.
YAML::Node read_actor(const Reader& r, const YAML::Node& root, const ObjectNames& names,
                      Scene& scene) {
  const YAML::Node a = r.get(root, "world", "actor");
  if (!a.IsMap()) r.fail(a, "actor must be a map");
  const std::string kind = r.text(a, "actor", "kind", "actor");
  const bool arm = kind == "arm";
  const char* sec = arm ? "arm actor" : "actor";
  r.section(a, sec, "actor");
  Crow& crow = scene.actor;
  if (arm) crow.kind = Crow::Kind::kArm;
  crow.name = lower(r.text(a, sec, "name", "actor"));
  if (a["name"]) names.check(a["name"], crow.name, "actor");
  crow.region = r.boxes(a["region"], "actor region");
  const YAML::Node pose = arm ? read_arm(r, a, scene) : read_crow(r, a, scene);
  const Eigen::Vector3d head = scene.initial.X_WA.translation();
  const bool inside = std::any_of(crow.region.begin(), crow.region.end(),
                                  [&](const Eigen::AlignedBox3d& b) { return b.contains(head); });
  if (!inside)
    r.fail(pose, std::string("the actor's ") + (arm ? "grasp frame" : "head") + " at " + fmt(head) +
                     " is outside its region");
  return pose;
}

// The bodies, in the file's order; `nodes` gets each body's node by name.
void read_bodies(const Reader& r, const YAML::Node& root, const ObjectNames& names, Scene& scene,
                 std::map<std::string, YAML::Node>& nodes) {
  const YAML::Node bodies = r.get(root, "world", "bodies");
  if (!bodies) return;
  if (!bodies.IsMap()) r.fail(bodies, "bodies must be a map from names to bodies");
  if (bodies.size() > static_cast<size_t>(r.budget.bodies))
    r.fail(bodies, "the world has " + std::to_string(bodies.size()) +
                       " bodies, more than a world's " + std::to_string(r.budget.bodies));
  for (const auto& kv : bodies) {
    const std::string name = lower(kv.first.as<std::string>());
    const std::string what = "body '" + name + "'";
    if (nodes.count(name)) r.fail(kv.first, what + " is declared twice");
    if (name == scene.actor.name) r.fail(kv.first, what + " has the actor's name");
    names.check(kv.first, name, "body");
    const YAML::Node& n = kv.second;
    r.section(n, "body", what);
    Body body;
    body.name = name;
    read_form(r, n, "body", what, body.shape, body.frames);
    const YAML::Node frames = n["frames"];
    body.round = std::holds_alternative<Sphere>(body.shape) && !n["bent"] &&
                 !(frames && frames.IsMap() && frames["handle"]);
    if (const YAML::Node b = n["bent"]) {
      const std::string w = what + " bent form";
      if (!b.IsMap()) r.fail(b, w + " must be a map: a shape and frames");
      r.section(b, "bent", w);
      body.bent.emplace();
      read_form(r, b, "bent", w, body.bent->shape, body.bent->frames);
    }
    body.needs_hook = r.boolean(n, "body", "needs-hook", what);
    body.density = r.number(n, "body", "density", what);
    body.friction = r.number(n, "body", "friction", what);
    BodyState st;
    st.X_WB = r.pose(n["pose"], what + " pose");
    nodes[name] = n;
    scene.bodies.push_back(std::move(body));
    scene.initial.bodies.push_back(st);
  }
}

// Bodies in name order, so that the world bytes do not depend on the file's order.
void sort_bodies(Scene& scene) {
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
}

// No two things in collision in the initial world; the error points at the body that collides
// (the later one in the file if both are bodies) or at the actor's pose.
void check_initial_world(const Reader& r, const Scene& scene,
                         const std::map<std::string, YAML::Node>& body_nodes,
                         const YAML::Node& actor_pose) {
  Collider collider(scene);
  for (const Collision& c : collider.collisions(scene, scene.initial)) {
    const Piece p = c.b.kind == Piece::kBody ? c.b : c.a;
    const YAML::Node at =
        p.kind == Piece::kBody ? body_nodes.at(scene.bodies[p.body].name)["pose"] : actor_pose;
    const double res = scene.environment ? scene.environment->resolution : 0;
    if (c.a.kind == Piece::kEnvironment || c.b.kind == Piece::kEnvironment) {
      // Measured against the voxels, which are not the boxes given: say so, and by how much
      // they may differ.
      const Piece other = c.a.kind == Piece::kEnvironment ? c.b : c.a;
      const bool boxes = scene.environment->source.rfind("voxelised", 0) == 0;
      r.fail(at, collider.name(other, scene) +
                     " is in collision with the environment in the "
                     "initial world: it overlaps an occupied voxel (a cube of " +
                     fmt(res * 1000) + " mm, or a pruned cube of them) by " +
                     fmt(-c.distance * 1000) +
                     " mm (the least move that clears that cube), beyond the " +
                     fmt(scene.tolerances.contact * 1000) + " mm tolerance" +
                     (boxes ? "; a box's voxels are those whose centres lie in it, so their "
                              "faces lie up to half a voxel (" +
                                  fmt(res * 500) + " mm) beyond the box's"
                            : std::string()));
    }
    r.fail(at, collider.name(c.a, scene) + " and " + collider.name(c.b, scene) +
                   " are in collision in the initial world (overlap " + fmt(-c.distance * 1000) +
                   " mm, tolerance " + fmt(scene.tolerances.contact * 1000) + " mm)");
  }
}

// A body not at rest in the initial world (Scene::physics.initial): every free body is simulated
// until all are at rest (geometry/physics.h). One that moves by more than twice the contact
// tolerance at some point is settled where the simulation puts it (lowered onto its support as
// a let-go body is), with a warning, or refused; the others keep their poses as written.
void settle_initial_world(const Reader& r, Scene& scene,
                          const std::map<std::string, YAML::Node>& body_nodes) {
  // Without an environment there is no ground: nothing to rest on, nothing to judge.
  const bool ground = scene.environment && scene.environment->occupied_leaves > 0;
  if (scene.physics.initial == PhysicsOptions::Initial::kKeep || scene.bodies.empty() || !ground)
    return;
  std::vector<int> roots;
  for (size_t b = 0; b < scene.bodies.size(); ++b)
    if (scene.initial.bodies[b].holder == BodyState::kFree) roots.push_back(static_cast<int>(b));
  const Physics physics(scene);
  const Collider collider(scene);
  // Bodies that touch fall together, each such cluster in a simulation of its own (the rest of
  // the world fixed), so that a simulation holds a few bodies, not a thousand.
  std::vector<int> cluster(scene.bodies.size());
  for (size_t b = 0; b < cluster.size(); ++b) cluster[b] = static_cast<int>(b);
  auto find = [&](int b) {
    while (cluster[b] != b) b = cluster[b] = cluster[cluster[b]];
    return b;
  };
  const WorldState& s0 = scene.initial;
  for (size_t i = 0; i < roots.size(); ++i) {
    for (size_t j = i + 1; j < roots.size(); ++j) {
      const int a = roots[i], b = roots[j];
      const double reach = bounding_radius(scene.bodies[a].shape) +
                           bounding_radius(scene.bodies[b].shape) + 2 * scene.tolerances.contact;
      if ((s0.bodies[a].X_WB.translation() - s0.bodies[b].X_WB.translation()).norm() > reach)
        continue;
      const Proximity d = collider.proximity(Piece::of_body(s0, a), s0.bodies[a].X_WB,
                                             Piece::of_body(s0, b), s0.bodies[b].X_WB);
      if (d.distance < 2 * scene.tolerances.contact) cluster[find(a)] = find(b);
    }
  }
  std::map<int, std::vector<int>> clusters;
  for (int b : roots) clusters[find(b)].push_back(b);
  const std::string hint =
      " (world key physics: {initial: keep} plans from the world as written)";
  WorldState settled = s0;
  for (const auto& [key, members] : clusters) {
    SettleReport report;
    std::optional<WorldState> rest;
    try {
      rest = physics.settle(s0, members, &report);
    } catch (const std::runtime_error& e) {
      r.fail(body_nodes.at(scene.bodies[members[0]].name)["pose"], e.what());
    }
    if (!rest) {
      r.fail(body_nodes.at(scene.bodies[report.body].name)["pose"],
             "the initial world is not at rest: " + report.why + hint);
    }
    for (int b : members) settled.bodies[b].X_WB = rest->bodies[b].X_WB;
  }
  const std::vector<int> moved =
      moved_roots(scene, s0, settled, roots, 2 * scene.tolerances.contact);
  if (moved.empty()) return;
  auto says = [&](int b) {
    const Eigen::Isometry3d d = s0.bodies[b].X_WB.inverse() * settled.bodies[b].X_WB;
    return "body '" + scene.bodies[b].name + "' is not at rest in the initial world: it moves " +
           fmt((settled.bodies[b].X_WB.translation() - s0.bodies[b].X_WB.translation()).norm() *
               1000) +
           " mm and turns " + fmt(Eigen::AngleAxisd(d.rotation()).angle() * 180 / M_PI) +
           " degrees before it comes to rest";
  };
  const YAML::Node first_pose = body_nodes.at(scene.bodies[moved.front()].name)["pose"];
  if (scene.physics.initial == PhysicsOptions::Initial::kRefuse)
    r.fail(first_pose, says(moved.front()) + " (world key physics: {initial: settle} settles it first)");
  WorldState out = s0;
  std::string why;
  if (!take_engine_poses(scene, collider, out, settled, moved, &why))
    r.fail(first_pose, "the initial world is not at rest: " + why + hint);
  for (int b : moved)
    scene.warnings.push_back(r.where(body_nodes.at(scene.bodies[b].name)["pose"]) +
                             ": warning: " + says(b) + "; planning from where it rests" + hint);
  out = quantised(scene, out);
  for (const Collision& c : collider.collisions(scene, out)) {
    r.fail(first_pose, "the initial world settled by the physics is not collision-free (" +
                           collider.name(c.a, scene) + " and " + collider.name(c.b, scene) + ")" +
                           hint);
  }
  scene.initial = out;
}

// Where a plan can take things: the region's farthest corner, the beak beyond it, every body
// carried in a chain from there, and a metre's fall below; the world bytes must hold it all.
void check_extent(const Reader& r, const Scene& scene, const YAML::Node& actor) {
  double far = 0;
  for (const Eigen::AlignedBox3d& b : scene.actor.region)
    far = std::max({far, b.min().cwiseAbs().maxCoeff(), b.max().cwiseAbs().maxCoeff()});
  far += scene.actor.head_radius + scene.actor.beak_length + 1.0;
  for (const Body& b : scene.bodies) {
    double size = bounding_radius(b.shape);
    if (b.bent) size = std::max(size, bounding_radius(b.bent->shape));
    far += 2 * size;
  }
  if (!(far <= r.extent()))
    r.fail(actor, "the actor's region with the bodies it may carry in a chain spans " + fmt(far) +
                      " m from the origin, farther than the world bytes hold at a position "
                      "quantum of " +
                      fmt(r.extent() / 1e9) + " m (+-" + fmt(r.extent()) +
                      " m; tolerances: position-quantum)");
}

Scene read(const YAML::Node& root, const std::string& path,
           const std::vector<std::string>& objects) {
  Reader r(path);
  Scene scene;
  scene.file = path;
  r.section(root, "world", "the world");
  read_tolerances(r, root, scene);
  r.set_position_quantum(scene.tolerances.position_quantum);
  scene.refine.max_outcomes = r.integer(root, "world", "outcomes", "");
  scene.refine.motion = r.text(root, "world", "motion", "");
  scene.environment = read_environment(r, root);
  const ObjectNames names(r, objects);
  const YAML::Node actor_pose = read_actor(r, root, names, scene);
  std::map<std::string, YAML::Node> body_nodes;
  read_bodies(r, root, names, scene, body_nodes);
  sort_bodies(scene);
  scene.initial = quantised(scene, scene.initial);
  check_extent(r, scene, root["actor"]);
  check_initial_world(r, scene, body_nodes, actor_pose);
  read_physics(r, root, scene);
  settle_initial_world(r, scene, body_nodes);
  return scene;
}

// Where a second document of `text` holds something, or a mark with line -1. (Not YAML::LoadAll:
// on some malformed input it loops without end, allocating; the parser is asked for two
// documents at most.)
YAML::Mark second_document(const std::string& text) {
  struct Events : YAML::EventHandler {
    YAML::Mark first = YAML::Mark::null_mark();
    void seen(const YAML::Mark& m) {
      if (first.line < 0) first = m;
    }
    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { seen(m); }
    void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  const std::string&) override {
      seen(m);
    }
    void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {
      seen(m);
    }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {
      seen(m);
    }
    void OnMapEnd() override {}
  };
  std::istringstream in(text);
  YAML::Parser parser(in);
  Events skip, next;
  if (!parser.HandleNextDocument(skip)) return YAML::Mark::null_mark();
  parser.HandleNextDocument(next);
  return next.first;
}

// yaml-cpp keeps every pair of a map and answers a lookup with the first: a key given twice
// would be read once and the other silently dropped.
void refuse_duplicate_keys(const Reader& r, const YAML::Node& n) {
  if (n.IsSequence()) {
    for (const YAML::Node& x : n) refuse_duplicate_keys(r, x);
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : n) {
    if (kv.first.IsScalar()) {
      const auto [at, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark());
      if (!fresh)
        r.fail(kv.first, "key '" + kv.first.Scalar() + "' is given twice in this map (first at " +
                             std::to_string(at->second.line + 1) + ":" +
                             std::to_string(at->second.column + 1) + ")");
    }
    refuse_duplicate_keys(r, kv.second);
  }
}

}  // namespace

Scene read_world_text(const std::string& text, const std::string& path,
                      const std::vector<std::string>& objects) {
  const WorldBudget budget;
  if (text.size() > budget.file_bytes)
    throw WorldFileError(path + ": error: the world file is " + std::to_string(text.size()) +
                         " bytes, more than the " + std::to_string(budget.file_bytes) +
                         " a world file may have (meshes and octomaps go in files of their own)");
  YAML::Node root;
  YAML::Mark second;
  try {
    root = YAML::Load(text);
    second = second_document(text);
  } catch (const YAML::Exception& e) {
    Reader(path).fail(e.mark, "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) {
    // Nothing but comments and blanks, or text yaml-cpp reads as no document at all.
    bool blank = true;
    std::istringstream lines(text);
    for (std::string line; blank && std::getline(lines, line);) {
      const size_t at = line.find_first_not_of(" \t\r");
      blank = at == std::string::npos || line[at] == '#';
    }
    throw WorldFileError(path + ":1:1: error: " +
                         (blank ? "the world file is empty"
                                : "malformed YAML: no document can be read from the world file"));
  }
  if (second.line >= 0)
    Reader(path).fail(second, "a second YAML document: a world file is one document");
  refuse_duplicate_keys(Reader(path), root);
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
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > WorldBudget{}.file_bytes)
    throw WorldFileError(path + ": error: the world file is " + std::to_string(size) +
                         " bytes, more than the " + std::to_string(WorldBudget{}.file_bytes) +
                         " a world file may have (meshes and octomaps go in files of their own)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorldFileError(path + ": error: cannot read the world file");
  std::stringstream ss;
  ss << in.rdbuf();
  return read_world_text(ss.str(), path, objects);
}

}  // namespace betty::geometry
