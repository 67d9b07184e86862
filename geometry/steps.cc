#include "geometry/steps.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "geometry/arm.h"
#include "geometry/solve.h"

namespace betty::geometry {

namespace {

using namespace solve;

double distance_to_box(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  return std::sqrt(box.squaredExteriorDistance(p));
}

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

// The pull toward pose `now` for parameters starting at quaternion q (q and -q are one rotation:
// pull toward the nearer sign).
StayCost stay_toward(const Eigen::Isometry3d& now, const double* q, double lever) {
  StayCost stay;
  to_params(now, stay.p0, stay.q0);
  double dot = 0;
  for (int i = 0; i < 4; ++i) dot += q[i] * stay.q0[i];
  if (dot < 0)
    for (double& v : stay.q0) v = -v;
  stay.lever = lever;
  return stay;
}

void bound_to(ceres::Problem& problem, double* p, const Eigen::AlignedBox3d& box) {
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(p, i, box.min()[i]);
    problem.SetParameterUpperBound(p, i, box.max()[i]);
  }
}

// Solves `problem`, whose position blocks `p` are bounded to `box`: a few iterations, then again
// from there with every coordinate that lies on its bound held there (ceres::SubsetManifold).
// Ceres projects each step onto the bounds, which leaves behind the turn of the head that the
// step coupled to the blocked motion; with a bound active (a tool used near its full reach puts
// the head against the region's edge) convergence then creeps, 60 iterations and more where the
// held problem takes a few. Returns whether the solution is usable; adds the iterations.
struct Bounded {
  double* p;
  const Eigen::AlignedBox3d* box;
};
bool solve_bounded(ceres::Problem& problem, std::initializer_list<Bounded> blocks,
                   int max_iterations, uint64_t& iterations) {
  constexpr int kFirst = 4;
  ceres::Solver::Summary first;
  ceres::Solve(solver_options(std::min(kFirst, max_iterations)), &problem, &first);
  iterations += first.iterations.size();
  if (first.termination_type == ceres::CONVERGENCE || first.termination_type == ceres::FAILURE ||
      first.termination_type == ceres::USER_FAILURE || max_iterations <= kFirst)
    return first.IsSolutionUsable();
  for (const Bounded& b : blocks) {
    std::vector<int> held;
    for (int i = 0; i < 3; ++i) {
      if (b.p[i] <= b.box->min()[i] + 1e-9 || b.p[i] >= b.box->max()[i] - 1e-9) held.push_back(i);
    }
    if (held.size() == 3) {
      problem.SetParameterBlockConstant(b.p);
    } else if (!held.empty()) {
      problem.SetManifold(b.p, new ceres::SubsetManifold(3, held));
    }
  }
  ceres::Solver::Summary second;
  ceres::Solve(solver_options(max_iterations - kFirst), &problem, &second);
  iterations += second.iterations.size();
  return second.IsSolutionUsable();
}

// Adds `next` to `found` unless an outcome within 5 mm and 0.05 rad of its head is there.
bool add_distinct(std::vector<StepOutcome>& found, const WorldState& next, double motion) {
  bool duplicate = std::any_of(found.begin(), found.end(), [&](const StepOutcome& o) {
    return (o.state.X_WA.translation() - next.X_WA.translation()).norm() < 0.005 &&
           angle_between(o.state.X_WA, next.X_WA) < 0.05;
  });
  if (!duplicate) found.push_back({next, motion});
  return !duplicate;
}

// The cheapest `k` outcomes, cheapest first.
void keep_cheapest(std::vector<StepOutcome>& found, int k) {
  std::sort(found.begin(), found.end(),
            [](const StepOutcome& a, const StepOutcome& b) { return a.motion < b.motion; });
  if (found.size() > static_cast<size_t>(k)) found.resize(k);
}

}  // namespace

// What moves with the actor in a state, and what it may hit.
struct Steps::Pieces {
  std::vector<MovingPiece> moving;  // head, beak, carried bodies (in the actor's frame)
  std::vector<Piece> moved;         // the same, for the exact check
  std::vector<Obstacle> obstacles;  // the environment and every body not carried
};

Steps::Pieces Steps::pieces(const WorldState& s, double reach) const {
  Pieces out;
  for (Piece p : actor_pieces()) {
    out.moving.push_back({p, Eigen::Isometry3d::Identity()});
    out.moved.push_back(p);
  }
  if (collider_.has_environment())
    out.obstacles.push_back({Piece::environment(), Eigen::Isometry3d::Identity()});
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    int bi = static_cast<int>(b);
    const Eigen::Isometry3d& X_WB = world_pose(scene_, s, bi);
    if (held_by_actor(s, bi)) {
      out.moving.push_back({Piece::of_body(s, bi), s.X_WA.inverse() * X_WB});
      out.moved.push_back(Piece::of_body(s, bi));
      continue;
    }
    // A body nothing carried can come near is no obstacle.
    double r = bounding_radius(scene_.bodies[b].shape_in(s.bodies[b].form)) + reach;
    bool near =
        std::any_of(scene_.actor.region.begin(), scene_.actor.region.end(),
                    [&](const auto& box) { return distance_to_box(box, X_WB.translation()) <= r; });
    if (near) out.obstacles.push_back({Piece::of_body(s, bi), X_WB});
  }
  return out;
}

Eigen::Isometry3d gripped_pose(const Scene& scene, const Eigen::Isometry3d& X_WA,
                               const Eigen::Isometry3d& X_WB, int x, int form) {
  const Body& body = scene.bodies[x];
  const Eigen::Vector3d handle_B = body.frame("handle", form);
  // The turn about the vertical that points the body's handle-to-tip direction along the
  // heading (both projected on the horizontal plane).
  Eigen::Vector3d along = X_WB.rotation() * (body.frame("tip", form) - handle_B);
  Eigen::Vector3d heading = X_WA.rotation() * Eigen::Vector3d::UnitX();
  along.z() = 0;
  heading.z() = 0;
  Eigen::Isometry3d out = X_WB;
  if (along.norm() > 1e-9 && heading.norm() > 1e-9) {
    double turn = std::atan2(along.x() * heading.y() - along.y() * heading.x(), along.dot(heading));
    out.linear() =
        Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_WB.rotation();
  }
  // The handle at the beak tip.
  out.translation() = X_WA * scene.actor.grasp_point_A() - out.rotation() * handle_B;
  return out;
}

// What one contact step asks: point_A (in the actor's frame) at target_W, and how the world
// changes once the actor stands at the solved pose.
struct Steps::Goal {
  Goal(Eigen::Vector3d point, Eigen::Vector3d target, std::function<void(WorldState&)> change)
      : point_A(std::move(point)), target_W(std::move(target)), apply(std::move(change)) {}
  Eigen::Vector3d point_A, target_W;
  std::function<void(WorldState&)> apply;  // after X_WA is set (e.g. x now held)
  std::vector<Eigen::Isometry3d> hints;    // starts to try first
  // The piece that carries point_A and the body it touches: they may touch, so their clearance
  // is not padded.
  Piece toucher = Piece::beak();
  int touched = -1;
  bool picks_up = false;  // the step takes `touched` into the chain where it was (a grasp)
};

std::vector<Piece> Steps::actor_pieces() const {
  if (scene_.arm) return {Piece::head()};  // the hand
  return {Piece::head(), Piece::beak()};
}

bool Steps::place(WorldState& s, const Eigen::Isometry3d& X_WA) const {
  if (!scene_.arm) {
    move_actor(s, X_WA);
    return true;
  }
  // The arm's joints for the hand at X_WA: inverse kinematics from the initial joints (so that
  // the joints are a function of the hand's pose, not of the way there), the first solution
  // whose links (but the hand, which the caller checks with what it carries) are clear.
  const Arm& arm = *scene_.arm;
  IkTarget target;
  target.p_WG = X_WA.translation();
  target.R_WG = X_WA.rotation();
  IkOptions options;
  options.position_tolerance = 2e-5;
  options.angle_tolerance = 1e-4;
  options.starts = 6;
  const IkResult ik = solve_ik(arm, target, scene_.initial.q, options);
  stats_.ik_solves += ik.solves;
  ArmCollisionRequest links;
  links.gripper = false;
  links.stop_at_first = true;
  for (const IkSolution& solution : ik.solutions) {
    WorldState w = s;
    move_actor(w, gripper_pose(arm, solution.q));
    w.q = solution.q;
    if (arm_collisions(arm, collider_, scene_, w, w.q, links).empty()) {
      s = std::move(w);
      return true;
    }
  }
  ++stats_.ik_failures;
  return false;
}

double Steps::lever(const WorldState& s) const {
  double l = scene_.arm ? kHandLever : scene_.actor.grasp_point_A().norm();
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    if (!held_by_actor(s, static_cast<int>(b))) continue;
    Eigen::Isometry3d X_AB = s.X_WA.inverse() * world_pose(scene_, s, static_cast<int>(b));
    l = std::max(l, X_AB.translation().norm() +
                        bounding_radius(scene_.bodies[b].shape_in(s.bodies[b].form)));
  }
  return l;
}

double Steps::motion(const WorldState& from, const Eigen::Isometry3d& X_WA) const {
  return (X_WA.translation() - from.X_WA.translation()).norm() +
         lever(from) * angle_between(from.X_WA, X_WA);
}

std::vector<Eigen::Isometry3d> Steps::starts(const WorldState& /*s*/,
                                             const Eigen::Vector3d& point_A,
                                             const Eigen::Vector3d& target_W) const {
  // Starts depend on the world but not on where the actor is now, so that a step taken again
  // from a world that differs only in the actor's pose finds the same outcomes (and the search's
  // worlds do not multiply through the actor's last position).
  std::vector<Eigen::Isometry3d> out;
  double reach = point_A.norm();
  // An arm's hand keeps the initial hand's tilt, turned about the vertical to face the target.
  const Eigen::Matrix3d& R0 = scene_.initial.X_WA.rotation();
  const Eigen::Vector3d h0 = R0.col(0);
  const double yaw0 = std::atan2(h0.y(), h0.x());
  for (const Eigen::AlignedBox3d& box : scene_.actor.region) {
    Eigen::Vector3d toward = target_W - box.center();
    Eigen::Vector3d u0 =
        toward.norm() > 1e-9 ? Eigen::Vector3d(toward.normalized()) : Eigen::Vector3d::UnitX();
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> heads;  // position, facing
    // Aimed at the target straight from the box's centre and from either side, and the centre.
    for (double yaw : {0.0, 0.6, -0.6}) {
      Eigen::Vector3d u = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * u0;
      heads.emplace_back(target_W - reach * u, u);
    }
    heads.emplace_back(box.center(), u0);
    for (const auto& [p0, u] : heads) {
      Eigen::Vector3d p = p0.cwiseMax(box.min()).cwiseMin(box.max());
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      Eigen::Vector3d want = target_W - p;
      if (scene_.arm) {
        const double yaw = std::atan2(u.y(), u.x()) - yaw0;
        X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * R0;
      } else if (point_A.norm() > 1e-9 && want.norm() > 1e-9) {
        X.linear() = Eigen::Quaterniond::FromTwoVectors(point_A, want).toRotationMatrix();
      }
      X.translation() = p;
      out.push_back(X);
    }
  }
  return out;
}

std::vector<StepOutcome> Steps::solve(const WorldState& s, const Goal& goal,
                                      bool first_only) const {
  std::vector<StepOutcome> found;
  const double tol = scene_.tolerances.contact;
  const Crow& crow = scene_.actor;
  // Out of any reach: no head position in the region brings the point within its length.
  double reach = goal.point_A.norm() + tol;
  if (!head_within(goal.target_W, reach)) {
    ++stats_.quick_rejects;
    return found;
  }

  double lever_now = lever(s);
  const auto [moving, moved, obstacles] = pieces(s, lever_now + tol);
  const ContactRules& rules = collider_.contacts();
  std::vector<Pair> pairs;
  for (const MovingPiece& m : moving) {
    for (const Obstacle& o : obstacles) {
      // The pair that touches on purpose is joined by the step (a grip, a hook): exempt, as in
      // the world after the step.
      const bool touch = ContactRules::joined_by_step(goal.toucher, goal.touched, m.piece, o.piece);
      if (!touch && !rules.may_touch(m.piece, o.piece, s)) pairs.push_back({m, o, true});
    }
  }

  std::vector<Piece> checked = moved;  // what the exact check asks about
  if (goal.picks_up) checked.push_back(Piece::of_body(goal.touched));

  std::vector<Eigen::Isometry3d> all_starts = goal.hints;
  for (const Eigen::Isometry3d& x : starts(s, goal.point_A, goal.target_W)) all_starts.push_back(x);
  for (const Eigen::Isometry3d& start : all_starts) {
    for (const Eigen::AlignedBox3d& box : crow.region) {
      // Each start is tried in the box that holds it.
      if (!box.contains(start.translation())) continue;
      double p[3], q[4];
      to_params(start, p, q);
      ceres::Problem problem;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ContactCost, 3, 3, 4>(
                                   new ContactCost{goal.point_A, goal.target_W}),
                               nullptr, p, q);
      if (!pairs.empty())
        problem.AddResidualBlock(new ClearanceCost(collider_, pairs), nullptr, p, q);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StayCost, 7, 3, 4>(
                                   new StayCost(stay_toward(start, q, lever_now))),
                               nullptr, p, q);
      problem.SetManifold(q, new ceres::EigenQuaternionManifold);
      bound_to(problem, p, box);
      bool usable = solve_bounded(problem, {{p, &box}}, 60, stats_.iterations);
      ++stats_.solves;

      WorldState next = s;
      if (!place(next, pose_of(p, q))) {
        ++stats_.rejected;
        continue;
      }
      if (goal.apply) goal.apply(next);
      next = quantised(scene_, next);
      // The exact check, on the poses the world bytes hold.
      Eigen::Vector3d head = next.X_WA.translation();
      Eigen::AlignedBox3d loose = box;
      loose.extend(box.min() - Eigen::Vector3d::Constant(2 * scene_.tolerances.position_quantum));
      loose.extend(box.max() + Eigen::Vector3d::Constant(2 * scene_.tolerances.position_quantum));
      bool ok = usable && loose.contains(head) &&
                (next.X_WA * goal.point_A - goal.target_W).norm() <= tol &&
                collider_.collisions(scene_, next, &checked).empty();
      if (!ok) {
        ++stats_.rejected;
        continue;
      }
      if (add_distinct(found, next, motion(s, next.X_WA)) && first_only) return found;
    }
  }
  keep_cheapest(found, scene_.refine.max_outcomes);
  return found;
}

namespace {
// The tip of carried tool y in the actor's frame.
Eigen::Vector3d tip_in_actor(const Scene& scene, const WorldState& s, int y) {
  return s.X_WA.inverse() *
         (world_pose(scene, s, y) * scene.bodies[y].frame("tip", s.bodies[y].form));
}
// Something hangs on x.
bool holds_something(const WorldState& s, int x) {
  return std::any_of(s.bodies.begin(), s.bodies.end(),
                     [x](const BodyState& b) { return b.holder == x; });
}
// Tool y can take x: x needs no hook, or y is one (in its bent form).
bool hooks_it(const Scene& scene, const WorldState& s, int x, int y) {
  return !scene.bodies[x].needs_hook || s.bodies[y].form == Body::kBent;
}
// x is held, or holds something: the steps that bind it may have moved it anywhere.
bool bound(const WorldState& s, int x) {
  return s.bodies[x].holder != BodyState::kFree || holds_something(s, x);
}
}  // namespace

// Slack of the reach bounds: the contact tolerance of a grip and of the contact itself, and the
// quantisation of the poses between them, with room to spare.
bool Steps::reachable_bound(const WorldState& s, int x) const {
  if (s.bodies[x].holder != BodyState::kFree) return false;  // so is reachable
  const double reach = scene_.actor.grasp_point_A().norm() + 2 * scene_.tolerances.contact + 1e-3;
  const Eigen::Vector3d handle =
      world_pose(scene_, s, x) * scene_.bodies[x].frame("handle", s.bodies[x].form);
  return head_within(handle, reach) && !enclosure_.shut_from_beak(handle);
}

bool Steps::head_within(const Eigen::Vector3d& p, double reach) const {
  if (!std::any_of(scene_.actor.region.begin(), scene_.actor.region.end(),
                   [&](const auto& box) { return distance_to_box(box, p) <= reach; }))
    return false;
  if (!confined_) return true;
  const double r2 = (reach + head_slack_) * (reach + head_slack_);
  return std::any_of(head_cells_.begin(), head_cells_.end(),
                     [&](const Eigen::Vector3d& c) { return (c - p).squaredNorm() <= r2; });
}

bool Steps::connectable_bound(const WorldState& s, int x, int y) const {
  if (x == y) return false;
  const Body& tool = scene_.bodies[y];
  // Only a hook takes a body that needs one. A tool that bends may become one: the bound holds
  // for either form, so that bend is no influence (influences name effects, not bodies: bend
  // as one would let every tool seem to reach everything, bent or not).
  if (scene_.bodies[x].needs_hook && !tool.bent) return false;
  if (bound(s, x)) return true;
  // y, wherever it is now, is a tool only in the beak: its tip reaches as far as the beak's reach
  // and its length (the longer of its forms), once it is taken there.
  double length = (tool.frame("tip") - tool.frame("handle")).norm();
  if (tool.bent)
    length = std::max(length,
                      (tool.frame("tip", Body::kBent) - tool.frame("handle", Body::kBent)).norm());
  const double reach =
      scene_.actor.grasp_point_A().norm() + length + 2 * scene_.tolerances.contact + 1e-3;
  const Eigen::Vector3d hook =
      world_pose(scene_, s, x) * scene_.bodies[x].frame("hook", s.bodies[x].form);
  return head_within(hook, reach) && !enclosure_.shut_from_tool(hook, y);
}

Steps::Goal Steps::grasp_goal(const WorldState& s, int x) const {
  const Scene& scene = scene_;
  const int form = s.bodies[x].form;
  Goal g{scene.actor.grasp_point_A(),
         world_pose(scene, s, x) * scene.bodies[x].frame("handle", form),
         [&scene, x, form](WorldState& next) {
           next.bodies[x].holder = BodyState::kActor;
           next.bodies[x].X_WB = gripped_pose(scene, next.X_WA, next.bodies[x].X_WB, x, form);
         }};
  g.touched = x;
  g.picks_up = true;
  return g;
}

// The predicates and the steps that hook or take x first ask the reach bounds, which are cheap
// and false only where no solve could succeed (a target out of reach or shut in).
bool Steps::reachable(const WorldState& s, int x) const {
  if (!reachable_bound(s, x)) return false;
  return !solve(s, grasp_goal(s, x), true).empty();
}

std::vector<StepOutcome> Steps::grasp(const WorldState& s, int x) const {
  if (s.bodies[x].holder != BodyState::kFree) return {};
  for (const BodyState& b : s.bodies)
    if (b.holder == BodyState::kActor) return {};  // the beak is not empty
  if (!reachable_bound(s, x)) return {};
  return solve(s, grasp_goal(s, x), false);
}

bool Steps::connectable(const WorldState& s, int x, int y) const {
  if (x == y || s.bodies[y].holder != BodyState::kActor || held_by_actor(s, x) ||
      !hooks_it(scene_, s, x, y) || !connectable_bound(s, x, y))
    return false;
  Goal g{tip_in_actor(scene_, s, y),
         world_pose(scene_, s, x) * scene_.bodies[x].frame("hook", s.bodies[x].form),
         [x, y](WorldState& next) { next.bodies[x].holder = y; }};
  g.toucher = Piece::of_body(s, y);
  g.touched = x;
  return !solve(s, g, true).empty();
}

std::vector<StepOutcome> Steps::hook(const WorldState& s, int x, int y) const {
  if (x == y || s.bodies[y].holder != BodyState::kActor || s.bodies[x].holder != BodyState::kFree ||
      !hooks_it(scene_, s, x, y) || !connectable_bound(s, x, y))
    return {};
  Goal g{tip_in_actor(scene_, s, y),
         world_pose(scene_, s, x) * scene_.bodies[x].frame("hook", s.bodies[x].form),
         [x, y](WorldState& next) { next.bodies[x].holder = y; }};
  g.toucher = Piece::of_body(s, y);
  g.touched = x;
  return solve(s, g, false);
}

bool Steps::touching(const WorldState& s, Piece a, Piece b) const {
  if (a == b) return false;
  if (collider_.contacts().held_together(a, b, s)) return true;
  auto frame = [&](Piece p) { return collider_.frame_of(p, scene_, s); };
  if (a.moves_with_actor() || b.moves_with_actor()) {
    // The actor touches by its head or its beak (an arm by its hand).
    Piece other = a.moves_with_actor() ? b : a;
    for (Piece mine : actor_pieces()) {
      if (collider_.proximity(mine, s.X_WA, other, frame(other)).distance <=
          scene_.tolerances.contact)
        return true;
    }
    return false;
  }
  return collider_.proximity(a, frame(a), b, frame(b)).distance <= scene_.tolerances.contact;
}

std::optional<WorldState> Steps::let_go(const WorldState& s, Piece holder, int x) const {
  WorldState next = s;
  next.bodies[x].holder = BodyState::kFree;
  // A grip or a hook may overlap what it holds: once let go, the actor draws back along the
  // normal of the overlap until they only touch.
  std::vector<Piece> moved = actor_pieces();
  for (size_t b = 0; b < next.bodies.size(); ++b)
    if (held_by_actor(next, static_cast<int>(b)))
      moved.push_back(Piece::of_body(next, static_cast<int>(b)));
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::optional<Overlap> o;
    for (Piece p : holder.moves_with_actor() ? actor_pieces() : std::vector<Piece>{holder}) {
      auto d = collider_.overlap(p, collider_.frame_of(p, scene_, next), Piece::of_body(next, x),
                                 next.bodies[x].X_WB, false);
      if (d && (!o || d->depth > o->depth)) o = d;
    }
    if (!o || o->depth <= 0.5 * scene_.tolerances.contact) break;
    if (!std::isfinite(o->depth)) return std::nullopt;
    Eigen::Isometry3d back = next.X_WA;
    back.translation() += o->normal * (o->depth + 0.5 * collider_.padding());
    if (!place(next, back)) return std::nullopt;
  }
  if (!settle(next, x)) return std::nullopt;
  next = quantised(scene_, next);
  for (size_t b = 0; b < next.bodies.size(); ++b) {
    if (static_cast<int>(b) == x || root_holder(next, static_cast<int>(b)) == x)
      moved.push_back(Piece::of_body(next, static_cast<int>(b)));
  }
  if (!collider_.collisions(scene_, next, &moved).empty()) return std::nullopt;
  return next;
}

bool Steps::settle(WorldState& s, int x) const {
  std::vector<int> group{x};
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    if (static_cast<int>(b) != x && root_holder(s, static_cast<int>(b)) == x)
      group.push_back(static_cast<int>(b));
  }
  std::vector<Piece> moved;
  for (int b : group) moved.push_back(Piece::of_body(s, b));
  // What x may rest on: the environment and the bodies that stay (not the actor and its chain,
  // which draw back next).
  auto clear = [&](const WorldState& w) {
    for (const Collision& c : collider_.collisions(scene_, w, &moved)) {
      Piece other = std::find(moved.begin(), moved.end(), c.a) != moved.end() ? c.b : c.a;
      if (other.moves_with_actor() || other.kind == Piece::kLink) continue;
      if (other.kind == Piece::kBody && held_by_actor(w, other.body)) continue;
      return false;
    }
    return true;
  };
  auto moved_by = [&](const WorldState& w, const Eigen::Isometry3d& delta) {
    WorldState out = w;
    for (int b : group) out.bodies[b].X_WB = delta * w.bodies[b].X_WB;
    return out;
  };
  if (!clear(s)) return true;  // in collision where it is: the caller's check refuses it
  // Lie as in the initial world, turned about the vertical to keep the heading.
  const Body& body = scene_.bodies[x];
  const int form = s.bodies[x].form;
  const Eigen::Vector3d along_B = body.frame("tip", form) - body.frame("handle", form);
  const Eigen::Isometry3d& X_now = s.bodies[x].X_WB;
  const Eigen::Matrix3d& R_init = scene_.initial.bodies[x].X_WB.rotation();
  Eigen::Vector3d a0 = R_init * along_B, a1 = X_now.rotation() * along_B;
  a0.z() = 0;
  a1.z() = 0;
  if (a0.norm() > 1e-9 && a1.norm() > 1e-9) {
    double turn = std::atan2(a0.x() * a1.y() - a0.y() * a1.x(), a0.dot(a1));
    Eigen::Matrix3d R_rest = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * R_init;
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.linear() = R_rest * X_now.rotation().transpose();
    delta.translation() = X_now.translation() - delta.linear() * X_now.translation();
    WorldState level = moved_by(s, delta);
    if (clear(level)) s = level;
  }
  // Straight down until it rests on something: coarse steps, then bisection.
  constexpr double kStep = 0.005, kMaxDrop = 1.0;
  auto dropped = [&](double d) {
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.translation() = Eigen::Vector3d(0, 0, -d);
    return moved_by(s, delta);
  };
  double free_at = 0, blocked_at = -1;
  for (double d = kStep; d <= kMaxDrop + 1e-12; d += kStep) {
    if (!clear(dropped(d))) {
      blocked_at = d;
      break;
    }
    free_at = d;
  }
  if (blocked_at < 0) return false;  // nothing below: it would fall out of the world
  while (blocked_at - free_at > 0.25 * scene_.tolerances.contact) {
    double mid = 0.5 * (free_at + blocked_at);
    (clear(dropped(mid)) ? free_at : blocked_at) = mid;
  }
  s = dropped(free_at);
  return true;
}

std::optional<StepOutcome> Steps::release(const WorldState& s, int x) const {
  if (s.bodies[x].holder != BodyState::kActor) return std::nullopt;
  std::optional<WorldState> next = let_go(s, Piece::head(), x);
  // With the beak empty the crow draws back to its rest pose (the world file's), so that worlds
  // differ only where things are, not where the head last stopped; where the rest pose is
  // blocked it stays.
  WorldState rest = s;
  rest.bodies[x].holder = BodyState::kFree;
  if (next) {
    rest = *next;
  } else if (!settle(rest, x)) {
    return std::nullopt;
  }
  move_actor(rest, scene_.initial.X_WA);
  rest.q = scene_.initial.q;
  rest = quantised(scene_, rest);
  bool empty = std::none_of(rest.bodies.begin(), rest.bodies.end(),
                            [](const BodyState& b) { return b.holder == BodyState::kActor; });
  std::vector<Piece> moved = actor_pieces();
  moved.push_back(Piece::of_body(x));
  if (empty && collider_.collisions(scene_, rest, &moved).empty())
    return StepOutcome{rest, motion(s, rest.X_WA)};
  if (!next) return std::nullopt;
  return StepOutcome{*next, motion(s, next->X_WA)};
}

std::optional<StepOutcome> Steps::bend(const WorldState& s, int x) const {
  const Body& body = scene_.bodies[x];
  if (s.bodies[x].holder != BodyState::kActor || !body.bent || s.bodies[x].form == Body::kBent)
    return std::nullopt;
  WorldState next = s;
  next.bodies[x].form = Body::kBent;
  // The grip stays: the bent form's handle where the straight one's was.
  Eigen::Isometry3d& X = next.bodies[x].X_WB;
  X.translation() += X.rotation() * (body.frame("handle") - body.frame("handle", Body::kBent));
  next = quantised(scene_, next);
  std::vector<Piece> moved = actor_pieces();
  for (size_t b = 0; b < next.bodies.size(); ++b)
    if (held_by_actor(next, static_cast<int>(b)))
      moved.push_back(Piece::of_body(next, static_cast<int>(b)));
  if (!collider_.collisions(scene_, next, &moved).empty()) return std::nullopt;
  return StepOutcome{next, 0.0};
}

std::optional<StepOutcome> Steps::unhook(const WorldState& s, int x, int y) const {
  if (s.bodies[x].holder != y) return std::nullopt;
  std::optional<WorldState> next = let_go(s, Piece::of_body(s, y), x);
  if (!next) return std::nullopt;
  return StepOutcome{*next, motion(s, next->X_WA)};
}

// Starts independent of where the actor is now (see starts()): at the box's centre, turned about
// the vertical so that the chain points ahead, half or fully to either side. (An arm's hand turned
// likewise from the initial hand's orientation.)
std::vector<Eigen::Isometry3d> Steps::bring_starts(const Eigen::AlignedBox3d& box) const {
  std::vector<Eigen::Isometry3d> out;
  const Eigen::Matrix3d R0 =
      scene_.arm ? Eigen::Matrix3d(scene_.initial.X_WA.rotation()) : Eigen::Matrix3d::Identity();
  for (double yaw : {0.0, 0.8, -0.8, 1.57, -1.57}) {
    Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
    a.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * R0;
    a.translation() = box.center();
    out.push_back(a);
  }
  return out;
}

// Whether x, brought to where it lies in `next`, can be taken then: x unhooked and the tool in
// the beak let go, as the plan's next steps would (x comes to rest, the tool comes to rest too,
// on x perhaps, the head draws back), and then exactly the predicate (no hint from the bring's
// pose of the empty beak): a bring must not promise a grasp that the grasp step cannot find.
bool Steps::takeable_after_bring(const WorldState& next, int x) const {
  WorldState let_go = next;
  std::optional<StepOutcome> step = unhook(let_go, x, let_go.bodies[x].holder);
  if (!step) return false;
  let_go = step->state;
  for (size_t b = 0; b < let_go.bodies.size(); ++b) {
    if (let_go.bodies[b].holder != BodyState::kActor) continue;
    step = release(let_go, static_cast<int>(b));
    if (!step) return false;
    let_go = step->state;
  }
  return reachable(let_go, x);
}

std::vector<StepOutcome> Steps::bring(const WorldState& s, int x) const {
  // x must be carried through a chain, not held in the beak itself.
  if (!held_by_actor(s, x) || s.bodies[x].holder == BodyState::kActor) return {};
  const Crow& crow = scene_.actor;
  Eigen::Vector3d handle_A =
      s.X_WA.inverse() *
      (world_pose(scene_, s, x) * scene_.bodies[x].frame("handle", s.bodies[x].form));

  // Every body not carried is an obstacle, near or far: the actor may go anywhere in its region.
  const auto [moving, moved, obstacles] = pieces(s, std::numeric_limits<double>::infinity());
  const std::vector<MovingPiece> hand(moving.begin(),
                                      moving.begin() + actor_pieces().size());  // head and beak
  std::vector<Pair> pairs, hand_pairs;
  for (const Obstacle& o : obstacles) {
    for (const MovingPiece& m : moving)
      if (!collider_.contacts().may_touch(m.piece, o.piece, s)) pairs.push_back({m, o, true});
    for (const MovingPiece& m : hand) hand_pairs.push_back({m, o, true});
  }
  double lever_now = lever(s);
  std::vector<StepOutcome> found;
  Eigen::Vector3d handle_W = s.X_WA * handle_A;
  // The actor's pose A (the chain dragged along) in one region box and the empty beak's pose B,
  // taking x's handle where A leaves it, in another; B aimed at where the handle is now.
  const Eigen::Isometry3d aimed = starts(s, crow.grasp_point_A(), handle_W).back();
  for (const Eigen::AlignedBox3d& box_a : crow.region) {
    for (const Eigen::Isometry3d& a0 : bring_starts(box_a)) {
      for (const Eigen::AlignedBox3d& box_b : crow.region) {
        Eigen::Isometry3d b0 = aimed;
        b0.translation() = box_b.center();
        double p[3], q[4], pb[3], qb[4];
        to_params(a0, p, q);
        to_params(b0, pb, qb);
        ceres::Problem problem;
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<HandOverCost, 3, 3, 4, 3, 4>(
                                     new HandOverCost{crow.grasp_point_A(), handle_A}),
                                 nullptr, p, q, pb, qb);
        if (!pairs.empty())
          problem.AddResidualBlock(new ClearanceCost(collider_, pairs), nullptr, p, q);
        if (!hand_pairs.empty())
          problem.AddResidualBlock(new ClearanceCost(collider_, hand_pairs), nullptr, pb, qb);
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StayCost, 7, 3, 4>(
                                     new StayCost(stay_toward(a0, q, lever_now))),
                                 nullptr, p, q);
        problem.SetManifold(q, new ceres::EigenQuaternionManifold);
        problem.SetManifold(qb, new ceres::EigenQuaternionManifold);
        bound_to(problem, p, box_a);
        bound_to(problem, pb, box_b);
        bool usable = solve_bounded(problem, {{p, &box_a}, {pb, &box_b}}, 80, stats_.iterations);
        ++stats_.solves;

        WorldState next = s;
        bool ok = usable && place(next, pose_of(p, q));
        next = quantised(scene_, next);
        ok = ok && collider_.collisions(scene_, next, &moved).empty();
        ok = ok && takeable_after_bring(next, x);
        if (!ok) {
          ++stats_.rejected;
          continue;
        }
        add_distinct(found, next, motion(s, next.X_WA));
      }
    }
  }
  keep_cheapest(found, scene_.refine.max_outcomes);
  return found;
}

}  // namespace betty::geometry
