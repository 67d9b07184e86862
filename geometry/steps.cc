#include "geometry/steps.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "geometry/arm.h"
#include "geometry/solve.h"
#include "geometry/steps_internal.h"

namespace betty::geometry {

namespace {

using namespace solve;
using namespace steps_detail;

double distance_to_box(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  return std::sqrt(box.squaredExteriorDistance(p));
}

}  // namespace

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
                               const Eigen::Isometry3d& X_WB, int x, int form,
                               const Eigen::Vector3d* handle_W) {
  const Body& body = scene.bodies[x];
  if (body.round) {
    // As it lies, the point taken (the handle where none is given) at the beak tip: a ball has
    // no "ahead", and turning it about the point taken would move its centre.
    const Eigen::Vector3d taken = handle_W ? *handle_W : X_WB * body.frame("handle", form);
    Eigen::Isometry3d out = X_WB;
    out.translation() =
        X_WA * scene.actor.grasp_point_A() - X_WB.rotation() * (X_WB.inverse() * taken);
    return out;
  }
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

Eigen::Vector3d handle_point(const Scene& scene, const WorldState& s, int x) {
  const Body& body = scene.bodies[x];
  const Eigen::Isometry3d& X_WB = world_pose(scene, s, x);
  if (!body.round || scene.actor.region.empty())
    return X_WB * body.frame("handle", s.bodies[x].form);
  const Eigen::Vector3d c = X_WB.translation();
  Eigen::Vector3d nearest = c;
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::AlignedBox3d& box : scene.actor.region) {
    const Eigen::Vector3d p = c.cwiseMax(box.min()).cwiseMin(box.max());
    if ((p - c).norm() < best) {
      best = (p - c).norm();
      nearest = p;
    }
  }
  // Inside the region: from above.
  const Eigen::Vector3d u =
      best > 1e-9 ? Eigen::Vector3d((nearest - c) / best) : Eigen::Vector3d::UnitZ();
  return c + std::get<Sphere>(body.shape).radius * u;
}

// What one contact step asks: point_A (in the actor's frame) at target_W, and how the world
// changes once the actor stands at the solved pose.
struct Steps::Goal {
  Goal(Eigen::Vector3d point, Eigen::Vector3d target, std::function<void(WorldState&)> change)
      : point_A(std::move(point)), target_W(std::move(target)), apply(std::move(change)) {}
  Eigen::Vector3d point_A, target_W;
  // > 0: point_A anywhere on the sphere of this radius about target_W (a round body's surface).
  double surface = 0;
  std::function<void(WorldState&)> apply;  // after X_WA is set (e.g. x now held)
  std::vector<Eigen::Isometry3d> hints;    // starts to try first
  std::vector<Eigen::Isometry3d> last;     // starts to try after the others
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

// One solve of a contact step from `start`, its position bounded to `box`: the contact (a point,
// or a round body's surface), the clearance of `pairs`, a weak pull toward the start. p and q
// hold the result; true where Ceres calls it usable.
bool Steps::solve_contact(const Goal& goal, const std::vector<Pair>& pairs,
                          const Eigen::Isometry3d& start, const Eigen::AlignedBox3d& box,
                          double lever, double* p, double* q) const {
  ceres::Problem problem;
  if (goal.surface > 0) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SurfaceCost, 1, 3, 4>(
                                 new SurfaceCost{goal.point_A, goal.target_W, goal.surface}),
                             nullptr, p, q);
  } else {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ContactCost, 3, 3, 4>(
                                 new ContactCost{goal.point_A, goal.target_W}),
                             nullptr, p, q);
  }
  if (!pairs.empty()) problem.AddResidualBlock(new ClearanceCost(collider_, pairs), nullptr, p, q);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StayCost, 7, 3, 4>(
                               new StayCost(stay_toward(start, q, lever))),
                           nullptr, p, q);
  problem.SetManifold(q, new ceres::EigenQuaternionManifold);
  bound_to(problem, p, box);
  const bool usable = solve_bounded(problem, {{p, &box}}, 60, stats_.iterations);
  ++stats_.solves;
  return usable;
}

std::vector<StepOutcome> Steps::solve(const WorldState& s, const Goal& goal,
                                      bool first_only) const {
  std::vector<StepOutcome> found;
  const double tol = scene_.tolerances.contact;
  const Crow& crow = scene_.actor;
  // Out of any reach: no head position in the region brings the point within its length.
  double reach = goal.point_A.norm() + tol + goal.surface;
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
  all_starts.insert(all_starts.end(), goal.last.begin(), goal.last.end());
  for (const Eigen::Isometry3d& start : all_starts) {
    for (const Eigen::AlignedBox3d& box : crow.region) {
      // Each start is tried in the box that holds it.
      if (!box.contains(start.translation())) continue;
      double p[3], q[4];
      to_params(start, p, q);
      const bool usable = solve_contact(goal, pairs, start, box, lever_now, p, q);
      WorldState next = s;
      if (!place(next, pose_of(p, q))) {
        ++stats_.rejected;
        continue;
      }
      if (goal.apply) goal.apply(next);
      // Taken into the beak, a body turns about its handle to lie along the heading: by
      // kMaxGripTurn at most (a larger turn would sweep it through what lies around it).
      if (goal.picks_up &&
          angle_between(next.bodies[goal.touched].X_WB, s.bodies[goal.touched].X_WB) >
              kMaxGripTurn) {
        ++stats_.rejected;
        continue;
      }
      next = quantised(scene_, next);
      // The exact check, on the poses the world bytes hold.
      Eigen::Vector3d head = next.X_WA.translation();
      Eigen::AlignedBox3d loose = box;
      loose.extend(box.min() - Eigen::Vector3d::Constant(2 * scene_.tolerances.position_quantum));
      loose.extend(box.max() + Eigen::Vector3d::Constant(2 * scene_.tolerances.position_quantum));
      const double miss =
          std::abs((next.X_WA * goal.point_A - goal.target_W).norm() - goal.surface);
      bool ok = usable && loose.contains(head) && miss <= tol &&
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
  const Eigen::Vector3d handle = handle_point(scene_, s, x);
  if (!head_within(handle, reach)) return false;
  // A round body is taken anywhere on its surface: shut only if all of it is.
  const Body& body = scene_.bodies[x];
  if (body.round)
    return !enclosure_.shut_from_beak(world_pose(scene_, s, x).translation(),
                                      std::get<Sphere>(body.shape).radius);
  return !enclosure_.shut_from_beak(handle);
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

Steps::Goal Steps::grasp_goal(const WorldState& s, int x, bool anywhere) const {
  const Scene& scene = scene_;
  const int form = s.bodies[x].form;
  const Body& body = scene.bodies[x];
  if (anywhere) {
    // Anywhere on its surface: the solve chooses the side; held by the point the beak touches.
    const Eigen::Vector3d c = world_pose(scene, s, x).translation();
    const double r = std::get<Sphere>(body.shape).radius;
    Goal g{scene.actor.grasp_point_A(), c, [&scene, x, form, c, r](WorldState& next) {
             const Eigen::Vector3d tip = next.X_WA * scene.actor.grasp_point_A();
             const Eigen::Vector3d d = tip - c;
             const Eigen::Vector3d handle_W =
                 d.norm() > 1e-12 ? Eigen::Vector3d(c + r * d.normalized()) : tip;
             next.bodies[x].holder = BodyState::kActor;
             next.bodies[x].X_WB =
                 gripped_pose(scene, next.X_WA, next.bodies[x].X_WB, x, form, &handle_W);
           }};
    g.surface = r;
    g.touched = x;
    g.picks_up = true;
    return g;
  }
  Goal g{scene.actor.grasp_point_A(), world_pose(scene, s, x) * body.frame("handle", form),
         [&scene, x, form](WorldState& next) {
           next.bodies[x].holder = BodyState::kActor;
           next.bodies[x].X_WB = gripped_pose(scene, next.X_WA, next.bodies[x].X_WB, x, form);
         }};
  g.touched = x;
  g.picks_up = true;
  // Tried after the usual starts (where those find too few grips within kMaxGripTurn): the head
  // behind the handle, heading along the body's handle-to-tip direction, so that the body turns
  // little as it is taken into the beak (gripped_pose turns it about its handle until it points
  // along the heading). Looking down at 30, 50 or 70 degrees; an arm's hand with its initial
  // tilt, turned to that heading.
  if (!body.round) {
    const Eigen::Isometry3d& X_WB = world_pose(scene, s, x);
    Eigen::Vector3d along = X_WB.rotation() * (body.frame("tip", form) - body.frame("handle", form));
    along.z() = 0;
    if (along.norm() > 1e-9) {
      along.normalize();
      const Eigen::Vector3d handle = g.target_W;
      const Eigen::Matrix3d& R0 = scene.initial.X_WA.rotation();
      const double yaw0 = std::atan2(R0(1, 0), R0(0, 0));
      const double yaw = std::atan2(along.y(), along.x());
      for (const Eigen::AlignedBox3d& box : scene.actor.region) {
        for (double down : {0.52, 0.87, 1.22}) {
          Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
          if (scene.arm) {
            X.linear() = Eigen::AngleAxisd(yaw - yaw0, Eigen::Vector3d::UnitZ()) * R0;
            X.translation() = handle.cwiseMax(box.min()).cwiseMin(box.max());
            g.last.push_back(X);
            break;
          }
          const Eigen::Vector3d u = std::cos(down) * along - std::sin(down) * Eigen::Vector3d::UnitZ();
          const Eigen::Vector3d p =
              (handle - g.point_A.norm() * u).cwiseMax(box.min()).cwiseMin(box.max());
          if ((handle - p).norm() < 1e-9) continue;
          X.linear() = Eigen::Quaterniond::FromTwoVectors(g.point_A, handle - p).toRotationMatrix();
          X.translation() = p;
          g.last.push_back(X);
        }
      }
    }
  }
  return g;
}

// The predicates and the steps that hook or take x first ask the reach bounds, which are cheap
// and false only where no solve could succeed (a target out of reach or shut in).
bool Steps::reachable(const WorldState& s, int x) const {
  if (!reachable_bound(s, x)) return false;
  if (!solve(s, grasp_goal(s, x, false), true).empty()) return true;
  return scene_.bodies[x].round && !solve(s, grasp_goal(s, x, true), true).empty();
}

std::vector<StepOutcome> Steps::grasp(const WorldState& s, int x) const {
  if (s.bodies[x].holder != BodyState::kFree) return {};
  for (const BodyState& b : s.bodies)
    if (b.holder == BodyState::kActor) return {};  // the beak is not empty
  if (!reachable_bound(s, x)) return {};
  // By its handle; a round body, where that fails, from whichever side the solve finds.
  std::vector<StepOutcome> found = solve(s, grasp_goal(s, x, false), false);
  if (found.empty() && scene_.bodies[x].round) found = solve(s, grasp_goal(s, x, true), false);
  return found;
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

std::vector<StepOutcome> Steps::turn(const WorldState& s, int x) const {
  const Body& body = scene_.bodies[x];
  if (s.bodies[x].holder != BodyState::kActor || body.round) return {};
  for (const BodyState& b : s.bodies)
    if (b.holder == x) return {};  // a chain would swing with it
  const int form = s.bodies[x].form;
  // The tool in the head's frame: where its handle is, which way it points.
  const Eigen::Isometry3d X_AB = s.X_WA.inverse() * s.bodies[x].X_WB;
  const Eigen::Vector3d handle_A = X_AB * body.frame("handle", form);
  const Eigen::Vector3d along_A =
      (X_AB.rotation() * (body.frame("tip", form) - body.frame("handle", form))).normalized();
  // Where the head may stand for it: where it is, lifted (a tool taken from the table points into
  // it once turned along the bill), and the region boxes' centres; its orientation kept.
  std::vector<Eigen::Vector3d> stands = {s.X_WA.translation()};
  for (double up : {0.03, 0.06, 0.1})
    stands.push_back(s.X_WA.translation() + Eigen::Vector3d(0, 0, up));
  for (const Eigen::AlignedBox3d& box : scene_.actor.region) stands.push_back(box.center());
  std::vector<StepOutcome> found;
  for (double pitch : {0.0, 0.5, -0.5}) {
    // Along the bill, turned about the head's y axis (down for a positive pitch).
    const Eigen::Vector3d want_A =
        Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
    const double angle = std::acos(std::clamp(along_A.dot(want_A), -1.0, 1.0));
    if (angle <= 0.05) continue;
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(along_A, want_A).toRotationMatrix();
    // The tool in A turned by t of the way (t = 1: all of it), about its handle.
    const Eigen::Quaterniond q_full(R);
    auto turned_by = [&](double t) {
      const Eigen::Matrix3d R_t =
          Eigen::Quaterniond::Identity().slerp(t, q_full).toRotationMatrix();
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R_t * X_AB.rotation();
      X.translation() = handle_A + R_t * (X_AB.translation() - handle_A);
      return X;
    };
    const Eigen::Isometry3d turned = turned_by(1.0);
    // The sweep between, at the stand: the tip moves at most a centimetre from one check to the
    // next (the motion to the stand, with the tool as it was, is the motion planner's).
    const double reach_A =
        (X_AB * body.frame("tip", form) - handle_A).norm() + bounding_radius(body.shape_in(form));
    const int sweeps = std::max(1, static_cast<int>(std::ceil(angle * reach_A / 0.01)));
    for (const Eigen::Vector3d& stand : stands) {
      if (std::none_of(scene_.actor.region.begin(), scene_.actor.region.end(),
                       [&](const Eigen::AlignedBox3d& b) { return b.contains(stand); }))
        continue;
      WorldState next = s;
      Eigen::Isometry3d X_WA = s.X_WA;
      X_WA.translation() = stand;
      if (!place(next, X_WA)) continue;
      std::vector<Piece> tool = {Piece::of_body(next, x)};
      bool swept = true;
      for (int k = 1; k < sweeps && swept; ++k) {
        WorldState between = next;
        between.bodies[x].X_WB = next.X_WA * turned_by(static_cast<double>(k) / sweeps);
        swept = collider_.collisions(scene_, between, &tool).empty();
      }
      next.bodies[x].X_WB = next.X_WA * turned;
      next = quantised(scene_, next);
      std::vector<Piece> moved = actor_pieces();
      moved.push_back(tool.front());
      if (!swept || !collider_.collisions(scene_, next, &moved).empty()) {
        ++stats_.rejected;
        continue;
      }
      found.push_back({next, motion(s, next.X_WA) + lever(s) * angle});
      break;  // the nearest place that fits, per direction (0.5 rad apart: distinct)
    }
  }
  keep_cheapest(found, scene_.refine.max_outcomes);
  return found;
}

}  // namespace betty::geometry
