// Geometry bench: the geometry layer's costs against the raw FCL floor, in one run.
//   build/bench/geometry_bench [WORLD.yaml] [--repeat N]
// Prints per query microseconds per call: a raw FCL capsule-capsule collide and a raw octree-
// capsule collide (the floor), the same through geometry::Collider::overlap (ratio = overhead),
// and the crow's predicates and steps on the world's initial state (uncached: each a Ceres solve);
// then, through the geometry plugin as the planner calls it (attachments::PluginWorld), a cached
// predicate and a relaxed form, and per predicate and effect the calls, cache hits and hit rate of
// a search on problems/betty/two-sticks.
#include <fcl/fcl.h>
#include <octomap/octomap.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "attachments/plugin_world.h"
#include "geometry/collision.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"
#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/search/search.h"

using namespace betty::geometry;

template <typename F>
double micros(int n, F f) {
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) f(i);
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
         n;
}

int main(int argc, char** argv) {
  std::string file = BETTY_SOURCE_DIR "/problems/betty/one-stick.yaml";
  int repeat = 200;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else {
      file = a;
    }
  }
  Scene scene = read_world_file(file);
  Collider c(scene);
  Steps steps(scene, c);
  int stick = scene.body_index("short-stick");
  if (stick < 0) stick = 0;
  Eigen::Isometry3d X = scene.initial.bodies[stick].X_WB, Y = X;
  Y.translation().y() += 0.006;
  auto cap = std::make_shared<fcl::Capsuled>(0.004, 0.1);
  fcl::CollisionObjectd a(cap, X), b(cap, Y);
  size_t sink = 0;  // read at the end, so the queries are not optimised away
  double raw_pair = micros(repeat * 50, [&](int) {
    fcl::CollisionRequestd req(64, true);
    fcl::CollisionResultd res;
    fcl::collide(&a, &b, req, res);
    sink += res.numContacts();
  });
  double ours_pair = micros(repeat * 50, [&](int) {
    sink += c.overlap(Piece::of_body(stick), X, Piece::of_body(stick), Y, false).has_value();
  });
  std::printf("%-40s %12s %10s\n", "query", "us/call", "ratio");
  std::printf("%-40s %12.3f %10s\n", "raw FCL capsule-capsule collide", raw_pair, "1.00");
  std::printf("%-40s %12.3f %10.2f\n", "Collider::overlap capsule-capsule", ours_pair,
              ours_pair / raw_pair);
  if (c.has_environment()) {
    auto octree = std::make_shared<fcl::OcTreed>(
        std::const_pointer_cast<octomap::OcTree>(scene.environment->tree));
    fcl::CollisionObjectd env(octree, Eigen::Isometry3d::Identity());
    // Into the table (deep: many leaves overlap) and just clear of it (what most clearance
    // terms of a solve ask).
    for (auto [dz, what] :
         {std::pair{-0.015, "into the table"}, std::pair{0.0, "near the table"}}) {
      Eigen::Isometry3d at = X;
      at.translation().z() += dz;
      fcl::CollisionObjectd s(
          cap, at * Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY())));
      double raw_env = micros(repeat * 5, [&](int) {
        fcl::CollisionRequestd req(64, true);
        fcl::CollisionResultd res;
        fcl::collide(&env, &s, req, res);
        sink += res.numContacts();
      });
      double ours_env = micros(repeat * 5, [&](int) {
        sink += c.overlap(Piece::of_body(stick), at, Piece::environment(),
                          Eigen::Isometry3d::Identity(), false)
                    .has_value();
      });
      std::printf("%-40s %12.3f %10s\n", (std::string("raw FCL octree-capsule, ") + what).c_str(),
                  raw_env, "1.00");
      std::printf("%-40s %12.3f %10.2f\n",
                  (std::string("Collider::overlap octree-capsule, ") + what).c_str(), ours_env,
                  ours_env / raw_env);
    }
  }
  std::printf("\n%-40s %12s %10s %10s %10s\n", "crow step (initial world, uncached)", "us/call",
              "solves", "iters", "outcomes");
  for (size_t bi = 0; bi < scene.bodies.size(); ++bi) {
    int body = static_cast<int>(bi);
    StepStats before = steps.stats();
    bool r = false;
    double t =
        micros(std::max(1, repeat / 20), [&](int) { r = steps.reachable(scene.initial, body); });
    int calls = std::max(1, repeat / 20);
    std::printf("%-40s %12.1f %10.1f %10.1f %10s\n",
                ("reachable " + scene.bodies[bi].name + (r ? " (true)" : " (false)")).c_str(), t,
                double(steps.stats().solves - before.solves) / calls,
                double(steps.stats().iterations - before.iterations) / calls, "");
    size_t n = 0;
    before = steps.stats();
    t = micros(std::max(1, repeat / 20), [&](int) { n = steps.grasp(scene.initial, body).size(); });
    std::printf("%-40s %12.1f %10.1f %10.1f %10zu\n", ("grasp " + scene.bodies[bi].name).c_str(), t,
                double(steps.stats().solves - before.solves) / calls,
                double(steps.stats().iterations - before.iterations) / calls, n);
  }
  std::printf("(collider queries: %llu)\n",
              static_cast<unsigned long long>(c.queries() + sink * 0));

  // Through the plugin, as the search asks it.
  const std::string src = BETTY_SOURCE_DIR;
  betty::pddl::Domain d = betty::pddl::parse_domain_file(src + "/domains/betty/domain.pddl");
  betty::pddl::Problem p =
      betty::pddl::parse_problem_file(src + "/problems/betty/two-sticks.pddl", d);
  betty::planner::Task task = betty::planner::ground(d, p);
  betty::attachments::PluginWorld::Config config;
  config.plugin_files = {GEOMETRY_PLUGIN};
  config.common_options = {{"world", src + "/problems/betty/two-sticks.yaml"}};
  betty::attachments::PluginWorld world(d, p, config);
  const int grabbable = d.predicate_index.at("grabbable");
  const std::vector<int> short_stick{p.object_index.at("short-stick")};
  betty::planner::WorldId w0 = world.initial_world();
  auto t_first = std::chrono::steady_clock::now();
  bool v = world.holds(grabbable, short_stick, w0);
  double first =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_first).count();
  int n = repeat * 1000;
  double cached = micros(n, [&](int) { v = world.holds(grabbable, short_stick, w0) && v; });
  double relaxed =
      micros(n, [&](int) { v = world.relaxed_holds(grabbable, short_stick, w0) || v; });
  std::printf("\n%-40s %12s\n", "through the plugin (two-sticks)", "us/call");
  std::printf("%-40s %12.1f\n", "grabbable short-stick, first (uncached)", first);
  std::printf("%-40s %12.3f\n", "grabbable short-stick, cached", cached);
  std::printf("%-40s %12.3f\n", "relaxed grabbable short-stick, cached", relaxed);

  betty::planner::SearchOptions o;  // lazy greedy best-first; LM-cut, betty plan's default here
  o.heuristic = "lmcut";
  o.heuristic_cost_type = betty::planner::CostType::kOne;
  betty::attachments::PluginWorld search_world(d, p, config);  // fresh caches and statistics
  o.world = &search_world;
  auto t0 = std::chrono::steady_clock::now();
  betty::planner::SearchResult r = betty::planner::search(task, o);
  double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "\nsearch on two-sticks: %zu steps, %llu expanded, %zu worlds, %.2f s, plugins %.2f s\n",
      r.plan.size(), static_cast<unsigned long long>(r.stats.expanded), search_world.num_worlds(),
      t, search_world.plugin_seconds());
  std::printf("%-32s %10s %10s %10s %12s\n", "", "calls", "hits", "hit rate", "us/call");
  for (const auto& ps : search_world.stats()) {
    for (const auto& sym : ps.symbols) {
      uint64_t asked = sym.calls + sym.cache_hits;
      if (asked == 0) continue;
      std::printf("%-32s %10llu %10llu %9.0f%% %12.1f\n", sym.name.c_str(),
                  static_cast<unsigned long long>(sym.calls),
                  static_cast<unsigned long long>(sym.cache_hits), 100.0 * sym.cache_hits / asked,
                  sym.calls ? 1e6 * sym.seconds / sym.calls : 0.0);
    }
  }
  return v ? 0 : 0;
}
