// The arm model (geometry/arm.h) against the real urdfdom, Ceres, FCL and OctoMap: URDF reading
// and its errors, forward kinematics against poses computed by hand, inverse kinematics on random
// reachable targets, and link collisions checked again by FCL directly (tests/fcl_check.h).
#include "geometry/arm.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include "geometry/motion.h"
#include "geometry/steps.h"
#include "geometry/urdf.h"
#include "geometry/world_file.h"
#include "tests/fcl_check.h"

namespace betty::geometry {
namespace {

const std::string kArmFile = BETTY_SOURCE_DIR "/robots/betty-arm.urdf";
const std::string kTableWorld = BETTY_SOURCE_DIR "/problems/betty/one-stick.yaml";

// The mount robots/betty-arm.urdf describes: at the near edge of the table, at the top's height.
Eigen::Isometry3d table_mount() {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, 0.105);
  return X_WB;
}

ArmOptions mounted_at_the_table() {
  ArmOptions o;
  o.X_WB = table_mount();
  return o;
}
ArmOptions with_gripper(const std::string& link) {
  ArmOptions o;
  o.gripper_link = link;
  return o;
}

IkTarget at(const Eigen::Vector3d& p) {
  IkTarget t;
  t.p_WG = p;
  return t;
}
IkTarget approaching(const Eigen::Vector3d& p, const Eigen::Vector3d& approach_W) {
  IkTarget t = at(p);
  t.approach_W = approach_W;
  return t;
}
IkTarget posed(const Eigen::Vector3d& p, const Eigen::Matrix3d& R_WG) {
  IkTarget t = at(p);
  t.R_WG = R_WG;
  return t;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd q(v.size());
  int i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// The error message of reading `text` as URDF, or "" where it reads; nothing may reach the
// console (urdfdom's own messages are captured into the error).
std::string urdf_error(const std::string& text, const ArmOptions& options = {}) {
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  std::string message;
  try {
    read_urdf_text(text, "inline.urdf", options);
  } catch (const ArmError& e) {
    message = e.what();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(err, "") << "printed to stderr";
  EXPECT_EQ(out, "") << "printed to stdout";
  return message;
}

// A two-link arm around one joint, with the joint's element given.
std::string one_joint(const std::string& joint) {
  return "<robot name='r'>\n"
         "  <link name='a'/>\n"
         "  <link name='b'/>\n" +
         joint + "\n</robot>\n";
}

TEST(ArmUrdf, ReadsTheExampleArm) {
  const Arm arm = read_urdf(kArmFile, mounted_at_the_table());
  EXPECT_EQ(arm.name, "betty-arm");
  ASSERT_EQ(arm.dof(), 6);
  const std::vector<std::string> links{"base_link",    "shoulder_link", "upper_arm_link",
                                       "forearm_link", "wrist_link",    "hand_link",
                                       "flange_link"};
  EXPECT_EQ(arm.links, links);
  const std::vector<std::string> joints{"shoulder_pan", "shoulder_lift", "elbow",
                                        "forearm_roll", "wrist_pitch",   "wrist_roll"};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(arm.joints[i].name, joints[i]);
  EXPECT_EQ(arm.joints[5].type, JointType::kContinuous);
  EXPECT_FALSE(std::isfinite(arm.joints[5].lower));
  EXPECT_EQ(arm.joints[2].type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(arm.joints[2].lower, -2.7);
  EXPECT_DOUBLE_EQ(arm.joints[2].upper, 2.7);
  EXPECT_TRUE(arm.joints[1].axis.isApprox(Eigen::Vector3d::UnitY()));
  // The gripper link and the grasp point hang on the flange by fixed joints: folded into it.
  EXPECT_EQ(arm.gripper.name, "grasp_point");
  EXPECT_EQ(arm.gripper.link, 6);
  EXPECT_TRUE(arm.gripper.X_LG.translation().isApprox(Eigen::Vector3d(0, 0, 0.10)));
  // One cylinder on each of the seven links, and the palm and two fingers on the flange.
  ASSERT_EQ(arm.shapes.size(), 10u);
  int boxes = 0;
  for (const LinkShape& s : arm.shapes) boxes += std::holds_alternative<Box>(s.shape);
  EXPECT_EQ(boxes, 3);
  const LinkShape& finger = arm.shapes[8];
  EXPECT_EQ(finger.link, 6);
  EXPECT_TRUE(finger.X_LS.translation().isApprox(Eigen::Vector3d(0, 0.035, 0.0715)));
}

TEST(ArmUrdf, ErrorsNameTheFileAndWhatIsWrong) {
  try {
    read_urdf("/nonexistent/arm.urdf");
    FAIL() << "no error";
  } catch (const ArmError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/arm.urdf: error: the URDF file does not exist");
  }
  // Malformed XML: the line and column TinyXML stopped at.
  EXPECT_EQ(urdf_error("<robot name='r'>\n  <link name='a'\n</robot>\n"),
            "inline.urdf:3:1: error: malformed XML: Error reading Attributes.");
  // A revolute joint without limits: urdfdom's message, at the joint's line.
  const std::string no_limits = urdf_error(
      one_joint("  <joint name='j' type='revolute'><parent link='a'/><child link='b'/></joint>"));
  EXPECT_NE(no_limits.find("inline.urdf:4:3: error:"), std::string::npos) << no_limits;
  EXPECT_NE(no_limits.find("does not specify limits"), std::string::npos) << no_limits;
  // A limit element without bounds leaves the joint no motion.
  const std::string empty_limits =
      urdf_error(one_joint("  <joint name='j' type='prismatic'><parent link='a'/><child "
                           "link='b'/><limit effort='1' velocity='1'/></joint>"));
  EXPECT_NE(empty_limits.find("inline.urdf:4:3: error: joint j has limits [0.000000, 0.000000]"),
            std::string::npos)
      << empty_limits;
  // No such gripper link, with the links there are.
  const std::string continuous =
      one_joint("  <joint name='j' type='continuous'><parent link='a'/><child link='b'/></joint>");
  EXPECT_EQ(urdf_error(continuous, with_gripper("hand")),
            "inline.urdf: error: no link named 'hand' for the gripper (the links: a, b)");
  ArmOptions from_b = with_gripper("a");
  from_b.base_link = "b";
  EXPECT_EQ(urdf_error(continuous, from_b),
            "inline.urdf: error: the gripper link a is not below the base link b");
  from_b.gripper_link = "b";
  EXPECT_EQ(urdf_error(continuous, from_b),
            "inline.urdf: error: no moving joint between the base link b and the gripper link b");
  // Not a serial chain: two moving branches, with or without a gripper link named.
  const std::string branched =
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>\n"
      "<joint name='j1' type='continuous'><parent link='a'/><child link='b'/></joint>\n"
      "<joint name='j2' type='continuous'><parent link='a'/><child link='c'/></joint></robot>";
  EXPECT_EQ(urdf_error(branched),
            "inline.urdf: error: the links below the base link a end in 2 leaves (b, c): name the "
            "gripper link");
  const std::string branch = urdf_error(branched, with_gripper("b"));
  EXPECT_NE(branch.find("inline.urdf:3:1: error: joint j2 joins link c to link a and moves"),
            std::string::npos)
      << branch;
  // Unsupported geometry: a mesh (refused by betty), a capsule (dropped by urdfdom with only a
  // message: an error here, never a robot without that shape).
  const std::string mesh = urdf_error(
      "<robot name='r'><link name='a'><collision><geometry><mesh filename='a.stl'/></geometry>"
      "</collision></link><link name='b'/>\n"
      "<joint name='j' type='continuous'><parent link='a'/><child link='b'/></joint></robot>");
  EXPECT_NE(mesh.find("error: link a has mesh collision geometry (a.stl): not supported"),
            std::string::npos)
      << mesh;
  const std::string capsule = urdf_error(
      "<robot name='r'><link name='a'><collision><geometry><capsule radius='1' length='2'/>"
      "</geometry></collision></link></robot>");
  EXPECT_NE(capsule.find("inline.urdf:1:17: error: not a usable URDF: Unknown geometry type "
                         "'capsule'"),
            std::string::npos)
      << capsule;
  const std::string floating = urdf_error(
      one_joint("  <joint name='j' type='floating'><parent link='a'/><child link='b'/></joint>"));
  EXPECT_NE(floating.find("inline.urdf:4:3: error: joint j is floating"), std::string::npos)
      << floating;
  EXPECT_NE(urdf_error("").find("inline.urdf:"), std::string::npos);
  EXPECT_NE(urdf_error("<robot name='r'/>").find("inline.urdf: error: not a usable URDF"),
            std::string::npos);
}

// URDF's cylinders lie along their frame's z, betty's along x: the reader turns them.
TEST(ArmUrdf, CylindersTurnFromUrdfZToBettyX) {
  const Arm arm = read_urdf_text(
      "<robot name='r'><link name='a'/><link name='b'><collision><origin xyz='0.1 0 0'/>"
      "<geometry><cylinder radius='0.01' length='0.4'/></geometry></collision></link>"
      "<joint name='j' type='continuous'><parent link='a'/><child link='b'/></joint></robot>",
      "cylinder.urdf");
  ASSERT_EQ(arm.shapes.size(), 1u);
  const LinkShape& s = arm.shapes[0];
  ASSERT_TRUE(std::holds_alternative<Cylinder>(s.shape));
  EXPECT_DOUBLE_EQ(std::get<Cylinder>(s.shape).length, 0.4);
  // The shape's x axis (betty's cylinder axis) is the link's z.
  EXPECT_TRUE((s.X_LS * Eigen::Vector3d(0.2, 0, 0)).isApprox(Eigen::Vector3d(0.1, 0, 0.2)));
  EXPECT_TRUE((s.X_LS * Eigen::Vector3d(-0.2, 0, 0)).isApprox(Eigen::Vector3d(0.1, 0, -0.2)));
  // And the Collider sees it so: a small ball near the end along z touches it, one along x does
  // not.
  Scene scene;
  Body ball;
  ball.name = "ball";
  ball.shape = Sphere{0.005};
  scene.bodies.push_back(ball);
  scene.initial.bodies.resize(1);
  Collider collider(scene, arm.shapes);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(1);
  auto ball_at = [&](const Eigen::Vector3d& p) {
    WorldState s = scene.initial;
    s.bodies[0].X_WB.translation() = p;
    return arm_collisions(arm, collider, scene, s, q).size();
  };
  EXPECT_EQ(ball_at({0.1, 0, 0.19}), 1u);
  EXPECT_EQ(ball_at({0.1, 0, -0.19}), 1u);
  EXPECT_EQ(ball_at({0.29, 0, 0}), 0u);
  EXPECT_EQ(ball_at({0.1, 0, 0.22}), 0u);
  // The link shape's frame is its link's, and distances to it are measured from the turned
  // cylinder: 0.19 m from its axis to the ball's centre, less both radii.
  const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, q);
  EXPECT_TRUE(collider.frame_of(Piece::link_shape(0), X_WL).isApprox(X_WL[1]));
  EXPECT_THROW(collider.frame_of(Piece::link_shape(0), scene, scene.initial), GeometryError);
  Eigen::Isometry3d X_ball = Eigen::Isometry3d::Identity();
  X_ball.translation() = Eigen::Vector3d(0.29, 0, 0);
  const Proximity d = collider.proximity(Piece::link_shape(0), X_WL[1], Piece::of_body(0), X_ball);
  EXPECT_NEAR(d.distance, 0.19 - 0.01 - 0.005, 1e-6);
  EXPECT_TRUE(d.normal.isApprox(-Eigen::Vector3d::UnitX(), 1e-6));
}

TEST(ArmUrdf, FixedJointsAreFoldedAndPrismaticJointsSlide) {
  ArmOptions tip = with_gripper("tip");
  tip.X_LG.translation() = Eigen::Vector3d(0, 0, 0.01);
  const Arm arm = read_urdf_text(
      "<robot name='r'>\n"
      "<link name='world'/><link name='mount'><collision><geometry><sphere radius='0.05'/>"
      "</geometry></collision></link>\n"
      "<joint name='f0' type='fixed'><parent link='world'/><child link='mount'/>"
      "<origin xyz='0 0 0.1'/></joint>\n"
      "<link name='slider'/><link name='camera'><collision><origin xyz='0.01 0 0'/><geometry>"
      "<box size='0.02 0.02 0.02'/></geometry></collision></link>\n"
      "<joint name='lift' type='prismatic'><parent link='mount'/><child link='slider'/>"
      "<origin xyz='0.2 0 0' rpy='0 0 1.5707963267948966'/><axis xyz='0 0 2'/>"
      "<limit lower='0' upper='0.5' effort='1' velocity='1'/></joint>\n"
      "<joint name='f1' type='fixed'><parent link='slider'/><child link='camera'/>"
      "<origin xyz='0 0.3 0'/></joint>\n"
      "<link name='tip'/><joint name='f2' type='fixed'><parent link='slider'/>"
      "<child link='tip'/><origin xyz='0 0 0.05'/></joint>\n"
      "</robot>",
      "folded.urdf", tip);
  ASSERT_EQ(arm.dof(), 1);
  EXPECT_EQ(arm.links, (std::vector<std::string>{"world", "slider"}));
  EXPECT_EQ(arm.joints[0].type, JointType::kPrismatic);
  EXPECT_TRUE(arm.joints[0].axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  // The mount's offset is folded into the joint's origin, the mount's ball into the base link,
  // the camera (off the chain, fixed) and the tip (below the gripper) into the slider.
  EXPECT_TRUE(arm.joints[0].X_PJ.translation().isApprox(Eigen::Vector3d(0.2, 0, 0.1)));
  ASSERT_EQ(arm.shapes.size(), 2u);
  EXPECT_EQ(arm.shapes[0].link, 0);
  EXPECT_TRUE(arm.shapes[0].X_LS.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_EQ(arm.shapes[1].link, 1);
  EXPECT_TRUE(arm.shapes[1].X_LS.translation().isApprox(Eigen::Vector3d(0.01, 0.3, 0)));
  EXPECT_TRUE(arm.gripper.X_LG.translation().isApprox(Eigen::Vector3d(0, 0, 0.06)));
  // The slider turned 90 degrees about z: its y is the world's -x.
  const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, vec({0.25}));
  EXPECT_TRUE(X_WL[1].translation().isApprox(Eigen::Vector3d(0.2, 0, 0.35)));
  EXPECT_TRUE(
      (X_WL[1] * arm.shapes[1].X_LS).translation().isApprox(Eigen::Vector3d(-0.1, 0.01, 0.35)));
  EXPECT_TRUE(gripper_pose(arm, vec({0.25})).translation().isApprox(Eigen::Vector3d(0.2, 0, 0.41)));
}

// Arm is a plain struct (a YAML reader will fill one); validate() says what is inconsistent.
TEST(ArmModel, AHandBuiltArmIsValidated) {
  Arm arm;
  arm.name = "planar";
  arm.links = {"base", "upper", "lower"};
  for (const char* name : {"shoulder", "elbow"}) {
    ArmJoint j;
    j.name = name;
    j.lower = -2;
    j.upper = 2;
    arm.joints.push_back(j);
  }
  arm.joints[1].X_PJ.translation() = Eigen::Vector3d(0.3, 0, 0);
  arm.shapes.push_back(
      {1, Capsule{0.02, 0.3}, Eigen::Isometry3d(Eigen::Translation3d(0.15, 0, 0))});
  arm.gripper.link = 2;
  arm.gripper.X_LG.translation() = Eigen::Vector3d(0.2, 0, 0);
  EXPECT_NO_THROW(validate(arm));
  EXPECT_TRUE(gripper_pose(arm, vec({M_PI / 2, -M_PI / 2}))
                  .translation()
                  .isApprox(Eigen::Vector3d(0.2, 0.3, 0)));
  auto error = [](const Arm& a) {
    try {
      validate(a);
    } catch (const ArmError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Arm bad = arm;
  bad.joints[0].axis = Eigen::Vector3d(0, 0, 2);
  EXPECT_EQ(error(bad), "arm planar: error: joint shoulder's axis is not a unit vector");
  bad = arm;
  bad.links.pop_back();
  EXPECT_EQ(error(bad),
            "arm planar: error: 2 links for 2 joints (a chain has one link more than joints)");
  bad = arm;
  bad.joints[1].type = JointType::kContinuous;
  EXPECT_EQ(error(bad), "arm planar: error: joint elbow is continuous and has limits");
  bad = arm;
  bad.joints[1].upper = -3;
  EXPECT_EQ(error(bad), "arm planar: error: joint elbow needs finite limits lower < upper");
  bad = arm;
  bad.shapes[0].link = 3;
  EXPECT_EQ(error(bad), "arm planar: error: a shape on link 3, which does not exist");
  bad = arm;
  bad.shapes[0].shape = Sphere{0};
  EXPECT_EQ(error(bad),
            "arm planar: error: a sphere on link upper has a size that is not positive");
}

TEST(ArmKinematics, ZeroAndBentPosesAsComputedByHand) {
  const Arm arm = read_urdf(kArmFile);
  // Straight up: 0.12 + 0.10 + 0.35 + 0.15 + 0.15 + 0.06 + 0.02 + 0.08 = 1.03 m.
  Eigen::Isometry3d X_WG = gripper_pose(arm, Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(X_WG.translation().isApprox(Eigen::Vector3d(0, 0, 1.03)));
  EXPECT_TRUE(X_WG.linear().isIdentity(1e-12));
  // The elbow bent 90 degrees: the forearm along +x from the elbow at 0.57 m.
  std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, vec({0, 0, M_PI / 2, 0, 0, 0}));
  EXPECT_TRUE(X_WL[3].translation().isApprox(Eigen::Vector3d(0, 0, 0.57)));
  EXPECT_TRUE(X_WL[3].linear().isApprox(rot(Eigen::Vector3d::UnitY(), M_PI / 2)));
  EXPECT_TRUE(X_WL[4].translation().isApprox(Eigen::Vector3d(0.15, 0, 0.57)));
  X_WG = gripper_pose(arm, vec({0, 0, M_PI / 2, 0, 0, 0}));
  EXPECT_TRUE(X_WG.translation().isApprox(Eigen::Vector3d(0.46, 0, 0.57)));
  EXPECT_TRUE((X_WG.linear() * arm.gripper.approach_G).isApprox(Eigen::Vector3d::UnitX()));
  // And the wrist bent back up, the wrist rolled by 1 rad (continuous): the hand upright at the
  // end of the forearm, turned by 1 rad about z.
  X_WG = gripper_pose(arm, vec({0, 0, M_PI / 2, 0, -M_PI / 2, 1.0}));
  EXPECT_TRUE(X_WG.translation().isApprox(Eigen::Vector3d(0.3, 0, 0.73)));
  EXPECT_TRUE(X_WG.linear().isApprox(rot(Eigen::Vector3d::UnitZ(), 1.0)));
  // Panned and lifted 90 degrees on a base at (0.1, -0.2, 0.105) turned 90 degrees about z:
  // the arm lies along the base's y at the shoulder's height, 0.22 m; the base's y is W's -x.
  Arm mounted = arm;
  mounted.X_WB.translation() = Eigen::Vector3d(0.1, -0.2, 0.105);
  mounted.X_WB.linear() = rot(Eigen::Vector3d::UnitZ(), M_PI / 2);
  X_WG = gripper_pose(mounted, vec({M_PI / 2, M_PI / 2, 0, 0, 0, 0}));
  EXPECT_TRUE(X_WG.translation().isApprox(Eigen::Vector3d(-0.71, -0.2, 0.325)));
  EXPECT_TRUE((X_WG.linear() * arm.gripper.approach_G).isApprox(-Eigen::Vector3d::UnitX()));
  // The link poses end where the gripper's chain does.
  X_WL = link_poses(mounted, vec({0.3, -0.4, 1.1, 0.2, -0.7, 2.5}));
  EXPECT_TRUE((X_WL[6] * arm.gripper.X_LG)
                  .isApprox(gripper_pose(mounted, vec({0.3, -0.4, 1.1, 0.2, -0.7, 2.5}))));
  EXPECT_THROW(gripper_pose(arm, Eigen::VectorXd::Zero(5)), ArmError);
}

// The templated forward kinematics on Ceres' Jets (what the IK's automatic derivatives use)
// gives the derivatives central differences give.
TEST(ArmKinematics, JetDerivativesMatchFiniteDifferences) {
  const Arm arm = read_urdf(kArmFile, mounted_at_the_table());
  using Jet = ceres::Jet<double, 6>;
  const Eigen::VectorXd q = vec({0.3, -0.4, 1.1, 0.2, -0.7, 2.5});
  std::vector<Jet> qj(6);
  for (int i = 0; i < 6; ++i) qj[i] = Jet(q[i], i);
  const Isometry3<Jet> X = gripper_pose(arm, qj.data());
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd up = q, down = q;
    up[i] += h;
    down[i] -= h;
    const Eigen::Isometry3d Xu = gripper_pose(arm, up), Xd = gripper_pose(arm, down);
    const Eigen::Vector3d dp = (Xu.translation() - Xd.translation()) / (2 * h);
    const Eigen::Matrix3d dR = (Xu.linear() - Xd.linear()) / (2 * h);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(X.translation()[k].v[i], dp[k], 1e-7) << "joint " << i;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(X.linear()(k, c).v[i], dR(k, c), 1e-7);
    }
  }
}

// Every solution: within the limits, and forward kinematics within the tolerance of the target.
void expect_valid(const Arm& arm, const IkTarget& target, const IkResult& r,
                  const IkOptions& options) {
  for (const IkSolution& s : r.solutions) {
    EXPECT_TRUE(within_limits(arm, s.q));
    const Eigen::Isometry3d X_WG = gripper_pose(arm, s.q);
    EXPECT_LE((X_WG.translation() - target.p_WG).norm(), options.position_tolerance);
    if (target.approach_W) {
      const double angle = std::acos(
          std::clamp((X_WG.linear() * arm.gripper.approach_G).dot(*target.approach_W), -1.0, 1.0));
      EXPECT_LE(angle, options.angle_tolerance);
    }
    if (target.R_WG) {
      EXPECT_LE(Eigen::AngleAxisd(target.R_WG->transpose() * X_WG.linear()).angle(),
                options.angle_tolerance);
    }
  }
}

TEST(ArmIk, ReachesTheGraspPointOfRandomConfigurations) {
  const Arm arm = read_urdf(kArmFile, mounted_at_the_table());
  const IkOptions options;
  const Eigen::VectorXd seed = middle_configuration(arm);
  int reached = 0;
  for (const Eigen::VectorXd& q : random_configurations(arm, 50, 1)) {
    const IkTarget target = at(gripper_pose(arm, q).translation());
    const IkResult r = solve_ik(arm, target, seed, options);
    reached += !r.solutions.empty();
    expect_valid(arm, target, r, options);
  }
  EXPECT_EQ(reached, 50);
}

// A whole pose (6 constraints on 6 joints) or a position with an approach axis (5) has a few
// isolated solutions or a thin family, some outside the limits: a local solver from finitely many
// starts misses some. Measured here over 200 such targets: 8 starts miss 7 poses and 7
// approaches, 16 starts 2 and 1; of these 50, 16 starts miss one pose.
TEST(ArmIk, ReachesTheWholePoseOfRandomConfigurations) {
  const Arm arm = read_urdf(kArmFile, mounted_at_the_table());
  IkOptions options;
  options.max_solutions = 1;
  options.starts = 16;
  const Eigen::VectorXd seed = middle_configuration(arm);
  int poses = 0, approached = 0;
  for (const Eigen::VectorXd& q : random_configurations(arm, 50, 2)) {
    const Eigen::Isometry3d X_WG = gripper_pose(arm, q);
    const IkTarget pose = posed(X_WG.translation(), X_WG.linear());
    const IkResult r = solve_ik(arm, pose, seed, options);
    poses += !r.solutions.empty();
    expect_valid(arm, pose, r, options);
    const IkTarget approach =
        approaching(X_WG.translation(), X_WG.linear() * arm.gripper.approach_G);
    const IkResult a = solve_ik(arm, approach, seed, options);
    approached += !a.solutions.empty();
    expect_valid(arm, approach, a, options);
  }
  EXPECT_GE(poses, 49);
  EXPECT_GE(approached, 49);
}

TEST(ArmIk, AHandHalfATurnRoundFromTheSeedIsFoundFromTheTurnedSeed) {
  // The hand pointing down over the table; the seed's wrist roll half a turn from the target's:
  // from the seed alone the whole-pose solve stops at a saddle, the start with the wrist turned
  // half a turn round (the second) finds it.
  const Arm arm = read_urdf(kArmFile, mounted_at_the_table());
  const Eigen::VectorXd q = vec({0, 0.673, 2.192, 0, 0.276, M_PI});
  const Eigen::Isometry3d X_WG = gripper_pose(arm, q);
  Eigen::VectorXd seed = q;
  seed[5] = 0;
  IkOptions one;
  one.starts = 1;
  EXPECT_TRUE(solve_ik(arm, posed(X_WG.translation(), X_WG.linear()), seed, one).solutions.empty());
  IkOptions two;
  two.starts = 2;
  const IkResult r = solve_ik(arm, posed(X_WG.translation(), X_WG.linear()), seed, two);
  ASSERT_FALSE(r.solutions.empty());
  expect_valid(arm, posed(X_WG.translation(), X_WG.linear()), r, two);
  EXPECT_NEAR(std::abs(r.solutions[0].q[5]), M_PI, 1e-3);
}

TEST(ArmIk, SolutionsAreDistinctSortedAndKeepContinuousJointsNearTheSeed) {
  const Arm arm = read_urdf(kArmFile, mounted_at_the_table());
  IkOptions options;
  options.starts = 12;
  Eigen::VectorXd seed = middle_configuration(arm);
  seed[5] = 7.0;  // a continuous joint far from zero: solutions stay within pi of it
  const IkTarget target = approaching({0.4, 0.1, 0.2}, -Eigen::Vector3d::UnitZ());
  const IkResult r = solve_ik(arm, target, seed, options);
  ASSERT_GE(r.solutions.size(), 2u);
  EXPECT_EQ(r.solves, 12);
  expect_valid(arm, target, r, options);
  for (size_t i = 0; i < r.solutions.size(); ++i) {
    EXPECT_LE(std::abs(r.solutions[i].q[5] - seed[5]), M_PI + 1e-9);
    EXPECT_NEAR(r.solutions[i].distance, (r.solutions[i].q - seed).norm(), 1e-12);
    for (size_t j = i + 1; j < r.solutions.size(); ++j) {
      EXPECT_GE((r.solutions[i].q - r.solutions[j].q).cwiseAbs().maxCoeff(), options.distinct);
      const double step = 0.1 * options.position_tolerance;
      const double ri = std::floor(r.solutions[i].residual / step);
      const double rj = std::floor(r.solutions[j].residual / step);
      EXPECT_TRUE(ri < rj || (ri == rj && r.solutions[i].distance <= r.solutions[j].distance));
    }
  }
  // Asked for one, it stops at the first.
  options.max_solutions = 1;
  const IkResult one = solve_ik(arm, target, seed, options);
  EXPECT_EQ(one.solutions.size(), 1u);
  EXPECT_LT(one.solves, 12);
}

TEST(ArmIk, AnUnreachableTargetHasNoSolution) {
  const Arm arm = read_urdf(kArmFile, mounted_at_the_table());
  const IkResult r = solve_ik(arm, at({2.0, 0, 0.105}), middle_configuration(arm));
  EXPECT_TRUE(r.solutions.empty());
  EXPECT_EQ(r.solves, IkOptions().starts);
  // Just beyond full reach: 0.825 m below the shoulder, whose reach is 0.81 m.
  const IkResult up = solve_ik(arm, at({0.0, 0.0, -0.5}), middle_configuration(arm));
  EXPECT_TRUE(up.solutions.empty());
}

TEST(ArmIk, RefusesBadRequests) {
  const Arm arm = read_urdf(kArmFile);
  const Eigen::VectorXd seed = middle_configuration(arm);
  IkOptions bad;
  bad.starts = 0;
  std::string why;
  EXPECT_FALSE(bad.valid(&why));
  EXPECT_EQ(why, "starts must be at least 1");
  const Eigen::Vector3d p(0.3, 0, 0.3);
  EXPECT_THROW(solve_ik(arm, at(p), seed, bad), ArmError);
  EXPECT_THROW(solve_ik(arm, at(p), Eigen::VectorXd::Zero(3)), ArmError);
  EXPECT_THROW(solve_ik(arm, approaching(p, Eigen::Vector3d(0, 0, 2)), seed), ArmError);
  EXPECT_THROW(solve_ik(arm, posed(p, 2 * Eigen::Matrix3d::Identity()), seed), ArmError);
  IkTarget both = posed(p, Eigen::Matrix3d::Identity());
  both.approach_W = Eigen::Vector3d::UnitZ();
  EXPECT_THROW(solve_ik(arm, both, seed), ArmError);
}

// The collisions of every link shape of the arm at q with the environment, by FCL directly.
std::set<int> fcl_environment_hits(const Arm& arm, const Scene& scene, const Eigen::VectorXd& q) {
  std::set<int> out;
  const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, q);
  for (size_t k = 0; k < arm.shapes.size(); ++k) {
    auto [g, X] = fcl_shape(arm.shapes[k].shape, X_WL[arm.shapes[k].link] * arm.shapes[k].X_LS);
    if (fcl_penetration(fcl_environment(scene), Eigen::Isometry3d::Identity(), g, X) >
        scene.tolerances.contact)
      out.insert(static_cast<int>(k));
  }
  return out;
}

std::set<int> shapes_hitting(const std::vector<Collision>& collisions, Piece::Kind other) {
  std::set<int> out;
  for (const Collision& c : collisions)
    if (c.b.kind == other) out.insert(c.a.shape);
  return out;
}

class ArmAtTheTable : public testing::Test {
 protected:
  ArmAtTheTable()
      : scene(read_world_file(kTableWorld)),
        arm(read_urdf(kArmFile, mounted_at_the_table())),
        collider(scene, arm.shapes) {}
  Scene scene;
  Arm arm;
  Collider collider;
};

TEST_F(ArmAtTheTable, ALinkInTheTableIsFoundAndFclAgrees) {
  // Lifted to its limit the arm leans 0.43 rad below the horizontal over the table: the forearm
  // and the wrist go through the top (the hand and the gripper pass beyond its far edge).
  const Eigen::VectorXd down = vec({0, 2.0, 0, 0, 0, 0});
  const std::vector<Collision> hits = arm_collisions(arm, collider, scene, scene.initial, down);
  const std::set<int> in_table = shapes_hitting(hits, Piece::kEnvironment);
  EXPECT_EQ(in_table, (std::set<int>{3, 4}));
  EXPECT_EQ(in_table, fcl_environment_hits(arm, scene, down));
  EXPECT_EQ(piece_name(arm, collider, scene, Piece::link_shape(*in_table.begin())),
            "link " + arm.links[arm.shapes[*in_table.begin()].link]);
  ArmCollisionRequest first;
  first.stop_at_first = true;
  EXPECT_EQ(arm_collisions(arm, collider, scene, scene.initial, down, first).size(), 1u);
  // Standing straight up, or reaching over the table from above, it touches nothing.
  for (const Eigen::VectorXd& q : {Eigen::VectorXd(Eigen::VectorXd::Zero(6)),
                                   Eigen::VectorXd(vec({0, 1.0, 1.2, 0, 0.9, 0}))}) {
    EXPECT_TRUE(arm_collisions(arm, collider, scene, scene.initial, q).empty()) << q.transpose();
    EXPECT_TRUE(fcl_environment_hits(arm, scene, q).empty());
  }
}

TEST_F(ArmAtTheTable, TheTableTopIsReachableFromAboveWithoutCollision) {
  IkOptions options;
  options.starts = 12;
  const Eigen::VectorXd seed = vec({0, 1.0, 1.2, 0, 0.9, 0});
  ArmCollisionRequest table_only;
  table_only.bodies = false;
  int reached = 0, points = 0;
  for (double x = 0.2; x <= 0.601; x += 0.1) {
    for (double y = -0.15; y <= 0.151; y += 0.075) {
      ++points;
      const IkTarget target = approaching({x, y, 0.13}, -Eigen::Vector3d::UnitZ());
      const IkResult r = solve_ik(arm, target, seed, options);
      for (const IkSolution& s : r.solutions) {
        if (!arm_collisions(arm, collider, scene, scene.initial, s.q, table_only).empty()) continue;
        EXPECT_TRUE(fcl_environment_hits(arm, scene, s.q).empty());
        ++reached;
        break;
      }
    }
  }
  EXPECT_EQ(reached, points);
}

TEST_F(ArmAtTheTable, AFingerInTheMeatIsABodyCollision) {
  const int meat = scene.body_index("meat");
  ASSERT_GE(meat, 0);
  const Eigen::Vector3d p_meat = scene.initial.bodies[meat].X_WB.translation();
  // Gripper pointing down, its y along W's -y: the fingers (at +-3.5 cm along G's y) straddle
  // the meat when the grasp point is at its centre, and one goes through it 3.5 cm aside.
  Eigen::Matrix3d R_WG;
  R_WG.col(0) = Eigen::Vector3d::UnitX();
  R_WG.col(1) = -Eigen::Vector3d::UnitY();
  R_WG.col(2) = -Eigen::Vector3d::UnitZ();
  auto pose_at = [&](const Eigen::Vector3d& p) {
    const IkResult r = solve_ik(arm, posed(p, R_WG), vec({0, 1.0, 1.2, 0, 0.9, 0}));
    EXPECT_FALSE(r.solutions.empty());
    return r.solutions.empty() ? Eigen::VectorXd(Eigen::VectorXd::Zero(6)) : r.solutions[0].q;
  };
  const Eigen::Vector3d up(0, 0, 0.005);
  const Eigen::VectorXd around = pose_at(p_meat + up);
  EXPECT_TRUE(arm_collisions(arm, collider, scene, scene.initial, around).empty());
  const Eigen::VectorXd into = pose_at(p_meat + up + Eigen::Vector3d(0, 0.035, 0));
  const std::vector<Collision> hits = arm_collisions(arm, collider, scene, scene.initial, into);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].b, Piece::of_body(meat));
  EXPECT_EQ(arm.shapes[hits[0].a.shape].link, arm.gripper.link);
  // FCL directly: that finger and the meat overlap, the other shapes and the meat do not.
  const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, into);
  auto [gm, Xm] = fcl_shape(scene.bodies[meat].shape, scene.initial.bodies[meat].X_WB);
  for (size_t k = 0; k < arm.shapes.size(); ++k) {
    auto [g, X] = fcl_shape(arm.shapes[k].shape, X_WL[arm.shapes[k].link] * arm.shapes[k].X_LS);
    const double depth = fcl_penetration(g, X, gm, Xm);
    EXPECT_EQ(depth > scene.tolerances.contact, static_cast<int>(k) == hits[0].a.shape) << k;
  }
  // Held by the actor, the meat is in the grip: exempt with the gripper's shapes.
  WorldState held = scene.initial;
  held.bodies[meat].holder = BodyState::kActor;
  EXPECT_TRUE(arm_collisions(arm, collider, scene, held, into).empty());
}

TEST_F(ArmAtTheTable, FoldedLinksCollideWithEachOtherButNeighboursDoNot) {
  // The elbow and the wrist folded back hard: the gripper comes down onto the upper arm, two
  // links apart (the forearm's two halves and the hand between them).
  const Eigen::VectorXd folded = vec({0, 0, 2.7, 0, 2.0, 0});
  ArmCollisionRequest self_only;
  self_only.environment = false;
  self_only.bodies = false;
  const std::vector<Collision> hits =
      arm_collisions(arm, collider, scene, scene.initial, folded, self_only);
  ASSERT_FALSE(hits.empty());
  const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, folded);
  for (const Collision& c : hits) {
    ASSERT_EQ(c.b.kind, Piece::kLink);
    const LinkShape& a = arm.shapes[c.a.shape];
    const LinkShape& b = arm.shapes[c.b.shape];
    EXPECT_GE(std::abs(a.link - b.link), 2);
    auto [ga, Xa] = fcl_shape(a.shape, X_WL[a.link] * a.X_LS);
    auto [gb, Xb] = fcl_shape(b.shape, X_WL[b.link] * b.X_LS);
    EXPECT_GT(fcl_penetration(ga, Xa, gb, Xb), scene.tolerances.contact);
  }
  // Neighbours meet at their joint (and overlap there once bent) and are exempt: straight up,
  // nothing collides with itself.
  EXPECT_TRUE(
      arm_collisions(arm, collider, scene, scene.initial, Eigen::VectorXd::Zero(6), self_only)
          .empty());
  // A collider built without the arm's shapes is refused.
  Collider plain(scene);
  EXPECT_THROW(arm_collisions(arm, plain, scene, scene.initial, folded), ArmError);
}

// ---------------------------------------------------------------------------------------------
// The arm as the actor of a world file (problems/betty/seed-s1-arm.yaml)

const std::string kArmWorld = BETTY_SOURCE_DIR "/problems/betty/seed-s1-arm.yaml";

std::string arm_world_with(const std::string& from, const std::string& to) {
  std::ifstream in(kArmWorld);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string arm_world_error(const std::string& from, const std::string& to) {
  try {
    read_world_text(arm_world_with(from, to), kArmWorld);
  } catch (const WorldFileError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmActor, TheWorldFileMountsTheArmAndItsHandIsWhereTheJointsPutIt) {
  const Scene scene = read_world_file(kArmWorld);
  ASSERT_TRUE(scene.arm);
  EXPECT_TRUE(scene.actor.is_arm());
  EXPECT_EQ(scene.arm->dof(), 6);
  ASSERT_EQ(scene.initial.q.size(), 6);
  EXPECT_TRUE(scene.arm->X_WB.translation().isApprox(Eigen::Vector3d(-0.25, 0, 0.105)));
  const Eigen::Isometry3d X = gripper_pose(*scene.arm, scene.initial.q);
  EXPECT_LT((X.translation() - scene.initial.X_WA.translation()).norm(), 2e-4);
  EXPECT_LT(Eigen::AngleAxisd(X.rotation().transpose() * scene.initial.X_WA.rotation()).angle(),
            1e-3);
  // The hand points down, its x (along which it holds a stick) along the world's.
  EXPECT_LT((X.rotation().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-3);
  EXPECT_LT((X.rotation().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-3);
  // The world bytes hold the joints: they come back from decode.
  const WorldState back = decode(scene, encode(scene, scene.initial));
  EXPECT_TRUE(back.q.isApprox(scene.initial.q, 1e-9));
}

TEST(ArmActor, ABadArmIsRefusedWithItsPlace) {
  std::string e = arm_world_error("joints: [0, 0.4607, 1.9760, 0, 0.7049, 3.14159]",
                                  "joints: [0, 0.4607, 1.9760]");
  EXPECT_NE(e.find("seed-s1-arm.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("must be a list of 6 joint positions"), std::string::npos) << e;
  e = arm_world_error("joints: [0, 0.4607, 1.9760, 0, 0.7049, 3.14159]",
                      "joints: [0, 0.4607, 3.5, 0, 0.7049, 3.14159]");
  EXPECT_NE(e.find("arm joint elbow at 3.5 is outside its limits [-2.7, 2.7]"), std::string::npos)
      << e;
  e = arm_world_error("urdf: ../../robots/betty-arm.urdf", "urdf: ../../robots/none.urdf");
  EXPECT_NE(e.find("none.urdf"), std::string::npos) << e;
  e = arm_world_error("  kind: arm\n", "  kind: arm\n  head-radius: 0.02\n");
  EXPECT_NE(e.find("head-radius"), std::string::npos) << e;
  e = arm_world_error("  kind: arm\n", "  kind: robot\n");
  EXPECT_NE(e.find("actor kind must be crow or arm, not 'robot'"), std::string::npos) << e;
  // The hand turned a quarter about its approach axis over T1: a finger through the stick, a
  // collision in the initial world, named.
  const Scene scene = read_world_file(kArmWorld);
  const WorldState& w0 = scene.initial;
  const Eigen::Vector3d over_t1 = w0.bodies[scene.body_index("t1")].X_WB *
                                  Eigen::Vector3d(-0.075, 0, 0.002);  // 20 cm from the edge
  const Eigen::Matrix3d turned =
      w0.X_WA.rotation() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const IkResult ik = solve_ik(*scene.arm, posed(over_t1, turned), w0.q);
  ASSERT_FALSE(ik.solutions.empty());
  std::string joints = "joints: [";
  for (int i = 0; i < 6; ++i) joints += (i ? ", " : "") + std::to_string(ik.solutions[0].q[i]);
  e = arm_world_error("joints: [0, 0.4607, 1.9760, 0, 0.7049, 3.14159]", joints + "]");
  EXPECT_NE(e.find("base's hand and t1 are in collision in the initial world"), std::string::npos)
      << e;
}

class ArmActorSteps : public testing::Test {
 protected:
  ArmActorSteps() : scene(read_world_file(kArmWorld)), collider(scene), steps(scene, collider) {}
  // The arm puts its hand where the state says, within the IK's tolerances, within its joint
  // limits, and nothing overlaps by FCL directly (the link shapes where the joints put them).
  void expect_reached(const WorldState& s, const std::string& what) {
    ASSERT_EQ(s.q.size(), 6) << what;
    EXPECT_TRUE(within_limits(*scene.arm, s.q, 1e-9)) << what;
    const Eigen::Isometry3d X = gripper_pose(*scene.arm, s.q);
    EXPECT_LT((X.translation() - s.X_WA.translation()).norm(), 2e-4) << what;
    EXPECT_LT(Eigen::AngleAxisd(X.rotation().transpose() * s.X_WA.rotation()).angle(), 2e-3)
        << what;
    EXPECT_LE(deepest_overlap(scene, s), scene.tolerances.contact + 1e-6) << what;
  }
  Scene scene;
  Collider collider;
  Steps steps;
};

TEST_F(ArmActorSteps, EveryOutcomeIsAPoseTheArmTakesWithItsLinksClear) {
  const int t1 = scene.body_index("t1"), t3 = scene.body_index("t3");
  const std::vector<StepOutcome> grasps = steps.grasp(scene.initial, t1);
  ASSERT_FALSE(grasps.empty());
  for (const StepOutcome& g : grasps) {
    expect_reached(g.state, "grasp");
    // The handle between the fingers, at the grasp point.
    const Eigen::Vector3d handle = g.state.bodies[t1].X_WB * scene.bodies[t1].frame("handle");
    EXPECT_LE((handle - g.state.X_WA.translation()).norm(), scene.tolerances.contact);
  }
  const std::vector<StepOutcome> hooks = steps.hook(grasps[0].state, t3, t1);
  ASSERT_FALSE(hooks.empty());
  for (const StepOutcome& h : hooks) expect_reached(h.state, "hook");
  const std::vector<StepOutcome> brings = steps.bring(hooks[0].state, t3);
  ASSERT_FALSE(brings.empty());
  for (const StepOutcome& b : brings) expect_reached(b.state, "bring");
  // T3 itself is out of the hand's reach: no grasp, and its reach bound says so.
  EXPECT_TRUE(steps.grasp(scene.initial, t3).empty());
  EXPECT_FALSE(steps.reachable_bound(scene.initial, t3));
  EXPECT_GT(steps.stats().ik_solves, 0u);
}

// The worlds of an arm's motion on joints turned linearly between its waypoints, 0.5 mrad apart,
// each given to `at` (within the limits checked on the way).
void along_joints(const Scene& scene, const Motion& m, const std::function<void(WorldState&)>& at) {
  for (size_t k = 0; k + 1 < m.worlds.size(); ++k) {
    const WorldState &a = m.worlds[k], &b = m.worlds[k + 1];
    ASSERT_EQ(a.q.size(), scene.arm->dof());
    EXPECT_TRUE(within_limits(*scene.arm, a.q, 1e-9));
    const int n = std::max(1, static_cast<int>((b.q - a.q).cwiseAbs().maxCoeff() / 5e-4));
    for (int j = 0; j <= n; ++j) {
      WorldState w = a;
      w.q = a.q + (b.q - a.q) * (static_cast<double>(j) / n);
      move_actor(w, gripper_pose(*scene.arm, w.q));
      at(w);
    }
  }
}

TEST_F(ArmActorSteps, MotionsAreCollisionFreeByAnIndependentDenseCheck) {
  const int t1 = scene.body_index("t1"), t3 = scene.body_index("t3");
  MotionPlanner planner(scene, collider);
  std::vector<WorldState> worlds{scene.initial};
  worlds.push_back(steps.grasp(worlds.back(), t1).at(0).state);
  worlds.push_back(steps.hook(worlds.back(), t3, t1).at(0).state);
  for (size_t i = 0; i + 1 < worlds.size(); ++i) {
    const WorldState &from = worlds[i], &to = worlds[i + 1];
    const Motion m = planner.plan(from, to);
    ASSERT_TRUE(m.found) << m.reason;
    ASSERT_EQ(m.worlds.size(), m.path.size());
    // What the step takes or hooks touches on purpose at the end; everything else is checked on
    // joints turned linearly between the waypoints, 0.5 mrad apart.
    const int taken = i == 0 ? t1 : t3;
    int samples = 0;
    along_joints(scene, m, [&](WorldState& w) {
      w.bodies[taken] = from.bodies[taken];
      ++samples;
      const double depth = deepest_overlap(scene, w, [&](Piece p, Piece o) {
        return o.kind == Piece::kBody && o.body == taken &&
               (p.kind == Piece::kBeak || (p.kind == Piece::kBody && p.body == t1));
      });
      EXPECT_LE(depth, 2 * scene.tolerances.contact + 1e-4)
          << "step " << i << " sample " << samples;
    });
    EXPECT_GT(samples, 20);
  }
}

TEST(ArmActor, AMotionBlockedByTheArmsLinksIsRejectedWithItsReasonAndTheSampledTryGoesRound) {
  // A post in front of the forearm where the hand's own way (below it) is clear: a turn of the
  // shoulder to the left sweeps the forearm through it.
  Scene scene = read_world_text(
      arm_world_with("    - {name: table, min: [0.12, -0.30, 0.085], max: [0.70, 0.30, 0.105]}\n",
                     "    - {name: table, min: [0.12, -0.30, 0.085], max: [0.70, 0.30, 0.105]}\n"
                     "    - {name: post, min: [-0.03, 0.05, 0.42], max: [0.05, 0.09, 0.70]}\n"),
      kArmWorld);
  Collider collider(scene);
  Steps steps(scene, collider);
  WorldState to = scene.initial;
  Eigen::Isometry3d X = scene.initial.X_WA;
  X.translation() += Eigen::Vector3d(0, 0.2, 0);
  ASSERT_TRUE(steps.place(to, X));
  to = quantised(scene, to);
  // The pipeline's cheap tries (the sampled one below).
  MotionOptions cheap;
  cheap.sampled = false;
  MotionPlanner planner(scene, collider, cheap);
  const Motion m = planner.plan(scene.initial, to);
  EXPECT_FALSE(m.found);
  EXPECT_NE(m.reason.find("base's link"), std::string::npos) << m.reason;
  EXPECT_NE(m.reason.find("passes through the environment"), std::string::npos) << m.reason;
  // FCL directly agrees: the joints turned straight put a link into the post.
  double worst = 0;
  for (int j = 0; j <= 100; ++j) {
    WorldState w = scene.initial;
    w.q = scene.initial.q + (to.q - scene.initial.q) * (j / 100.0);
    move_actor(w, gripper_pose(*scene.arm, w.q));
    worst = std::max(worst, deepest_overlap(scene, w));
  }
  EXPECT_GT(worst, 2 * scene.tolerances.contact);

  // The whole pipeline: the sampled try finds a way round the post in the joints' space, and
  // FCL directly finds it clear on joints 0.5 mrad apart; the same step, the same path.
  // (Time enough that the samples decide, not the machine's load: the same path on any machine.)
  MotionOptions patient;
  patient.sampled_seconds = 60;
  const MotionPlanner whole(scene, collider, patient);
  const Motion d = whole.plan(scene.initial, to);
  ASSERT_TRUE(d.found) << d.reason;
  EXPECT_EQ(d.tries.back().name, "sampled");
  double deepest = 0;
  along_joints(scene, d,
               [&](WorldState& w) { deepest = std::max(deepest, deepest_overlap(scene, w)); });
  EXPECT_LE(deepest, 2 * scene.tolerances.contact + 1e-4);
  const Motion again = MotionPlanner(scene, collider).plan(scene.initial, to);
  ASSERT_EQ(again.worlds.size(), d.worlds.size());
  for (size_t k = 0; k < d.worlds.size(); ++k)
    EXPECT_TRUE(again.worlds[k].q.isApprox(d.worlds[k].q));
}

}  // namespace
}  // namespace betty::geometry
