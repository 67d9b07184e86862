// Arm bench: the arm model's costs on robots/betty-arm.urdf mounted at the table of
// problems/betty/one-stick.yaml, in one run.
//   build/bench/arm_bench [--repeat N] [--targets N]
// Prints a table: forward kinematics per second (the gripper pose, every link pose, and the
// gripper pose on Ceres' Jets, as the IK's automatic derivatives evaluate it); IK solves per second
// and their success rate for random reachable targets (the FK of random configurations within the
// limits) by the kind of target and the number of solutions asked; link collision checks per
// configuration (every link shape against the table's octree, the bodies and the other links) for
// random configurations and for configurations reaching over the table. Then the arm as the
// actor of the seed's table scenarios (problems/betty/seed-s*-arm.yaml): per step of the plan a
// tool-use plan takes there (take the tool, hook the target, bring it, unhook, let go, take the
// target), the step's time and the IK starts it tried, and the motion to its first outcome: its
// time, the samples of its dense check and the paths it judged; and the same for the crow's
// worlds of those scenarios (seed-s*.yaml), the baseline.
#include <ceres/jet.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "geometry/arm.h"
#include "geometry/motion.h"
#include "geometry/steps.h"
#include "geometry/urdf.h"
#include "geometry/world_file.h"

using namespace betty::geometry;

namespace {

template <typename F>
double seconds(F f) {
  auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void row(const char* what, int calls, double total_s, const std::string& note) {
  std::printf("%-44s %8d %12.2f %12.0f  %s\n", what, calls, 1e6 * total_s / calls, calls / total_s,
              note.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 200000, targets = 200;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (a == "--targets" && i + 1 < argc) {
      targets = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: arm_bench [--repeat N] [--targets N]\n");
      return 2;
    }
  }
  if (repeat < 1 || targets < 1) {
    std::fprintf(stderr, "arm_bench: --repeat and --targets must be at least 1\n");
    return 2;
  }
  ArmOptions mount;
  mount.X_WB.translation() = Eigen::Vector3d(0, 0, 0.105);
  const Arm arm = read_urdf(BETTY_SOURCE_DIR "/robots/betty-arm.urdf", mount);
  const Scene scene = read_world_file(BETTY_SOURCE_DIR "/problems/betty/one-stick.yaml");
  const Collider collider(scene, arm.shapes);
  std::mt19937 rng(7);
  const std::vector<Eigen::VectorXd> qs = random_configurations(arm, 1000, 7);
  std::printf("arm %s: %d joints, %zu link shapes; table %s, %zu occupied leaves\n",
              arm.name.c_str(), arm.dof(), arm.shapes.size(), scene.environment->source.c_str(),
              scene.environment->occupied_leaves);
  std::printf("%-44s %8s %12s %12s  %s\n", "what", "calls", "us/call", "per second", "note");

  double sink = 0;  // read at the end, so that nothing is optimised away
  double t = seconds([&] {
    for (int k = 0; k < repeat; ++k) sink += gripper_pose(arm, qs[k % qs.size()]).translation().x();
  });
  row("FK: gripper pose", repeat, t, "");
  t = seconds([&] {
    for (int k = 0; k < repeat; ++k)
      sink += link_poses(arm, qs[k % qs.size()])[3].translation().x();
  });
  row("FK: all link poses", repeat, t, "7 links");
  using Jet = ceres::Jet<double, 8>;
  std::vector<Jet> qj(arm.dof());
  t = seconds([&] {
    for (int k = 0; k < repeat; ++k) {
      const Eigen::VectorXd& q = qs[k % qs.size()];
      for (int i = 0; i < arm.dof(); ++i) qj[i] = Jet(q[i], i);
      sink += gripper_pose(arm, qj.data()).translation().x().v[0];
    }
  });
  row("FK: gripper pose on Jets (value + Jacobian)", repeat, t, "ceres::Jet<double, 8>");

  // IK on random reachable targets, seeded at the middle of the limits.
  const Eigen::VectorXd seed = middle_configuration(arm);
  const std::vector<Eigen::VectorXd> goals = random_configurations(arm, targets, 8);
  struct Case {
    const char* what;
    int kind;  // 0 position, 1 position and approach, 2 whole pose
    int max_solutions;
    int starts;
  };
  const Case cases[] = {
      {"IK: position, all solutions", 0, 0, 8},         {"IK: position, first solution", 0, 1, 8},
      {"IK: approach, all solutions", 1, 0, 8},         {"IK: approach, first solution", 1, 1, 8},
      {"IK: whole pose, all solutions", 2, 0, 8},       {"IK: whole pose, first solution", 2, 1, 8},
      {"IK: whole pose, first of 16 starts", 2, 1, 16},
  };
  for (const Case& c : cases) {
    IkOptions options;
    options.max_solutions = c.max_solutions;
    options.starts = c.starts;
    int found = 0;
    long solves = 0, iterations = 0, solutions = 0;
    t = seconds([&] {
      for (const Eigen::VectorXd& q : goals) {
        const Eigen::Isometry3d X_WG = gripper_pose(arm, q);
        IkTarget target;
        target.p_WG = X_WG.translation();
        if (c.kind == 1) target.approach_W = X_WG.linear() * arm.gripper.approach_G;
        if (c.kind == 2) target.R_WG = X_WG.linear();
        const IkResult r = solve_ik(arm, target, seed, options);
        found += !r.solutions.empty();
        solutions += r.solutions.size();
        solves += r.solves;
        iterations += r.iterations;
      }
    });
    char note[160];
    std::snprintf(note, sizeof note,
                  "success %d/%d (%.1f%%), %.1f solutions, %.1f Ceres solves, %.0f iterations",
                  found, targets, 100.0 * found / targets, double(solutions) / targets,
                  double(solves) / targets, double(iterations) / targets);
    row(c.what, targets, t, note);
  }
  // Ceres solves alone (one start each), for the cost of one local solve.
  {
    IkOptions one;
    one.starts = 1;
    int found = 0;
    t = seconds([&] {
      for (const Eigen::VectorXd& q : goals) {
        IkTarget target;
        target.p_WG = gripper_pose(arm, q).translation();
        found += !solve_ik(arm, target, seed, one).solutions.empty();
      }
    });
    char note[80];
    std::snprintf(note, sizeof note, "success %d/%d from the seed alone", found, targets);
    row("IK: position, one start", targets, t, note);
  }

  // Link collision checks: random configurations (many reach far from the table), and
  // configurations reaching down over the table top (the grasp point 3 cm above it, from above).
  std::vector<Eigen::VectorXd> over_table;
  {
    IkOptions options;
    options.max_solutions = 1;
    std::uniform_real_distribution<double> ux(0.2, 0.6), uy(-0.15, 0.15);
    for (int k = 0; k < 200 && static_cast<int>(over_table.size()) < 50; ++k) {
      IkTarget target;
      target.p_WG = Eigen::Vector3d(ux(rng), uy(rng), 0.135);
      target.approach_W = -Eigen::Vector3d::UnitZ();
      const IkResult r = solve_ik(arm, target, seed, options);
      if (!r.solutions.empty()) over_table.push_back(r.solutions[0].q);
    }
  }
  struct Check {
    const char* what;
    const std::vector<Eigen::VectorXd>* qs;
    bool bodies, self, first;
  };
  const Check checks[] = {
      {"collision: random q, table only", &qs, false, false, false},
      {"collision: random q, table + bodies + self", &qs, true, true, false},
      {"collision: random q, all, stop at first", &qs, true, true, true},
      {"collision: over the table, table only", &over_table, false, false, false},
      {"collision: over the table, all", &over_table, true, true, false},
  };
  const int checks_n = std::max(1, repeat / 100);
  for (const Check& c : checks) {
    if (c.qs->empty()) continue;
    ArmCollisionRequest request;
    request.bodies = c.bodies;
    request.self = c.self;
    request.stop_at_first = c.first;
    int colliding = 0;
    const uint64_t queries = collider.queries();
    t = seconds([&] {
      for (int k = 0; k < checks_n; ++k) {
        const auto hits =
            arm_collisions(arm, collider, scene, scene.initial, (*c.qs)[k % c.qs->size()], request);
        colliding += !hits.empty();
      }
    });
    char note[120];
    std::snprintf(note, sizeof note, "%.0f%% in collision, %.1f overlap queries each",
                  100.0 * colliding / checks_n, double(collider.queries() - queries) / checks_n);
    row(c.what, checks_n, t, note);
  }
  std::printf("(sink %.3g)\n", sink);

  // The arm as the actor.
  struct Scenario {
    const char* name;
    const char* tool;
    const char* target;
  };
  const Scenario scenarios[] = {
      {"seed-s1-arm", "t1", "t3"},
      {"seed-s2-arm", "t1", "ball"},
      {"seed-s4-arm", "t2", "target"},
      // The crow's worlds of the same scenarios, as the baseline of this run.
      {"seed-s1", "t1", "t3"},
      {"seed-s2", "t1", "ball"},
      {"seed-s4", "t3", "target"}};
  std::printf("\n%-12s %-8s %8s %10s %8s %10s %8s %8s  %s\n", "scenario", "step", "outcomes",
              "step ms", "IK starts", "motion ms", "samples", "paths", "motion");
  for (const Scenario& sc : scenarios) {
    const Scene world =
        read_world_file(std::string(BETTY_SOURCE_DIR "/problems/betty/") + sc.name + ".yaml");
    const Collider actor_collider(world);
    const Steps steps(world, actor_collider);
    const MotionPlanner planner(world, actor_collider);
    const int tool = world.body_index(sc.tool), target = world.body_index(sc.target);
    WorldState s = world.initial;
    auto step = [&](const char* what, auto f) {
      const uint64_t ik = steps.stats().ik_solves;
      std::vector<StepOutcome> out;
      const double ts = seconds([&] { out = f(s); });
      if (out.empty()) {
        std::printf("%-12s %-8s %8d %10.1f %8llu  (no outcome: the rest is skipped)\n", sc.name,
                    what, 0, 1e3 * ts,
                    static_cast<unsigned long long>(steps.stats().ik_solves - ik));
        return false;
      }
      Motion m;
      const double tm = seconds([&] { m = planner.plan(s, out[0].state); });
      std::printf("%-12s %-8s %8zu %10.1f %8llu %10.1f %8d %8d  %s\n", sc.name, what, out.size(),
                  1e3 * ts, static_cast<unsigned long long>(steps.stats().ik_solves - ik), 1e3 * tm,
                  m.checked, m.attempts, m.found ? "found" : m.reason.c_str());
      s = out[0].state;
      return true;
    };
    auto one = [](std::optional<StepOutcome> o) {
      return o ? std::vector<StepOutcome>{*o} : std::vector<StepOutcome>{};
    };
    step("grasp", [&](const WorldState& w) { return steps.grasp(w, tool); }) &&
        step("hook", [&](const WorldState& w) { return steps.hook(w, target, tool); }) &&
        step("bring", [&](const WorldState& w) { return steps.bring(w, target); }) &&
        step("unhook", [&](const WorldState& w) { return one(steps.unhook(w, target, tool)); }) &&
        step("release", [&](const WorldState& w) { return one(steps.release(w, tool)); }) &&
        step("grasp", [&](const WorldState& w) { return steps.grasp(w, target); });
  }
  return 0;
}
