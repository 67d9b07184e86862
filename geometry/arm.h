// A serial manipulator: a base pose in W, a chain of moving joints from a base link to a gripper
// link, collision shapes on the links, and a gripper frame (the grasp point with an approach
// axis). Read from URDF (geometry/urdf.h: read_urdf) or filled in by hand (Arm is a plain struct;
// validate() checks one). Kinematics and link collisions in arm.cc, inverse kinematics in ik.cc.
//
//   ArmOptions options;                                               // geometry/urdf.h
//   options.X_WB = X_WB;                                              // the base in W
//   Arm arm = read_urdf("robots/betty-arm.urdf", options);
//   Eigen::VectorXd q = middle_configuration(arm);
//   Eigen::Isometry3d X_WG = gripper_pose(arm, q);                    // forward kinematics
//   IkTarget target;
//   target.p_WG = {0.4, 0, 0.15};
//   IkResult ik = solve_ik(arm, target, q);                           // inverse kinematics
//   Collider collider(scene, arm.shapes);                              // the link shapes
//   std::vector<Collision> hits = arm_collisions(arm, collider, scene, scene.initial, q);
//
// Frames: W the world, B the base link, L a link, G the gripper (grasp) frame; X_AB is the pose
// of B in A (scene.h). links[0] is the base link and joint i moves links[i + 1] against links[i]:
//
//   X_L(i) L(i+1) (q_i) = joints[i].X_PJ * motion_i(q_i)
//
// where motion_i turns by q_i (rad) about the joint's axis (revolute, continuous) or shifts by q_i
// (m) along it (prismatic), the axis given in the child link's frame (URDF's convention: the joint
// frame is the child link's frame). Links joined by fixed joints are one rigid link here: the
// URDF's fixed joints are folded into the origins of the joints and shapes that follow them.
//
// Inverse kinematics is a small nonlinear least-squares problem over q (Ceres, joint limits as
// bounds): the grasp point at a target (3 residuals, m) and optionally the approach axis or the
// whole orientation of G (weighted residuals, m per rad), from several deterministic starts; the
// distinct solutions that forward kinematics confirms within the tolerances come back, best first.
//
// Collision: every link shape against the environment and the bodies of a WorldState, through
// geometry::Collider built with the arm's link shapes (pieces of kind kLink: the same octree
// descent and FCL narrow phase as the crow's pieces), and link against link for links that are
// not neighbours in the chain.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/collision.h"
#include "geometry/scene.h"

namespace betty::geometry {

// An arm that cannot be read or is not well formed. what() starts with the file (and line:column
// where the URDF's element is known) and says what is wrong.
class ArmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType : uint8_t { kRevolute, kContinuous, kPrismatic };
const char* joint_type_name(JointType type);

struct ArmJoint {
  std::string name;
  JointType type = JointType::kRevolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the child link's frame
  // The child link's frame in the parent link's frame at q = 0 (URDF's joint origin, with the
  // fixed joints between the two moving links folded in).
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  // rad (revolute) or m (prismatic); a continuous joint has none (infinite).
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

// The grasp frame G: a point on a link (where the gripper holds what it takes) with an axis along
// which the gripper approaches it (by convention G's z, the "approach vector" of a tool frame).
struct Gripper {
  std::string name;  // the URDF link it was given by
  int link = 0;      // index in Arm::links
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  Eigen::Vector3d approach_G = Eigen::Vector3d::UnitZ();  // unit
};

struct Arm {
  std::string name;    // the URDF robot's name
  std::string source;  // the file it was read from ("" when built by hand)
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // the base link's frame in W
  std::vector<std::string> links;                          // links[0] is the base link
  std::vector<ArmJoint> joints;                            // joints[i]: links[i] -> links[i + 1]
  std::vector<LinkShape> shapes;                           // LinkShape::link indexes links
  Gripper gripper;

  int dof() const { return static_cast<int>(joints.size()); }
};

// A continuous joint has no limits; a revolute or prismatic one has both.
inline bool has_limits(const ArmJoint& j) {
  return j.type != JointType::kContinuous;
}

// Throws ArmError naming what is inconsistent: links and joints that do not match, an axis that
// is not a unit vector, limits that are not lower < upper (continuous: none), a shape or the
// gripper on a link that does not exist, a non-positive size.
void validate(const Arm& arm);

// Forward kinematics, on any scalar (double, or ceres::Jet for automatic derivatives).
template <typename T>
using Isometry3 = Eigen::Transform<T, 3, Eigen::Isometry>;

// The motion of joint j by q: a turn about its axis, or a shift along it.
template <typename T>
Isometry3<T> joint_motion(const ArmJoint& j, const T& q) {
  Isometry3<T> X = Isometry3<T>::Identity();
  const Eigen::Matrix<T, 3, 1> axis = j.axis.cast<T>();
  if (j.type == JointType::kPrismatic) {
    X.translation() = axis * q;
  } else {
    X.linear() = Eigen::AngleAxis<T>(q, axis).toRotationMatrix();
  }
  return X;
}

// X_WL[i] for every link i (arm.links.size() of them) at q (arm.dof() values).
template <typename T>
void link_poses(const Arm& arm, const T* q, Isometry3<T>* X_WL) {
  X_WL[0] = arm.X_WB.cast<T>();
  for (size_t i = 0; i < arm.joints.size(); ++i)
    X_WL[i + 1] = X_WL[i] * arm.joints[i].X_PJ.cast<T>() * joint_motion(arm.joints[i], q[i]);
}

// X_WG at q.
template <typename T>
Isometry3<T> gripper_pose(const Arm& arm, const T* q) {
  Isometry3<T> X = arm.X_WB.cast<T>();
  for (int i = 0; i < arm.gripper.link; ++i)
    X = X * arm.joints[i].X_PJ.cast<T>() * joint_motion(arm.joints[i], q[i]);
  return X * arm.gripper.X_LG.cast<T>();
}

// The same on doubles; throw ArmError when q has not arm.dof() values.
std::vector<Eigen::Isometry3d> link_poses(const Arm& arm, const Eigen::VectorXd& q);
Eigen::Isometry3d gripper_pose(const Arm& arm, const Eigen::VectorXd& q);

// The middle of every joint's limits (0 for a continuous joint).
Eigen::VectorXd middle_configuration(const Arm& arm);
// The configuration at fractions u (in [0, 1], one per joint) of every joint's range: lower + u
// (upper - lower), and -pi + 2 pi u for a continuous joint. (The IK's spread starts; uniform u
// gives uniform configurations.)
Eigen::VectorXd configuration_at(const Arm& arm, const Eigen::VectorXd& u);
// n configurations drawn uniformly within the limits (std::mt19937 from `seed`: the same ones
// for the same seed on one standard library), for tests, benchmarks and samplers.
std::vector<Eigen::VectorXd> random_configurations(const Arm& arm, int n, uint32_t seed);
// Every q_i within [lower_i - slack, upper_i + slack].
bool within_limits(const Arm& arm, const Eigen::VectorXd& q, double slack = 0);

// Where the grasp point must be, and optionally which way G must face: its approach axis alone,
// or its whole orientation (not both).
struct IkTarget {
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> approach_W;  // unit
  std::optional<Eigen::Matrix3d> R_WG;        // a rotation
};

struct IkOptions {
  double position_tolerance = 1e-4;  // m: how far FK may put the grasp point from the target
  double angle_tolerance = 1e-3;     // rad: how far the approach axis or orientation may turn
  double orientation_weight = 0.2;   // m per rad: the orientation residuals against position's
  int starts = 8;                    // the seed, the seed with each continuous joint half a
                                     // turn round, the middle of the limits, then spread ones
  int max_iterations = 100;          // per start
  int max_solutions = 0;             // stop once this many distinct ones are found (0: all)
  double distinct = 1e-3;            // solutions closer than this in every joint are one
  // Ceres' Solver::Options::IsValid style: false with the reason when a value is out of range.
  bool valid(std::string* error) const;
};

struct IkSolution {
  Eigen::VectorXd q;          // within the limits; continuous joints within pi of the seed
  double position_error = 0;  // m, by forward kinematics
  double angle_error = 0;     // rad, by forward kinematics (0 when no direction was asked)
  double residual = 0;        // position_error and orientation_weight * angle_error, combined
  double distance = 0;        // |q - seed|
  int iterations = 0;
};

struct IkResult {
  // Distinct solutions within the tolerances, sorted by residual (in steps of a tenth of the
  // position tolerance), then by distance from the seed. Empty: none found (unreachable, or
  // missed by every start).
  std::vector<IkSolution> solutions;
  int solves = 0;      // starts tried
  int iterations = 0;  // Ceres iterations over all of them
};

// Throws ArmError for invalid options, a seed that has not arm.dof() values, an approach that is
// not a unit vector, an R_WG that is not a rotation, or both approach_W and R_WG.
IkResult solve_ik(const Arm& arm, const IkTarget& target, const Eigen::VectorXd& seed,
                  const IkOptions& options = {});

struct ArmCollisionRequest {
  bool environment = true;     // link shapes against the environment
  bool bodies = true;          // against the bodies of the state
  bool self = true;            // against the shapes of links that are not neighbours
  bool gripper = true;         // the gripper link's shapes too (false: the other links only)
  bool stop_at_first = false;  // a yes-or-no question: stop at the first collision
  double tolerance = -1;       // m: how deep an overlap may be; < 0: the scene's contact tolerance
};

// Every overlap of the arm at q deeper than the scene's contact tolerance (Collision::a is a link
// shape), but the pairs that may touch (Collider::contacts(), geometry/contacts.h: shapes of one
// link or of neighbouring links, a body in the grip with the gripper link's shapes, the base link
// with the environment it stands on). The collider must have been built with arm.shapes (else
// ArmError).
std::vector<Collision> arm_collisions(const Arm& arm, const Collider& collider, const Scene& scene,
                                      const WorldState& s, const Eigen::VectorXd& q,
                                      const ArmCollisionRequest& request = {});
// A piece's name for messages: "link forearm" for a link shape, else Collider::name.
std::string piece_name(const Arm& arm, const Collider& collider, const Scene& scene, Piece p);

}  // namespace betty::geometry
