// k-tool chains (tools/chain_world, tools/chain_layout.h, problems/betty/chain-*, unsolvable-*):
// the generator's files and errors, the layout's promises checked with the geometry plugin's own
// reach bounds, and end-to-end runs of `betty plan` and `betty validate` on the shipped worlds.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/collision.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"
#include "tests/run_command.h"
#include "tools/chain_layout.h"

namespace {

namespace fs = std::filesystem;
using namespace betty;

const std::string kBetty = BETTY_BINARY;
const std::string kChainWorld = CHAIN_WORLD_BINARY;
const std::string kSource = BETTY_SOURCE_DIR;
const std::string kProblems = kSource + "/problems/betty/";
const std::string kDomain = kSource + "/domains/betty/domain.pddl";

using betty::testing::Outcome;

Outcome run(const std::string& program, const std::string& args) {
  return betty::testing::run_command(program + " " + args);
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir() {
  fs::path dir = fs::temp_directory_path() / ("betty_chain_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// The shipped generated worlds and the layouts they were written from.
struct Shipped {
  const char* name;
  chain::Layout layout;
};
std::vector<Shipped> shipped() {
  using chain::Variant;
  auto L = [](int k, Variant v, int blocked = 0, double wall = chain::Layout{}.cage_wall,
              const char* name = "") {
    chain::Layout l;
    l.sticks = k;
    l.variant = v;
    l.blocked = blocked;
    l.cage_wall = wall;
    l.name = name;
    return l;
  };
  return {{"chain-2", L(2, Variant::kChain)},
          {"chain-3", L(3, Variant::kChain)},
          {"chain-3-distractor", L(3, Variant::kDistractor)},
          {"unsolvable-too-short", L(3, Variant::kTooShort, 0, 0.045, "unsolvable-too-short")},
          {"unsolvable-wall", L(3, Variant::kWall, 0, 0.045, "unsolvable-wall")},
          {"unsolvable-wall-thin", L(3, Variant::kWall, 2, 0.005, "unsolvable-wall-thin")}};
}

TEST(ChainWorld, TheShippedWorldsAreWhatTheGeneratorWrites) {
  for (const Shipped& s : shipped()) {
    SCOPED_TRACE(s.name);
    ASSERT_EQ(chain::check(s.layout), "");
    EXPECT_EQ(chain::problem_name(s.layout), s.name);
    EXPECT_EQ(read(kProblems + s.name + ".yaml"), chain::world_yaml(s.layout));
    EXPECT_EQ(read(kProblems + s.name + ".pddl"), chain::problem_pddl(s.layout));
  }
}

TEST(ChainWorld, TheProgramWritesBothFilesAndSaysWhatReachesWhat) {
  fs::path out = temp_dir() / "written";
  Outcome r = run(kChainWorld, "4 --variant distractor --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  chain::Layout l;
  l.sticks = 4;
  l.variant = chain::Variant::kDistractor;
  EXPECT_EQ(read(out.string() + ".yaml"), chain::world_yaml(l));
  EXPECT_EQ(read(out.string() + ".pddl"), chain::problem_pddl(l));
  EXPECT_NE(r.output.find("problem chain-4-distractor"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("caged-stick"), std::string::npos) << r.output;
}

TEST(ChainWorld, BadInputIsAUsageErrorThatSaysWhatIsWrong) {
  fs::path out = temp_dir() / "never";
  const std::pair<const char*, const char*> cases[] = {
      {"0", "the number of sticks must be 1 to 20, not 0"},
      {"21", "the number of sticks must be 1 to 20, not 21"},
      {"3 --variant spiral", "unknown variant 'spiral'"},
      {"3 --variant wall --blocked 1", "the caged stick must be one of 2 to 3, not 1"},
      {"3 --variant wall --blocked 4", "the caged stick must be one of 2 to 3, not 4"},
      {"1 --variant wall", "the wall variant needs at least 2 sticks"},
      {"3 --blocked 2", "belongs to the wall variant only"},
      {"3 --variant wall --cage-wall 0.001", "the cage wall must be 0.005 to 0.1 m thick"},
      {"3 --name 9lives", "the problem name '9lives' is no PDDL name"},
      {"three", "Could not convert: k = three"},
      {"", "k is required"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    Outcome r = run(kChainWorld, std::string(args) + " --out " + out.string());
    EXPECT_EQ(r.code, 36) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out.string() + ".yaml"));
    EXPECT_FALSE(fs::exists(out.string() + ".pddl"));
  }
  Outcome r = run(kChainWorld, "3 --out " + (temp_dir() / "no-such-dir" / "x").string());
  EXPECT_EQ(r.code, 36) << r.output;
  EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
}

// A generated world read as the plugin reads it, with its bounds.
struct Generated {
  explicit Generated(const chain::Layout& layout)
      : scene(geometry::read_world_text(chain::world_yaml(layout), "generated.yaml")),
        collider(scene),
        steps(scene, collider) {}
  int body(const std::string& name) const {
    int b = scene.body_index(name);
    EXPECT_GE(b, 0) << name;
    return b;
  }
  bool reach(const std::string& x, const std::string& y) const {
    return steps.connectable_bound(scene.initial, body(x), body(y));
  }
  geometry::Scene scene;
  geometry::Collider collider;
  geometry::Steps steps;
};

std::string stick(int i) {
  return "stick-" + std::to_string(i);
}

TEST(ChainLayout, EachStickReachesTheNextHookAndNotTheOneAfter) {
  for (int k : {1, 2, 3, 6, 12}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    chain::Layout l;
    l.sticks = k;
    Generated g(l);
    // The beak reaches stick 1 only, and really (a solve, not a bound).
    EXPECT_TRUE(g.steps.reachable(g.scene.initial, g.body(stick(1))));
    for (int i = 2; i <= k; ++i)
      EXPECT_FALSE(g.steps.reachable_bound(g.scene.initial, g.body(stick(i))));
    EXPECT_FALSE(g.steps.reachable_bound(g.scene.initial, g.body("meat")));
    // Stick i reaches stick i+1's hook, by the plugin's own reach bound, and no hook beyond.
    for (int i = 1; i <= k; ++i) {
      SCOPED_TRACE(stick(i));
      for (int j = i + 1; j <= k; ++j) EXPECT_EQ(g.reach(stick(j), stick(i)), j == i + 1) << j;
      EXPECT_EQ(g.reach("meat", stick(i)), i == k);
    }
  }
}

TEST(ChainLayout, DistractorsAndCagedSticksAreOutOfEveryReach) {
  for (int k : {3, 12}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    chain::Layout l;
    l.sticks = k;
    l.variant = chain::Variant::kDistractor;
    Generated d(l);
    std::vector<std::string> tools;
    for (int i = 1; i <= k; ++i) tools.push_back(stick(i));
    // Beyond every reach, or shut in; the caged stick would reach the meat and is within stick
    // 1's reach by distance alone.
    for (const std::string& y : tools) {
      EXPECT_FALSE(d.reach("far-stick", y)) << y;
      EXPECT_FALSE(d.reach("caged-stick", y)) << y;
    }
    EXPECT_FALSE(d.steps.reachable_bound(d.scene.initial, d.body("caged-stick")));
    int caged = d.body("caged-stick");
    geometry::Enclosure open_cage(d.scene);
    Eigen::Vector3d hook = d.scene.initial.bodies[caged].X_WB * d.scene.bodies[caged].frame("hook");
    EXPECT_TRUE(open_cage.shut_from_tool(hook, d.body(stick(1))));
    EXPECT_TRUE(d.reach("meat", "caged-stick"));
    // The chain itself is as without them.
    for (int i = 1; i < k; ++i) EXPECT_TRUE(d.reach(stick(i + 1), stick(i)));

    l.variant = chain::Variant::kTooShort;
    Generated t(l);
    for (const std::string& y : tools) EXPECT_FALSE(t.reach("meat", y)) << y;

    l.variant = chain::Variant::kWall;
    for (int blocked : {2, k}) {
      l.blocked = blocked;
      Generated w(l);
      for (const std::string& y : tools) EXPECT_FALSE(w.reach(stick(blocked), y)) << y;
      if (blocked > 2) {
        EXPECT_TRUE(w.reach(stick(blocked - 1), stick(blocked - 2)));
      }
    }
  }
}

std::vector<std::string> plan_steps(const std::string& file) {
  std::vector<std::string> steps;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '(') steps.push_back(line);
  return steps;
}

// Plans `name` with its world; the plan's steps.
std::vector<std::string> plan(const std::string& name, Outcome& r) {
  std::string file = (temp_dir() / (name + ".plan")).string();
  r = run(kBetty, "plan " + kDomain + " " + kProblems + name + ".pddl --world " + kProblems + name +
                      ".yaml --plan-file " + file + " --time-limit 120 --quiet");
  return plan_steps(file);
}

// The grab steps of a plan, in order.
std::vector<std::string> grabs(const std::vector<std::string>& steps) {
  std::vector<std::string> out;
  for (const std::string& s : steps)
    if (s.rfind("(grab ", 0) == 0) out.push_back(s);
  return out;
}

TEST(CliChain, ATwoStickChainPlansStickByStickAndTheValidatorAgrees) {
  Outcome r;
  std::vector<std::string> steps = plan("chain-2", r);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("plan validated"), std::string::npos) << r.output;
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.back(), "(grab meat base)");
  // Each stick taken in turn (a stick may be taken again, to lay it elsewhere).
  std::vector<std::string> g = grabs(steps);
  ASSERT_GE(g.size(), 3u);
  EXPECT_EQ(g.front(), "(grab stick-1 base)");
  auto first = [&](const std::string& s) { return std::find(g.begin(), g.end(), s) - g.begin(); };
  EXPECT_LT(first("(grab stick-1 base)"), first("(grab stick-2 base)"));
  EXPECT_LT(first("(grab stick-2 base)"), first("(grab meat base)"));
  Outcome v = run(kBetty, "validate " + kDomain + " " + kProblems + "chain-2.pddl " +
                              (temp_dir() / "chain-2.plan").string() + " --world " + kProblems +
                              "chain-2.yaml");
  EXPECT_EQ(v.code, 0) << v.output;
  EXPECT_NE(v.output.find("plan valid"), std::string::npos) << v.output;
}

TEST(CliChain, AThreeStickChainPlansStickByStickDistractorsOrNot) {
  for (const char* name : {"chain-3", "chain-3-distractor"}) {
    SCOPED_TRACE(name);
    Outcome r;
    std::vector<std::string> steps = plan(name, r);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("plan validated"), std::string::npos) << r.output;
    std::vector<std::string> g = grabs(steps);
    auto first = [&](const std::string& s) { return std::find(g.begin(), g.end(), s) - g.begin(); };
    EXPECT_EQ(g.front(), "(grab stick-1 base)");
    EXPECT_LT(first("(grab stick-1 base)"), first("(grab stick-2 base)"));
    EXPECT_LT(first("(grab stick-2 base)"), first("(grab stick-3 base)"));
    EXPECT_LT(first("(grab stick-3 base)"), first("(grab meat base)"));
    for (const std::string& s : steps) {
      EXPECT_EQ(s.find("far-stick"), std::string::npos) << s;
      EXPECT_EQ(s.find("caged-stick"), std::string::npos) << s;
    }
  }
}

TEST(CliChain, UnsolvableWorldsAreProvedUnsolvable) {
  // A chain too short, a stick in a thick cage and one in a one-voxel cage: proved (exit 11),
  // not out of time (23), before any search, and the verdict names what no step can reach: the
  // meat, and the caged stick (stick 3, or stick 2 in the thin cage).
  const std::vector<std::pair<const char*, const char*>> cases = {
      {"unsolvable-too-short", nullptr},
      {"unsolvable-wall", "(grabbable stick-3), (connectable stick-3 ?) for stick-1, stick-2"},
      {"unsolvable-wall-thin", "(connectable stick-2 ?) for stick-1, stick-3"}};
  for (const auto& [name, caged] : cases) {
    SCOPED_TRACE(name);
    Outcome r;
    std::vector<std::string> steps = plan(name, r);
    EXPECT_EQ(r.code, 11) << r.output;
    EXPECT_NE(r.output.find("result: unsolvable (the initial state is a dead end: no relaxed plan "
                            "reaches (grabbed meat base); behind it, no step can make true "
                            "(grabbable meat), (connectable meat ?) for stick-1"),
              std::string::npos)
        << r.output;
    if (caged) EXPECT_NE(r.output.find(caged), std::string::npos) << r.output;
    EXPECT_TRUE(steps.empty());
  }
}

}  // namespace
