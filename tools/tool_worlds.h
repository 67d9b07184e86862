// Tool-use worlds for domains/betty that vary what the shipped scenarios hold fixed, for measuring
// how the geometric planner generalises (issue 28; docs/tool-use.md, "Generated worlds").
//
//   betty::worlds::Spec spec{betty::worlds::Family::kFan, 42};   // family and seed
//   betty::worlds::World w = betty::worlds::generate(spec);       // deterministic for the spec
//   w.label;                        // kSolvable, kUnsolvable (with w.argument) or kUnknown
//   std::string yaml = betty::worlds::world_yaml(w), pddl = betty::worlds::problem_pddl(w);
//
// A family fixes the kind of task and draws the rest from the seed (std::mt19937; the same world
// for the same spec on one standard library): the number of tools and their length ratio, where
// they lie, distractors, the target's place, the perch's size. Sizes are a crow's (head radius
// 2 cm, beak 4 cm; sticks 4 mm thick) on a table whose top is at z = 0.105, the crow standing on
// it; the arm family is robots/betty-arm.urdf at a table.
//
// Labels come from arguments that do not ask the planner:
//   kSolvable    by construction: each tool, held, reaches the next one's hook with 1 cm to spare
//                and can pull it straight back over open table (or out of its tube) into beak
//                reach, the last tool reaches the target the same way, or the beak reaches it;
//   kUnsolvable  by a reach argument: the target (or a tool every chain needs) lies beyond the
//                reach of the beak with any tool that can be had (a tool is one only in the beak,
//                so no chain reaches farther than its longest tool), or shut in a closed cage, or
//                it needs a hook and no tool bends into one;
//   kUnknown     where neither argument applies (a distractor in the way).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace betty::worlds {

enum class Family {
  kFan,        // 1-12 sticks, ratio 1.2-2, each on its own ray from the perch, in order
  kScattered,  // the same on rays in random order, turned up to 20 degrees off the ray
  kTubes,      // every stick but the first inside a horizontal tube open toward the crow
  kDistract,   // a fan with distractors: too short, out of every reach, in a closed cage
  kCaged,      // unsolvable: a stick the chain needs shut in a closed cage (walls 5-45 mm)
  kTooShort,   // unsolvable: the target beyond the reach bound of the longest stick
  kBehind,     // the target behind the crow (it must turn round), taken or raked with a stick
  kHole,       // a bucket at the bottom of a vertical tube: a wire that bends (solvable) or not
  kArm,        // the robot arm, a long stick and a ball beyond the hand's reach
};
inline constexpr Family kAllFamilies[] = {Family::kFan,      Family::kScattered, Family::kTubes,
                                          Family::kDistract, Family::kCaged,     Family::kTooShort,
                                          Family::kBehind,   Family::kHole,      Family::kArm};

const char* family_name(Family f);
bool parse_family(const std::string& text, Family& out);

struct Spec {
  Family family = Family::kFan;
  uint32_t seed = 1;
  int tools = 0;     // 0: drawn from the seed (1-12 for the chains), else this many
  double ratio = 0;  // 0: drawn (1.2-2, as far as the longest stick stays under 1.6 m)
};

enum class Label { kSolvable, kUnsolvable, kUnknown };
const char* label_name(Label l);

struct Box {
  std::string name;
  double min[3], max[3];
};

struct Stick {
  std::string name;
  double length = 0.1;  // the capsule's cylinder (handle to tip: length + 2 radius)
  double radius = 0.004;
  double x = 0, y = 0, z = 0, yaw = 0;  // the centre's pose
  // Frames in the body frame (the default handle is the -x end, tip +x end, hook the middle top).
  bool hook_at_handle = true;  // the hook on top of the handle end
  bool bends = false;          // has a bent form (a hook at its tip)
  std::string comment;
};

struct Target {
  std::string name = "food";
  bool sphere = true;
  double radius = 0.01;  // sphere
  double size = 0.02;    // a cube's edge (the bucket)
  double x = 0, y = 0, z = 0;
  bool needs_hook = false;
  std::string comment;
};

struct World {
  Spec spec;
  std::string name;  // e.g. fan-7 (family-seed)
  Label label = Label::kUnknown;
  std::string argument;  // why the label holds, in words
  std::vector<Box> boxes;
  std::vector<Box> region;  // the head's (or an arm's grasp frame's) region
  bool arm = false;
  double head[3] = {0.05, 0, 0.15};  // the crow's rest position, facing yaw
  double head_yaw = 0;
  std::vector<Stick> sticks;
  Target target;
  int chain = 0;        // sticks the construction uses (0: none, the beak alone)
  std::string summary;  // one line: what the world holds
};

World generate(const Spec& spec);

// The files for domains/betty (the world file's format: docs/geometry.md). `urdf` is the arm's
// robot description as the world file should name it (relative to where the world file goes).
std::string world_yaml(const World& w, const std::string& urdf = "robots/betty-arm.urdf");
std::string problem_pddl(const World& w);

}  // namespace betty::worlds
