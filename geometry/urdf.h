// Reading a serial arm (geometry/arm.h) from a URDF robot description, through Debian's urdfdom
// (whose types and console messages stay in urdf.cc).
//
//   ArmOptions options;
//   options.X_WB = X_WB;                   // the base link's pose in W
//   Arm arm = read_urdf("robots/betty-arm.urdf", options);
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "geometry/arm.h"

namespace betty::geometry {

struct ArmOptions {
  std::string base_link;     // "": the URDF's root link
  std::string gripper_link;  // "": the single leaf link below the base
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // G in the gripper link's frame
  Eigen::Vector3d approach_G = Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // the base link's pose in W
};

// Reads a URDF file. The links from the base to the gripper link must form a serial chain of
// revolute, continuous, prismatic and fixed joints; links hanging off it (or below the gripper)
// must be joined by fixed joints only and are folded into the link they hang on. Revolute and
// prismatic joints need limits. Collision geometry: boxes, spheres and cylinders (URDF's
// cylinders lie along z, betty's along x: turned by a fixed rotation about y). Visual elements
// are ignored. Errors throw ArmError naming the file (missing or unreadable, malformed XML with
// its line:column, no such link, not a serial chain, a joint without limits, an unsupported joint
// or geometry); urdfdom's own console messages are captured into it, never printed.
Arm read_urdf(const std::string& file, const ArmOptions& options = {});
// The same from text in memory (`file` only names it in messages).
Arm read_urdf_text(const std::string& text, const std::string& file,
                   const ArmOptions& options = {});

}  // namespace betty::geometry
