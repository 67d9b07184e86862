// Motion bench: the motion pipeline (geometry/motion_pipeline.h) on plans of betty's geometric
// domain (domains/betty): the shipped scenarios and the chains of tools/chain_layout.h.
//
//   build/bench/motion_bench [--limit S] [--kmax K] [--only TEXT] [--verbose]
//                            [--scenario PROBLEM WORLD]...
//
// Each scenario is planned in this process as `betty plan` plans it (lazy greedy best-first with
// LM-cut, the geometry plugin's defaults), then the motion of every step of the plan is planned
// twice, in one run: by the whole pipeline (the default, the sampled try last) and by the tries
// before the sampled one (the pipeline without OMPL). Table 1, per scenario: steps, steps with a
// motion and seconds for both, and over the steps both give a motion, the motions' total length
// (Motion::length: the head's travel and its turns times the lever) for both. Table 2, per try in
// the pipeline's order over every motion the whole pipeline planned: how often it ran, how often it
// found the path, its seconds and share of the time; and for the sampled try, the length of its
// paths as RRT-Connect found them against after shortening and smoothing. --verbose: why a step has
// no motion. Times are the machine's; the rest is deterministic.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "attachments/plugin_world.h"
#include "bench/bench_util.h"
#include "geometry/collision.h"
#include "geometry/motion.h"
#include "geometry/world_file.h"
#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/search/defaults.h"
#include "planner/search/search.h"
#include "tools/chain_layout.h"

namespace {

namespace fs = std::filesystem;
using namespace betty;

struct Scenario {
  std::string name, problem, world;
};

// A scenario's plan, as the geometry plugin's worlds along it; empty where none was found.
std::vector<geometry::WorldState> plan_worlds(const std::string& domain, const Scenario& s,
                                              double limit, const geometry::Scene& scene) {
  pddl::Domain d = pddl::parse_domain_file(domain);
  pddl::Problem p = pddl::parse_problem_file(s.problem, d);
  planner::Task task = planner::ground(d, p);
  attachments::PluginWorld::Config config;
  config.plugin_files = {GEOMETRY_PLUGIN};
  config.common_options = {{"world", s.world}};
  attachments::PluginWorld world(d, p, config);
  planner::SearchOptions o;
  o.algorithm = planner::SearchAlgorithm::kLazyGreedy;
  planner::set_heuristics(o, planner::default_heuristics(o.algorithm, true));
  o.heuristic_cost_type = planner::default_heuristic_costs(o.algorithm);
  o.world = &world;
  o.time_limit_seconds = limit;
  planner::SearchResult r = planner::search(task, o);
  std::vector<geometry::WorldState> out;
  if (r.status != planner::SearchStatus::kSolved) return out;
  for (planner::WorldId w : r.worlds)
    out.push_back(geometry::decode(scene, world.world_bytes(w, "geometry")));
  return out;
}

std::vector<std::string> objects_of(const std::string& domain, const std::string& problem) {
  pddl::Domain d = pddl::parse_domain_file(domain);
  pddl::Problem p = pddl::parse_problem_file(problem, d);
  std::vector<std::string> out;
  for (const auto& o : p.objects) out.push_back(o.name);
  return out;
}

struct TryTotal {
  int runs = 0, found = 0;
  double seconds = 0, first_length = 0, length = 0;
};

}  // namespace

int main(int argc, char** argv) {
  double limit = 60;
  int kmax = 12;
  std::string only;
  bool verbose = false;
  std::vector<Scenario> given;  // --scenario: these instead of the shipped ones and the chains
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--limit") {
      limit = std::atof(value().c_str());
    } else if (a == "--kmax") {
      kmax = std::atoi(value().c_str());
    } else if (a == "--only") {
      only = value();
    } else if (a == "--verbose") {
      verbose = true;
    } else if (a == "--scenario" && i + 2 < argc) {
      given.push_back({fs::path(argv[i + 1]).stem().string(), argv[i + 1], argv[i + 2]});
      i += 2;
    } else {
      std::fprintf(stderr,
                   "usage: motion_bench [--limit S] [--kmax K] [--only TEXT] [--verbose]\n"
                   "                    [--scenario PROBLEM WORLD]...\n");
      return 36;
    }
  }
  if (!(limit > 0) || kmax < 0 || kmax > chain::kMaxSticks) {
    std::fprintf(stderr, "error: --limit must be positive and --kmax 0 to %d\n", chain::kMaxSticks);
    return 36;
  }
  const std::string src = BETTY_SOURCE_DIR, domain = src + "/domains/betty/domain.pddl";
  std::vector<Scenario> scenarios = given;
  if (!given.empty()) kmax = 0;
  if (given.empty())
    for (const bench::Shipped& s : bench::shipped_scenarios(src))
      scenarios.push_back({s.name, s.problem, s.world});
  const fs::path tmp =
      fs::temp_directory_path() / ("betty-motion-bench-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  for (int k = 1; k <= kmax; ++k) {
    chain::Layout l;
    l.sticks = k;
    const std::string name = chain::problem_name(l);
    std::ofstream(tmp / (name + ".yaml")) << chain::world_yaml(l);
    std::ofstream(tmp / (name + ".pddl")) << chain::problem_pddl(l);
    scenarios.push_back(
        {name, (tmp / (name + ".pddl")).string(), (tmp / (name + ".yaml")).string()});
  }

  std::printf(
      "1. Motions of each plan's steps: the whole pipeline, and without the sampled try\n\n");
  std::printf("%-28s %6s | %8s %10s | %8s %10s | %6s %10s %10s\n", "scenario", "steps", "moving",
              "seconds", "w/o OMPL", "seconds", "both", "len [m]", "w/o [m]");
  std::vector<std::string> order;
  std::map<std::string, TryTotal> totals;
  int all_steps = 0, all_moving = 0, all_moving_without = 0, all_both = 0;
  double all_length[2] = {0, 0};
  double all_seconds = 0, all_seconds_without = 0;
  for (const Scenario& s : scenarios) {
    if (!only.empty() && s.name.find(only) == std::string::npos) continue;
    const geometry::Scene scene = geometry::read_world_file(s.world, objects_of(domain, s.problem));
    const std::vector<geometry::WorldState> worlds = plan_worlds(domain, s, limit, scene);
    if (worlds.empty()) {
      std::printf("%-28s %6s\n", s.name.c_str(), "no plan");
      continue;
    }
    const geometry::Collider collider(scene);
    std::vector<double> found_first;  // per step, the whole pipeline's motion length (-1: none)
    int moving[2] = {0, 0}, both = 0;
    double seconds[2] = {0, 0}, length[2] = {0, 0};  // length: over the steps both move
    for (int pass = 0; pass < 2; ++pass) {
      geometry::MotionOptions options;
      options.sampled = pass == 0;
      const geometry::MotionPlanner planner(scene, collider, options);
      const auto t0 = std::chrono::steady_clock::now();
      for (size_t i = 0; i + 1 < worlds.size(); ++i) {
        const geometry::Motion m = planner.plan(worlds[i], worlds[i + 1]);
        moving[pass] += m.found;
        if (pass == 0) found_first.push_back(m.found ? m.length : -1);
        if (pass == 1 && m.found && found_first[i] >= 0) {
          ++both;
          length[0] += found_first[i];
          length[1] += m.length;
        }
        if (pass) continue;
        if (verbose && !m.found)
          std::printf("  step %zu: %s\n", i + 1, m.reason.substr(0, 600).c_str());
        for (const geometry::Motion::Try& t : m.tries) {
          if (!totals.count(t.name)) order.push_back(t.name);
          TryTotal& x = totals[t.name];
          ++x.runs;
          x.seconds += t.seconds;
          if (!t.found) continue;
          ++x.found;
          if (t.first_length > 0) {
            x.first_length += t.first_length;
            x.length += m.length;
          }
        }
      }
      seconds[pass] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const int steps = static_cast<int>(worlds.size()) - 1;
    std::printf("%-28s %6d | %8d %10.2f | %8d %10.2f | %6d %10.3f %10.3f\n", s.name.c_str(), steps,
                moving[0], seconds[0], moving[1], seconds[1], both, length[0], length[1]);
    all_both += both;
    all_length[0] += length[0];
    all_length[1] += length[1];
    all_steps += steps;
    all_moving += moving[0];
    all_moving_without += moving[1];
    all_seconds += seconds[0];
    all_seconds_without += seconds[1];
  }
  std::printf("%-28s %6d | %8d %10.2f | %8d %10.2f | %6d %10.3f %10.3f\n\n", "all", all_steps,
              all_moving, all_seconds, all_moving_without, all_seconds_without, all_both,
              all_length[0], all_length[1]);
  if (all_seconds_without > 0)
    std::printf("time with the sampled try: %.2f x the time without\n\n",
                all_seconds / all_seconds_without);

  std::printf("2. The tries, in the pipeline's order, over every motion above\n\n");
  std::printf("%-46s %6s %6s %10s %7s %14s %14s\n", "try", "runs", "found", "seconds", "share",
              "first len [m]", "final len [m]");
  double total = 0;
  for (const auto& [name, t] : totals) total += t.seconds;
  for (const std::string& name : order) {
    const TryTotal& t = totals[name];
    std::printf("%-46s %6d %6d %10.2f %6.1f%%", name.c_str(), t.runs, t.found, t.seconds,
                total > 0 ? 100 * t.seconds / total : 0.0);
    if (t.first_length > 0) std::printf(" %14.3f %14.3f", t.first_length, t.length);
    std::printf("\n");
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
