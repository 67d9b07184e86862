// Physics: where things let go come to rest, simulated in MuJoCo (whose types stay in physics.cc).
//
//   Physics physics(scene);                       // the environment merged into boxes once
//   SettleReport why;
//   std::optional<WorldState> rest = physics.settle(s, {stick}, &why);
//
// The model given to the engine: the environment's occupied voxels merged into boxes (runs along
// x, then rows along y, of the tree's leaves, so that it is the very obstacle FCL answers for);
// the bodies that fall (each with what hangs on it, one rigid body) as free bodies of their
// shapes; every other free body as a fixed obstacle of its shape; nothing of the actor and of
// what it holds (it draws back). Cylinders and capsules lie along x as in the scene; a mesh
// collides as its convex hull (MuJoCo's rule) and weighs as the box around it, half full.
// Contacts are soft but stiff (solref 4 ms), with sliding, torsional and rolling friction
// (condim 6) and several contact points between convex shapes (multiccd), so that a cylinder
// lies still on a box instead of rocking on one point.
//
// A body at rest on a point of unstable balance (a stick across the top of a ball, exactly above
// its centre) stays there in a simulation without noise. Each falling body therefore starts
// with a small turn (Physics::kNudge rad/s about the horizontal axis across it): what is
// supported comes back to rest, what balances by accident tips.
//
// One body that lies on what is fixed only, on level contacts, its centre of mass over the
// convex hull of the engine's contact points by Physics::kSupportMargin, is at rest where it
// lies without a simulation (SettleReport::statically): most bodies let go on a table.
//
// docs/physics.md says what is simulated and what is not.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/scene.h"

namespace betty::geometry {

class Collider;  // geometry/collision.h

struct SettleReport {
  double seconds = 0;  // simulated time
  int steps = 0;
  bool at_rest = false;
  bool statically = false;  // at rest on its support as it lies, not simulated
  std::string why;          // where there is no resting pose: why,
  int body = -1;            // and about which body
};

class Physics {
 public:
  static constexpr double kTimestep = 0.001;    // s
  static constexpr double kMaxSeconds = 4;      // simulated time before "still moving"
  static constexpr double kRestSpeed = 0.005;   // m/s, every point of every falling body ...
  static constexpr double kRestSeconds = 0.05;  // ... for this long: at rest
  static constexpr double kNudge = 0.3;         // rad/s
  // A body whose centre of mass lies over its support by so much, on level contacts with what
  // is fixed, is at rest where it lies without a simulation.
  static constexpr double kSupportMargin = 0.002;  // m
  // How far a falling body may travel from where it starts, sideways and down (m): the obstacles
  // within it are given to the engine; a body that leaves it has left the world.
  static constexpr double kReach = 0.5;
  static constexpr int kMaxContacts = 300;  // in one simulation
  // A simulation has room for so many first (12 bodies falling together touch each other and
  // the table at 24 points), and is run again with room for kMaxContacts only where they do not
  // suffice: the engine's data grows with the square of its room.
  static constexpr int kFirstContacts = 120;

  explicit Physics(const Scene& scene);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  // The free bodies `roots` (each with what hangs on it) fall from their poses in s under
  // gravity until every one is at rest. Their new poses, unquantised; none where one leaves the
  // world or is still moving after kMaxSeconds (report->why says which).
  // `chain_fixed`: what the actor carries (but the roots' groups) is a fixed obstacle where it
  // is, not left out: a body dragged on a tool's tip rests on the table and on the tip.
  std::optional<WorldState> settle(const WorldState& s, const std::vector<int>& roots,
                                   SettleReport* report = nullptr, bool chain_fixed = false) const;

  // Whether the free body x (with what hangs on it) lies at rest where it is without a
  // simulation: on level contacts with what is fixed only, its centre of mass over their convex
  // hull by kSupportMargin (the test settle() makes first). A stick with its centre on the
  // table's edge does not, whatever a simulation of it says.
  bool rests_statically(const WorldState& s, int x) const;

  // The MJCF text settle() gives the engine (for tests and `betty simulate --mjcf`), with room
  // for 60 contacts and 30 more per falling body, at most `max_contacts`.
  std::string model_text(const WorldState& s, const std::vector<int>& roots,
                         bool chain_fixed = false, int max_contacts = kMaxContacts) const;

  // The environment as the engine sees it: merged boxes.
  const std::vector<Eigen::AlignedBox3d>& environment_boxes() const;

 private:
  // settle() with room for `max_contacts`; `out_of_room` set where the engine had too little.
  std::optional<WorldState> settle_within(const WorldState& s, const std::vector<int>& roots,
                                          SettleReport& r, bool chain_fixed, int max_contacts,
                                          bool& out_of_room) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The group of x: x and every body whose chain of holders ends at x.
std::vector<int> body_group(const WorldState& s, int x);

// x and its group lowered straight down onto what is below (the environment, the free bodies
// outside the group not carried by the actor) until they rest on it, within a quarter of the
// contact tolerance deep (measured exactly for spheres and capsules on voxels). False where
// nothing is below within max_drop; true and s unchanged where the group already collides.
bool lower_onto_support(const Scene& scene, const Collider& collider, WorldState& s, int x,
                        double max_drop = 1.0);

// The roots (of `roots`) whose groups moved by more than `threshold` at some point from `before`
// to `after` (the engine's poses), the lowest in `after` first.
std::vector<int> moved_roots(const Scene& scene, const WorldState& before, const WorldState& after,
                             const std::vector<int>& roots, double threshold);

// The groups of `roots` take their poses in `engine`, in that order, each then lifted by 1, 2 or
// 4 contact tolerances until clear and lowered onto its support again (lower_onto_support): the
// engine's contacts are soft, so its pose may lie micrometres in what it rests on or above it;
// lowered, it rests as the geometry counts contacts. Lowest first, so that what rests on another
// is lowered onto it where it now lies. False, s unchanged and `why` set, where a group comes to
// rest wedged (no lift clears it) or nothing is below it.
bool take_engine_poses(const Scene& scene, const Collider& collider, WorldState& s,
                       const WorldState& engine, const std::vector<int>& roots,
                       std::string* why = nullptr);

}  // namespace betty::geometry
