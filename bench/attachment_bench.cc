// Attachment benchmark, two tables.
//
//   attachment_bench [--rounds N] [--only SUBSTRING] [BENCHMARKS_DIR]
//
// 1. Overhead of the extension machinery on plain PDDL: each instance of a fixed set of shared
//    benchmarks is searched in this process with the plain code path and with the attachment code
//    path forced on (SearchOptions::force_world_path with a one-world model: a world word in every
//    state, attached-condition tests, outcome lists, the refinement check of the plan), in
//    alternation, best of N rounds each. Ratio: attachment path / plain path, same run.
// 2. The gridworld example (examples/gridworld): per configuration, the plan cost, the search
//    statistics, and per plugin predicate and effect the calls, cache hits and time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "attachments/plugin_world.h"
#include "bench/bench_util.h"
#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/search/defaults.h"
#include "planner/search/search.h"

namespace {

using namespace betty;

// A model with a single world and nothing attached: what the attachment path costs by itself.
class OneWorld : public planner::WorldModel {
 public:
  planner::WorldId initial_world() override { return 0; }
  bool holds(int, const std::vector<int>&, planner::WorldId) override { return true; }
  void apply(int, const std::vector<int>&, planner::WorldId w,
             std::vector<planner::WorldOutcome>& out) override {
    out.push_back({w, 0});
  }
  bool accepts(int, const std::vector<int>&, planner::WorldId, planner::WorldId,
               std::string&) override {
    return true;
  }
};

struct Instance {
  const char* domain;
  const char* problem;
  const char* config;  // "astar" (lmcut) or "lazy" (the satisficing default)
};

// Instances that take a fraction of a second to a few seconds in both configurations.
const Instance kInstances[] = {
    {"blocks/domain.pddl", "blocks/probBLOCKS-12-0.pddl", "astar"},
    {"gripper/domain.pddl", "gripper/prob03.pddl", "astar"},
    {"logistics00/domain.pddl", "logistics00/probLOGISTICS-8-0.pddl", "astar"},
    {"miconic/domain.pddl", "miconic/s24-0.pddl", "astar"},
    {"depot/domain.pddl", "depot/p16.pddl", "lazy"},
    {"elevators-sat08-strips/domain.pddl", "elevators-sat08-strips/p30.pddl", "lazy"},
    {"logistics00/domain.pddl", "logistics00/probLOGISTICS-15-1.pddl", "lazy"},
    {"psr-middle/domain.pddl", "psr-middle/p45-s132-n9-l3-f10.pddl", "lazy"},
    {"satellite/domain.pddl", "satellite/p26-HC-pfile6.pddl", "lazy"},
    {"visitall-sat11-strips/domain.pddl", "visitall-sat11-strips/problem50.pddl", "lazy"},
};

// `betty plan`'s heuristics and costs without attachments (planner/search/defaults.h), for the
// plain and the attached run alike (no recheck).
planner::SearchOptions options_for(const std::string& config) {
  planner::SearchOptions o;
  o.algorithm =
      config == "astar" ? planner::SearchAlgorithm::kAStar : planner::SearchAlgorithm::kLazyGreedy;
  planner::set_heuristics(o, planner::default_heuristics(o.algorithm, false));
  o.heuristic_cost_type = planner::default_heuristic_costs(o.algorithm);
  return o;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

using betty::bench::median;

}  // namespace

int main(int argc, char** argv) {
  std::string dir = BETTY_BENCHMARKS_DIR, only;
  int rounds = 3;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--rounds" && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else {
      dir = a;
    }
  }

  std::printf("1. Overhead of the attachment path on plain PDDL (best of %d, same process)\n\n",
              rounds);
  std::printf("%-58s %-6s %10s %10s %10s %7s %s\n", "instance", "search", "expanded", "plain [s]",
              "attach [s]", "ratio", "same plan");
  std::vector<double> ratios;
  for (const Instance& in : kInstances) {
    std::string name = std::string(in.problem);
    if (!only.empty() && name.find(only) == std::string::npos) continue;
    std::string dpath = dir + "/" + in.domain, ppath = dir + "/" + in.problem;
    if (!std::filesystem::exists(dpath) || !std::filesystem::exists(ppath)) {
      std::printf("%-58s missing\n", name.c_str());
      continue;
    }
    pddl::Domain d = pddl::parse_domain_file(dpath);
    pddl::Problem p = pddl::parse_problem_file(ppath, d);
    planner::Task task = planner::ground(d, p);
    planner::SearchOptions plain = options_for(in.config);
    planner::SearchOptions attach = plain;
    OneWorld world;
    attach.world = &world;
    attach.force_world_path = true;
    double best_plain = 1e30, best_attach = 1e30;
    planner::SearchResult rp, ra;
    for (int r = 0; r < rounds; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      rp = planner::search(task, plain);
      best_plain = std::min(best_plain, seconds(t0));
      t0 = std::chrono::steady_clock::now();
      ra = planner::search(task, attach);
      best_attach = std::min(best_attach, seconds(t0));
    }
    bool same = rp.plan == ra.plan && rp.cost == ra.cost && rp.stats.expanded == ra.stats.expanded;
    double ratio = best_attach / best_plain;
    ratios.push_back(ratio);
    std::printf("%-58s %-6s %10llu %10.3f %10.3f %7.3f %s\n", name.c_str(), in.config,
                static_cast<unsigned long long>(rp.stats.expanded), best_plain, best_attach, ratio,
                same ? "yes" : "NO");
  }
  if (!ratios.empty()) {
    std::printf("\nsummary: %zu instances, median ratio %.3f, worst %.3f\n\n", ratios.size(),
                median(ratios), *std::max_element(ratios.begin(), ratios.end()));
  }

  std::printf("2. gridworld (examples/gridworld): calls and cache hits\n\n");
  const std::string src = BETTY_SOURCE_DIR;
  struct Grid {
    const char* problem;
    const char* map;
  };
  const Grid grids[] = {{"corridor", "corridor-near"},
                        {"corridor", "corridor-far"},
                        {"rooms", "rooms"},
                        {"warehouse", "warehouse"}};
  for (const Grid& g : grids) {
    pddl::Domain d = pddl::parse_domain_file(src + "/domains/gridworld/domain.pddl");
    pddl::Problem p =
        pddl::parse_problem_file(src + "/problems/gridworld/" + g.problem + ".pddl", d);
    planner::Task task = planner::ground(d, p);
    for (const char* config : {"astar", "blind", "lazy"}) {
      attachments::PluginWorld::Config c;
      c.plugin_files = {GRIDWORLD_PLUGIN};
      c.options["gridworld"] = {{"map", src + "/problems/gridworld/" + g.map + ".map"}};
      attachments::PluginWorld world(d, p, c);
      planner::SearchOptions o = options_for(config == std::string("lazy") ? "lazy" : "astar");
      if (config == std::string("blind")) o.heuristic = "blind";
      o.world = &world;
      auto t0 = std::chrono::steady_clock::now();
      planner::SearchResult r = planner::search(task, o);
      double t = seconds(t0);
      std::printf(
          "%s with %s, %s: cost %lld, %zu steps, %llu expanded, %llu generated, %zu worlds, "
          "%.4f s\n",
          g.problem, g.map, config, static_cast<long long>(r.cost), r.plan.size(),
          static_cast<unsigned long long>(r.stats.expanded),
          static_cast<unsigned long long>(r.stats.generated), world.num_worlds(), t);
      world.print_stats(std::cout);
      std::printf("\n");
    }
  }
  return 0;
}
