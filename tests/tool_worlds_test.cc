// Generated tool-use worlds (tools/tool_world, tools/tool_worlds.h): every family's worlds are
// valid world files whose initial world is free of collisions, the same for the same seed, labelled
// as the family says, and a few of them planned end to end as their labels say.
#include "tools/tool_worlds.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/steps.h"
#include "geometry/world_file.h"
#include "tests/run_command.h"

namespace {

namespace fs = std::filesystem;
using namespace betty;

const std::string kSource = BETTY_SOURCE_DIR;
const std::string kUrdf = kSource + "/robots/betty-arm.urdf";

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("betty_tool_worlds_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::vector<std::string> objects_of(const worlds::World& w) {
  std::vector<std::string> out = {"base", w.target.name};
  for (const worlds::Stick& s : w.sticks) out.push_back(s.name);
  return out;
}

TEST(ToolWorlds, EveryFamilyWritesValidWorldsWithTheirLabels) {
  for (worlds::Family f : worlds::kAllFamilies) {
    for (uint32_t seed = 1; seed <= 6; ++seed) {
      const worlds::Spec spec{f, seed};
      const worlds::World w = worlds::generate(spec);
      SCOPED_TRACE(w.name);
      const std::string yaml = worlds::world_yaml(w, kUrdf);
      // Deterministic: the same world for the same spec.
      EXPECT_EQ(worlds::world_yaml(worlds::generate(spec), kUrdf), yaml);
      // A world file betty reads (no initial collision, every body an object of the problem).
      EXPECT_NO_THROW(
          geometry::read_world_text(yaml, (temp_dir() / "w.yaml").string(), objects_of(w)));
      EXPECT_NE(worlds::problem_pddl(w).find("(:goal (grabbed " + w.target.name + " base))"),
                std::string::npos);
      EXPECT_FALSE(w.argument.empty());
      switch (f) {
        case worlds::Family::kCaged:
        case worlds::Family::kTooShort:
          EXPECT_EQ(w.label, worlds::Label::kUnsolvable);
          break;
        case worlds::Family::kArm:
          EXPECT_EQ(w.label, worlds::Label::kUnknown);
          break;
        case worlds::Family::kHole:
          EXPECT_EQ(w.label == worlds::Label::kUnsolvable, !w.sticks[0].bends);
          break;
        default:
          EXPECT_EQ(w.label, worlds::Label::kSolvable);
      }
    }
  }
  // Different seeds, different worlds.
  EXPECT_NE(worlds::world_yaml(worlds::generate({worlds::Family::kFan, 1}), kUrdf),
            worlds::world_yaml(worlds::generate({worlds::Family::kFan, 2}), kUrdf));
}

// The unsolvable labels' reach arguments, against the plugin's own reach bounds: in a caged world
// the food is beyond every stick's connectable bound and no stick can get it; in a too-short one
// the food is beyond the longest stick's.
TEST(ToolWorlds, UnsolvableLabelsHoldForTheReachBounds) {
  for (worlds::Family f : {worlds::Family::kCaged, worlds::Family::kTooShort}) {
    for (uint32_t seed = 1; seed <= 6; ++seed) {
      const worlds::World w = worlds::generate({f, seed});
      SCOPED_TRACE(w.name);
      const geometry::Scene scene = geometry::read_world_text(
          worlds::world_yaml(w, kUrdf), (temp_dir() / "w.yaml").string(), objects_of(w));
      const geometry::Collider collider(scene);
      const geometry::Steps steps(scene, collider);
      const int food = scene.body_index(w.target.name);
      EXPECT_FALSE(steps.reachable_bound(scene.initial, food));
      bool some_tool_reaches = false;
      for (const worlds::Stick& s : w.sticks)
        some_tool_reaches |= steps.connectable_bound(scene.initial, food, scene.body_index(s.name));
      if (f == worlds::Family::kTooShort) EXPECT_FALSE(some_tool_reaches);
    }
  }
}

// A bucket down a vertical tube: within the beak's length of the head's region in a straight line
// (through the tube's wall), but not along any path through free space from where the head fits,
// so the beak's reach bound rules it out whether the wire bends or not; only a bent wire reaches
// its hook, and a wire that does not bend leaves nothing.
TEST(ToolWorlds, TheBeakDoesNotReachDownATubeThroughItsWall) {
  int bending = 0, straight = 0;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    const worlds::World w = worlds::generate({worlds::Family::kHole, seed});
    SCOPED_TRACE(w.name);
    const geometry::Scene scene = geometry::read_world_text(
        worlds::world_yaml(w, kUrdf), (temp_dir() / "w.yaml").string(), objects_of(w));
    const geometry::Collider collider(scene);
    const geometry::Steps steps(scene, collider);
    const int bucket = scene.body_index(w.target.name);
    const int wire = scene.body_index(w.sticks[0].name);
    // The straight-line distance alone would allow it: some region box lies within reach.
    const Eigen::Vector3d handle =
        scene.initial.bodies[bucket].X_WB * scene.bodies[bucket].frame("handle");
    double nearest = 1e9;
    for (const Eigen::AlignedBox3d& box : scene.actor.region)
      nearest = std::min(nearest, box.exteriorDistance(handle));
    EXPECT_LT(nearest, scene.actor.grasp_point_A().norm());
    EXPECT_FALSE(steps.reachable_bound(scene.initial, bucket));
    EXPECT_EQ(steps.connectable_bound(scene.initial, bucket, wire), w.sticks[0].bends);
    // The wire on the table is within the beak's reach, bound and solve.
    EXPECT_TRUE(steps.reachable(scene.initial, wire));
    (w.sticks[0].bends ? bending : straight)++;
  }
  EXPECT_GT(bending, 0);
  EXPECT_GT(straight, 0);
}

// End to end: a small fan, the food behind the crow and a bucket down a tube with a wire that
// bends plan; a caged world, a too-short one and the tube with a wire that does not bend are
// proved unsolvable (exit 11) before any search.
TEST(ToolWorlds, BettyPlansAndProvesAsTheLabelsSay) {
  const fs::path dir = temp_dir();
  auto plan = [&](const worlds::Spec& spec) {
    const worlds::World w = worlds::generate(spec);
    const std::string prefix = (dir / w.name).string();
    std::ofstream(prefix + ".yaml") << worlds::world_yaml(w, kUrdf);
    std::ofstream(prefix + ".pddl") << worlds::problem_pddl(w);
    return betty::testing::run_command(std::string(BETTY_BINARY) + " plan " + kSource +
                                       "/domains/betty/domain.pddl " + prefix + ".pddl --world " +
                                       prefix + ".yaml --plan-file " + prefix +
                                       ".plan --time-limit 120 --quiet");
  };
  worlds::Spec fan{worlds::Family::kFan, 1};
  fan.tools = 2;
  EXPECT_EQ(plan(fan).code, 0);
  EXPECT_EQ(plan({worlds::Family::kBehind, 2}).code, 0);  // within beak reach, behind the crow
  EXPECT_EQ(plan({worlds::Family::kCaged, 8}).code, 11);
  EXPECT_EQ(plan({worlds::Family::kTooShort, 3}).code, 11);
  EXPECT_EQ(plan({worlds::Family::kHole, 1}).code, 0);   // the wire bends: bend, turn, hook
  EXPECT_EQ(plan({worlds::Family::kHole, 2}).code, 11);  // it does not: no step reaches the bucket
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
