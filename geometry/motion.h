// The actor's motion between two consecutive worlds of a plan (the low-level planner): a path of
// head poses from the first world's to the second's, carrying along what the actor carries in
// both, that no piece passes through anything on the way.
//
//   MotionPlanner planner(scene, collider);
//   Motion m = planner.plan(from, to);
//   if (!m.found) std::cerr << m.reason;   // which pieces block, where along the way
//
// plan() walks a list of tries (geometry/motion_pipeline.h, motion_tries.cc), each from the
// step's ends to a path, nothing, or a proof that no path exists. The path is first the straight
// one (positions interpolated linearly, orientations by slerp); an arm's joints turned straight;
// the proof that the environment parts the head's free space (separated()); paths that hop a few
// centimetres, rise to the top of the region, or draw back along the heading and push in along
// the end's, as made; OMPL's RRT-Connect, which samples the head's poses (an arm's joints) with
// the dense check's own judgement of a pose, within a budget of samples (MotionOptions), its path
// shortened (optimised where the check finds it blocked); without it (MotionOptions::sampled),
// the straight path and the detours with their inner waypoints optimised by Ceres (ends fixed):
// smoothness (the squared steps between waypoints, turns weighted by the lever of what is carried)
// and clearance (the overlap of every moving piece with every obstacle, as the steps' solves have
// it). Every path is judged by a dense check: samples so close that no point of the carried chain
// moves more than `check_step` between two, each a collision query of every moving piece against
// every obstacle (deeper than twice the contact tolerance is a collision: the ends may rest within
// it on what they touch, as a stick dragged along the table does), and the head within its region
// (or, where an end of the step lies outside it, no farther out than that end, and at most 2 cm).
//
// What moves: the head, the beak and every body the actor carries in both worlds, rigidly. A
// body taken or hooked in the step (carried only at its end) is an obstacle where it lay; one let
// go (carried only at its start) is an obstacle where it comes to rest, and so is every other body
// not carried (what it pushed as it came to rest has moved by then). A pair that touches on
// purpose at an end (such a body and the beak, or the tool that hooks it or lets it go) is held
// to how deep it is at that end, and the tolerance. A body turns in the bill at the moment it is
// taken (geometry/steps.h: gripped_pose); that turn is not part of the motion.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/collision.h"
#include "geometry/scene.h"

namespace betty::geometry {

struct MotionOptions {
  int waypoints = 8;           // at least, both ends included (long motions get about one per
                               // centimetre of the chain's motion, up to 40)
  double check_step = 0.002;   // m: the most any carried point moves between two checked samples
  int max_iterations = 30;     // per optimisation
  bool sampled = true;         // the sampling-based try (OMPL) after the others,
  int sampled_samples = 0;     // with at most so many samples per motion (0: 10,000 for a crow's
                               // head, 2,000 for a drag on its plane, 30,000 for an arm)
  double sampled_seconds = 2;  // and so long (a safety on a loaded machine; the samples decide)
};

// Where a path is blocked: the first sample of the dense check that collides.
struct MotionBlock {
  Piece moving, obstacle;
  double depth = 0;       // m; 0 where the head leaves its region instead
  double fraction = 0;    // where along the path, 0 (start) to 1 (end)
  int segment = 0;        // between waypoints segment and segment + 1
  Eigen::Vector3d point;  // a deepest contact point, in W (an arm's link: the link's origin)
  std::string note;       // where nothing collides: why the path fails (an arm's posture)
};

// What a motion's outcome is a function of: its ends, what moves with the head (and where in
// the head's frame), and the obstacles near some path it tried, with the paths tried. A step
// whose worlds give the same inputs gets the same motion, or none, however else they differ
// (bodies far from every path tried, the symbolic state, the action's name).
struct MotionInputs {
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity(), end = Eigen::Isometry3d::Identity();
  std::vector<MovingPiece> moving;
  std::vector<Pair> near;  // the step's pairs whose obstacle is near some path tried (all of
                           // them where a try judged poses anywhere: all_pairs)
  bool all_pairs = false;
  std::vector<std::vector<Eigen::Isometry3d>> tried;  // head poses of every path judged
};

struct Motion {
  bool found = false;
  std::vector<Eigen::Isometry3d> path;  // head poses, from's first and to's last
  std::vector<WorldState> worlds;       // the worlds at those poses (carried bodies moved, an
                                        // arm's joints set)
  double length = 0;                    // m: the head's travel plus its turns times the lever
  int checked = 0;                      // samples of the dense check, over every path tried
  int attempts = 0;                     // paths judged (straight, optimised, via the top)
  std::vector<MotionBlock> blocks;      // per path tried that failed, where it was blocked
  std::string reason;                   // for a user: why no motion was found ("" if found)
  // A drag (MotionPlanner::Setup::plane) whose path leaves the plane of its ends, lifting what
  // it drags, because no path on the plane was found.
  bool lifted = false;
  struct Try {
    std::string name;  // MotionTry::name()
    bool found = false;
    double seconds = 0;
    double first_length = 0;  // the path's length as the try first made it (the sampled try's,
                              // before shortening and smoothing), 0 where it gives none
  };
  std::vector<Try> tries;  // the tries run, in order (for benchmarks)
  MotionInputs inputs;
};

// How a step relates to motions that were not found (MotionPlanner::recognise).
enum class Likeness {
  kUnlike,  // nothing in common that the planner knows of
  kAlike,   // what moves is the same, and the step shares an end with a failed motion, or its
            // straight path passes near where one was blocked, by the same piece, with the
            // obstacle that blocked it where it was: likely blocked too (plan it to know)
  kSame,    // the same inputs as a failed motion (MotionInputs): no motion, without planning
};

class MotionTry;  // geometry/motion_pipeline.h

class MotionPlanner {
 public:
  MotionPlanner(const Scene& scene, const Collider& collider, MotionOptions options = {});

  // A motion from `from` to `to`, consecutive worlds of a plan (the second the outcome of a step
  // from the first): the tries of the pipeline in order (geometry/motion_pipeline.h), until one
  // finds a path or proves that none exists.
  Motion plan(const WorldState& from, const WorldState& to) const;
  // A step in two parts (StepOutcome::via: a release that carries what it lets go first): from
  // `from` to `via`, then from `via` to `to`, joined into one motion (its path passes through
  // via's pose; its length, checks, attempts, blocks and tries are the two parts' together).
  // Not found where either part is not; the reason says which, and the inputs are that part's.
  Motion plan(const WorldState& from, const WorldState& via, const WorldState& to) const;

  std::string describe(const MotionBlock& block) const;

  // Whether no path of the head alone joins the two worlds' head positions: on a grid over the
  // region, the cells where the head fits among the static environment (within the check's
  // allowances grown by the half cell diagonal) fall apart into connected parts, and the two
  // ends are in different ones. Then plan() finds no motion, nor would any planner judged by the
  // same check (the head's overlap allowance, the region), so a step between such worlds is
  // rejected without trying paths. The grid is built on first use (a collision query per cell).
  bool separated(const WorldState& from, const WorldState& to) const;
  // Where the head can get to from `start` by motions this check accepts, and by any sequence of
  // them: the centres of the grid's cells in start's parts; every such head position lies
  // within `slack` of one of them. Empty where the region is all one part (nothing to confine).
  std::vector<Eigen::Vector3d> head_cells(const Eigen::Vector3d& start, double& slack) const;

  // The closest relation of the step from `from` to `to` to any of `failed` (motions not
  // found): kSame only if plan(from, to) would not find one either, by the same computation.
  Likeness recognise(const std::vector<const Motion*>& failed, const WorldState& from,
                     const WorldState& to) const;

 private:
  struct Setup;
  using PairRef = size_t;
  Setup setup(const WorldState& from, const WorldState& to) const;
  Motion run_tries(const Setup& s, const WorldState& from, const WorldState& to) const;
  // The dense check of one path (head poses, the step's start first and its end last): the first
  // block, or none. `samples` counts the samples checked.
  // An arm follows the hand by inverse kinematics along the samples, its links checked too;
  // `joints` gets its joints at the waypoints.
  std::optional<MotionBlock> check(const Setup& s, const std::vector<Eigen::Isometry3d>& path,
                                   int& samples,
                                   std::vector<Eigen::VectorXd>* joints = nullptr) const;
  // An arm's path in joint space (waypoints, interpolated linearly), the hand where they put it.
  std::optional<MotionBlock> check_joints(const Setup& s, const std::vector<Eigen::VectorXd>& qs,
                                          int& samples) const;
  // One sample; `slack`, where given: the least of each overlapping pair's bound less its depth.
  std::optional<MotionBlock> sample(const Setup& s, const std::vector<PairRef>& pairs,
                                    const Eigen::Isometry3d& X, const Eigen::VectorXd* q,
                                    double fraction, int segment, double allowed,
                                    double* slack = nullptr) const;
  // The poses between two samples of a crow's path whose carried points move at most `step`,
  // where their slacks do not rule out a deeper overlap between them: halved until they do.
  std::optional<MotionBlock> between(const Setup& s, const std::vector<PairRef>& pairs,
                                     const Eigen::Isometry3d& A, double slack_a,
                                     const Eigen::Isometry3d& B, double slack_b, double step,
                                     double fraction, int segment, double allowed,
                                     int& samples) const;
  double outside(const Eigen::Vector3d& p) const;  // how far p is outside the region
  // How far outside the region a path between these ends may take the head.
  double allowance(const Eigen::Vector3d& start, const Eigen::Vector3d& end) const;
  std::optional<Eigen::VectorXd> follow(const Eigen::Isometry3d& X, const Eigen::VectorXd& q) const;
  std::optional<MotionBlock> links_between(const Setup& s, const Eigen::VectorXd& a,
                                           const Eigen::VectorXd& b, const Eigen::Isometry3d& X,
                                           double fraction, int segment, int& samples) const;
  std::vector<PairRef> near(const Setup& s, const std::vector<Eigen::Isometry3d>& path) const;
  // The pairs of `s` near some of `paths` (MotionInputs::near), in s's order.
  std::vector<Pair> near_pairs(const Setup& s,
                               const std::vector<std::vector<Eigen::Isometry3d>>& paths) const;

  struct HeadSpace;
  const HeadSpace& head_space() const;

  friend class MotionAttempt;

  const Scene& scene_;
  const Collider& collider_;
  MotionOptions options_;
  std::vector<std::shared_ptr<const MotionTry>> tries_;
  mutable std::shared_ptr<const HeadSpace> head_space_;  // made by the first separated()
};

}  // namespace betty::geometry
