#include "geometry/enclosure.h"

#include <octomap/octomap.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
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
  double quantum = 1e-4;                    // the world's position quantum
  double beak_seed = 0;                     // the beak tip's target from the beak's axis
  std::vector<double> tool_seed, tool_hop;  // per body: its tip's target, the grip's hop
  std::array<int, 3> lo{}, hi{};            // keys of the occupied voxels' bounding box
  std::vector<std::array<int, 6>> region;   // key ranges of the region's boxes, one voxel wider
  // Per hop (in micrometres): the answer for the voxels of every fill so far (a fill that meets
  // one of them has the same answer).
  mutable std::unordered_map<int64_t, std::unordered_map<uint64_t, bool>> answers;
  // The beak's path (far_from_beak): its length from the head's centre to the end of the beak's
  // axis, and how far the head's centre lies from every occupied voxel where the head fits.
  bool head_and_beak = false;
  double beak_path = 0, head_clear = 0;
  mutable std::map<std::array<int64_t, 4>, bool> far_answers;  // per target (quantised), seed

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
  // The beak is a capsule from the head's centre whose rounded end is the grasp point: its axis
  // ends a beak radius short of it.
  impl_->beak_path = crow.grasp_point_A().norm() - crow.beak_radius;
  impl_->head_and_beak = !crow.is_arm();  // an arm's hand is no head with a beak
  impl_->head_clear = crow.head_radius - tol;
  bool tools_ok = true;
  for (const Body& b : scene.bodies) {
    // Either form the body may take: the larger seed and hop.
    double seed = 0, hop = 0;
    for (int form : {Body::kStraight, Body::kBent}) {
      if (form == Body::kBent && !b.bent) continue;
      std::optional<Core> c = core_of(b.shape_in(form), tol);
      if (!c || c->depth <= margin) {
        tools_ok = false;  // too thin for the argument: no answer for tools
        break;
      }
      seed = std::max(seed, distance_to_segment(b.frame("tip", form), *c) + tol);
      const double grip = crow.beak_radius + tol + distance_to_segment(b.frame("handle", form), *c);
      hop = std::max(hop, grip - (crow.beak_radius - tol) - (c->depth - tol));
    }
    impl_->tool_seed.push_back(seed);
    impl_->tool_hop.push_back(hop);
  }
  tools_active_ = tools_ok;
  const octomap::OcTree& tree = *scene.environment->tree;
  impl_->tree = &tree;
  impl_->quantum = scene.tolerances.position_quantum;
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
  return active_ &&
         (shut(p_W, impl_->beak_seed + radius, 0) || far_from_beak(p_W, impl_->beak_seed + radius));
}

bool Enclosure::shut_from_tool(const Eigen::Vector3d& p_W, int y) const {
  return active_ && tools_active_ && shut(p_W, impl_->tool_seed.at(y), impl_->tool_hop.at(y));
}

bool Enclosure::far_from_beak(const Eigen::Vector3d& p_W, double seed) const {
  const Impl& m = *impl_;
  if (!m.head_and_beak) return false;
  const double r = m.resolution;
  octomap::OcTreeKey centre;
  if (!m.tree->coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), centre)) return false;
  // Cached per target rounded to the position quantum (and seed): the seeds are taken a quantum
  // wider, so that the answer holds for every target that rounds so.
  const std::array<int64_t, 4> id{std::llround(p_W.x() / m.quantum),
                                  std::llround(p_W.y() / m.quantum),
                                  std::llround(p_W.z() / m.quantum), std::llround(seed * 1e7)};
  seed += m.quantum;
  if (auto it = m.far_answers.find(id); it != m.far_answers.end()) return it->second;
  const int hops = static_cast<int>(std::ceil(m.beak_path / r - 1e-9));
  const int around = 1 + static_cast<int>(std::ceil(seed / r));
  const int clear = 1 + static_cast<int>(std::ceil(m.head_clear / r));
  const int half = hops + around + clear;
  const int n = 2 * half + 1;
  if (n > 128) return false;  // a grid too fine for the beak's length: no answer
  // The occupied voxels of the cube of side n about the target's voxel, from the tree's leaves.
  std::vector<char> occ(static_cast<size_t>(n) * n * n, 0);
  auto index = [n](int x, int y, int z) { return (static_cast<size_t>(z) * n + y) * n + x; };
  const int base[3] = {centre[0] - half, centre[1] - half, centre[2] - half};
  for (int i = 0; i < 3; ++i)
    if (base[i] < 1 || base[i] + n >= 65535) return false;
  const octomap::OcTreeKey kmin(base[0], base[1], base[2]),
      kmax(base[0] + n - 1, base[1] + n - 1, base[2] + n - 1);
  for (auto it = m.tree->begin_leafs_bbx(kmin, kmax), end = m.tree->end_leafs_bbx(); it != end;
       ++it) {
    if (!m.tree->isNodeOccupied(*it)) continue;
    const double h = it.getSize() / 2 - r / 2;  // centre to the centre of its outermost voxels
    const octomap::OcTreeKey a = m.tree->coordToKey(it.getX() - h, it.getY() - h, it.getZ() - h),
                             b = m.tree->coordToKey(it.getX() + h, it.getY() + h, it.getZ() + h);
    int lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::max(0, int(a[i]) - base[i]);
      hi[i] = std::min(n - 1, int(b[i]) - base[i]);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) occ[index(x, y, z)] = 1;
  }
  // Where the head's centre may be in a voxel: within the region (one voxel wider), and no
  // occupied voxel's box nearer its centre than the head's clearance less half the voxel's
  // diagonal (a centre in the voxel with that clearance lies at most so far from it).
  const double near = m.head_clear - r * std::sqrt(3.0) / 2;
  std::vector<std::array<int, 3>> crowd;
  for (int dz = -clear; dz <= clear; ++dz)
    for (int dy = -clear; dy <= clear; ++dy)
      for (int dx = -clear; dx <= clear; ++dx) {
        auto g = [r](int d) { return std::max(0.0, (std::abs(d) - 0.5) * r); };
        if (std::sqrt(g(dx) * g(dx) + g(dy) * g(dy) + g(dz) * g(dz)) < near)
          crowd.push_back({dx, dy, dz});
      }
  auto head_fits = [&](int x, int y, int z) {
    const int k[3] = {x + base[0], y + base[1], z + base[2]};
    const bool in_region =
        std::any_of(m.region.begin(), m.region.end(), [&](const std::array<int, 6>& b) {
          return k[0] >= b[0] && k[0] <= b[1] && k[1] >= b[2] && k[1] <= b[3] && k[2] >= b[4] &&
                 k[2] <= b[5];
        });
    if (!in_region) return false;
    for (const std::array<int, 3>& d : crowd)
      if (occ[index(x + d[0], y + d[1], z + d[2])]) return false;
    return true;
  };
  // Breadth first from the seeds (free voxels whose boxes lie within `seed` of the target), at
  // most `hops` steps to the 26 neighbours through free voxels.
  std::vector<int> depth(occ.size(), -1);
  std::vector<std::array<int, 3>> frontier, next;
  for (int dz = -around; dz <= around; ++dz)
    for (int dy = -around; dy <= around; ++dy)
      for (int dx = -around; dx <= around; ++dx) {
        const int x = half + dx, y = half + dy, z = half + dz;
        const octomap::OcTreeKey k(base[0] + x, base[1] + y, base[2] + z);
        if (occ[index(x, y, z)] || m.box(k).exteriorDistance(p_W) > seed) continue;
        depth[index(x, y, z)] = 0;
        frontier.push_back({x, y, z});
      }
  bool far = true;
  for (int level = 0; far && !frontier.empty(); ++level) {
    for (const std::array<int, 3>& c : frontier) {
      ++visited_;
      if (head_fits(c[0], c[1], c[2])) {
        far = false;
        break;
      }
      if (level == hops) continue;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const size_t i = index(c[0] + dx, c[1] + dy, c[2] + dz);
            if (occ[i] || depth[i] >= 0) continue;
            depth[i] = level + 1;
            next.push_back({c[0] + dx, c[1] + dy, c[2] + dz});
          }
    }
    frontier.swap(next);
    next.clear();
  }
  m.far_answers.emplace(id, far);
  return far;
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
