// Chain bench: betty's geometric domain (domains/betty) on every shipped world and on k-tool
// chains (tools/chain_layout.h), two tables.
//
//   build/bench/chain_bench [--limit S] [--kmax K] [--only TEXT] [--repeat N]
//   build/bench/chain_bench --rejections [--limit S]
//
// 1. Per scenario: each problems/betty/*.pddl with its .yaml, then the chains k = 1..K written
//    by the generator into a temporary folder, for k = K the distractor, too-short and wall
//    variants, and a wall variant with a one-voxel cage (k = 3, stick 2 caged). Each is planned in
//    this process as `betty plan` does by default (lazy greedy best-first search with LM-cut on
//    unit costs and preferred operators), from parsing to the plan checked by the validator with
//    the planner's worlds: status, wall and CPU seconds (the best of N runs), plan length and cost,
//    expansions, the geometry plugin's calls and cache hits over its predicates and effects
//    (PluginWorld::stats(); the relaxed answers the heuristics ask for apart), its seconds, and the
//    seed's published time (Fig. 1, i7-5700HQ) where a scenario corresponds to one of its four;
//    then, apart from those times, the seconds spent planning the motions of the plan's steps
//    (geometry/motion.h, as `betty plan` does after the search) and how many steps have one.
// 2. Scaling over the chains: k, seconds, plan length, expansions, seconds per plan step, and
//    least-squares fits of log(time) against log(k) (time ~ k^p) and against k (time ~ b^k).
// With --rejections, instead: 3. motions required (the plugin's motion=require) on worlds whose
//    obvious plans have steps without a motion, each planned with rejections learned (ABI 6,
//    known_rejection; the default) and exact (only the rejected transitions forbidden):
//    searches, rejected transitions, known rejections (of those asked), seconds, plan length and
//    cost. Same costs where both solve; learning should take fewer searches.
// Times are the machine's; plan lengths, costs, expansions and calls are deterministic.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "attachments/plugin_world.h"
#include "bench/bench_util.h"
#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/search/defaults.h"
#include "planner/search/search.h"
#include "tools/chain_layout.h"
#include "validator/validator.h"

namespace {

namespace fs = std::filesystem;
using namespace betty;

struct Scenario {
  std::string name, problem, world;
  int k = 0;  // a generated chain of k sticks (variant chain), else 0
};

struct Run {
  std::string status;
  double wall = 0, cpu = 0, plugin_seconds = 0;
  size_t length = 0;
  int64_t cost = 0;
  uint64_t expanded = 0, calls = 0, hits = 0, relaxed = 0;
  bool valid = false;
  double motion_seconds = 0;  // planning the motions of the plan's steps, after the search
  size_t moving = 0;          // steps with a collision-free motion
  uint64_t searches = 0, rejected = 0, known = 0, asked = 0;
};

// What differs from `betty plan`'s defaults (table 3).
struct Setting {
  std::vector<std::pair<std::string, std::string>> options;  // geometry plugin options
  bool astar = false;
  bool learn = true;
};

double cpu_seconds() {
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

const char* status_name(planner::SearchStatus s) {
  switch (s) {
    case planner::SearchStatus::kSolved:
      return "solved";
    case planner::SearchStatus::kUnsolvable:
      return "unsolvable";
    case planner::SearchStatus::kUnsolvedIncomplete:
      return "incomplete";
    case planner::SearchStatus::kOutOfTime:
      return "out of time";
    case planner::SearchStatus::kOutOfMemory:
      return "out of memory";
  }
  return "?";
}

// `betty plan DOMAIN PROBLEM --world WORLD` with its defaults, in this process.
Run plan(const std::string& domain, const Scenario& s, double limit, const Setting& set = {}) {
  Run out;
  auto t0 = std::chrono::steady_clock::now();
  double c0 = cpu_seconds();
  pddl::Domain d = pddl::parse_domain_file(domain);
  pddl::Problem p = pddl::parse_problem_file(s.problem, d);
  planner::Task task = planner::ground(d, p);
  attachments::PluginWorld::Config config;
  config.plugin_files = {GEOMETRY_PLUGIN};
  config.common_options = {{"world", s.world}};
  for (const auto& kv : set.options) config.options["geometry"].push_back(kv);
  attachments::PluginWorld world(d, p, config);
  // As `betty plan` searches with attachments (planner/search/defaults.h): lmcut, costs one for
  // the lazy greedy search and the costs themselves for A* (no recheck: the plugin's worlds).
  planner::SearchOptions o;
  o.algorithm =
      set.astar ? planner::SearchAlgorithm::kAStar : planner::SearchAlgorithm::kLazyGreedy;
  planner::set_heuristics(o, planner::default_heuristics(o.algorithm, true));
  o.heuristic_cost_type = planner::default_heuristic_costs(o.algorithm);
  o.learn_rejections = set.learn;
  o.world = &world;
  o.time_limit_seconds = limit;
  planner::SearchResult r = planner::search(task, o);
  out.status = status_name(r.status);
  if (r.status == planner::SearchStatus::kSolved) {
    std::string text;
    for (uint32_t op : r.plan) text += task.operator_name(op) + "\n";
    validator::Result v = validator::validate(d, p, validator::parse_plan(text), &world, &r.worlds);
    out.valid = v.valid && v.cost == r.cost;
  }
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.cpu = cpu_seconds() - c0;
  // The motions, as `betty plan` plans them after the search (the plugin's motion=plan).
  auto m0 = std::chrono::steady_clock::now();
  if (r.status == planner::SearchStatus::kSolved) {
    for (size_t i = 0; i < r.plan.size(); ++i) {
      const planner::Operator& x = task.operators[r.plan[i]];
      if (world.explain(x.action, x.args, r.worlds[i], r.worlds[i + 1]).reasons.empty())
        ++out.moving;
    }
  }
  out.motion_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
  out.length = r.plan.size();
  out.cost = r.cost;
  out.expanded = r.stats.expanded;
  out.searches = r.stats.searches;
  out.rejected = r.stats.rejected_transitions;
  out.known = r.stats.known_rejections;
  out.asked = r.stats.asked_rejections;
  out.plugin_seconds = world.plugin_seconds();
  for (const auto& ps : world.stats()) {
    for (const auto& sym : ps.symbols) {
      if (sym.name.rfind("relaxed", 0) == 0) {
        out.relaxed += sym.calls;
      } else {
        out.calls += sym.calls;
        out.hits += sym.cache_hits;
      }
    }
  }
  return out;
}

// The seed's Fig. 1 (single instantiation / geometric backtracking, seconds), by the name of the
// problem that rebuilds the scenario.
const std::map<std::string, std::string> kSeed = {{"seed-s1", "1432.5 / 1011.3"},
                                                  {"seed-s2", "34.9 / 28.0"},
                                                  {"seed-s3", "1264.5 / failed > 1 h"},
                                                  {"seed-s4", "233.3 / 254.7"}};

struct Fit {
  double slope = 0, intercept = 0, r2 = 0;
};
Fit least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  Fit f;
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  double den = n * sxx - sx * sx;
  if (x.size() < 2 || den == 0) return f;
  f.slope = (n * sxy - sx * sy) / den;
  f.intercept = (sy - f.slope * sx) / n;
  double mean = sy / n, ss_tot = 0, ss_res = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    double e = y[i] - (f.intercept + f.slope * x[i]);
    ss_res += e * e;
    ss_tot += (y[i] - mean) * (y[i] - mean);
  }
  f.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : 1;
  return f;
}

// The bench's folder of generated worlds, and a chain layout written into it as a scenario.
fs::path scratch_folder() {
  fs::path tmp = fs::temp_directory_path() / ("betty-chain-bench-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  return tmp;
}
Scenario write_generated(const fs::path& tmp, const chain::Layout& l, int k) {
  const std::string name = chain::problem_name(l);
  std::ofstream(tmp / (name + ".yaml")) << chain::world_yaml(l);
  std::ofstream(tmp / (name + ".pddl")) << chain::problem_pddl(l);
  return {"generated " + name, (tmp / (name + ".pddl")).string(), (tmp / (name + ".yaml")).string(),
          k};
}

// Table 3: motions required, rejections learned against exact.
int rejections_table(const std::string& src, const std::string& domain, double limit) {
  const fs::path tmp = scratch_folder();
  std::vector<std::pair<Scenario, Setting>> rows;
  const std::vector<std::pair<std::string, std::string>> require = {{"motion", "require"}};
  auto with = [&](std::vector<std::pair<std::string, std::string>> extra) {
    extra.insert(extra.begin(), require.begin(), require.end());
    return extra;
  };
  const std::string pane = src + "/problems/betty/seed-s3-pane",
                    small = src + "/tests/data/pane-small";
  rows.push_back({{"seed-s3-pane", pane + ".pddl", pane + ".yaml"}, {with({})}});
  rows.push_back({{"seed-s3-pane head-space=region", pane + ".pddl", pane + ".yaml"},
                  {with({{"head-space", "region"}})}});
  rows.push_back({{"pane-small A* region outcomes=2", small + ".pddl", small + ".yaml"},
                  {with({{"head-space", "region"}, {"outcomes", "2"}}), true}});
  for (int k : {6, 8}) {
    chain::Layout l;
    l.sticks = k;
    rows.push_back({write_generated(tmp, l, k), {with({})}});
  }
  std::printf(
      "3. Motions required (motion=require): rejections learned (ABI 6) and exact; limit %.0f "
      "s\n\n",
      limit);
  std::printf("%-34s %-6s %-11s %8s %8s %9s %9s %8s %6s %7s\n", "world", "mode", "status",
              "searches", "rejected", "known", "asked", "wall [s]", "steps", "cost");
  for (const auto& [sc, setting] : rows) {
    for (bool learn : {false, true}) {
      Setting st = setting;
      st.learn = learn;
      Run r = plan(domain, sc, limit, st);
      const bool solved = r.status == "solved";
      std::printf(
          "%-34s %-6s %-11s %8llu %8llu %9llu %9llu %8.2f %6s %7s\n", sc.name.c_str(),
          learn ? "learn" : "exact", r.status.c_str(), static_cast<unsigned long long>(r.searches),
          static_cast<unsigned long long>(r.rejected), static_cast<unsigned long long>(r.known),
          static_cast<unsigned long long>(r.asked), r.wall,
          solved ? std::to_string(r.length).c_str() : "-",
          solved ? std::to_string(r.cost).c_str() : "-");
      std::fflush(stdout);
    }
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  double limit = 60;
  int kmax = 12, repeat = 1;
  std::string only;
  bool rejections = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "error: %s needs a value\n", a.c_str());
        std::exit(36);
      }
      return argv[++i];
    };
    if (a == "--limit") {
      limit = std::atof(value().c_str());
    } else if (a == "--kmax") {
      kmax = std::atoi(value().c_str());
    } else if (a == "--only") {
      only = value();
    } else if (a == "--rejections") {
      rejections = true;
    } else if (a == "--repeat") {
      repeat = std::max(1, std::atoi(value().c_str()));
    } else {
      std::fprintf(stderr,
                   "usage: chain_bench [--limit S] [--kmax K] [--only TEXT] [--repeat N]\n"
                   "       chain_bench --rejections [--limit S]\n");
      return 36;
    }
  }
  if (!(limit > 0) || kmax < 0 || kmax > chain::kMaxSticks) {
    std::fprintf(stderr, "error: --limit must be positive and --kmax 0 to %d\n", chain::kMaxSticks);
    return 36;
  }
  const std::string src = BETTY_SOURCE_DIR, domain = src + "/domains/betty/domain.pddl";
  if (rejections) return rejections_table(src, domain, limit);
  std::vector<Scenario> scenarios;
  for (const bench::Shipped& s : bench::shipped_scenarios(src))
    scenarios.push_back({s.name, s.problem, s.world});
  const fs::path tmp = scratch_folder();
  auto generate = [&](const chain::Layout& l, int k) {
    scenarios.push_back(write_generated(tmp, l, k));
  };
  for (int k = 1; k <= kmax; ++k) {
    chain::Layout l;
    l.sticks = k;
    generate(l, k);
  }
  if (kmax >= 2) {
    for (chain::Variant v :
         {chain::Variant::kDistractor, chain::Variant::kTooShort, chain::Variant::kWall}) {
      chain::Layout l;
      l.sticks = kmax;
      l.variant = v;
      generate(l, 0);
    }
    // A cage too thin for the reach bounds (one voxel): only the search can rule it out.
    chain::Layout thin;
    thin.sticks = std::min(kmax, 3);
    thin.variant = chain::Variant::kWall;
    thin.blocked = 2;
    thin.cage_wall = 0.005;
    thin.name = "wall-" + std::to_string(thin.sticks) + "-2-thin";
    generate(thin, 0);
  }

  std::printf("1. Scenarios (domains/betty, betty plan's defaults; limit %.0f s, best of %d)\n\n",
              limit, repeat);
  std::printf("%-32s %-11s %8s %8s %6s %7s %8s %8s %8s %8s %9s %5s %9s %6s  %s\n", "scenario",
              "status", "wall [s]", "cpu [s]", "steps", "cost", "expanded", "calls", "hits",
              "relaxed", "plugin[s]", "valid", "motion[s]", "moving", "seed Fig. 1 [s]");
  std::vector<std::pair<int, Run>> chains;
  for (const Scenario& s : scenarios) {
    if (!only.empty() && s.name.find(only) == std::string::npos) continue;
    Run best;
    for (int r = 0; r < repeat; ++r) {
      Run run = plan(domain, s, limit);
      if (r == 0 || run.wall < best.wall) best = run;
    }
    auto seed = kSeed.find(s.name);
    bool solved = best.status == "solved";
    std::printf(
        "%-32s %-11s %8.3f %8.3f %6s %7s %8llu %8llu %8llu %8llu %9.3f %5s %9.3f %6s  %s\n",
        s.name.c_str(), best.status.c_str(), best.wall, best.cpu,
        solved ? std::to_string(best.length).c_str() : "-",
        solved ? std::to_string(best.cost).c_str() : "-",
        static_cast<unsigned long long>(best.expanded), static_cast<unsigned long long>(best.calls),
        static_cast<unsigned long long>(best.hits), static_cast<unsigned long long>(best.relaxed),
        best.plugin_seconds, solved ? (best.valid ? "yes" : "NO") : "-", best.motion_seconds,
        solved ? (std::to_string(best.moving) + "/" + std::to_string(best.length)).c_str() : "-",
        seed == kSeed.end() ? "-" : seed->second.c_str());
    std::fflush(stdout);
    if (s.k > 0) chains.emplace_back(s.k, best);
  }
  std::printf(
      "\nseed Fig. 1 (i7-5700HQ; single instantiation / geometric backtracking): S1 1432.5 / "
      "1011.3,"
      " S2 34.9 / 28.0,\nS3 1264.5 / failed after 1 h, S4 233.3 / 254.7; filled in for "
      "problems/betty/seed-s1..s4.\n");

  if (!chains.empty()) {
    std::printf("\n2. Scaling over k-tool chains\n\n%4s %-11s %8s %8s %6s %8s %10s\n", "k",
                "status", "wall [s]", "cpu [s]", "steps", "expanded", "s per step");
    std::vector<double> logk, k_, logt;
    for (const auto& [k, r] : chains) {
      bool solved = r.status == "solved";
      std::printf("%4d %-11s %8.3f %8.3f %6s %8llu %10s\n", k, r.status.c_str(), r.wall, r.cpu,
                  solved ? std::to_string(r.length).c_str() : "-",
                  static_cast<unsigned long long>(r.expanded),
                  solved
                      ? std::to_string(r.cpu / std::max<size_t>(1, r.length)).substr(0, 6).c_str()
                      : "-");
      if (solved && r.cpu > 0) {
        logk.push_back(std::log(k));
        k_.push_back(k);
        logt.push_back(std::log(r.cpu));
      }
    }
    if (logk.size() >= 3) {
      Fit poly = least_squares(logk, logt), expo = least_squares(k_, logt);
      std::printf(
          "\nfits of the CPU time over the solved chains: t ~ k^%.2f (R^2 %.3f); t ~ %.3f^k "
          "(R^2 %.3f)\n",
          poly.slope, poly.r2, std::exp(expo.slope), expo.r2);
      std::printf("%s\n", poly.r2 >= expo.r2 ? "the power law fits better: polynomial growth in k"
                                             : "the exponential fits better");
    }
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
