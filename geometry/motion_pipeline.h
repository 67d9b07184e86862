// The motion pipeline behind MotionPlanner::plan() (geometry/motion.h), internal to geometry/: an
// ordered list of tries, walked until one finds a path or proves that none exists.
//
//   for (const auto& t : tries) {                       // default_motion_tries(), in order
//     TryResult r = t->run(attempt);
//     if (r.verdict == TryResult::kFound) ...           // r.path passed the dense check
//     if (r.verdict == TryResult::kImpossible) ...      // r.proof: why no motion can exist
//   }                                                   // else: every path judged was blocked
//
// A try has one contract: from the step's two worlds and what moves (a MotionAttempt) to a path
// that passed the dense check, to nothing (every path it judged was blocked; the attempt keeps
// where, under the labels the try gave), or to a proof that no motion can exist, which stops the
// pipeline. Tries judge paths only through the attempt, which counts them, keeps them (the
// motion's inputs) and keeps their blocks for the reason a user reads. A new planner (a sampling
// one) is one more MotionTry in default_motion_tries().
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/motion.h"

namespace betty::geometry {

using HeadPath = std::vector<Eigen::Isometry3d>;  // head (an arm's hand) poses, ends included

// The farthest the head may be outside its region on the way, where an end of the step lies
// outside it (letting go draws the head back along a contact normal).
constexpr double kOutsideAllowance = 0.02;

double turn_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
// Positions linearly, orientations by slerp; t in [0, 1].
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t);
double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b);

// What moves in a step and what it must stay clear of (MotionPlanner::setup).
struct MotionPlanner::Setup {
  WorldState along;  // the world on the way: carried bodies as in `from`, the rest where they lie
  std::vector<MovingPiece> moving;
  std::vector<Obstacle> obstacles;
  std::vector<Pair> pairs;  // moving x obstacle (those that touch on purpose: Pair::allowed)
  double lever = 0;
  // An arm's joints at the two ends, and how far a point of its links or of what it carries
  // can be from a joint's axis (a joint's turn by a moves no point farther than reach * a).
  Eigen::VectorXd q_from, q_to;
  double reach = 0;
  // A drag (a crow carries a body through a tool, and the step's ends are at one height and
  // tilt, turned about the vertical only: bring's drag along the table): the head keeps to that
  // plane on the way, so that what it drags stays on its support. The start's pose.
  std::optional<Eigen::Isometry3d> plane;
};

// Whether X lies on the drag's plane (MotionPlanner::Setup::plane): at its height, within
// `below` under it and `above` over it, and turned from the plane's pose about the vertical only
// (within kPlaneTilt).
constexpr double kPlaneTilt = 0.01;  // rad
bool on_plane(const Eigen::Isometry3d& plane, const Eigen::Isometry3d& X, double below,
              double above);
// On the way, a drag may rise this many contact tolerances over its plane (the hop of a drag rises
// by 0.9 of it; the sampled try draws states on the plane): what it drags grazes
// a stick that lies in its way (a head 0.7 mm into one lying under it, a dragged stick 1 mm into
// another's end) and drops back by as much, less than the 2 mm that the replay counts as a lift.
constexpr double kPlaneRise = 1.5;

// One plan() call: the step, and the judge of the paths its tries make.
class MotionAttempt {
 public:
  MotionAttempt(const MotionPlanner& planner, const MotionPlanner::Setup& setup,
                const WorldState& from, const WorldState& to, Motion& out);

  const WorldState& from() const { return from_; }
  const WorldState& to() const { return to_; }
  const Scene& scene() const { return planner_.scene_; }
  const Collider& collider() const { return planner_.collider_; }
  const MotionOptions& options() const { return planner_.options_; }
  // Waypoints of a path, ends included: about one per centimetre of the chain's motion (at least
  // options().waypoints, at most 40), so that an optimised path cuts few corners between them.
  int waypoints() const { return waypoints_; }
  // The most a point of what moves can be from the head (turns are weighed with it).
  double lever() const;
  // A drag's plane (MotionPlanner::Setup::plane), where the step is one.
  const std::optional<Eigen::Isometry3d>& plane() const { return setup_.plane; }
  // The bounding box of the actor's region (where inner waypoints are kept).
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  // The step's pairs (moving piece x obstacle) whose obstacle the path comes near.
  std::vector<Pair> pairs_near(const HeadPath& path) const;
  // MotionPlanner::separated for the step's ends.
  bool separated() const;
  // One pose as the dense check judges each of its samples (the head within the allowance of its
  // region, every pair of the step, not only those near a path; an arm's links at q): clear or
  // not. A failed motion that asked this depends on every pair (MotionInputs::near).
  bool clear(const Eigen::Isometry3d& X, const Eigen::VectorXd* q = nullptr);
  // How many poses clear() judged.
  int cleared_checks() const { return clear_checks_; }

  // The dense check of a head path; true: it passed. `label` names it in the reason.
  bool judge(const std::string& label, const HeadPath& path);
  // The dense check of an arm's joint path (waypoints, turned linearly between them) whose hand
  // poses are `hands`; true: it passed.
  bool judge_joints(const std::string& label, const std::vector<Eigen::VectorXd>& qs,
                    const HeadPath& hands);

  // The motion as the pipeline ends: along a path that passed; with none (the reason: every
  // label with its block); or one that cannot exist (the proof, then the last path judged with
  // its block).
  // A try that judged no path and proves nothing says why, under its label (in the reason).
  void gave_up(const std::string& label, const std::string& why);
  void found(const HeadPath& path);
  void not_found();
  void impossible(const std::string& proof);

 private:
  const MotionPlanner& planner_;
  const MotionPlanner::Setup& setup_;
  const WorldState& from_;
  const WorldState& to_;
  Motion& out_;
  int waypoints_ = 0;
  Eigen::AlignedBox3d bounds_;
  std::vector<std::string> labels_;      // per path judged
  std::vector<Eigen::VectorXd> joints_;  // an arm's, at the waypoints of the path judged last
  std::vector<size_t> all_pairs_;        // for clear()
  double allowed_ = 0;                   // how far outside the region the head may be
  int clear_checks_ = 0;
};

struct TryResult {
  enum Verdict { kBlocked, kFound, kImpossible };
  Verdict verdict = kBlocked;
  HeadPath path;            // kFound
  std::string proof;        // kImpossible
  double first_length = 0;  // Motion::Try::first_length
};

class MotionTry {
 public:
  virtual ~MotionTry() = default;
  virtual TryResult run(MotionAttempt& attempt) const = 0;
  virtual std::string name() const = 0;  // for benchmarks
};

// betty's tries, in order (geometry/motion.h): the straight path; an arm's joints turned
// straight; the separation proof of the head's free space; paths with a hop, via the region's
// top, and drawn back and pushed in along the heading, as made; then the sampling-based planner
// (OMPL's RRT-Connect, motion_sampled.cc), or without it (sampled false) the straight path and
// those three optimised.
std::vector<std::shared_ptr<const MotionTry>> default_motion_tries(bool arm, bool sampled = true);

// `start` with its inner waypoints optimised by Ceres (its ends fixed): smoothness and clearance.
HeadPath optimise(const MotionAttempt& a, const HeadPath& start);

// OMPL's RRT-Connect over the head's poses within the region's bounding box (an arm's joints
// within their limits), valid where MotionAttempt::clear says so; its path shortened, judged,
// and optimised where the judge finds it blocked (smoothed where it is not). At most
// MotionOptions::sampled_samples samples and sampled_seconds per motion, drawn from a generator
// seeded by the step's ends, so that the same step gets the same path.
std::shared_ptr<const MotionTry> sampled_motion_try();

}  // namespace betty::geometry
