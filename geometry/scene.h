// The geometric world of betty's tool-use domains: what is there (Scene) and where it is now
// (WorldState). This library knows nothing of PDDL; its headers speak Eigen only (FCL, OctoMap and
// Ceres stay inside its sources).
//
// Frames follow one convention everywhere: X_AB is the pose of frame B in frame A (a point p_B
// given in B is X_AB * p_B in A); W is the world, A the actor (the crow's head), B a body.
//
//   Scene scene = read_world_file("world.yaml", object_names);   // geometry/world_file.h
//   WorldState s = scene.initial;
//   Eigen::Isometry3d X_WB = world_pose(scene, s, scene.body_index("long-stick"));
//
// Scene: the static environment (an OctoMap occupancy tree), the movable bodies (a shape and named
// frames each), the actor (a crow: a head sphere with a beak whose tip is its grasp point, and the
// boxes of free space its head may occupy), tolerances and quanta.
//
// WorldState: the actor's pose and, per body, who holds it and its pose in W. When the actor
// moves (move_actor), everything it holds, directly or through a chain actor -> tool -> tool ->
// object, moves with it as one rigid body; a body that is let go keeps exactly its pose, so
// taking a thing and letting it go again gives back the same world bytes.
// encode() gives canonical bytes (quantised poses, bodies in name order): equal worlds, equal
// bytes; decode() is its inverse, and every collision judgement is made on decoded poses.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace octomap {
class OcTree;
}

namespace betty::geometry {

struct Arm;  // geometry/arm.h

// Shapes in their own frame. Cylinders and capsules lie along the frame's x axis, centred at its
// origin (sticks point along x); a capsule's `length` is that of its cylindrical part, so it spans
// length + 2 radius.
struct Box {
  Eigen::Vector3d size;  // full edge lengths
};
struct Sphere {
  double radius;
};
struct Cylinder {
  double radius, length;
};
struct Capsule {
  double radius, length;
};
struct Mesh {
  std::string file;  // where the triangles came from
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};
using Shape = std::variant<Box, Sphere, Cylinder, Capsule, Mesh>;

// Half extent of a shape along its x axis, and the radius of the smallest ball about the origin
// that contains it.
double half_length_x(const Shape& shape);
double half_height_z(const Shape& shape);
double bounding_radius(const Shape& shape);
const char* shape_kind(const Shape& shape);

// A shape a body can take, with its frames (a wire, bent into a hook, has another shape and
// another tip).
struct BodyForm {
  Shape shape;
  std::map<std::string, Eigen::Vector3d> frames;
};

struct Body {
  std::string name;  // lower case: the PDDL object it stands for
  Shape shape;       // the shape it starts in (form 0)
  // Named points in the body frame. Every body has `handle` (where a beak grasps it), `tip` (its
  // working end) and `hook` (where another tool's tip engages it); those not given default to
  // the ends of the shape along x (handle at -x, tip at +x) and the top of its middle (hook, at
  // +z: where a stick rakes a thing lying before it).
  std::map<std::string, Eigen::Vector3d> frames;
  // Form 1, what the step `bend` makes of it: a tool in that form is a hook. None: it does not
  // bend.
  std::optional<BodyForm> bent;
  // Only a hook (a tool in its bent form) can hook it: a bucket lifted by its handle.
  bool needs_hook = false;
  // A sphere whose handle the world file does not give: it looks the same from every side, so
  // the beak takes it on the side the actor stands on (geometry/steps.h: handle_point), not at
  // the default handle (its -x side, which may face away).
  bool round = false;
  // For the physics (geometry/physics.h): kg/m^3, and the friction coefficient against anything
  // (the larger of the two touching things' coefficients counts, MuJoCo's rule).
  double density = 700;  // dry wood; a crow's meat is about 1000
  double friction = 0.6;
  static constexpr int kStraight = 0, kBent = 1;
  Eigen::Vector3d frame(const std::string& name, int form = kStraight) const;  // out_of_range
  const Shape& shape_in(int form) const { return form == kBent && bent ? bent->shape : shape; }
};

// The actor. A crow: its head is a sphere, its beak a capsule from the head's centre along the
// head frame's x axis, ending in the grasp point (beak tip) at head_radius + beak_length from the
// centre. An arm (Scene::arm): the actor frame A is the arm's grasp frame G, its "head" the
// shapes of the gripper link (the hand), its grasp point A's origin; what it holds lies along A's
// x axis (between the fingers), and it approaches along A's z. The steps place the hand as they
// place a crow's head, and the arm must then reach that pose (inverse kinematics) with every link
// clear: WorldState::q.
// An arm's hand: its size, the least lever its turns are weighed with (a crow's is its reach).
constexpr double kHandLever = 0.1;  // m

struct Crow {
  enum class Kind : uint8_t { kCrow, kArm };
  Kind kind = Kind::kCrow;
  std::string name = "crow";
  double head_radius = 0.02;
  double beak_length = 0.04;
  double beak_radius = 0.003;
  std::vector<Eigen::AlignedBox3d> region;  // where the head's centre (an arm's G) may be
  bool is_arm() const { return kind == Kind::kArm; }
  Eigen::Vector3d grasp_point_A() const {
    return is_arm() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(head_radius + beak_length, 0, 0);
  }
  const char* head_word() const { return is_arm() ? "hand" : "head"; }  // for messages
};

struct Tolerances {
  double contact = 0.001;          // m: how far apart two things may be and still touch, and
                                   // how deep they may overlap and not collide
  double position_quantum = 1e-4;  // m
  double angle_quantum = 1e-4;     // quaternion component step (about 2e-4 rad)
};

struct RefineOptions {
  int max_outcomes = 3;          // distinct local optima kept per step
  double cost_per_metre = 1000;  // outcome costs are motion in mm by default
  // The geometry plugin's motion option where it is not given: plan, require or off.
  std::string motion = "plan";
};

// What the physics does (world-file section physics, docs/physics.md).
struct PhysicsOptions {
  // A body let go comes to rest where a simulation puts it (the default); false: it is lowered
  // straight down and nothing else (no tipping, rolling, sliding).
  bool settle = true;
  // An initial world in which a body is not at rest: settle it first (a warning per body moved),
  // refuse it (an error at the body's pose), or keep it as written.
  enum class Initial : uint8_t { kSettle, kRefuse, kKeep };
  Initial initial = Initial::kSettle;
  double friction = 0.6;  // the environment's
};

struct BodyState {
  static constexpr int kFree = -1;
  static constexpr int kActor = -2;
  int holder = kFree;  // kFree, kActor, or the index of the holding body
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  int form = Body::kStraight;  // Body::kBent once bent
};

struct WorldState {
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();  // the actor (head, or hand) pose
  std::vector<BodyState> bodies;                           // in Scene::bodies order
  // An arm's joint positions (Arm::dof() of them; empty for a crow): X_WA is the grasp frame's
  // pose at q, within the inverse kinematics' tolerance.
  Eigen::VectorXd q;
};

// The static environment: an OctoMap occupancy tree (occupied leaves are obstacles, free and
// unknown space is free), read from a .bt/.ot file or voxelised from boxes of the world file.
struct Environment {
  std::shared_ptr<const octomap::OcTree> tree;  // null: no environment
  double resolution = 0;
  size_t occupied_leaves = 0;
  std::string source;  // "file.bt" or "voxelised from N boxes"
  // The named boxes of the world file it was voxelised from (for pictures).
  struct Label {
    std::string name;
    Eigen::AlignedBox3d box;
  };
  std::vector<Label> labels;
  // Occupied leaves as axis-aligned boxes (for pictures and tests), computed on demand.
  std::vector<Eigen::AlignedBox3d> occupied_boxes() const;
  // The occupied leaves merged into boxes whose union is theirs (per leaf size and height: runs
  // along x, the runs into rectangles along y): what the physics engine is given, and what the
  // collision checks of spheres and capsules test first. Computed once, on first use.
  const std::vector<Eigen::AlignedBox3d>& merged_boxes() const;

 private:
  struct Merged;
  static std::shared_ptr<Merged> make_merged();
  // The boxes once computed; a copy computes its own (its tree may be given another).
  struct Cache {
    std::shared_ptr<Merged> merged = make_merged();
    Cache() = default;
    Cache(const Cache&) : merged(make_merged()) {}
    Cache& operator=(const Cache&) {
      merged = make_merged();
      return *this;
    }
  } cache_;
};

struct Scene {
  std::string file;                                // the world file
  std::shared_ptr<const Environment> environment;  // may hold an empty tree
  std::vector<Body> bodies;                        // sorted by name
  Crow actor;
  std::shared_ptr<const Arm> arm;  // the actor's arm (actor.kind kArm), else null
  Tolerances tolerances;
  RefineOptions refine;
  PhysicsOptions physics;
  WorldState initial;
  // What reading the world changed and its user should know (an initial body settled).
  std::vector<std::string> warnings;

  int body_index(std::string_view name) const;  // -1 if none
};

// Where body `b` is in W in state `s`.
inline const Eigen::Isometry3d& world_pose(const Scene&, const WorldState& s, int b) {
  return s.bodies[b].X_WB;
}
// The actor at X_WA, carrying its chain along (every body held_by_actor keeps its pose relative
// to the head).
void move_actor(WorldState& s, const Eigen::Isometry3d& X_WA);
// The actor's chain: every body held by the actor directly or through other bodies.
bool held_by_actor(const WorldState& s, int b);
// The root holder of b: kFree for a free body, kActor for a body in the actor's chain, else the
// index of the free body at the root of its chain.
int root_holder(const WorldState& s, int b);

// Canonical bytes: the poses quantised by the scene's quanta, quaternions with w >= 0, an arm's
// joints in steps of kJointQuantum.
constexpr double kJointQuantum = 1e-5;  // rad or m
std::string encode(const Scene& scene, const WorldState& s);
// Throws std::invalid_argument on bytes encode() did not produce for this scene.
WorldState decode(const Scene& scene, std::string_view bytes);
// decode(encode(s)): the state whose poses the world bytes stand for.
WorldState quantised(const Scene& scene, const WorldState& s);

// JSON text of a state: the actor's pose, every body's world pose, holder and shape.
std::string describe_json(const Scene& scene, const WorldState& s);
// JSON text of what every state of `scene` shares: the environment (its occupied voxels as the
// OctoMap binary stream, base64), the actor's sizes and region, the tolerances (docs/geometry.md,
// "The geometric plan").
std::string describe_scene_json(const Scene& scene);

}  // namespace betty::geometry
