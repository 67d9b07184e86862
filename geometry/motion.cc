#include "geometry/motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "geometry/arm.h"
#include "geometry/solve.h"

namespace betty::geometry {

namespace {

using namespace solve;

constexpr double kSmoothWeight = 1.0;
// The farthest the head may be outside its region on the way, where an end of the step lies
// outside it (letting go draws the head back along a contact normal).
constexpr double kOutsideAllowance = 0.02;

// Squared steps between consecutive waypoints: the head's travel, and its turn times the lever.
struct SmoothCost {
  double lever;
  template <typename T>
  bool operator()(const T* p0, const T* q0, const T* p1, const T* q1, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = T(kSmoothWeight) * (p1[i] - p0[i]);
    for (int i = 0; i < 4; ++i) r[3 + i] = T(kSmoothWeight * lever) * (q1[i] - q0[i]);
    return true;
  }
};

double turn_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = qa.slerp(t, qb).toRotationMatrix();
  X.translation() = (1 - t) * a.translation() + t * b.translation();
  return X;
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  Eigen::Vector3d ab = b - a;
  double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0;
  return (a + t * ab - p).norm();
}

// Exactly equal, bit for bit: two computations from equal inputs give equal results.
bool same(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return a.matrix() == b.matrix();
}
bool same(const Piece& a, const Piece& b) {
  return a == b && a.form == b.form;
}
bool same(const MovingPiece& a, const MovingPiece& b) {
  return same(a.piece, b.piece) && same(a.X_AP, b.X_AP);
}
bool same(const Pair& a, const Pair& b) {
  return same(a.m, b.m) && same(a.o.piece, b.o.piece) && same(a.o.X_WO, b.o.X_WO) &&
         a.padded == b.padded;
}
template <typename T>
bool same(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

}  // namespace

struct MotionPlanner::Setup {
  WorldState along;  // the world on the way: carried bodies as in `from`, the rest where they lie
  std::vector<MovingPiece> moving;
  std::vector<Obstacle> obstacles;
  std::vector<Pair> pairs;  // moving x obstacle, but the pairs that touch on purpose
  double lever = 0;
  // An arm's joints at the two ends, and how far a point of its links or of what it carries
  // can be from a joint's axis (a joint's turn by a moves no point farther than reach * a).
  Eigen::VectorXd q_from, q_to;
  double reach = 0;
};

MotionPlanner::Setup MotionPlanner::setup(const WorldState& from, const WorldState& to) const {
  Setup out;
  out.along = from;
  out.moving = {{Piece::head(), Eigen::Isometry3d::Identity()}};
  if (!scene_.arm) out.moving.push_back({Piece::beak(), Eigen::Isometry3d::Identity()});
  if (collider_.has_environment())
    out.obstacles.push_back({Piece::environment(), Eigen::Isometry3d::Identity()});
  out.lever = scene_.arm ? kHandLever : scene_.actor.grasp_point_A().norm();
  for (size_t b = 0; b < from.bodies.size(); ++b) {
    const int bi = static_cast<int>(b);
    const bool before = held_by_actor(from, bi), after = held_by_actor(to, bi);
    if (before && after) {
      Eigen::Isometry3d X_AB = from.X_WA.inverse() * from.bodies[b].X_WB;
      out.moving.push_back({Piece::of_body(from, bi), X_AB});
      out.lever =
          std::max(out.lever, X_AB.translation().norm() +
                                  bounding_radius(scene_.bodies[b].shape_in(from.bodies[b].form)));
      continue;
    }
    // Let go: an obstacle where it comes to rest; otherwise where it lies before the step.
    const WorldState& where = before ? to : from;
    out.along.bodies[b] = where.bodies[b];
    out.obstacles.push_back({Piece::of_body(where, bi), where.bodies[b].X_WB});
  }
  // The pairs that touch on purpose at an end of the step (a grip, a hook) are exempt.
  const ContactRules& rules = collider_.contacts();
  for (const MovingPiece& m : out.moving)
    for (const Obstacle& o : out.obstacles)
      if (!rules.joined_at_an_end(m.piece, o.piece, from, to)) out.pairs.push_back({m, o, true});
  if (scene_.arm) {
    out.q_from = from.q;
    out.q_to = to.q;
    // The links' offsets from the base along the chain, the hand's, and the carried chain's.
    double r = out.lever;
    for (const ArmJoint& j : scene_.arm->joints) r += j.X_PJ.translation().norm();
    r += scene_.arm->gripper.X_LG.translation().norm();
    for (const MovingPiece& m : out.moving)
      if (m.piece.kind == Piece::kBody)
        r = std::max(r, out.lever + m.X_AP.translation().norm() +
                            bounding_radius(scene_.bodies[m.piece.body].shape_in(m.piece.form)));
    out.reach = r;
  }
  return out;
}

// One sample of a path: the hand (head), its chain, the region, and an arm's links at q.
std::optional<MotionBlock> MotionPlanner::sample(const Setup& s, const std::vector<PairRef>& pairs,
                                                 const Eigen::Isometry3d& X,
                                                 const Eigen::VectorXd* q, double fraction,
                                                 int segment, double allowed) const {
  const double tol = 2 * scene_.tolerances.contact;
  const Eigen::Vector3d head = X.translation();
  if (outside(head) > allowed) {
    MotionBlock b{Piece::head(), Piece::head(), 0, fraction, segment, head, {}};
    return b;
  }
  for (size_t k : pairs) {
    const Pair& pr = s.pairs[k];
    std::optional<Overlap> o =
        collider_.overlap(pr.m.piece, X * pr.m.X_AP, pr.o.piece, pr.o.X_WO, false);
    if (o && o->depth > tol)
      return MotionBlock{pr.m.piece, pr.o.piece, o->depth, fraction, segment, o->point, {}};
  }
  if (q) {
    // The links but the hand (checked above with the chain): the environment, every body where
    // it is on the way (the carried ones moved with the hand), and each other.
    WorldState w = s.along;
    move_actor(w, X);
    ArmCollisionRequest request;
    request.gripper = false;
    request.stop_at_first = true;
    request.tolerance = tol;
    std::vector<Collision> hit = arm_collisions(*scene_.arm, collider_, scene_, w, *q, request);
    if (!hit.empty()) {
      const Eigen::Isometry3d X_WL =
          link_poses(*scene_.arm, *q)[collider_.link_shapes().at(hit[0].a.shape).link];
      return MotionBlock{hit[0].a,    hit[0].b, -hit[0].distance, fraction,
                         segment,     X_WL.translation(), {}};
    }
  }
  return std::nullopt;
}

double MotionPlanner::outside(const Eigen::Vector3d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Eigen::AlignedBox3d& b : scene_.actor.region) d = std::min(d, b.exteriorDistance(p));
  return d;
}

// The pairs of `s` whose obstacle the path's chain can come near: the environment, and bodies
// within the chain's lever (and their own size, and 2 cm) of the head's path.
std::vector<MotionPlanner::PairRef> MotionPlanner::near(
    const Setup& s, const std::vector<Eigen::Isometry3d>& path) const {
  std::vector<PairRef> out;
  for (size_t k = 0; k < s.pairs.size(); ++k) {
    const Piece& o = s.pairs[k].o.piece;
    if (o.kind == Piece::kBody) {
      const Eigen::Vector3d c = s.pairs[k].o.X_WO.translation();
      const double reach = s.lever + bounding_radius(scene_.bodies[o.body].shape_in(o.form)) + 0.02;
      double d = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i + 1 < path.size(); ++i)
        d = std::min(d, distance_to_segment(c, path[i].translation(), path[i + 1].translation()));
      if (path.size() == 1) d = (c - path[0].translation()).norm();
      if (d > reach) continue;
    }
    out.push_back(k);
  }
  return out;
}

std::vector<Pair> MotionPlanner::near_pairs(
    const Setup& s, const std::vector<std::vector<Eigen::Isometry3d>>& paths) const {
  std::vector<char> near_any(s.pairs.size(), 0);
  for (const std::vector<Eigen::Isometry3d>& path : paths)
    for (size_t k : near(s, path)) near_any[k] = 1;
  std::vector<Pair> out;
  for (size_t k = 0; k < s.pairs.size(); ++k)
    if (near_any[k]) out.push_back(s.pairs[k]);
  return out;
}

std::optional<MotionBlock> MotionPlanner::check(const Setup& s,
                                                const std::vector<Eigen::Isometry3d>& path,
                                                int& samples,
                                                std::vector<Eigen::VectorXd>* joints) const {
  const std::vector<PairRef> pairs = near(s, path);
  double total = 0;
  std::vector<double> lengths;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    lengths.push_back((path[i + 1].translation() - path[i].translation()).norm() +
                      s.lever * turn_between(path[i], path[i + 1]));
    total += lengths.back();
  }
  // The head stays in its region; where a step left it a little outside (letting go draws the
  // head back along a contact normal), no farther out than at the farther end.
  const double allowed = std::min(kOutsideAllowance, std::max(outside(path.front().translation()),
                                                              outside(path.back().translation()))) +
                         1e-6;
  // An arm follows the hand by inverse kinematics from the joints of the sample before; where a
  // joint turns much between two samples (a posture near a singularity), the links are checked
  // on joint-space samples between them too.
  const bool arm = scene_.arm != nullptr;
  Eigen::VectorXd q = s.q_from;
  if (joints) {
    joints->clear();
    if (arm) joints->push_back(q);
  }
  auto links_between = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                           const Eigen::Isometry3d& X, double fraction,
                           int segment) -> std::optional<MotionBlock> {
    const double span = (b - a).cwiseAbs().maxCoeff() * s.reach;
    const int m = static_cast<int>(std::ceil(span / options_.check_step));
    for (int k = 1; k < m; ++k) {
      const Eigen::VectorXd qk = a + (b - a) * (static_cast<double>(k) / m);
      ++samples;
      if (auto block = sample(s, {}, X, &qk, fraction, segment, 1e9)) return block;
    }
    return std::nullopt;
  };
  double done = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil(lengths[i] / options_.check_step)));
    for (int j = 1; j <= n; ++j) {
      const double t = static_cast<double>(j) / n;
      const Eigen::Isometry3d X = interpolate(path[i], path[i + 1], t);
      ++samples;
      const double fraction = total > 0 ? (done + t * lengths[i]) / total : 1.0;
      const int segment = static_cast<int>(i);
      if (arm) {
        IkTarget target;
        target.p_WG = X.translation();
        target.R_WG = X.rotation();
        IkOptions options;
        options.starts = 1;
        options.max_solutions = 1;
        const IkResult ik = solve_ik(*scene_.arm, target, q, options);
        if (ik.solutions.empty())
          return MotionBlock{Piece::head(), Piece::head(), 0, fraction, segment, X.translation(),
                             "the arm cannot follow its hand"};
        const Eigen::VectorXd next = ik.solutions[0].q;
        if (auto block = links_between(q, next, X, fraction, segment)) return block;
        q = next;
      }
      if (auto block = sample(s, pairs, X, arm ? &q : nullptr, fraction, segment, allowed))
        return block;
    }
    done += lengths[i];
    if (arm && joints) joints->push_back(q);
  }
  if (arm) {
    // The path's end in the end world's posture: the hand there, the joints a little apart at
    // most (the inverse kinematics' tolerance); another posture would need a motion of its own.
    if ((q - s.q_to).cwiseAbs().maxCoeff() > 0.05)
      return MotionBlock{Piece::head(), Piece::head(), 0, 1.0,
                         static_cast<int>(path.size()) - 2, path.back().translation(),
                         "the arm reaches the end in another posture"};
    if (auto block = links_between(q, s.q_to, path.back(), 1.0,
                                   static_cast<int>(path.size()) - 2))
      return block;
    if (joints) joints->back() = s.q_to;
  }
  return std::nullopt;
}

std::optional<MotionBlock> MotionPlanner::check_joints(const Setup& s,
                                                       const std::vector<Eigen::VectorXd>& qs,
                                                       int& samples) const {
  std::vector<Eigen::Isometry3d> hands;
  for (const Eigen::VectorXd& q : qs) hands.push_back(gripper_pose(*scene_.arm, q));
  const std::vector<PairRef> pairs = near(s, hands);
  const double allowed = std::min(kOutsideAllowance, std::max(outside(hands.front().translation()),
                                                              outside(hands.back().translation()))) +
                         1e-6;
  for (size_t i = 0; i + 1 < qs.size(); ++i) {
    const double span = (qs[i + 1] - qs[i]).cwiseAbs().maxCoeff() * s.reach;
    const int n = std::max(1, static_cast<int>(std::ceil(span / options_.check_step)));
    for (int j = 1; j <= n; ++j) {
      const double t = static_cast<double>(j) / n;
      const Eigen::VectorXd q = qs[i] + (qs[i + 1] - qs[i]) * t;
      ++samples;
      const double fraction = (i + t) / static_cast<double>(qs.size() - 1);
      if (auto block = sample(s, pairs, gripper_pose(*scene_.arm, q), &q, fraction,
                              static_cast<int>(i), allowed))
        return block;
    }
  }
  return std::nullopt;
}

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

Likeness MotionPlanner::recognise(const std::vector<const Motion*>& failed, const WorldState& from,
                                  const WorldState& to) const {
  if (failed.empty()) return Likeness::kUnlike;
  const Setup s = setup(from, to);
  Likeness best = Likeness::kUnlike;
  for (const Motion* f : failed) {
    const MotionInputs& in = f->inputs;
    const bool same_start = same(from.X_WA, in.start), same_end = same(to.X_WA, in.end);
    if (!same(s.moving, in.moving)) continue;
    // Every path tried is the same, and so is every pair any of them comes near: the same
    // computation, the same outcome.
    // (An arm's links meet other things than the chain does: alike at most.)
    if (same_start && same_end && same(near_pairs(s, in.tried), in.near)) {
      if (!scene_.arm) return Likeness::kSame;
      best = Likeness::kAlike;
      continue;
    }
    if (same_start || same_end) {
      best = Likeness::kAlike;
      continue;
    }
    // The straight path passes near a place where a path of the failed motion was blocked, by
    // the same moving piece, and what blocked it (the environment, the region, or a body) is
    // still there.
    const Eigen::Vector3d a = from.X_WA.translation(), b = to.X_WA.translation();
    for (const MotionBlock& block : f->blocks) {
      bool there = block.obstacle.kind != Piece::kBody;
      for (const Pair& was : in.near) {
        if (there) break;
        if (!same(was.o.piece, block.obstacle) || !same(was.m.piece, block.moving)) continue;
        for (const Pair& pr : s.pairs)
          if (same(pr, was)) there = true;
      }
      if (there && distance_to_segment(block.point, a, b) <= s.lever + 0.02) {
        best = Likeness::kAlike;
        break;
      }
    }
  }
  return best;
}

std::string MotionPlanner::describe(const MotionBlock& b) const {
  char where[96];
  std::snprintf(where, sizeof where, " at %.0f%% of the way, near (%.3f, %.3f, %.3f)",
                100 * b.fraction, b.point.x(), b.point.y(), b.point.z());
  if (!b.note.empty()) return b.note + where;
  if (b.obstacle.kind == Piece::kHead)
    return scene_.actor.name + "'s " + scene_.actor.head_word() + " leaves its region" + where;
  char depth[48];
  std::snprintf(depth, sizeof depth, " (%.1f mm deep)", 1000 * b.depth);
  return collider_.name(b.moving, scene_) + " passes through " +
         collider_.name(b.obstacle, scene_) + depth + where;
}

Motion MotionPlanner::plan(const WorldState& from, const WorldState& to) const {
  Motion out;
  const Setup s = setup(from, to);
  out.inputs.start = from.X_WA;
  out.inputs.end = to.X_WA;
  out.inputs.moving = s.moving;
  // Waypoints about a centimetre of the chain's motion apart (at least options_.waypoints, at
  // most 40), so that the optimised path cuts few corners between them.
  const double span = (to.X_WA.translation() - from.X_WA.translation()).norm() +
                      s.lever * turn_between(from.X_WA, to.X_WA);
  const int k =
      std::clamp(static_cast<int>(std::ceil(span / 0.01)) + 1, std::max(3, options_.waypoints), 40);
  std::vector<Eigen::VectorXd> joints;  // an arm's, at the waypoints of the path judged last
  auto worlds_of = [&](const std::vector<Eigen::Isometry3d>& path) {
    std::vector<WorldState> worlds;
    for (size_t i = 0; i < path.size(); ++i) {
      if (i == 0) {
        worlds.push_back(from);
      } else if (i + 1 == path.size()) {
        worlds.push_back(to);
      } else {
        WorldState w = s.along;
        move_actor(w, path[i]);
        if (scene_.arm) w.q = joints.at(i);
        worlds.push_back(quantised(scene_, w));
      }
    }
    return worlds;
  };
  auto finish = [&](const std::vector<Eigen::Isometry3d>& path) {
    out.found = true;
    out.path = path;
    out.worlds = worlds_of(path);
    out.length = 0;
    for (size_t i = 0; i + 1 < path.size(); ++i)
      out.length += (path[i + 1].translation() - path[i].translation()).norm() +
                    s.lever * turn_between(path[i], path[i + 1]);
    return out;
  };
  auto judge = [&](const std::vector<Eigen::Isometry3d>& path) {
    ++out.attempts;
    out.inputs.tried.push_back(path);
    std::optional<MotionBlock> b = check(s, path, out.checked, &joints);
    if (b) out.blocks.push_back(*b);
    return !b;
  };
  // An arm's joints turned straight from the start's to the end's, the hand where they put it.
  auto judge_joints = [&]() {
    std::vector<Eigen::VectorXd> qs;
    std::vector<Eigen::Isometry3d> path;
    for (int i = 0; i < k; ++i) {
      const double t = double(i) / (k - 1);
      qs.push_back(s.q_from + (s.q_to - s.q_from) * t);
      path.push_back(i == 0 ? from.X_WA : i + 1 == k ? to.X_WA : gripper_pose(*scene_.arm, qs[i]));
    }
    ++out.attempts;
    out.inputs.tried.push_back(path);
    std::optional<MotionBlock> b = check_joints(s, qs, out.checked);
    if (b) {
      out.blocks.push_back(*b);
      return std::optional<std::vector<Eigen::Isometry3d>>();
    }
    joints = qs;
    return std::optional<std::vector<Eigen::Isometry3d>>(path);
  };

  // The straight path.
  std::vector<Eigen::Isometry3d> straight;
  for (int i = 0; i < k; ++i)
    straight.push_back(interpolate(from.X_WA, to.X_WA, double(i) / (k - 1)));
  if (judge(straight)) return finish(straight);
  std::vector<std::string> tried = {"straight"};
  if (scene_.arm) {
    tried.push_back("the joints turned straight");
    if (auto path = judge_joints()) return finish(*path);
  }
  if (separated(from, to)) {
    char where[160];
    const Eigen::Vector3d a = from.X_WA.translation(), b = to.X_WA.translation();
    std::snprintf(where, sizeof where, " from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f)", a.x(),
                  a.y(), a.z(), b.x(), b.y(), b.z());
    out.reason =
        "no collision-free motion can exist: the environment parts the head's region, "
        "and no path of the head alone leads" +
        std::string(where) + "; straight, " + describe(out.blocks.back());
    out.inputs.near = near_pairs(s, out.inputs.tried);
    return out;
  }

  // Optimised from a start path: ends fixed, inner waypoints free in the region's bounding box.
  Eigen::AlignedBox3d bounds;
  for (const Eigen::AlignedBox3d& b : scene_.actor.region) bounds.extend(b);
  auto optimise = [&](const std::vector<Eigen::Isometry3d>& start) {
    std::vector<std::array<double, 7>> x(start.size());
    for (size_t i = 0; i < start.size(); ++i) {
      to_params(start[i], x[i].data(), x[i].data() + 3);
      if (i > 0) {
        double dot = 0;
        for (int j = 3; j < 7; ++j) dot += x[i][j] * x[i - 1][j];
        if (dot < 0)
          for (int j = 3; j < 7; ++j) x[i][j] = -x[i][j];
      }
    }
    std::vector<Pair> near_pairs;
    for (size_t k : near(s, start)) near_pairs.push_back(s.pairs[k]);
    ceres::Problem problem;
    for (size_t i = 0; i < x.size(); ++i) {
      problem.AddParameterBlock(x[i].data(), 3);
      problem.AddParameterBlock(x[i].data() + 3, 4, new ceres::EigenQuaternionManifold);
      if (i == 0 || i + 1 == x.size()) {
        problem.SetParameterBlockConstant(x[i].data());
        problem.SetParameterBlockConstant(x[i].data() + 3);
        continue;
      }
      for (int j = 0; j < 3; ++j) {
        problem.SetParameterLowerBound(x[i].data(), j, bounds.min()[j]);
        problem.SetParameterUpperBound(x[i].data(), j, bounds.max()[j]);
      }
      problem.AddResidualBlock(new ClearanceCost(collider_, near_pairs), nullptr, x[i].data(),
                               x[i].data() + 3);
    }
    for (size_t i = 0; i + 1 < x.size(); ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<SmoothCost, 7, 3, 4, 3, 4>(new SmoothCost{s.lever}),
          nullptr, x[i].data(), x[i].data() + 3, x[i + 1].data(), x[i + 1].data() + 3);
    ceres::Solver::Summary summary;
    // The waypoints form a chain: a sparse solver, where Ceres has one (dense QR was most of
    // the time of a long motion).
    ceres::Solver::Options so = solver_options(options_.max_iterations);
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    }
    ceres::Solve(so, &problem, &summary);
    std::vector<Eigen::Isometry3d> path;
    for (size_t i = 0; i < x.size(); ++i)
      path.push_back(i == 0              ? from.X_WA
                     : i + 1 == x.size() ? to.X_WA
                                         : pose_of(x[i].data(), x[i].data() + 3));
    return path;
  };
  std::vector<Eigen::Isometry3d> optimised = optimise(straight);
  tried.push_back("optimised");
  if (judge(optimised)) return finish(optimised);

  // Paths through two intermediate points: the first segment in the start's orientation, the
  // middle one turning, the last in the end's; the points held in the region's bounding box.
  const Eigen::Vector3d a = from.X_WA.translation(), b = to.X_WA.translation();
  auto through = [&](Eigen::Vector3d p1, Eigen::Vector3d p2) {
    p1 = p1.cwiseMax(bounds.min()).cwiseMin(bounds.max());
    p2 = p2.cwiseMax(bounds.min()).cwiseMin(bounds.max());
    std::vector<Eigen::Isometry3d> path;
    for (int i = 0; i < k; ++i) {
      const double t = double(i) / (k - 1);
      Eigen::Isometry3d X;
      if (t <= 1.0 / 3) {
        X = from.X_WA;
        X.translation() = a + (p1 - a) * (3 * t);
      } else if (t < 2.0 / 3) {
        X = interpolate(from.X_WA, to.X_WA, 3 * t - 1);
        X.translation() = p1 + (p2 - p1) * (3 * t - 1);
      } else {
        X = to.X_WA;
        X.translation() = p2 + (b - p2) * (3 * t - 2);
      }
      path.push_back(X);
    }
    path.front() = from.X_WA;
    path.back() = to.X_WA;
    return path;
  };
  // A hop of a few centimetres (off the table), the region's top, and a retreat and approach
  // along the heading (a tool drawn back out of where it is, and pushed into where it goes, along
  // its own axis: into a channel, out of a tube), each then optimised.
  const double top = bounds.max().z();
  const double hop = std::min(top, std::max(a.z(), b.z()) + 0.03);
  constexpr double kBackOff = 0.06;
  const Eigen::Vector3d back_a = a - kBackOff * from.X_WA.rotation().col(0),
                        back_b = b - kBackOff * to.X_WA.rotation().col(0);
  const std::vector<std::pair<std::string, std::pair<Eigen::Vector3d, Eigen::Vector3d>>> seeds = {
      {"with a hop",
       {Eigen::Vector3d(a.x(), a.y(), std::max(a.z(), hop)),
        Eigen::Vector3d(b.x(), b.y(), std::max(b.z(), hop))}},
      {"via the top",
       {Eigen::Vector3d(a.x(), a.y(), std::max(a.z(), top)),
        Eigen::Vector3d(b.x(), b.y(), std::max(b.z(), top))}},
      {"drawn back and pushed in along the heading", {back_a, back_b}}};
  for (const auto& [name, points] : seeds) {
    std::vector<Eigen::Isometry3d> path = through(points.first, points.second);
    tried.push_back(name);
    if (judge(path)) return finish(path);
    tried.push_back(name + ", optimised");
    std::vector<Eigen::Isometry3d> optimised_path = optimise(path);
    if (judge(optimised_path)) return finish(optimised_path);
  }

  out.inputs.near = near_pairs(s, out.inputs.tried);
  out.reason = "no collision-free motion found:";
  for (size_t i = 0; i < out.blocks.size() && i < tried.size(); ++i)
    out.reason += std::string(i ? ";" : "") + " " + tried[i] + ", " + describe(out.blocks[i]);
  return out;
}

}  // namespace betty::geometry
