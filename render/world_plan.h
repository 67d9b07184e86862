// A geometric plan as `betty render` reads it: the symbolic steps with the world before each and
// after the last, and what all worlds share (the environment, the actor's region), from the JSON
// that `betty plan --world-plan` writes (docs/geometry.md, "The geometric plan"; the geometry
// plugin's descriptions). This library draws; it knows neither PDDL nor FCL.
//
//   WorldPlan plan = read_world_plan("one-stick.world.json");   // throws RenderInputError
//   for (const Step& s : plan.steps) ... s.action, s.before.bodies[i].X_WB ...
//   plan.final                                                   // after the last step
//
// Frames as in geometry/: X_WB is the pose of body B in the world W, X_WA the actor's (its head).
// Shapes lie in their body frame, cylinders and capsules along x and centred (a capsule's length
// is that of its cylindrical part). Every world lists the same bodies in the same order.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace betty::render {

// A world plan that cannot be read: not JSON, or without what a picture needs. The message starts
// with the file's name and names the place ("steps[2].world.geometry.bodies[0]: no pose").
class RenderInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Shape {
  enum class Kind { kBox, kSphere, kCylinder, kCapsule, kMesh };
  Kind kind = Kind::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full edge lengths
  double radius = 0, length = 0;                   // sphere, cylinder, capsule
  std::vector<Eigen::Vector3d> vertices;           // mesh, in the body frame
  std::vector<std::array<int, 3>> triangles;       // mesh
  // The radius of the smallest ball about the body's origin that holds the shape.
  double bounding_radius() const;
  // The shape's bounds in W when its body is at X_WB.
  Eigen::AlignedBox3d world_bounds(const Eigen::Isometry3d& X_WB) const;
};

struct BodyView {
  std::string name;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  std::string held_by;  // empty: free; else the actor's or another body's name
  Shape shape;
  std::map<std::string, Eigen::Vector3d> frames;  // named points in the body frame
};

struct ActorView {
  std::string name;
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  Eigen::Vector3d beak_tip = Eigen::Vector3d::Zero();  // in W (an arm's: its grasp point)
  double head_radius = 0, beak_radius = 0;             // a crow's
  // An arm's link shapes where its joints put them (name: the link's; X_WB: the shape's pose),
  // and its joints; empty for a crow.
  std::vector<BodyView> links;
  std::vector<double> joints;
};

struct WorldView {
  ActorView actor;
  std::vector<BodyView> bodies;
};

struct Step {
  std::string action;  // "(grab short-stick base)"
  WorldView before;
  // Intermediate worlds of the step's motion, in order, where the plan has them (steps[i].
  // trajectory); empty: only the worlds before and after are known.
  std::vector<WorldView> trajectory;
  // What the plugins say against the step where they found no motion (steps[i].blocked).
  std::string blocked;
};

// A box of voxels in voxel indices: voxel (i, j, k) spans [i, i+1) * resolution along x, and so
// on; a pruned octree leaf is a cube of `size` voxels a side.
struct VoxelBox {
  int32_t x, y, z, size;
};

// The static environment: the occupied leaves of its OctoMap tree, in voxel indices.
struct Environment {
  double resolution = 0;
  std::string source;
  std::vector<VoxelBox> leaves;
  struct Label {
    std::string name;
    Eigen::AlignedBox3d box;
  };
  std::vector<Label> labels;  // named parts (the world file's boxes)
  bool empty() const { return leaves.empty(); }
  // The occupied space's bounds in metres (empty box when there is none).
  Eigen::AlignedBox3d bounds() const;
};

struct WorldPlan {
  std::string file;  // where it was read from
  std::string domain, problem;
  int64_t cost = 0;
  // What the final picture's title says after "The final world, after step N of N: " (the
  // world plan's "final_caption": a replay's says what the simulation did).
  std::string final_caption = "the goal holds";
  std::vector<Step> steps;
  WorldView final;
  Environment environment;
  std::vector<Eigen::AlignedBox3d> region;  // where the actor's head may be
  double beak_length = 0;
  // Where everything drawn lies across all worlds: environment, region, bodies, actor.
  Eigen::AlignedBox3d extent() const;
  size_t num_worlds() const { return steps.size() + 1; }
  const WorldView& world(size_t k) const { return k < steps.size() ? steps[k].before : final; }
};

WorldPlan parse_world_plan(std::string_view json, const std::string& file);
WorldPlan read_world_plan(const std::string& path);

// The occupied leaves of an OctoMap tree given as its binary stream (a .bt file's bytes, as
// OcTree::writeBinary writes them). Throws RenderInputError on anything else.
Environment decode_octree(std::string_view bt_bytes);

}  // namespace betty::render
