// The head's free space on a grid over the actor's region, and what it proves: two head positions
// in different connected parts have no motion between them (MotionPlanner::separated), and
// where the head can get to at all (MotionPlanner::head_cells).
#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/motion_pipeline.h"

namespace betty::geometry {

// The head's free space on a grid: per cell, the connected part it belongs to, or -1 where the
// head does not fit or the cell is outside the region. Sound for separation (never splits
// what the check would join): a path the check accepts has its samples at most check_step
// apart (less than a cell), each at most kOutsideAllowance outside the region and with the head
// at most 2 x contact deep in the environment; the sample's cell centre is within h (the half
// cell diagonal) of it, so the head there is at most 2 x contact + h deep (the depth of a sphere
// changes no faster than its centre moves) and at most kOutsideAllowance + h outside the region:
// a free cell. Consecutive samples lie in the same or neighbouring cells (26-neighbourhood), so
// the path's cells are connected.
struct MotionPlanner::HeadSpace {
  Eigen::Vector3d origin;  // the centre of cell (0, 0, 0)
  double cell = 0;
  int parts = 0;
  Eigen::Vector3i n;
  std::vector<int> part;
  bool inside(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < n.array()).all();
  }
  size_t index(const Eigen::Vector3i& c) const {
    return (static_cast<size_t>(c.z()) * n.y() + c.y()) * n.x() + c.x();
  }
  Eigen::Vector3d centre(const Eigen::Vector3i& c) const {
    return origin + cell * c.cast<double>();
  }
  int at(const Eigen::Vector3i& c) const { return inside(c) ? part[index(c)] : -1; }
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    Eigen::Vector3d q = (p - origin) / cell;
    return Eigen::Vector3i(static_cast<int>(std::lround(q.x())),
                           static_cast<int>(std::lround(q.y())),
                           static_cast<int>(std::lround(q.z())));
  }
  // Calls f(d) for the 26 neighbours d of c and c itself.
  template <typename F>
  static void around(const Eigen::Vector3i& c, F f) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) f(Eigen::Vector3i(c + Eigen::Vector3i(dx, dy, dz)));
  }
  // The parts of the free cells next to p's cell (its own included).
  std::vector<int> parts_near(const Eigen::Vector3d& p) const {
    std::vector<int> out;
    around(cell_of(p), [&](const Eigen::Vector3i& d) {
      int k = at(d);
      if (k >= 0 && std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    });
    return out;
  }
};

const MotionPlanner::HeadSpace& MotionPlanner::head_space() const {
  if (head_space_) return *head_space_;
  auto hs = std::make_shared<HeadSpace>();
  Eigen::AlignedBox3d bounds;
  for (const Eigen::AlignedBox3d& b : scene_.actor.region) bounds.extend(b);
  // 5 mm cells, coarser where the region is large (at most about 2^17 cells); at least the
  // check's step, so that consecutive samples are in neighbouring cells.
  const Eigen::Vector3d size = bounds.sizes();
  hs->cell = std::max({0.005, std::cbrt(size.prod() / 131072.0), 1.01 * options_.check_step});
  const double h = hs->cell * std::sqrt(3.0) / 2;
  hs->origin = bounds.min();
  for (int i = 0; i < 3; ++i) hs->n[i] = static_cast<int>(std::ceil(size[i] / hs->cell)) + 1;
  const size_t cells = static_cast<size_t>(hs->n.prod());
  hs->part.assign(cells, -1);
  std::vector<char> free(cells, 0);
  const double allowance = 2 * scene_.tolerances.contact + h + 1e-4;
  auto fits = [&](const Eigen::Vector3d& c) {
    double out = std::numeric_limits<double>::infinity();
    for (const Eigen::AlignedBox3d& b : scene_.actor.region)
      out = std::min(out, b.exteriorDistance(c));
    if (out > kOutsideAllowance + h + 1e-6) return false;
    if (!collider_.has_environment()) return true;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = c;
    std::optional<Overlap> o = collider_.overlap(Piece::head(), X, Piece::environment(),
                                                 Eigen::Isometry3d::Identity(), false);
    return !o || o->depth <= allowance;
  };
  std::vector<Eigen::Vector3i> all;
  for (int z = 0; z < hs->n.z(); ++z)
    for (int y = 0; y < hs->n.y(); ++y)
      for (int x = 0; x < hs->n.x(); ++x) all.emplace_back(x, y, z);
  for (const Eigen::Vector3i& c : all) free[hs->index(c)] = fits(hs->centre(c));
  // Connected parts, 26-neighbourhood.
  std::vector<Eigen::Vector3i> stack;
  for (const Eigen::Vector3i& seed : all) {
    if (!free[hs->index(seed)] || hs->part[hs->index(seed)] >= 0) continue;
    hs->part[hs->index(seed)] = hs->parts;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Eigen::Vector3i c = stack.back();
      stack.pop_back();
      HeadSpace::around(c, [&](const Eigen::Vector3i& d) {
        if (!hs->inside(d) || !free[hs->index(d)] || hs->part[hs->index(d)] >= 0) return;
        hs->part[hs->index(d)] = hs->parts;
        stack.push_back(d);
      });
    }
    ++hs->parts;
  }
  head_space_ = std::move(hs);
  return *head_space_;
}

bool MotionPlanner::separated(const WorldState& from, const WorldState& to) const {
  // The grid is of a crow's head; an arm's hand and links are another matter.
  if (scene_.arm) return false;
  const Eigen::Vector3d a = from.X_WA.translation(), b = to.X_WA.translation();
  const HeadSpace& hs = head_space();
  const std::vector<int> pa = hs.parts_near(a), pb = hs.parts_near(b);
  for (int k : pa)
    if (std::find(pb.begin(), pb.end(), k) != pb.end()) return false;
  return true;
}

std::vector<Eigen::Vector3d> MotionPlanner::head_cells(const Eigen::Vector3d& start,
                                                       double& slack) const {
  slack = 0;
  if (scene_.arm) return {};  // (separated())
  const HeadSpace& hs = head_space();
  const std::vector<int> parts = hs.parts_near(start);
  std::vector<Eigen::Vector3d> out;
  slack = hs.cell * std::sqrt(3.0) / 2;
  if (hs.parts <= 1 && !parts.empty()) return out;  // one part: the whole region
  for (int z = 0; z < hs.n.z(); ++z)
    for (int y = 0; y < hs.n.y(); ++y)
      for (int x = 0; x < hs.n.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        const int k = hs.at(c);
        if (k >= 0 && std::find(parts.begin(), parts.end(), k) != parts.end())
          out.push_back(hs.centre(c));
      }
  return out;
}

}  // namespace betty::geometry
