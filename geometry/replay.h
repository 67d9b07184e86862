// Replay: a plan's motions driven through the physics engine (MuJoCo), every body dynamic, to see
// whether what was planned is what happens (`betty simulate`, docs/physics.md "Replay").
//
//   std::vector<ReplayStep> steps = ...;        // per step: the planned worlds along its motion
//   ReplayReport r = replay(scene, physics, steps);
//   r.steps[i].worst                             // the body farthest from its planned pose
//
// What the engine is given, per stretch of a motion between two waypoints: the environment's
// merged boxes (Physics::environment_boxes) fixed; the actor kinematic (a crow's head and beak,
// or an arm's links at the joints interpolated between the waypoints), moved at `speed` as a
// mocap body; what the beak or hand holds in both waypoints kinematic with it, where the plan
// has it (a firm grip); what a tool hooks, dynamic, welded to the tool where it hangs (or, with
// ReplayOptions::Hook::kPin, pinned at its hook point); every other body dynamic, free.
// Contacts between a body and what holds or takes it in the step are left out (the plan has
// them touch on purpose), every other pair collides: the actor pushes what it runs into.
//
// A take (a body held in a waypoint that was not held in the one before) happens where the
// simulated body lies within `take_distance` and `take_angle` of where the plan takes it; then
// it joins the grip as planned. Otherwise the take misses (an event), the body stays free, and
// the replay goes on from what happened. After each step's motion the bodies come to rest (as
// Physics::settle judges rest, at most `settle_seconds`), and every body's pose is compared
// with the planned world after the step: position in mm, turn in degrees (a sphere's turn does
// not count, nor a cylinder's or capsule's about its own axis).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/scene.h"

namespace betty::geometry {

class Physics;

struct ReplayStep {
  std::string name;               // for events: "(grab meat base)"
  std::vector<WorldState> worlds;  // planned: before the step, along its motion, after it (>= 2)
};

struct ReplayOptions {
  double speed = 0.1;           // m/s: the actor's head (and its turns times the lever carried)
  double joint_speed = 0.5;     // rad/s (or m/s): an arm's fastest joint
  double settle_seconds = 2;    // after each step's motion, at most
  double take_distance = 0.01;  // m: how far from where the plan takes a body it may lie
  // rad: a grasp turns what it takes by up to a quarter turn (geometry/steps.h, kMaxGripTurn:
  // the turn into the grip is not simulated)
  double take_angle = 1.6;
  double hook_angle = 0.1;  // rad: what a tool hooks, it hooks as it lies
  // What a tool holds (a hooked body, a connected tool): welded where it hangs (the plan's own
  // model: it keeps its pose on the tool; contacts may still push it against the weld's
  // softness), or pinned at its hook point (a ball joint: it swings and turns as it is dragged).
  enum class Hook : uint8_t { kWeld, kPin };
  Hook hook = Hook::kWeld;
};

struct BodyError {
  int body = -1;
  double mm = 0, deg = 0;
  bool lost = false;  // it fell out of the world (mm: how far from its planned pose it was last)
};

struct ReplayedStep {
  WorldState end;                 // the simulated world after the step (holders as in the
                                  // simulation: a missed take leaves the body free)
  std::vector<WorldState> along;  // the simulated world at each inner waypoint
  std::vector<BodyError> errors;  // per body, against the planned world after the step
  BodyError worst;                // the largest error (mm, then degrees)
  BodyError worst_along;          // the largest at the inner waypoints
  std::vector<std::string> events;  // what went otherwise than planned
  double seconds = 0;             // simulated time
  int engine_steps = 0;
  bool at_rest = true;            // every body came to rest after the motion
};

struct ReplayReport {
  std::vector<ReplayedStep> steps;
  bool complete = true;  // every step replayed (false: the engine failed; a body that falls out
                         // of the world is lost, an event, and the replay goes on without it)
  // At the end the actor holds, directly or through its chain, every body the plan's last
  // world has it hold (each taken where it lay within take_distance of where the plan takes it).
  bool holds = false;
  std::string failure;  // where !complete: why
  double wall_seconds = 0;
  int models = 0;  // models compiled (one per change of what holds what)
};

ReplayReport replay(const Scene& scene, const Physics& physics,
                    const std::vector<ReplayStep>& steps, const ReplayOptions& options = {});

// A body's error between two poses: position in mm, turn in degrees (none for a sphere, none
// about a cylinder's or capsule's own axis).
BodyError body_error(const Scene& scene, int body, int form, const Eigen::Isometry3d& simulated,
                     const Eigen::Isometry3d& planned);

}  // namespace betty::geometry
