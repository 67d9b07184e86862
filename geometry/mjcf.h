// What the physics and the replay share in writing MuJoCo's models (MJCF text) and in running
// them: internal to geometry/ (physics.cc, replay.cc), the only sources that see MuJoCo's types.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "geometry/scene.h"

namespace betty::geometry::mjcf {

// Numbers in MJCF text: "%.10g", a vector's three separated by spaces.
void num(std::string& out, double v);
void vec(std::string& out, const Eigen::Vector3d& v);
// pos="..." quat="w x y z"
void placement(std::string& out, const Eigen::Isometry3d& X);

// The shape's box in its own frame (a sphere, a cylinder or capsule along x: as wide and high
// as it is thick).
Eigen::AlignedBox3d shape_box(const Shape& shape);

// Rolling friction (m: the lever of the resisting torque per newton of normal force; MuJoCo
// takes the larger of the two geoms'): a ball's, the environment's, and every other shape's (a
// stick, a box). A ball rolls freely; a stick let go on the table rolls only a little way (wood
// on wood: real sticks are neither round nor straight), where with a ball's friction it would
// roll off the table from the least turn it has as it lands.
constexpr double kRolling = 0.0003;
constexpr double kStickRolling = 0.001;
// The rolling friction of a body of this shape: kRolling for a sphere, else kStickRolling.
double rolling_of(const Shape& shape);

// Geoms of betty's shapes: the assets (meshes) and the world body's text are written apart.
struct Writer {
  std::string assets, world;
  int meshes = 0;
  // A geom of `shape` at X (relative to its body, or to W for a fixed one); density 0: the
  // engine's default (a fixed geom has none); `extra`: more attributes (" name=...");
  // `rolling`: its rolling friction (< 0: rolling_of(shape)).
  void geom(std::string& out, const Shape& shape, const Eigen::Isometry3d& X, double friction,
            double density, const std::string& extra = "", double rolling = -1);
  // A body named `name` with a free joint, at the pose of group[0] in s, of the shapes of the
  // bodies `group` (in their forms and poses in s), each with its density and friction. A group
  // with a mesh weighs as its box, half full (a mesh's volume needs a closed mesh). `inside`:
  // more elements in the body (a site); `geom_extra`: more attributes of its geoms.
  void free_body(const Scene& scene, const WorldState& s, const std::string& name,
                 const std::vector<int>& group, const std::string& inside = "",
                 const std::string& geom_extra = "");
};

// The header every model of betty's starts with: compiler, options (timestep, gravity, elliptic
// cones, multiccd), the contact defaults (condim 6, stiff soft contacts), room for `contacts`
// contacts, and a stack for a model of at most `dofs` degrees of freedom.
std::string header(double timestep, int contacts, int dofs);

// A compiled model and its data, freed together.
struct Model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  Model() = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  ~Model();
};

// The model compiled from MJCF text in memory; throws std::runtime_error with the engine's
// message where it refuses it (MuJoCo's own fatal errors throw too, not end the process).
void load(Model& out, const std::string& xml);

// The pose of the free joint whose position starts at qpos[qadr].
Eigen::Isometry3d free_pose(const mjData* d, int qadr);

// Whether the engine ran out of room for contacts or constraints, or diverged.
bool in_trouble(const mjData* d);
// Whether it ran out of room for contacts or constraints.
bool out_of_room(const mjData* d);

}  // namespace betty::geometry::mjcf
