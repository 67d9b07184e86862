#include "geometry/motion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "geometry/arm.h"
#include "geometry/motion_pipeline.h"

namespace betty::geometry {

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

namespace {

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

MotionPlanner::MotionPlanner(const Scene& scene, const Collider& collider, MotionOptions options)
    : scene_(scene),
      collider_(collider),
      options_(options),
      tries_(default_motion_tries(scene.arm != nullptr, options.sampled)) {}

bool on_plane(const Eigen::Isometry3d& plane, const Eigen::Isometry3d& X, double below,
              double above) {
  const double dz = X.translation().z() - plane.translation().z();
  return dz >= -below && dz <= above &&
         (X.rotation() * plane.rotation().transpose() * Eigen::Vector3d::UnitZ()).z() >=
             std::cos(kPlaneTilt);
}

MotionPlanner::Setup MotionPlanner::setup(const WorldState& from, const WorldState& to) const {
  Setup out;
  out.along = from;
  out.moving = {{Piece::head(), Eigen::Isometry3d::Identity()}};
  if (!scene_.arm) out.moving.push_back({Piece::beak(), Eigen::Isometry3d::Identity()});
  if (collider_.has_environment())
    out.obstacles.push_back({Piece::environment(), Eigen::Isometry3d::Identity()});
  out.lever = scene_.arm ? kHandLever : scene_.actor.grasp_point_A().norm();
  // Whether the step lets something go (then what moves besides the actor has moved as the
  // actor draws back), or only takes (then what moves moves once the actor has taken it: what
  // rested on the body taken falls after the approach).
  bool lets_go = false;
  for (size_t b = 0; b < from.bodies.size(); ++b)
    if (held_by_actor(from, static_cast<int>(b)) && !held_by_actor(to, static_cast<int>(b)))
      lets_go = true;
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
    // Taken: an obstacle where it lay before the step. Let go: where it comes to rest, and so
    // everything else free (what a body let go pushes as it comes to rest has moved by the time
    // the actor draws back) in a step that lets go; in one that does not, where it was.
    const WorldState& where = after || (!before && !lets_go) ? from : to;
    out.along.bodies[b] = where.bodies[b];
    out.obstacles.push_back({Piece::of_body(where, bi), where.bodies[b].X_WB});
  }
  // A pair that touches on purpose at an end of the step (the beak and what it takes or lets
  // go, a tool and what it hooks) comes no deeper on the way than it is at that end, and the
  // tolerance (at least twice the tolerance). What moves may touch the environment as deep as
  // twice the tolerance, or as at the ends and half the tolerance up to 2.5 tolerances (a tool
  // dragged along the table lies on it, as deep on the way as where it starts). Every other
  // body is not touched on the way: no deeper than at the ends of the step and half the
  // tolerance, and at most twice the tolerance (deeper, the engine pushes it aside:
  // geometry/replay.h).
  const ContactRules& rules = collider_.contacts();
  const double tol = scene_.tolerances.contact;
  for (const MovingPiece& m : out.moving)
    for (const Obstacle& o : out.obstacles) {
      Pair pair{m, o, true};
      const bool joined = rules.joined_at_an_end(m.piece, o.piece, from, to);
      double end = 0;
      for (const WorldState* w : {&from, &to})
        if (auto d = collider_.overlap(m.piece, w->X_WA * m.X_AP, o.piece, o.X_WO, false))
          end = std::max(end, d->depth);
      if (joined)
        pair.allowed = std::max(2 * tol, end + tol);
      else if (o.piece.kind == Piece::kBody)
        pair.allowed = std::min(end + tol / 2, 2 * tol);
      else
        pair.allowed = std::max(2 * tol, std::min(end + tol / 2, 2.5 * tol));
      out.pairs.push_back(pair);
    }
  if (!scene_.arm) {
    bool drags = false;
    for (const MovingPiece& m : out.moving)
      if (m.piece.kind == Piece::kBody && from.bodies[m.piece.body].holder >= 0) drags = true;
    if (drags && on_plane(from.X_WA, to.X_WA, tol, tol)) out.plane = from.X_WA;
  }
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

MotionAttempt::MotionAttempt(const MotionPlanner& planner, const MotionPlanner::Setup& setup,
                             const WorldState& from, const WorldState& to, Motion& out)
    : planner_(planner), setup_(setup), from_(from), to_(to), out_(out) {
  out_.inputs.start = from.X_WA;
  out_.inputs.end = to.X_WA;
  out_.inputs.moving = setup.moving;
  const double span = (to.X_WA.translation() - from.X_WA.translation()).norm() +
                      setup.lever * turn_between(from.X_WA, to.X_WA);
  waypoints_ = std::clamp(static_cast<int>(std::ceil(span / 0.01)) + 1,
                          std::max(3, planner.options_.waypoints), 40);
  for (const Eigen::AlignedBox3d& b : planner.scene_.actor.region) bounds_.extend(b);
  allowed_ = planner.allowance(from.X_WA.translation(), to.X_WA.translation());
}

bool MotionAttempt::clear(const Eigen::Isometry3d& X, const Eigen::VectorXd* q) {
  if (all_pairs_.size() != setup_.pairs.size())
    for (size_t k = 0; k < setup_.pairs.size(); ++k) all_pairs_.push_back(k);
  ++clear_checks_;
  return !planner_.sample(setup_, all_pairs_, X, q, 0, 0, allowed_);
}

double MotionAttempt::lever() const {
  return setup_.lever;
}

std::vector<Pair> MotionAttempt::pairs_near(const HeadPath& path) const {
  std::vector<Pair> out;
  for (size_t k : planner_.near(setup_, path)) out.push_back(setup_.pairs[k]);
  return out;
}

bool MotionAttempt::separated() const {
  return planner_.separated(from_, to_);
}

bool MotionAttempt::judge(const std::string& label, const HeadPath& path) {
  ++out_.attempts;
  out_.inputs.tried.push_back(path);
  labels_.push_back(label);
  std::optional<MotionBlock> b = planner_.check(setup_, path, out_.checked, &joints_);
  if (b) out_.blocks.push_back(*b);
  return !b;
}

bool MotionAttempt::judge_joints(const std::string& label, const std::vector<Eigen::VectorXd>& qs,
                                 const HeadPath& hands) {
  ++out_.attempts;
  out_.inputs.tried.push_back(hands);
  labels_.push_back(label);
  std::optional<MotionBlock> b = planner_.check_joints(setup_, qs, out_.checked);
  if (b) {
    out_.blocks.push_back(*b);
    return false;
  }
  joints_ = qs;
  return true;
}

void MotionAttempt::gave_up(const std::string& label, const std::string& why) {
  labels_.push_back(label);
  MotionBlock b{Piece::head(), Piece::head(), 0, -1, 0, Eigen::Vector3d::Zero(), why};
  out_.blocks.push_back(b);
}

void MotionAttempt::found(const HeadPath& path) {
  out_.found = true;
  out_.path = path;
  out_.worlds.clear();
  for (size_t i = 0; i < path.size(); ++i) {
    if (i == 0) {
      out_.worlds.push_back(from_);
    } else if (i + 1 == path.size()) {
      out_.worlds.push_back(to_);
    } else {
      WorldState w = setup_.along;
      move_actor(w, path[i]);
      if (planner_.scene_.arm) w.q = joints_.at(i);
      out_.worlds.push_back(quantised(planner_.scene_, w));
    }
  }
  out_.length = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i)
    out_.length += (path[i + 1].translation() - path[i].translation()).norm() +
                   setup_.lever * turn_between(path[i], path[i + 1]);
}

void MotionAttempt::not_found() {
  out_.inputs.all_pairs = clear_checks_ > 0;
  out_.inputs.near = clear_checks_ ? setup_.pairs : planner_.near_pairs(setup_, out_.inputs.tried);
  out_.reason = "no collision-free motion found:";
  for (size_t i = 0; i < out_.blocks.size() && i < labels_.size(); ++i)
    out_.reason +=
        std::string(i ? ";" : "") + " " + labels_[i] + ", " + planner_.describe(out_.blocks[i]);
}

void MotionAttempt::impossible(const std::string& proof) {
  out_.inputs.all_pairs = clear_checks_ > 0;
  out_.inputs.near = clear_checks_ ? setup_.pairs : planner_.near_pairs(setup_, out_.inputs.tried);
  out_.reason = proof;
  if (!out_.blocks.empty() && !labels_.empty())
    out_.reason += "; " + labels_.back() + ", " + planner_.describe(out_.blocks.back());
}

Motion MotionPlanner::plan(const WorldState& from, const WorldState& to) const {
  const Setup s = setup(from, to);
  Motion out = run_tries(s, from, to);
  if (out.found || !s.plane) return out;
  // A drag with no path on its plane: lifted on the way (a bucket on a hook is lifted over a
  // tube's wall), and said so.
  Setup lifted = s;
  lifted.plane.reset();
  // (Where neither is found, the lifted run's reasons: those of every path, not only planar.)
  Motion up = run_tries(lifted, from, to);
  if (up.found) up.lifted = true;
  return up;
}

Motion MotionPlanner::run_tries(const Setup& s, const WorldState& from,
                                const WorldState& to) const {
  Motion out;
  MotionAttempt attempt(*this, s, from, to, out);
  for (const std::shared_ptr<const MotionTry>& t : tries_) {
    const auto t0 = std::chrono::steady_clock::now();
    const TryResult r = t->run(attempt);
    out.tries.push_back(
        {t->name(), r.verdict == TryResult::kFound,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
         r.first_length});
    if (r.verdict == TryResult::kFound) {
      attempt.found(r.path);
      return out;
    }
    if (r.verdict == TryResult::kImpossible) {
      attempt.impossible(r.proof);
      return out;
    }
  }
  attempt.not_found();
  return out;
}

Motion MotionPlanner::plan(const WorldState& from, const WorldState& via,
                           const WorldState& to) const {
  Motion out = plan(from, via);
  if (!out.found) {
    out.reason = "carrying it to where it is let go: " + out.reason;
    return out;
  }
  Motion second = plan(via, to);
  out.found = second.found;
  out.lifted = out.lifted || second.lifted;
  if (second.found) {
    out.path.insert(out.path.end(), second.path.begin() + 1, second.path.end());
    out.worlds.insert(out.worlds.end(), second.worlds.begin() + 1, second.worlds.end());
  } else {
    out.path.clear();
    out.worlds.clear();
    out.reason = "from where it is let go: " + second.reason;
    out.inputs = std::move(second.inputs);
  }
  out.length += second.length;
  out.checked += second.checked;
  out.attempts += second.attempts;
  out.blocks.insert(out.blocks.end(), second.blocks.begin(), second.blocks.end());
  out.tries.insert(out.tries.end(), second.tries.begin(), second.tries.end());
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
    if (same_start && same_end && same(in.all_pairs ? s.pairs : near_pairs(s, in.tried), in.near)) {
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
      if (block.fraction < 0) continue;  // no place (MotionAttempt::gave_up)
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
  if (b.fraction < 0) return b.note;  // no path judged (MotionAttempt::gave_up)
  if (!b.note.empty()) return b.note + where;
  if (b.obstacle.kind == Piece::kHead)
    return scene_.actor.name + "'s " + scene_.actor.head_word() + " leaves its region" + where;
  char depth[48];
  std::snprintf(depth, sizeof depth, " (%.1f mm deep)", 1000 * b.depth);
  return collider_.name(b.moving, scene_) + " passes through " +
         collider_.name(b.obstacle, scene_) + depth + where;
}

}  // namespace betty::geometry
