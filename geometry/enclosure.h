// Pockets of the environment that nothing from the actor's region can reach: a point shut in a
// cage (walls and lid thick enough) is out of every reach, whatever the distances say. The reach
// bounds (Steps::reachable_bound, connectable_bound) ask this, so the heuristics see a caged
// thing as out of reach and a world whose chain needs one as a dead end.
//
//   Enclosure enclosure(scene);
//   if (enclosure.shut_from_beak(handle_W)) ...     // the beak tip cannot get there
//   if (enclosure.shut_from_tool(hook_W, y)) ...    // nor the tip of body y held in the beak
//
// Why it is sound. Every piece that reaches out from the region has a core that the collision
// check keeps out of the environment: the head's centre, the beak's axis, the axis of a capsule
// (the shortened axis of a cylinder, the centre of a sphere or a box), each `depth` deep inside
// its piece, deeper than 1.5 x the contact tolerance. A pose the check accepts overlaps nothing
// by more than the tolerance, so every core point lies at least depth - tol outside every occupied
// voxel: in a free voxel. From the head's centre (in the region) to the target the cores form a
// path through free space but for two short jumps: from the beak's axis to the tool's (the beak
// tip grips the tool's handle), at most beak radius + tol + the handle's distance from the
// tool's core long, of which at most hop = that - (beak radius - tol) - (tool depth - tol) can
// lie in occupied voxels (3 x tol for a capsule held at its end); and from the last core to the
// target, at most `seed` = the target's distance from it (the tip's from the tool's core, or the
// beak's radius) + tol. So the path's voxels, from one whose box lies within `seed` of the target
// to one in the region, are free and each follows the one before by a neighbour (26 around it)
// or a hop over boxes at most `hop` apart. A flood fill of such voxels that meets neither the
// region nor the world beyond the occupied voxels' bounding box (nor a column open to the sky)
// proves the target shut: walls and lid of one voxel (5 mm) shut a stick in, whatever the
// distances. A fill that grows past a cap (kMaxVoxels) says "not shut", as does every world with
// a piece too thin for the argument (a core no deeper than 1.5 x tol, or a mesh), or without an
// environment: the answer may only err toward reachable.
//
// The beak has a second argument, of length: a target is also shut from it where no path through
// free voxels of at most n = ceil(l / resolution) steps to the 26 neighbours leads from a voxel
// where the head's centre can be to a seed, l being the beak's axis from the head's centre (the
// grasp point's distance less the beak's radius). Points taken every resolution along the
// head's centre and the beak's axis lie in free voxels, each a neighbour of the one before (no
// coordinate changes by more than a voxel). The head's centre lies in the region, at least
// head radius - tol from every occupied voxel, so its voxel is in the region's keys and has no
// occupied voxel's box within that clearance less half a voxel's diagonal of its centre. This is
// what rules out a bucket at the bottom of a tube whose wall alone stands between it and the
// region: within the beak's length in a straight line, out of it along the bore. It is a crow's
// (an arm's hand is no head with a beak) and holds whether the tools are thin or not.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "geometry/scene.h"

namespace betty::geometry {

class Enclosure {
 public:
  explicit Enclosure(const Scene& scene);
  ~Enclosure();

  // No beak tip, in any pose of the actor and whatever it carries, comes within the contact
  // tolerance of p_W (of any point within `radius` of it) without an overlap beyond it.
  bool shut_from_beak(const Eigen::Vector3d& p_W, double radius = 0) const;
  // The same for the tip of body y gripped at its handle by the beak.
  bool shut_from_tool(const Eigen::Vector3d& p_W, int y) const;

  // Whether the argument applies to this scene (false: every answer is "not shut").
  bool active() const { return active_; }
  // Voxels the flood fills have visited so far (for benchmarks).
  uint64_t voxels_visited() const { return visited_; }

  static constexpr size_t kMaxVoxels = 200000;

 private:
  bool shut(const Eigen::Vector3d& p_W, double seed, double hop) const;
  bool far_from_beak(const Eigen::Vector3d& p_W, double seed) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool active_ = false;        // the beak's argument applies
  bool tools_active_ = false;  // and every tool's (none too thin)
  mutable uint64_t visited_ = 0;
};

}  // namespace betty::geometry
