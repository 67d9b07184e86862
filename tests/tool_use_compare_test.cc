// The geometric planner against the seed's STRIPS rule set: every scenario of problems/betty is
// planned by `betty plan` in the geometric domain (domains/betty), and the plan, mapped onto the
// rule set (domains/betty-strips: the same operator names), must be valid there.
//
// The mapping: the rule set's initial state is the geometric problem's symbolic one plus the
// rule set's two geometric facts read off the initial world with the geometry library itself:
//   grabbable(X)    the empty beak can take X (geometry::Steps::reachable);
//   connectable(X)  X is grabbable (the rule set's rule 2), or some tool Y of the problem, held
//                   in the beak as a grasp would hold it (from the crow's rest pose), can bring
//                   its tip to X's hook (geometry::Steps::connectable) - "a tool held by the base
//                   can reach X".
// The goal is the geometric problem's. A plan that is valid geometrically but not in the rule set
// fails the test with the validator's message; a scenario where the two may disagree for a
// reason is listed in kDisagreements with that reason, and the test then checks that they do.
// Every world of each geometric plan (the `--world-plan` file) is also checked free of collision
// by FCL directly (tests/fcl_check.h), not through the plugin's own collision code.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/collision.h"
#include "geometry/scene.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"
#include "tests/fcl_check.h"
#include "tests/test_util.h"
#include "validator/validator.h"

namespace betty {
namespace {

namespace fs = std::filesystem;

const std::string kSource = BETTY_SOURCE_DIR;

// Scenarios where the rule set is expected to reject the geometric plan, and why. None so far.
const std::map<std::string, std::string> kDisagreements = {
    {"weir-2002",
     "bendTool (Weir et al.'s wire bent into a hook) is not an operator of the rule set"}};

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  std::regex re(pattern, std::regex::icase);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1].str());
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Scenario {
  std::string name;
  fs::path problem, world;
};

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  for (const auto& e : fs::directory_iterator(kSource + "/problems/betty")) {
    if (e.path().extension() != ".pddl") continue;
    fs::path world = e.path();
    world.replace_extension(".yaml");
    if (fs::exists(world)) out.push_back({e.path().stem().string(), e.path(), world});
  }
  std::sort(out.begin(), out.end(),
            [](const Scenario& a, const Scenario& b) { return a.name < b.name; });
  return out;
}

// The rule-set problem for a geometric problem: its objects, symbolic init and goal, plus
// grabbable and connectable read off the initial world.
std::string rule_set_problem(const Scenario& sc, std::string* facts_out) {
  const std::string text = read(sc.problem);
  std::smatch m;
  std::regex objects_re(R"(\(:objects([^)]*)\))", std::regex::icase);
  EXPECT_TRUE(std::regex_search(text, m, objects_re)) << sc.problem;
  std::string objects = m[1].str();
  std::vector<std::string> names;
  {
    std::istringstream in(objects);
    for (std::string w; in >> w;) names.push_back(lower(w));
  }
  std::vector<std::string> tools = matches(text, R"(\(\s*istool\s+([^\s()]+)\s*\))");
  for (std::string& t : tools) t = lower(t);

  geometry::Scene scene = geometry::read_world_file(sc.world.string(), names);
  geometry::Collider collider(scene);
  geometry::Steps steps(scene, collider);
  const geometry::WorldState& w0 = scene.initial;
  std::string facts;
  for (const std::string& x : names) {
    int bx = scene.body_index(x);
    if (bx < 0) continue;  // the actor
    bool grabbable = steps.reachable(w0, bx);
    bool connectable = grabbable;
    for (const std::string& y : tools) {
      int by = scene.body_index(y);
      if (connectable || by < 0 || by == bx) continue;
      geometry::WorldState held = w0;
      held.bodies[by].holder = geometry::BodyState::kActor;
      held.bodies[by].X_WB = geometry::gripped_pose(scene, w0.X_WA, w0.bodies[by].X_WB, by);
      connectable = steps.connectable(held, bx, by);
    }
    if (grabbable) facts += " (grabbable " + x + ")";
    if (connectable) facts += " (connectable " + x + ")";
  }
  if (facts_out) *facts_out = facts;

  std::regex init_re(R"(\(:init([\s\S]*)\(:goal)", std::regex::icase);
  EXPECT_TRUE(std::regex_search(text, m, init_re)) << sc.problem;
  std::string init = m[1].str();
  init = std::regex_replace(init, std::regex(R"(\(\s*=\s*\(\s*total-cost\s*\)\s*0\s*\))"), "");
  // The init section ends with the parenthesis that closes (:init.
  size_t close = init.find_last_of(')');
  init = init.substr(0, close);
  std::regex goal_re(R"(\(:goal\s*(\([^\n]*\))\s*\))", std::regex::icase);
  EXPECT_TRUE(std::regex_search(text, m, goal_re)) << sc.problem;
  std::string goal = m[1].str();
  return "(define (problem " + sc.name + "-rules) (:domain betty-strips)\n  (:objects" + objects +
         ")\n  (:init" + init + facts + ")\n  (:goal " + goal + "))\n";
}

// A world of the world plan (a plugin's describe_world) as the geometry library's state.
geometry::WorldState state_of(const geometry::Scene& scene, const nlohmann::json& world) {
  auto pose = [](const nlohmann::json& p) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(p["xyz"][0], p["xyz"][1], p["xyz"][2]);
    Eigen::Quaterniond q(p["quat_wxyz"][0], p["quat_wxyz"][1], p["quat_wxyz"][2],
                         p["quat_wxyz"][3]);
    X.linear() = q.normalized().toRotationMatrix();
    return X;
  };
  const nlohmann::json& g = world["geometry"];
  geometry::WorldState s = scene.initial;
  s.X_WA = pose(g["actor"]["pose"]);
  if (g["actor"].contains("joints")) {
    const nlohmann::json& q = g["actor"]["joints"];
    s.q.resize(static_cast<Eigen::Index>(q.size()));
    for (size_t i = 0; i < q.size(); ++i) s.q[static_cast<Eigen::Index>(i)] = q[i].get<double>();
  }
  for (const nlohmann::json& b : g["bodies"]) {
    int i = scene.body_index(b["name"].get<std::string>());
    EXPECT_GE(i, 0) << b.dump();
    if (i < 0) continue;
    s.bodies[i].X_WB = pose(b["pose"]);
    s.bodies[i].form =
        b.value("form", "straight") == "bent" ? geometry::Body::kBent : geometry::Body::kStraight;
    if (b["held_by"].is_null()) {
      s.bodies[i].holder = geometry::BodyState::kFree;
    } else if (b["held_by"] == scene.actor.name) {
      s.bodies[i].holder = geometry::BodyState::kActor;
    } else {
      s.bodies[i].holder = scene.body_index(b["held_by"].get<std::string>());
    }
  }
  return s;
}

TEST(ToolUse, EveryGeometricPlanIsAPlanOfTheRuleSet) {
  std::vector<Scenario> all = scenarios();
  ASSERT_GE(all.size(), 6u);
  const fs::path dir = fs::temp_directory_path() / ("betty-compare-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string rules = read(kSource + "/domains/betty-strips/domain.pddl");
  int compared = 0;
  for (const Scenario& sc : all) {
    SCOPED_TRACE(sc.name);
    fs::path plan = dir / (sc.name + ".plan"), world_plan = dir / (sc.name + ".json");
    std::string cmd = std::string(BETTY_BINARY) + " plan " + kSource +
                      "/domains/betty/domain.pddl " + sc.problem.string() + " --world " +
                      sc.world.string() + " --plan-file " + plan.string() + " --world-plan " +
                      world_plan.string() + " --quiet --time-limit 120 > " +
                      (dir / "out.txt").string() + " 2>&1";
    int status = std::system(cmd.c_str());
    int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 11) continue;  // unsolvable geometrically: nothing to compare
    ASSERT_EQ(code, 0) << cmd << "\n" << read(dir / "out.txt");

    // Every world of the plan, free of collision by FCL itself.
    {
      std::ifstream in(world_plan);
      nlohmann::json wp = nlohmann::json::parse(in);
      geometry::Scene scene = geometry::read_world_file(sc.world.string());
      std::vector<nlohmann::json> worlds;
      for (const nlohmann::json& step : wp["steps"]) worlds.push_back(step["world"]);
      worlds.push_back(wp["final"]);
      for (size_t i = 0; i < worlds.size(); ++i) {
        double depth = geometry::deepest_overlap(scene, state_of(scene, worlds[i]));
        // The JSON rounds to 0.1 mm and 1e-6 in a quaternion: allow that much on top.
        EXPECT_LE(depth, scene.tolerances.contact + 2e-4) << "world " << i << " of the plan";
      }
      // The waypoints of the motions found (docs/geometry.md, "Motion between the worlds"):
      // within twice the tolerance, the motion's own limit. Every step of every shipped plan has
      // one (the sampled try finds those the cheap tries miss); a step without one would say why.
      int moving = 0;
      for (size_t i = 0; i < wp["steps"].size(); ++i) {
        const nlohmann::json& step = wp["steps"][i];
        if (step.contains("blocked")) {
          ADD_FAILURE() << "step " << i + 1 << " has no motion: " << step["blocked"];
          EXPECT_FALSE(step.contains("trajectory")) << "step " << i + 1;
          EXPECT_NE(step["blocked"].get<std::string>().find("no collision-free motion"),
                    std::string::npos);
          continue;
        }
        ASSERT_TRUE(step.contains("trajectory")) << "step " << i + 1 << " has no motion";
        ++moving;
        // What the step takes, hooks or lets go touches the beak or its tool on purpose.
        geometry::WorldState a = state_of(scene, worlds[i]), b = state_of(scene, worlds[i + 1]);
        auto skip = [&](geometry::Piece m, geometry::Piece o) {
          if (o.kind != geometry::Piece::kBody) return false;
          if (geometry::held_by_actor(a, o.body) == geometry::held_by_actor(b, o.body))
            return false;
          for (const geometry::WorldState* s : {&a, &b}) {
            int holder = s->bodies[o.body].holder;
            if (holder == geometry::BodyState::kActor && m.kind == geometry::Piece::kBeak)
              return true;
            if (holder >= 0 && m.kind == geometry::Piece::kBody && m.body == holder) return true;
          }
          return false;
        };
        for (const nlohmann::json& w : step["trajectory"]) {
          double depth = geometry::deepest_overlap(scene, state_of(scene, w), skip);
          EXPECT_LE(depth, 2 * scene.tolerances.contact + 2e-4)
              << "a waypoint of step " << i + 1 << " " << step["action"];
        }
      }
      EXPECT_GT(moving, 0);
    }

    std::string facts;
    std::string problem = rule_set_problem(sc, &facts);
    auto l = testing::load_strings(rules, problem);
    validator::Result r = validator::validate(l->d, l->p, validator::parse_plan_file(plan));
    auto known = kDisagreements.find(sc.name);
    if (known == kDisagreements.end()) {
      EXPECT_TRUE(r.valid) << "the geometric plan\n"
                           << read(plan) << "is no plan of the rule set from" << facts << ": "
                           << r.message << "\nrule-set problem:\n"
                           << problem;
    } else {
      EXPECT_FALSE(r.valid) << "expected to disagree: " << known->second;
    }
    ++compared;
  }
  EXPECT_GE(compared, 6);
  fs::remove_all(dir);
}

// A* proves the optimum among the outcomes the plugin offers where the space is small: LM-cut
// (admissible with the plugin's relaxed forms) and blind search agree on the cost.
TEST(ToolUse, AStarWithLmCutAndBlindAgreeOnAGeometricOptimum) {
  const fs::path dir = fs::temp_directory_path() / ("betty-astar-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string problem = kSource + "/problems/betty/seed-s2";
  auto cost_with = [&](const std::string& heuristic) {
    fs::path plan = dir / (heuristic + ".plan"), out = dir / (heuristic + ".txt");
    std::string cmd = std::string(BETTY_BINARY) + " plan " + kSource +
                      "/domains/betty/domain.pddl " + problem + ".pddl --world " + problem +
                      ".yaml --search astar --heuristic " + heuristic +
                      " --plugin-option geometry:motion=off --quiet --time-limit 300 --plan-file " +
                      plan.string() + " > " + out.string() + " 2>&1";
    // (Blind search expands every state below the optimum, each letting things go in physics:
    // a limit far above its time alone, so that a loaded machine does not fail the test.)
    int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << read(out);
    std::smatch m;
    std::string text = read(out);
    EXPECT_TRUE(std::regex_search(text, m, std::regex(R"(plan cost: (\d+))"))) << text;
    return m.size() > 1 ? std::stoll(m[1].str()) : -1;
  };
  long long lmcut = cost_with("lmcut"), blind = cost_with("blind");
  EXPECT_GT(lmcut, 0);
  EXPECT_EQ(lmcut, blind);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace betty
