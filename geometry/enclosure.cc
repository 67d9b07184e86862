#include "geometry/enclosure.h"

#include <octomap/octomap.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "geometry/overloaded.h"

namespace betty::geometry {

namespace {

using detail::Overloaded;

// A core of a shape (in its frame): a segment from a to b (a point when a == b) and how deep
// inside the shape it lies; none for a mesh.
struct Core {
  Eigen::Vector3d a, b;
  double depth;
};

std::optional<Core> core_of(const Shape& shape, double tol) {
  return std::visit(
      Overloaded{
          [](const Box& b) -> std::optional<Core> {
            return Core{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), b.size.minCoeff() / 2};
          },
          [](const Sphere& s) -> std::optional<Core> {
            return Core{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), s.radius};
          },
          [tol](const Cylinder& c) -> std::optional<Core> {
            // The axis, short of the flat ends by twice the tolerance.
            double h = std::max(0.0, c.length / 2 - 2 * tol);
            return Core{Eigen::Vector3d(-h, 0, 0), Eigen::Vector3d(h, 0, 0),
                        std::min(c.radius, 2 * tol)};
          },
          [](const Capsule& c) -> std::optional<Core> {
            return Core{Eigen::Vector3d(-c.length / 2, 0, 0), Eigen::Vector3d(c.length / 2, 0, 0),
                        c.radius};
          },
          [](const Mesh&) -> std::optional<Core> { return std::nullopt; }},
      shape);
}

double distance_to_segment(const Eigen::Vector3d& p, const Core& c) {
  Eigen::Vector3d d = c.b - c.a;
  double t = d.squaredNorm() > 0 ? std::clamp((p - c.a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0;
  return (p - (c.a + t * d)).norm();
}

uint64_t pack(const octomap::OcTreeKey& k) {
  return uint64_t{k[0]} | (uint64_t{k[1]} << 16) | (uint64_t{k[2]} << 32);
}

}  // namespace

struct Enclosure::Impl {
  const octomap::OcTree* tree = nullptr;
  double resolution = 0;
  double beak_jump = 0;
  std::vector<double> tool_jump;           // per body
  std::array<int, 3> lo{}, hi{};           // keys of the occupied voxels' bounding box
  std::vector<std::array<int, 6>> region;  // key ranges of the region's boxes, one voxel wider
  // Per k: whether a voxel lies within k voxels of a free one, and the answer for the voxels of
  // every fill so far (a fill that meets one of them has the same answer).
  mutable std::unordered_map<int, std::unordered_map<uint64_t, bool>> passable;
  mutable std::unordered_map<int, std::unordered_map<uint64_t, bool>> answers;

  bool occupied(int x, int y, int z) const {
    const octomap::OcTreeNode* n = tree->search(octomap::OcTreeKey(x, y, z));
    return n && tree->isNodeOccupied(n);
  }
  bool is_passable(const octomap::OcTreeKey& key, int k) const {
    auto& memo = passable[k];
    auto [it, inserted] = memo.try_emplace(pack(key), false);
    if (!inserted) return it->second;
    bool out = false;
    for (int dx = -k; dx <= k && !out; ++dx)
      for (int dy = -k; dy <= k && !out; ++dy)
        for (int dz = -k; dz <= k && !out; ++dz)
          out = !occupied(key[0] + dx, key[1] + dy, key[2] + dz);
    it->second = out;
    return out;
  }
};

Enclosure::Enclosure(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  const double tol = scene.tolerances.contact;
  const double margin = 1.5 * tol;  // a core must lie deeper than this
  if (!scene.environment || !scene.environment->tree) return;
  const Crow& crow = scene.actor;
  if (crow.beak_radius <= margin || crow.head_radius - crow.beak_radius <= margin) return;
  impl_->beak_jump = crow.beak_radius + tol;
  for (const Body& b : scene.bodies) {
    std::optional<Core> c = core_of(b.shape, tol);
    if (!c || c->depth <= margin) return;
    impl_->tool_jump.push_back(
        std::max(impl_->beak_jump + distance_to_segment(b.frame("handle"), *c),
                 distance_to_segment(b.frame("tip"), *c) + tol));
  }
  const octomap::OcTree& tree = *scene.environment->tree;
  impl_->tree = &tree;
  impl_->resolution = tree.getResolution();
  bool any = false;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    any = true;
    Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(it.getSize() / 2));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(it.getSize() / 2));
  }
  if (!any) return;  // nothing can shut anything in
  octomap::OcTreeKey klo, khi;
  const double r = impl_->resolution;
  if (!tree.coordToKeyChecked(lo.x() + r / 2, lo.y() + r / 2, lo.z() + r / 2, klo) ||
      !tree.coordToKeyChecked(hi.x() - r / 2, hi.y() - r / 2, hi.z() - r / 2, khi))
    return;
  for (int i = 0; i < 3; ++i) {
    impl_->lo[i] = klo[i];
    impl_->hi[i] = khi[i];
  }
  for (const Eigen::AlignedBox3d& box : crow.region) {
    octomap::OcTreeKey a, b;
    if (!tree.coordToKeyChecked(box.min().x(), box.min().y(), box.min().z(), a) ||
        !tree.coordToKeyChecked(box.max().x(), box.max().y(), box.max().z(), b))
      return;  // a region outside the tree's key space: say nothing
    impl_->region.push_back({a[0] - 1, b[0] + 1, a[1] - 1, b[1] + 1, a[2] - 1, b[2] + 1});
  }
  active_ = true;
}

Enclosure::~Enclosure() = default;

bool Enclosure::shut_from_beak(const Eigen::Vector3d& p_W) const {
  return active_ && shut(p_W, impl_->beak_jump);
}

bool Enclosure::shut_from_tool(const Eigen::Vector3d& p_W, int y) const {
  return active_ && shut(p_W, impl_->tool_jump.at(y));
}

bool Enclosure::shut(const Eigen::Vector3d& p_W, double jump) const {
  const Impl& m = *impl_;
  octomap::OcTreeKey start;
  if (!m.tree->coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), start)) return false;
  const int k = static_cast<int>(std::floor(jump / m.resolution)) + 1;
  auto& known = m.answers[k];
  if (auto it = known.find(pack(start)); it != known.end()) return it->second;
  auto outside = [&](const octomap::OcTreeKey& key) {
    for (int i = 0; i < 3; ++i)
      if (key[i] < m.lo[i] - k - 1 || key[i] > m.hi[i] + k + 1) return true;
    return false;
  };
  auto in_region = [&](const octomap::OcTreeKey& key) {
    return std::any_of(m.region.begin(), m.region.end(), [&](const std::array<int, 6>& r) {
      return key[0] >= r[0] && key[0] <= r[1] && key[1] >= r[2] && key[1] <= r[3] &&
             key[2] >= r[4] && key[2] <= r[5];
    });
  };
  // Nothing occupied above it up to the top of the occupied voxels: open to the world above.
  auto open_sky = [&](const octomap::OcTreeKey& key) {
    for (int z = key[2]; z <= m.hi[2]; ++z)
      if (m.occupied(key[0], key[1], z)) return false;
    return true;
  };
  bool shut = true;
  std::vector<uint64_t> seen_list;
  if (m.is_passable(start, k)) {
    std::deque<octomap::OcTreeKey> queue{start};
    std::unordered_set<uint64_t> seen{pack(start)};
    seen_list.push_back(pack(start));
    while (!queue.empty() && shut) {
      octomap::OcTreeKey key = queue.front();
      queue.pop_front();
      ++visited_;
      auto it = known.find(pack(key));
      if (it != known.end()) {  // a voxel of an earlier fill (an open one: shut ones are closed)
        shut = it->second;
        break;
      }
      if (outside(key) || in_region(key) || open_sky(key) || seen.size() > kMaxVoxels) {
        shut = false;
        break;
      }
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            octomap::OcTreeKey n(key[0] + dx, key[1] + dy, key[2] + dz);
            if (seen.count(pack(n)) || !m.is_passable(n, k)) continue;
            seen.insert(pack(n));
            seen_list.push_back(pack(n));
            queue.push_back(n);
          }
    }
  }
  // Every voxel the fill reached is connected to the start: the same answer there. (A fill cut
  // short by the cap says "open" for its voxels too, which errs the safe way.)
  for (uint64_t v : seen_list) known.emplace(v, shut);
  known[pack(start)] = shut;
  return shut;
}

}  // namespace betty::geometry
