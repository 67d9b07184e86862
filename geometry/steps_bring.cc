// Bringing a thing within reach by dragging it with the chain (geometry/steps.h: bring).
#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/arm.h"
#include "geometry/steps_internal.h"

namespace betty::geometry {

using namespace steps_detail;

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
  // A drag along the table first (the chain moves only by a horizontal shift and a turn about the
  // vertical: what it drags stays on its support); only where none is found, any pose, which
  // physics then judges (a bucket hanging on a hook may be lifted, a stick on a tip may not).
  const Eigen::Vector3d up_now = s.X_WA.rotation().col(2);
  const Eigen::Vector3d heading = s.X_WA.rotation().col(0);
  const double yaw_now = std::atan2(heading.y(), heading.x());
  // X moved onto the drag's plane: at the head's height and tilt now, turned to X's heading.
  auto on_plane = [&](Eigen::Isometry3d X) {
    const Eigen::Vector3d h = X.rotation().col(0);
    X.linear() = Eigen::AngleAxisd(std::atan2(h.y(), h.x()) - yaw_now, Eigen::Vector3d::UnitZ()) *
                 s.X_WA.rotation();
    X.translation().z() = s.X_WA.translation().z();
    return X;
  };
  Eigen::Vector3d handle_W = s.X_WA * handle_A;
  // The actor's pose A (the chain dragged along) in one region box and the empty beak's pose B,
  // taking x's handle where A leaves it, in another; B aimed at where the handle is now.
  const Eigen::Isometry3d aimed = starts(s, crow.grasp_point_A(), handle_W).back();
  std::vector<StepOutcome> found;
  for (bool planar : {true, false}) {
    if (!found.empty()) break;
    if (planar && !scene_.physics.settle) continue;  // no physics: lifting is not judged
    std::vector<StepOutcome> candidates;
    for (const Eigen::AlignedBox3d& box_a : crow.region) {
      if (planar && (s.X_WA.translation().z() < box_a.min().z() - 1e-9 ||
                     s.X_WA.translation().z() > box_a.max().z() + 1e-9))
        continue;
      for (Eigen::Isometry3d a0 : bring_starts(box_a)) {
        if (planar) a0 = on_plane(a0);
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
          if (planar)
            problem.AddResidualBlock(
                new ceres::AutoDiffCostFunction<PlanarCost, 4, 3, 4>(new PlanarCost{
                    s.X_WA.translation().z(), {up_now.x(), up_now.y(), up_now.z()}, lever_now}),
                nullptr, p, q);
          problem.SetManifold(q, new ceres::EigenQuaternionManifold);
          problem.SetManifold(qb, new ceres::EigenQuaternionManifold);
          bound_to(problem, p, box_a);
          bound_to(problem, pb, box_b);
          bool usable = solve_bounded(problem, {{p, &box_a}, {pb, &box_b}}, 80, stats_.iterations);
          ++stats_.solves;

          // A level drag exactly so: the solve's shift and turn about the vertical, kept.
          const Eigen::Isometry3d X_WA = planar ? on_plane(pose_of(p, q)) : pose_of(p, q);
          WorldState next = s;
          bool ok = usable && place(next, X_WA);
          next = quantised(scene_, next);
          ok = ok && collider_.collisions(scene_, next, &moved).empty();
          if (!ok) {
                  ++stats_.rejected;
            continue;
          }
          candidates.push_back({next, motion(s, next.X_WA)});
        }
      }
    }
    // The cheapest distinct ones (within 5 mm and 0.05 rad of the head) after which x can be
    // taken: that check lets all go (it simulates what comes to rest), so it runs cheapest
    // first and stops at enough.
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const StepOutcome& a, const StepOutcome& b) { return a.motion < b.motion; });
    std::vector<StepOutcome> refused;
    for (StepOutcome& c : candidates) {
      if (found.size() >= static_cast<size_t>(scene_.refine.max_outcomes)) break;
      if (near_one_of(found, c.state.X_WA) || near_one_of(refused, c.state.X_WA)) continue;
      // What is dragged rests where physics puts it: on the table, hanging on the tip.
      WorldState dragged = c.state;
      if (!drag_settle(dragged, x) ||
          !collider_.collisions(scene_, dragged = quantised(scene_, dragged), &moved).empty() ||
          !takeable_after_bring(dragged, x)) {
        ++stats_.rejected;
        refused.push_back(std::move(c));
        continue;
      }
      c.state = std::move(dragged);
      found.push_back(std::move(c));
    }
  }
  return found;
}

}  // namespace betty::geometry
