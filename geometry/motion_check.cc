// The dense check of a motion's paths (MotionPlanner::check, check_joints): samples so close that
// no carried point moves more than the check's step between two, each a collision query of every
// moving piece against every obstacle near the path, the head within its region, an arm's links.
#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/arm.h"
#include "geometry/motion_pipeline.h"

namespace betty::geometry {

// One sample of a path: the hand (head), its chain, the region, and an arm's links at q.
std::optional<MotionBlock> MotionPlanner::sample(const Setup& s, const std::vector<PairRef>& pairs,
                                                 const Eigen::Isometry3d& X,
                                                 const Eigen::VectorXd* q, double fraction,
                                                 int segment, double allowed, double* slack) const {
  const double tol = 2 * scene_.tolerances.contact;
  if (slack) *slack = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d head = X.translation();
  if (outside(head) > allowed) {
    MotionBlock b{Piece::head(), Piece::head(), 0, fraction, segment, head, {}};
    return b;
  }
  if (s.plane &&
      !on_plane(*s.plane, X, scene_.tolerances.contact, kPlaneRise * scene_.tolerances.contact)) {
    MotionBlock b{Piece::head(), Piece::head(), 0, fraction, segment, head, {}};
    b.note = "the head leaves the drag's plane (what it drags would leave its support)";
    return b;
  }
  for (size_t k : pairs) {
    const Pair& pr = s.pairs[k];
    std::optional<Overlap> o =
        collider_.overlap(pr.m.piece, X * pr.m.X_AP, pr.o.piece, pr.o.X_WO, false);
    const double bound = pr.allowed > 0 ? pr.allowed : tol;
    if (o && o->depth > bound)
      return MotionBlock{pr.m.piece, pr.o.piece, o->depth, fraction, segment, o->point, {}};
    if (o && slack) *slack = std::min(*slack, bound - o->depth);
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
      return MotionBlock{hit[0].a,           hit[0].b, -hit[0].distance, fraction, segment,
                         X_WL.translation(), {}};
    }
  }
  return std::nullopt;
}

std::optional<MotionBlock> MotionPlanner::between(const Setup& s, const std::vector<PairRef>& pairs,
                                                  const Eigen::Isometry3d& A, double slack_a,
                                                  const Eigen::Isometry3d& B, double slack_b,
                                                  double step, double fraction, int segment,
                                                  double allowed, int& samples) const {
  constexpr double kFinest = 5e-5;  // m: below this, half a step is within the check's noise
  if (std::min(slack_a, slack_b) >= step / 2 || step < kFinest) return std::nullopt;
  const Eigen::Isometry3d M = interpolate(A, B, 0.5);
  double slack_m = 0;
  ++samples;
  if (auto block = sample(s, pairs, M, nullptr, fraction, segment, allowed, &slack_m)) return block;
  if (auto block =
          between(s, pairs, A, slack_a, M, slack_m, step / 2, fraction, segment, allowed, samples))
    return block;
  return between(s, pairs, M, slack_m, B, slack_b, step / 2, fraction, segment, allowed, samples);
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

// The head stays in its region; where a step left it a little outside (letting go draws the head
// back along a contact normal), no farther out than at the farther end.
double MotionPlanner::allowance(const Eigen::Vector3d& start, const Eigen::Vector3d& end) const {
  return std::min(kOutsideAllowance, std::max(outside(start), outside(end))) + 1e-6;
}

// The arm's joints with the hand at X, by inverse kinematics from q (one start, so that it stays
// on its branch), or none.
std::optional<Eigen::VectorXd> MotionPlanner::follow(const Eigen::Isometry3d& X,
                                                     const Eigen::VectorXd& q) const {
  IkTarget target;
  target.p_WG = X.translation();
  target.R_WG = X.rotation();
  IkOptions options;
  options.starts = 1;
  options.max_solutions = 1;
  const IkResult ik = solve_ik(*scene_.arm, target, q, options);
  if (ik.solutions.empty()) return std::nullopt;
  return ik.solutions[0].q;
}

// The links (not the hand) on joint-space samples strictly between a and b, with the hand at X.
std::optional<MotionBlock> MotionPlanner::links_between(const Setup& s, const Eigen::VectorXd& a,
                                                        const Eigen::VectorXd& b,
                                                        const Eigen::Isometry3d& X, double fraction,
                                                        int segment, int& samples) const {
  const double span = (b - a).cwiseAbs().maxCoeff() * s.reach;
  const int m = static_cast<int>(std::ceil(span / options_.check_step));
  for (int k = 1; k < m; ++k) {
    const Eigen::VectorXd qk = a + (b - a) * (static_cast<double>(k) / m);
    ++samples;
    if (auto block = sample(s, {}, X, &qk, fraction, segment, 1e9)) return block;
  }
  return std::nullopt;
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
  const double allowed = allowance(path.front().translation(), path.back().translation());
  // An arm follows the hand by inverse kinematics from the joints of the sample before; where a
  // joint turns much between two samples (a posture near a singularity), the links are checked
  // on joint-space samples between them too.
  const bool arm = scene_.arm != nullptr;
  Eigen::VectorXd q = s.q_from;
  if (joints) {
    joints->clear();
    if (arm) joints->push_back(q);
  }
  double done = 0;
  // The start's own slack (its depths against the bounds); it is the step's start world.
  double previous_slack = std::numeric_limits<double>::infinity();
  if (!arm && !path.empty())
    sample(s, pairs, path.front(), nullptr, 0, 0, allowed, &previous_slack);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil(lengths[i] / options_.check_step)));
    for (int j = 1; j <= n; ++j) {
      const double t = static_cast<double>(j) / n;
      const Eigen::Isometry3d X = interpolate(path[i], path[i + 1], t);
      ++samples;
      const double fraction = total > 0 ? (done + t * lengths[i]) / total : 1.0;
      const int segment = static_cast<int>(i);
      if (arm) {
        const std::optional<Eigen::VectorXd> next = follow(X, q);
        if (!next)
          return MotionBlock{Piece::head(),
                             Piece::head(),
                             0,
                             fraction,
                             segment,
                             X.translation(),
                             "the arm cannot follow its hand"};
        if (auto block = links_between(s, q, *next, X, fraction, segment, samples)) return block;
        q = *next;
      }
      double slack = 0;
      if (auto block = sample(s, pairs, X, arm ? &q : nullptr, fraction, segment, allowed, &slack))
        return block;
      // Between two samples a piece comes no deeper than at the deeper of them and half the
      // step (no point moves farther than the step): where that could pass a bound, the samples
      // between are checked, halving the step (a crow's head; an arm's links are sampled in
      // their joints' space).
      if (!arm) {
        const double step = lengths[i] / n;
        if (auto block =
                between(s, pairs, interpolate(path[i], path[i + 1], t - 1.0 / n), previous_slack, X,
                        slack, step, fraction, segment, allowed, samples))
          return block;
      }
      previous_slack = slack;
    }
    done += lengths[i];
    if (arm && joints) joints->push_back(q);
  }
  if (arm) {
    // The path's end in the end world's posture: the hand there, the joints a little apart at
    // most (the inverse kinematics' tolerance); another posture would need a motion of its own.
    if ((q - s.q_to).cwiseAbs().maxCoeff() > 0.05)
      return MotionBlock{Piece::head(),
                         Piece::head(),
                         0,
                         1.0,
                         static_cast<int>(path.size()) - 2,
                         path.back().translation(),
                         "the arm reaches the end in another posture"};
    if (auto block = links_between(s, q, s.q_to, path.back(), 1.0,
                                   static_cast<int>(path.size()) - 2, samples))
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
  const double allowed = allowance(hands.front().translation(), hands.back().translation());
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

}  // namespace betty::geometry
