// The crow's steps: the geometric side of grab, hook, bring, release and unhook (the interface
// layer between the task planner and motion), and the predicates that say whether they can be
// done. Each moving step is a small nonlinear least-squares problem over the actor's pose
// (position in its support region, orientation on SO(3) through ceres::EigenQuaternionManifold):
//
//   contact      the point that must touch (the beak tip, or the tip of a held tool) at the target
//                frame (a handle or a hook), 3 residuals;
//   clearance    a hinge on FCL's signed distance between every moving piece (head, beak, the
//                held chain) and every obstacle (the environment, every body not carried), with
//                the derivative taken from FCL's nearest points;
//   stay         a small pull toward the current pose, so the solver picks the least motion;
//   region       bounds on the head's position (one solve per box of the region); Ceres projects
//                its steps onto them, so after a few iterations the coordinates that lie on a
//                bound are held there and the rest solved again (convergence would creep).
//
// Several starts (the current pose, and per region box a pose aimed at the target) give several
// local optima; the distinct ones are the step's outcomes, at most Scene::refine.max_outcomes,
// cheapest first. Every outcome is quantised (as the world bytes will hold it) and checked again
// with exact FCL queries: the contact within the tolerance, no collision. A predicate is true
// exactly when its step would have an outcome (it stops at the first).
//
// Motion cost of an outcome: the head's travel plus its turn (in radians) times the lever of what
// it carries (the farthest point of the chain from the head, at least the beak's reach), in m.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "geometry/collision.h"
#include "geometry/enclosure.h"
#include "geometry/physics.h"
#include "geometry/scene.h"

namespace betty::geometry {

// Where body x is once gripped by a beak at X_WA: its pose X_WB turned about the vertical so that
// its handle-to-tip direction, projected on the horizontal plane, lies along the heading
// projected likewise (it keeps how it lies: a stick flat on the table stays flat), and moved so
// that its handle is at the beak tip.
// `form`: the body's form (its handle and tip). A round body (Body::round) keeps its pose, the
// point `handle_W` (handle_point; its handle where none is given) at the beak tip.
// A grasp turns a body by kMaxGripTurn at most: a larger turn would swing it about its handle
// through what lies around it (`betty simulate` would see it not taken).
constexpr double kMaxGripTurn = 1.571;  // rad, 90 degrees
Eigen::Isometry3d gripped_pose(const Scene& scene, const Eigen::Isometry3d& X_WA,
                               const Eigen::Isometry3d& X_WB, int x, int form = Body::kStraight,
                               const Eigen::Vector3d* handle_W = nullptr);

// Where the beak takes body x in state s, in W: its handle frame; for a round body the point of
// its surface facing the actor's region (nearest to it), so that a ball behind the crow is taken
// from the crow's side.
Eigen::Vector3d handle_point(const Scene& scene, const WorldState& s, int x);

struct StepOutcome {
  StepOutcome() = default;
  StepOutcome(WorldState s, double m) : state(std::move(s)), motion(m) {}

  WorldState state;   // quantised
  double motion = 0;  // metres
  // Where the actor carried what it lets go before letting go (release, where the body cannot
  // lie where the beak holds it): the world at that pose, still holding it. The step's motion
  // is then in two parts, to there and from there (MotionPlanner::plan with a via).
  std::optional<WorldState> via;
};

struct StepStats {
  uint64_t solves = 0;         // Ceres problems solved
  uint64_t iterations = 0;     // their iterations
  uint64_t rejected = 0;       // solutions refused by the exact check
  uint64_t quick_rejects = 0;  // answered without a solve (the target is out of any reach)
  uint64_t ik_solves = 0;      // an arm's inverse kinematics: starts tried
  uint64_t ik_failures = 0;    // hand poses the arm cannot take with its links clear
  uint64_t settles = 0;        // bodies let go and simulated until at rest
  double simulated_seconds = 0;
};

class Steps {
 public:
  Steps(const Scene& scene, const Collider& collider)
      : scene_(scene), collider_(collider), enclosure_(scene), physics_(scene) {}

  // The engine the steps settle with (its environment merged once): for a replay too.
  const Physics& physics() const { return physics_; }

  // x is free and the beak tip can touch its handle, carrying what the actor holds, without
  // collision.
  bool reachable(const WorldState& s, int x) const;
  // The tip of y, held in the beak, can touch x's hook (x not carried). A tool is one only in the
  // beak: a crow works with the stick it holds, not with one that hangs on another.
  bool connectable(const WorldState& s, int x, int y) const;
  // a and b touch now (within the contact tolerance), or one holds the other directly.
  bool touching(const WorldState& s, Piece a, Piece b) const;

  // Relaxed forms, for the planner's heuristics: cheap reach bounds, true whenever the predicate
  // is, and false only where no step but these can make them true: for reachable, those that set
  // x free (release or unhook x: it lies where it was let go); for connectable, those that take x
  // or hang it on a tool (grasp, hook or bring x). reachable_bound is false for a bound x (held,
  // or hanging on something) and otherwise asks whether some head position in the region puts
  // the beak tip within the contact tolerance of x's handle. connectable_bound is true for a
  // bound x (held, or holding something: where it is may still change) and otherwise asks whether
  // some head position puts the tip of y, gripped at its handle, at x's hook, wherever y is now
  // (a tool is one only in the beak, so where y lies or hangs does not extend its reach). Bodies
  // are ignored as obstacles; of the environment only pockets shut from the region count (the
  // handle or hook in a cage: geometry/enclosure.h).
  bool reachable_bound(const WorldState& s, int x) const;
  bool connectable_bound(const WorldState& s, int x, int y) const;

  // Where the head can get to (motions required: MotionPlanner::head_cells from the initial
  // head position): every head position of a reachable world lies within `slack` of one of
  // `cells`. The bounds, the predicates and the steps then count only what the head can reach
  // from there; without it, the whole region.
  void confine_head(std::vector<Eigen::Vector3d> cells, double slack) {
    head_cells_ = std::move(cells);
    head_slack_ = slack;
    confined_ = true;
  }

  // The beak takes x by its handle, x must be free and the beak empty, and holds it pointing
  // ahead: x turns about the vertical until its handle-to-tip direction lies along the heading,
  // its handle at the beak tip (gripped_pose below); crows hold a stick along the bill. The
  // predicate reachable is true exactly when grasp has an outcome.
  std::vector<StepOutcome> grasp(const WorldState& s, int x) const;
  // The tip of tool y, held in the beak, engages free body x at its hook; x then moves with y.
  std::vector<StepOutcome> hook(const WorldState& s, int x, int y) const;
  // The actor moves, dragging x (carried through a chain, not in the beak itself), until x's
  // handle lies where the empty beak could take it (checked as reachable with the chain let go).
  std::vector<StepOutcome> bring(const WorldState& s, int x) const;
  // The beak lets go of x, which comes to rest (settle below) where it is. With the beak empty
  // the head then draws back to its rest pose (the initial one) unless that
  // is blocked, else just clear of x. A grip may overlap what it holds; letting go never leaves
  // an overlap. Where x cannot come to rest from where it is held (it would fall out of the
  // world: a stick held with its centre beyond the table's edge tips off), the actor first
  // carries it, as a hand places a thing: the head moves horizontally, along x's heading (onto
  // what it points at) or up to 90 degrees to either side of it, by 2 to 15 cm within its
  // region, the nearest pose first whose chain is clear there and from which x comes to rest
  // (StepOutcome::via). None where no such pose is found.
  std::optional<StepOutcome> release(const WorldState& s, int x) const;
  // The tool x in the beak takes its bent form (Body::bent: a hook), its handle kept in the
  // beak; none where x does not bend, is bent already, or the bent form would collide. The
  // crow's pressing of the wire against something is not modelled: only that there is room.
  std::optional<StepOutcome> bend(const WorldState& s, int x) const;
  // The tool x in the beak is turned in it about its handle, as a crow re-grips a stick: its
  // handle-to-tip direction along the bill, or half a radian below or above it in the bill's
  // vertical plane. The head stays where it is, or, where the turned tool would not fit there,
  // rises by 3, 6 or 10 cm or moves to a region box's centre (its orientation kept) and turns the
  // tool there; the sweep of the turn is checked. One outcome per direction that differs from x's
  // now by more than 0.05 rad and leaves everything clear; none for a body something hangs on or
  // a round one.
  std::vector<StepOutcome> turn(const WorldState& s, int x) const;
  // y lets go of x, which comes to rest (settle below); the actor draws y back until the two
  // only touch.
  std::optional<StepOutcome> unhook(const WorldState& s, int x, int y) const;

  const StepStats& stats() const { return stats_; }

  // The actor at X_WA, carrying its chain: a crow's head goes there; an arm's hand goes there
  // if the arm can put it there (inverse kinematics from the initial joints, the first solution
  // whose other links are clear of everything), else false and s unchanged.
  bool place(WorldState& s, const Eigen::Isometry3d& X_WA) const;

 private:
  struct Goal;
  struct Pieces;
  // The moving pieces and the obstacles of state s; a free body farther than `reach` plus its
  // size from every region box is left out.
  Pieces pieces(const WorldState& s, double reach) const;
  // Taking x by its handle, or (anywhere: a round body) at any point of its surface.
  Goal grasp_goal(const WorldState& s, int x, bool anywhere) const;
  std::vector<StepOutcome> solve(const WorldState& s, const Goal& goal, bool first_only) const;
  bool solve_contact(const Goal& goal, const std::vector<Pair>& pairs,
                     const Eigen::Isometry3d& start, const Eigen::AlignedBox3d& box, double lever,
                     double* p, double* q) const;
  std::vector<Eigen::Isometry3d> starts(const WorldState& s, const Eigen::Vector3d& point_A,
                                        const Eigen::Vector3d& target_W) const;
  double lever(const WorldState& s) const;
  std::optional<WorldState> let_go(const WorldState& s, Piece holder, int x) const;
  // release from where the actor holds x now, without carrying it first; and release without
  // the memo.
  std::optional<StepOutcome> release_here(const WorldState& s, int x) const;
  std::optional<StepOutcome> release_at(const WorldState& s, int x) const;
  bool settle_from_support(WorldState& s, int x, const std::vector<int>& group,
                           std::string* why) const;
  std::optional<StepOutcome> carry_and_release(const WorldState& s, int x) const;
  // How tidily a release of x, let go from `from` (held there), leaves things in `next`: 2 where
  // a careful hand would leave them (x let go where it lies, within 3 mm and 0.05 rad of its
  // laid-down pose, lying there as it lay in the initial world and evidently at rest there
  // (Physics::rests_statically); not fallen from it, off an edge or a ball, by more than 1 cm;
  // x and what hangs on it touching no other free body, so not left leaning on the thing it just
  // brought; and no other body moved); 1 where only the first part fails (dropped from higher,
  // or laid where it cannot lie as it lay or not evidently at rest, onto a clear place, and
  // clear where it came to rest); 0 otherwise.
  int tidy_release(const WorldState& from, const WorldState& next, int x) const;
  // tidy_release without the physics: as x would lie laid down from `from` (2, 1 or 0).
  int tidy_pose(const WorldState& from, int x) const;
  // Whether, from `before` to `after`, no free body but x's group moved and none touches it.
  bool clear_of_others(const WorldState& before, const WorldState& after, int x) const;
  // x, just let go, comes to rest with what hangs on it: turned back to lie as it lay in the
  // initial world (about the vertical it keeps its heading), where that is clear, then lowered
  // straight down until it rests on the environment or a body that stays (lower_onto_support).
  // From there (Scene::physics.settle) it is simulated until at rest (geometry/physics.h): it
  // tips over an edge, rolls or slides off what does not hold it; the resting pose is lowered
  // onto its support again, as the contact tolerance counts it. False where it falls out of the
  // world (nothing below within 1 m, or the simulation says so) or does not come to rest (the
  // step that lets it go has no outcome; `why` says which).
  bool settle(WorldState& s, int x, std::string* why = nullptr) const;
  // settle()'s first part: x (free in s) and its group levelled and lowered onto its support,
  // without the physics. False where nothing is below it.
  bool lay_down(WorldState& s, int x, std::string* why = nullptr) const;
  // Whether a body held at X_held, laid down to X_laid, is let go where it lies: within 3 mm
  // and 0.05 rad of it.
  static bool lies_as_laid(const Eigen::Isometry3d& X_held, const Eigen::Isometry3d& X_laid);
  // Where the actor holds x (held in s) laid down as lay_down lays it: the head moved rigidly
  // with its chain, x still held; none where that is within 2 mm and 0.02 rad of where x is
  // held, or the head leaves its region, or the chain collides there.
  std::optional<WorldState> placed(const WorldState& s, int x) const;
  double motion(const WorldState& from, const Eigen::Isometry3d& X_WA) const;
  // bring's starts in a region box, and whether what it brings can be taken after it.
  std::vector<Eigen::Isometry3d> bring_starts(const Eigen::AlignedBox3d& box) const;
  bool takeable_after_bring(const WorldState& next, int x) const;
  // x, dragged on the tool's tip to where bring's pose leaves it, comes to rest as physics puts
  // it (Scene::physics.settle): the chain held still where it is, x free with what hangs on it.
  // Where it stays (within the contact tolerance) or comes to rest still on the tool (within
  // twice the tolerance of it), true, and x lies where it rests (a body lifted off the table
  // drops back onto it, hanging on the tip); false where it slips off the tool or out of the
  // world (the drag loses it; `why` says so).
  bool drag_settle(WorldState& next, int x, std::string* why = nullptr) const;
  // Physics::settle, counted in the stats; where the engine refuses the model or fails in it, no
  // outcome (`why` says why, as where nothing comes to rest).
  std::optional<WorldState> simulate(const WorldState& s, const std::vector<int>& roots,
                                     bool chain_fixed, std::string* why) const;
  // The actor's own pieces: a crow's head and beak, an arm's hand.
  std::vector<Piece> actor_pieces() const;

  // Some head position the actor can get to is within `reach` of p: in some region box, and
  // (confine_head) near one of the head cells.
  bool head_within(const Eigen::Vector3d& p, double reach) const;

  const Scene& scene_;
  const Collider& collider_;
  Enclosure enclosure_;
  Physics physics_;
  mutable StepStats stats_;
  // release and unhook by their world's bytes and bodies: bring's check lets go as the plan's
  // next steps will, and each simulation of what comes to rest is run once.
  mutable std::unordered_map<std::string, std::optional<StepOutcome>> let_go_memo_;
  bool confined_ = false;
  std::vector<Eigen::Vector3d> head_cells_;
  double head_slack_ = 0;
};

}  // namespace betty::geometry
