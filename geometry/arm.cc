// An arm's kinematics and link collisions (geometry/arm.h); its URDF reader is urdf.cc, its
// inverse kinematics ik.cc.
#include "geometry/arm.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "geometry/overloaded.h"

namespace betty::geometry {

using detail::Overloaded;

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

void validate(const Arm& arm) {
  const std::string who = (arm.source.empty() ? "arm " + arm.name : arm.source) + ": error: ";
  auto fail = [&](const std::string& what) { throw ArmError(who + what); };
  if (arm.links.size() != arm.joints.size() + 1)
    fail(std::to_string(arm.links.size()) + " links for " + std::to_string(arm.joints.size()) +
         " joints (a chain has one link more than joints)");
  for (const ArmJoint& j : arm.joints) {
    if (std::abs(j.axis.norm() - 1) > 1e-6)
      fail("joint " + j.name + "'s axis is not a unit vector");
    if (has_limits(j) && !(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower < j.upper))
      fail("joint " + j.name + " needs finite limits lower < upper");
    if (!has_limits(j) && (std::isfinite(j.lower) || std::isfinite(j.upper)))
      fail("joint " + j.name + " is continuous and has limits");
  }
  for (const LinkShape& s : arm.shapes) {
    if (s.link < 0 || s.link >= static_cast<int>(arm.links.size()))
      fail("a shape on link " + std::to_string(s.link) + ", which does not exist");
    const bool positive =
        std::visit(Overloaded{[](const Box& b) { return (b.size.array() > 0).all(); },
                              [](const Sphere& s) { return s.radius > 0; },
                              [](const Cylinder& c) { return c.radius > 0 && c.length > 0; },
                              [](const Capsule& c) { return c.radius > 0 && c.length >= 0; },
                              [](const Mesh& m) { return !m.triangles.empty(); }},
                   s.shape);
    if (!positive)
      fail("a " + std::string(shape_kind(s.shape)) + " on link " + arm.links[s.link] +
           " has a size that is not positive");
  }
  if (arm.gripper.link < 0 || arm.gripper.link >= static_cast<int>(arm.links.size()))
    fail("the gripper is on link " + std::to_string(arm.gripper.link) + ", which does not exist");
  if (std::abs(arm.gripper.approach_G.norm() - 1) > 1e-6)
    fail("the gripper's approach axis is not a unit vector");
}

std::vector<Eigen::Isometry3d> link_poses(const Arm& arm, const Eigen::VectorXd& q) {
  if (q.size() != arm.dof())
    throw ArmError("link_poses: " + std::to_string(q.size()) + " joint values for an arm of " +
                   std::to_string(arm.dof()));
  std::vector<Eigen::Isometry3d> X_WL(arm.links.size());
  link_poses(arm, q.data(), X_WL.data());
  return X_WL;
}

Eigen::Isometry3d gripper_pose(const Arm& arm, const Eigen::VectorXd& q) {
  if (q.size() != arm.dof())
    throw ArmError("gripper_pose: " + std::to_string(q.size()) + " joint values for an arm of " +
                   std::to_string(arm.dof()));
  return gripper_pose(arm, q.data());
}

Eigen::VectorXd middle_configuration(const Arm& arm) {
  Eigen::VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const ArmJoint& j = arm.joints[i];
    q[i] = has_limits(j) ? (j.lower + j.upper) / 2 : 0;
  }
  return q;
}

Eigen::VectorXd configuration_at(const Arm& arm, const Eigen::VectorXd& u) {
  if (u.size() != arm.dof())
    throw ArmError("configuration_at: " + std::to_string(u.size()) + " fractions for an arm of " +
                   std::to_string(arm.dof()));
  Eigen::VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const ArmJoint& j = arm.joints[i];
    q[i] = has_limits(j) ? j.lower + u[i] * (j.upper - j.lower) : -M_PI + 2 * M_PI * u[i];
  }
  return q;
}

std::vector<Eigen::VectorXd> random_configurations(const Arm& arm, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd fractions(arm.dof());
  for (int k = 0; k < n; ++k) {
    for (double& f : fractions) f = u(rng);
    out.push_back(configuration_at(arm, fractions));
  }
  return out;
}

bool within_limits(const Arm& arm, const Eigen::VectorXd& q, double slack) {
  if (q.size() != arm.dof()) return false;
  for (int i = 0; i < arm.dof(); ++i) {
    const ArmJoint& j = arm.joints[i];
    if (has_limits(j) && !(q[i] >= j.lower - slack && q[i] <= j.upper + slack)) return false;
  }
  return true;
}

std::vector<Collision> arm_collisions(const Arm& arm, const Collider& collider, const Scene& scene,
                                      const WorldState& s, const Eigen::VectorXd& q,
                                      const ArmCollisionRequest& request) {
  const std::vector<LinkShape>& built = collider.link_shapes();
  bool same = built.size() == arm.shapes.size();
  for (size_t k = 0; same && k < built.size(); ++k) same = built[k].link == arm.shapes[k].link;
  if (!same) throw ArmError("arm_collisions: the collider was not built with this arm's shapes");
  const std::vector<Eigen::Isometry3d> X_WL = link_poses(arm, q);
  const double tolerance = request.tolerance >= 0 ? request.tolerance : scene.tolerances.contact;
  std::vector<Collision> out;
  // Records a collision; true when the search should stop.
  auto collides = [&](Piece a, const Eigen::Isometry3d& X_Wa, Piece b,
                      const Eigen::Isometry3d& X_Wb) {
    const std::optional<Overlap> o = collider.overlap(a, X_Wa, b, X_Wb, false);
    if (!o || !(o->depth > tolerance)) return false;
    out.push_back({a, b, -o->depth});
    return request.stop_at_first;
  };
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // The scene's rules, or (a collider built with the arm's shapes for a scene whose actor is no
  // arm) the same rules for this arm.
  std::optional<ContactRules> own;
  if (!scene.arm) own.emplace(arm);
  const ContactRules& rules = own ? *own : collider.contacts();
  for (size_t k = 0; k < arm.shapes.size(); ++k) {
    const Piece a = Piece::link_shape(static_cast<int>(k));
    const int link = arm.shapes[k].link;
    const Eigen::Isometry3d& X_WL_a = X_WL[link];
    if (!request.gripper && link == arm.gripper.link) continue;
    const Piece environment = Piece::environment();
    if (request.environment && collider.has_environment() && !rules.may_touch(a, environment, s) &&
        collides(a, X_WL_a, environment, I))
      return out;
    if (request.bodies) {
      for (size_t b = 0; b < s.bodies.size(); ++b) {
        const Piece body = Piece::of_body(s, static_cast<int>(b));
        if (rules.may_touch(a, body, s)) continue;
        if (collides(a, X_WL_a, body, s.bodies[b].X_WB)) return out;
      }
    }
    if (request.self) {
      for (size_t k2 = k + 1; k2 < arm.shapes.size(); ++k2) {
        const int link2 = arm.shapes[k2].link;
        const Piece other = Piece::link_shape(static_cast<int>(k2));
        if (rules.may_touch(a, other, s)) continue;
        // (Without the gripper's shapes: none of them either way.)
        if (!request.gripper && link2 == arm.gripper.link) continue;
        if (collides(a, X_WL_a, other, X_WL[link2])) return out;
      }
    }
  }
  return out;
}

std::string piece_name(const Arm& arm, const Collider& collider, const Scene& scene, Piece p) {
  if (p.kind == Piece::kLink) return "link " + arm.links.at(arm.shapes.at(p.shape).link);
  return collider.name(p, scene);
}

}  // namespace betty::geometry
