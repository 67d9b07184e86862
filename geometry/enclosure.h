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
// (the shortened axis of a cylinder, the centre of a sphere or a box), each deeper inside its
// piece than the contact tolerance, so a core point inside an occupied voxel is an overlap the
// check refuses. From the head's centre (in the region) to the target the cores form a path
// through free space, broken only by short jumps: beak axis to beak tip to the tool's handle frame
// to the tool's core, and the tool's core to its tip frame to the target, each jump at most
// `jump` long. So the path never leaves the voxels within k = floor(jump / resolution) + 1 voxels
// (Chebyshev) of a free voxel, and those are 26-connected along it. A flood fill of such voxels
// from the target that meets neither the region nor the world beyond the occupied voxels' bounding
// box proves the target shut. A fill that grows past a cap (kMaxVoxels) says "not shut", as does
// every world with a piece too thin for the argument (a core no deeper than the tolerance, or a
// mesh), or without an environment: the answer may only err toward reachable.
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
  // tolerance of p_W without an overlap beyond it.
  bool shut_from_beak(const Eigen::Vector3d& p_W) const;
  // The same for the tip of body y gripped at its handle by the beak.
  bool shut_from_tool(const Eigen::Vector3d& p_W, int y) const;

  // Whether the argument applies to this scene (false: every answer is "not shut").
  bool active() const { return active_; }
  // Voxels the flood fills have visited so far (for benchmarks).
  uint64_t voxels_visited() const { return visited_; }

  static constexpr size_t kMaxVoxels = 200000;

 private:
  bool shut(const Eigen::Vector3d& p_W, double jump) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool active_ = false;
  mutable uint64_t visited_ = 0;
};

}  // namespace betty::geometry
