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
  double beak_seed = 0;                     // the beak tip's target from the beak's axis
  std::vector<double> tool_seed, tool_hop;  // per body: its tip's target, the grip's hop
  std::array<int, 3> lo{}, hi{};            // keys of the occupied voxels' bounding box
  std::vector<std::array<int, 6>> region;   // key ranges of the region's boxes, one voxel wider
  // Per hop (in micrometres): the answer for the voxels of every fill so far (a fill that meets
  // one of them has the same answer).
  mutable std::unordered_map<int64_t, std::unordered_map<uint64_t, bool>> answers;

  bool occupied(int x, int y, int z) const {
    const octomap::OcTreeNode* n = tree->search(octomap::OcTreeKey(x, y, z));
    return n && tree->isNodeOccupied(n);
  }
  bool free(const octomap::OcTreeKey& k) const { return !occupied(k[0], k[1], k[2]); }
  // The least distance between the boxes of two voxels `d` keys apart.
  double gap(int dx, int dy, int dz) const {
    auto g = [](int d) { return std::max(0, std::abs(d) - 1); };
    return resolution * std::sqrt(double(g(dx) * g(dx) + g(dy) * g(dy) + g(dz) * g(dz)));
  }
  // The box of a voxel.
  Eigen::AlignedBox3d box(const octomap::OcTreeKey& k) const {
    const octomap::point3d c = tree->keyToCoord(k);
    const Eigen::Vector3d centre(c.x(), c.y(), c.z()),
        half = Eigen::Vector3d::Constant(resolution / 2);
    return {centre - half, centre + half};
  }
};

Enclosure::Enclosure(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  const double tol = scene.tolerances.contact;
  const double margin = 1.5 * tol;  // a core must lie deeper than this
  if (!scene.environment || !scene.environment->tree) return;
  const Crow& crow = scene.actor;
  if (crow.beak_radius <= margin || crow.head_radius - crow.beak_radius <= margin) return;
  impl_->beak_seed = crow.beak_radius + tol;
  for (const Body& b : scene.bodies) {
    // Either form the body may take: the larger seed and hop.
    double seed = 0, hop = 0;
    for (int form : {Body::kStraight, Body::kBent}) {
      if (form == Body::kBent && !b.bent) continue;
      std::optional<Core> c = core_of(b.shape_in(form), tol);
      if (!c || c->depth <= margin) return;
      seed = std::max(seed, distance_to_segment(b.frame("tip", form), *c) + tol);
      const double grip = crow.beak_radius + tol + distance_to_segment(b.frame("handle", form), *c);
      hop = std::max(hop, grip - (crow.beak_radius - tol) - (c->depth - tol));
    }
    impl_->tool_seed.push_back(seed);
    impl_->tool_hop.push_back(hop);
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

bool Enclosure::shut_from_beak(const Eigen::Vector3d& p_W, double radius) const {
  return active_ && shut(p_W, impl_->beak_seed + radius, 0);
}

bool Enclosure::shut_from_tool(const Eigen::Vector3d& p_W, int y) const {
  return active_ && shut(p_W, impl_->tool_seed.at(y), impl_->tool_hop.at(y));
}

bool Enclosure::shut(const Eigen::Vector3d& p_W, double seed, double hop) const {
  const Impl& m = *impl_;
  octomap::OcTreeKey centre;
  if (!m.tree->coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), centre)) return false;
  // The steps of the fill: the 26 neighbours, and the voxels whose boxes lie at most `hop` apart.
  const int reach = 1 + static_cast<int>(std::ceil(hop / m.resolution));
  std::vector<std::array<int, 3>> steps;
  for (int dx = -reach; dx <= reach; ++dx)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dz = -reach; dz <= reach; ++dz)
        if ((dx || dy || dz) && m.gap(dx, dy, dz) <= hop + 1e-12) steps.push_back({dx, dy, dz});
  auto& known = m.answers[static_cast<int64_t>(std::llround(hop * 1e6))];
  const int margin = reach + 1;
  auto outside = [&](const octomap::OcTreeKey& key) {
    for (int i = 0; i < 3; ++i)
      if (key[i] < m.lo[i] - margin || key[i] > m.hi[i] + margin) return true;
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
  // The seeds: the free voxels whose boxes lie within `seed` of the target.
  std::deque<octomap::OcTreeKey> queue;
  std::unordered_set<uint64_t> seen;
  std::vector<uint64_t> seen_list;
  const int around = 1 + static_cast<int>(std::ceil(seed / m.resolution));
  for (int dx = -around; dx <= around; ++dx)
    for (int dy = -around; dy <= around; ++dy)
      for (int dz = -around; dz <= around; ++dz) {
        const octomap::OcTreeKey k(centre[0] + dx, centre[1] + dy, centre[2] + dz);
        if (m.box(k).exteriorDistance(p_W) > seed || !m.free(k)) continue;
        if (seen.insert(pack(k)).second) {
          seen_list.push_back(pack(k));
          queue.push_back(k);
        }
      }
  bool shut = true;
  while (!queue.empty() && shut) {
    const octomap::OcTreeKey key = queue.front();
    queue.pop_front();
    ++visited_;
    if (auto it = known.find(pack(key)); it != known.end()) {
      shut = it->second;  // a voxel of an earlier fill (an open one: shut ones are closed)
      break;
    }
    if (outside(key) || in_region(key) || open_sky(key) || seen.size() > kMaxVoxels) {
      shut = false;
      break;
    }
    for (const std::array<int, 3>& d : steps) {
      const octomap::OcTreeKey n(key[0] + d[0], key[1] + d[1], key[2] + d[2]);
      if (seen.count(pack(n)) || !m.free(n)) continue;
      seen.insert(pack(n));
      seen_list.push_back(pack(n));
      queue.push_back(n);
    }
  }
  // Every voxel the fill reached is connected to the seeds: the same answer there. (A fill cut
  // short by the cap says "open" for its voxels too, which errs the safe way.)
  for (uint64_t v : seen_list) known.emplace(v, shut);
  return shut;
}

}  // namespace betty::geometry
