#include "geometry/world_schema.h"

#include <sstream>

namespace betty::geometry {

namespace {

using V = WorldValue;

// A positive number (lo = 0, open).
constexpr double kPos = 0;
// The largest size of a shape (m): a body is a thing a crow or an arm moves.
constexpr double kSize = 100;

// clang-format off
const WorldKey kKeys[] = {
  {.section = "world", .key = "environment", .value = V::kMap, .of = "environment",
   .help = "the static environment: boxes voxelised, or an OctoMap file (none: empty space)"},
  {.section = "world", .key = "actor", .value = V::kMap, .of = "actor", .required = true,
   .help = "the actor: a crow (keys of section actor) or, with kind: arm, an arm (arm actor)"},
  {.section = "world", .key = "bodies", .value = V::kNames, .of = "body",
   .help = "the movable bodies, by the names of the problem's objects"},
  {.section = "world", .key = "tolerances", .value = V::kMap, .of = "tolerances",
   .help = "the contact tolerance and the quanta of the world bytes"},
  {.section = "world", .key = "outcomes", .value = V::kInteger, .lo = 1, .hi = 32,
   .fallback = "3", .help = "the distinct outcomes kept per step (geometric backtracking)"},
  {.section = "world", .key = "motion", .value = V::kChoice, .choices = "plan,require,off",
   .fallback = "plan",
   .help = "the geometry plugin's motion option where the command line gives none"},
  {.section = "world", .key = "physics", .value = V::kMap, .of = "physics",
   .help = "what the physics does (docs/physics.md)"},
  {.section = "world", .key = "notes", .value = V::kText, .help = "free text, not read"},

  {.section = "physics", .key = "settle", .value = V::kBool, .fallback = "true",
   .help = "a body let go comes to rest where a simulation puts it (false: lowered straight down)"},
  {.section = "physics", .key = "initial", .value = V::kChoice, .choices = "settle,refuse,keep",
   .fallback = "settle",
   .help = "an initial body not at rest: settled first (with a warning), refused, or kept"},
  {.section = "physics", .key = "friction", .value = V::kNumber, .lo = 0, .hi = 10,
   .fallback = "0.6", .help = "the environment's friction coefficient"},

  {.section = "tolerances", .key = "contact", .value = V::kNumber, .lo = kPos, .lo_open = true,
   .fallback = "0.001",
   .help = "how far apart two things may be and still touch, and how deep they may overlap (m)"},
  {.section = "tolerances", .key = "position-quantum", .value = V::kNumber, .lo = 1e-7,
   .fallback = "0.0001",
   .help = "the step of positions in the world bytes (m), at most a quarter of contact"},
  {.section = "tolerances", .key = "angle-quantum", .value = V::kNumber, .lo = 1e-8,
   .hi = 0.01, .fallback = "0.0001",
   .help = "the step of quaternion components in the world bytes"},

  {.section = "environment", .key = "resolution", .value = V::kNumber, .lo = kPos,
   .lo_open = true, .help = "the voxel edge (m), with boxes (an octomap has its own)"},
  {.section = "environment", .key = "octomap", .value = V::kFile,
   .help = "a .bt (binary) or .ot OcTree file; not with boxes"},
  {.section = "environment", .key = "boxes", .value = V::kList, .of = "box",
   .help = "boxes whose voxels (those with their centre inside) are occupied; not with octomap"},

  {.section = "box", .key = "name", .value = V::kText, .help = "a label for the pictures"},
  {.section = "box", .key = "min", .value = V::kPoint, .required = true,
   .help = "the lower corner (m)"},
  {.section = "box", .key = "max", .value = V::kPoint, .required = true,
   .help = "the upper corner (m), nowhere below min"},

  {.section = "actor", .key = "name", .value = V::kText, .fallback = "crow",
   .help = "the actor's object name in the problem"},
  {.section = "actor", .key = "kind", .value = V::kChoice, .choices = "crow,arm",
   .fallback = "crow", .help = "a crow, or an arm read from URDF (section arm actor)"},
  {.section = "actor", .key = "head-radius", .value = V::kNumber, .lo = kPos, .lo_open = true,
   .hi = kSize, .fallback = "0.02", .help = "the head is a sphere (m)"},
  {.section = "actor", .key = "beak-length", .value = V::kNumber, .lo = kPos, .lo_open = true,
   .hi = kSize, .fallback = "0.04", .help = "from the head's surface to the beak tip, the grasp point (m)"},
  {.section = "actor", .key = "beak-radius", .value = V::kNumber, .lo = kPos, .lo_open = true,
   .hi = kSize, .fallback = "0.003", .help = "the beak is a capsule (m), thinner than it is long"},
  {.section = "actor", .key = "pose", .value = V::kMap, .of = "pose", .required = true,
   .help = "the head's rest pose, in the region"},
  {.section = "actor", .key = "region", .value = V::kList, .of = "box", .required = true,
   .help = "boxes where the head's centre may be"},

  {.section = "arm actor", .key = "name", .value = V::kText, .fallback = "arm",
   .help = "the actor's object name in the problem"},
  {.section = "arm actor", .key = "kind", .value = V::kChoice, .choices = "arm",
   .required = true, .help = "an arm read from URDF"},
  {.section = "arm actor", .key = "urdf", .value = V::kFile, .required = true,
   .help = "the robot description (docs/arm.md)"},
  {.section = "arm actor", .key = "base", .value = V::kMap, .of = "pose", .required = true,
   .help = "the base link's pose"},
  {.section = "arm actor", .key = "gripper-link", .value = V::kText,
   .help = "the URDF's gripper link (default: its one leaf link)"},
  {.section = "arm actor", .key = "joints", .value = V::kList, .of = "number", .required = true,
   .help = "the initial joint positions (rad or m), in the chain's order, within their limits"},
  {.section = "arm actor", .key = "region", .value = V::kList, .of = "box", .required = true,
   .help = "boxes where the grasp frame may be"},

  {.section = "pose", .key = "xyz", .value = V::kPoint, .required = true,
   .help = "the position (m)"},
  {.section = "pose", .key = "rpy", .value = V::kPoint, .fallback = "[0, 0, 0]",
   .help = "roll, pitch, yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll)"},

  {.section = "body", .key = "box", .value = V::kMap, .of = "shape box",
   .help = "its shape (exactly one of box, sphere, cylinder, capsule, mesh)"},
  {.section = "body", .key = "sphere", .value = V::kMap, .of = "shape sphere",
   .help = "its shape"},
  {.section = "body", .key = "cylinder", .value = V::kMap, .of = "shape cylinder",
   .help = "its shape, along x"},
  {.section = "body", .key = "capsule", .value = V::kMap, .of = "shape capsule",
   .help = "its shape, along x"},
  {.section = "body", .key = "mesh", .value = V::kMap, .of = "shape mesh",
   .help = "its shape, triangles read by assimp"},
  {.section = "body", .key = "pose", .value = V::kMap, .of = "pose", .required = true,
   .help = "its initial pose"},
  {.section = "body", .key = "frames", .value = V::kNames, .of = "point",
   .help = "named points in the body frame (m): handle, tip, hook and any other"},
  {.section = "body", .key = "bent", .value = V::kMap, .of = "bent",
   .help = "the form the step bend gives it (a hook)"},
  {.section = "body", .key = "needs-hook", .value = V::kBool, .fallback = "false",
   .help = "only a hook (a bent tool) can hook it"},
  {.section = "body", .key = "density", .value = V::kNumber, .lo = kPos, .lo_open = true,
   .hi = 100000, .fallback = "700", .help = "its density for the physics (kg/m^3; meat about 1000)"},
  {.section = "body", .key = "friction", .value = V::kNumber, .lo = 0, .hi = 10,
   .fallback = "0.6", .help = "its friction coefficient (the larger of two counts)"},

  {.section = "bent", .key = "box", .value = V::kMap, .of = "shape box",
   .help = "its bent shape (exactly one)"},
  {.section = "bent", .key = "sphere", .value = V::kMap, .of = "shape sphere",
   .help = "its bent shape"},
  {.section = "bent", .key = "cylinder", .value = V::kMap, .of = "shape cylinder",
   .help = "its bent shape"},
  {.section = "bent", .key = "capsule", .value = V::kMap, .of = "shape capsule",
   .help = "its bent shape"},
  {.section = "bent", .key = "mesh", .value = V::kMap, .of = "shape mesh",
   .help = "its bent shape"},
  {.section = "bent", .key = "frames", .value = V::kNames, .of = "point",
   .help = "the bent form's named points (m)"},

  {.section = "shape box", .key = "size", .value = V::kPoint, .lo = kPos, .lo_open = true,
   .hi = kSize, .required = true, .help = "the edge lengths (m)"},
  {.section = "shape sphere", .key = "radius", .value = V::kNumber, .lo = kPos,
   .lo_open = true, .hi = kSize, .required = true, .help = "the sphere's radius (m)"},
  {.section = "shape cylinder", .key = "radius", .value = V::kNumber, .lo = kPos,
   .lo_open = true, .hi = kSize, .required = true, .help = "the cylinder's radius (m)"},
  {.section = "shape cylinder", .key = "length", .value = V::kNumber, .lo = kPos,
   .lo_open = true, .hi = kSize, .required = true, .help = "along x, centred (m)"},
  {.section = "shape capsule", .key = "radius", .value = V::kNumber, .lo = kPos,
   .lo_open = true, .hi = kSize, .required = true, .help = "the capsule's radius (m)"},
  {.section = "shape capsule", .key = "length", .value = V::kNumber, .lo = kPos,
   .lo_open = true, .hi = kSize, .required = true,
   .help = "of the cylindrical part, along x, centred (m): it spans length + 2 radius"},
  {.section = "shape mesh", .key = "file", .value = V::kFile, .required = true,
   .help = "OBJ, STL, ... in the body frame (m before scale)"},
  {.section = "shape mesh", .key = "scale", .value = V::kNumber, .lo = kPos, .lo_open = true,
   .hi = 1000, .fallback = "1", .help = "the factor of every vertex"},
};
// clang-format on

std::string number_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string range_text(const WorldKey& k) {
  const bool lo = k.lo > -std::numeric_limits<double>::infinity();
  const bool hi = k.hi < std::numeric_limits<double>::infinity();
  if (k.value == V::kInteger && lo && hi)
    return " from " + number_text(k.lo) + " to " + number_text(k.hi);
  std::string out;
  if (lo) out += std::string(k.lo_open ? " > " : " >= ") + number_text(k.lo);
  if (hi) out += std::string(lo ? "," : "") + " <= " + number_text(k.hi);
  return out;
}

std::string choices_text(const std::string& choices) {
  std::vector<std::string> all;
  std::stringstream in(choices);
  for (std::string c; std::getline(in, c, ',');) all.push_back(c);
  std::string out;
  for (size_t i = 0; i < all.size(); ++i)
    out += (i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + all[i];
  return out;
}

}  // namespace

std::span<const WorldKey> world_schema() {
  return kKeys;
}

const WorldKey* find_world_key(const std::string& section, const std::string& key) {
  for (const WorldKey& k : kKeys)
    if (section == k.section && key == k.key) return &k;
  return nullptr;
}

std::vector<const WorldKey*> world_section(const std::string& section) {
  std::vector<const WorldKey*> out;
  for (const WorldKey& k : kKeys)
    if (section == k.section) out.push_back(&k);
  return out;
}

std::string world_value_text(const WorldKey& k) {
  switch (k.value) {
    case V::kMap:
      return std::string("a map (") + k.of + ")";
    case V::kList:
      return std::string(k.of) == "number" ? "a list of numbers"
                                           : std::string("a list of maps (") + k.of + ")";
    case V::kNames:
      return std::string(k.of) == "point" ? "a map from names to points"
                                          : std::string("a map from names to maps (") + k.of + ")";
    case V::kNumber:
      return "a number" + range_text(k);
    case V::kInteger:
      return "a whole number" + range_text(k);
    case V::kText:
      return "a string";
    case V::kFile:
      return "a file";
    case V::kChoice:
      return choices_text(k.choices);
    case V::kBool:
      return "true or false";
    case V::kPoint: {
      const std::string range = range_text(k);
      return "a list of three numbers" + (range.empty() ? "" : ", each" + range);
    }
  }
  return "";
}

std::string world_schema_markdown() {
  std::string out = "| section | key | value | default | meaning |\n|---|---|---|---|---|\n";
  for (const WorldKey& k : kKeys) {
    const std::string fallback = k.required ? "required" : *k.fallback ? k.fallback : "";
    out += std::string("| ") + k.section + " | `" + k.key + "` | " + world_value_text(k) + " | " +
           fallback + " | " + k.help + " |\n";
  }
  return out;
}

}  // namespace betty::geometry
