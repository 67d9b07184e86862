#include "tools/plan_command.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "attachments/world.h"
#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/search/search.h"
#include "tools/common.h"
#include "tools/exit_codes.h"
#include "tools/limits.h"
#include "tools/render_command.h"
#include "tools/world_plan.h"
#include "validator/validator.h"

namespace betty::cli {

namespace {

bool parse_scaled(const std::string& text, double& value, char default_unit,
                  const std::string& units, const double* scales) {
  if (text.empty()) return false;
  size_t pos = 0;
  double v;
  try {
    v = std::stod(text, &pos);
  } catch (...) {
    return false;
  }
  std::string rest = text.substr(pos);
  char unit = rest.empty() ? default_unit : rest[0];
  if (rest.size() > 1) return false;
  size_t u = units.find(static_cast<char>(std::tolower(unit)));
  if (u == std::string::npos || !(v > 0) || !std::isfinite(v)) return false;
  value = v * scales[u];
  return true;
}

// VmPeak: the largest address space the process had, in KB.
size_t peak_address_space_kb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmPeak:", 0) == 0) return std::stoull(line.substr(7));
  }
  return 0;
}

}  // namespace

bool parse_duration(const std::string& text, double& seconds) {
  static const double scales[] = {1, 60, 3600};
  return parse_scaled(text, seconds, 's', "smh", scales);
}

bool parse_memory(const std::string& text, size_t& bytes) {
  static const double scales[] = {1024.0, 1024.0 * 1024, 1024.0 * 1024 * 1024};
  double v;
  if (!parse_scaled(text, v, 'm', "kmg", scales)) return false;
  bytes = static_cast<size_t>(v);
  return bytes > 0;
}

CLI::App* add_plan_command(CLI::App& app, PlanOptions& o) {
  auto* plan =
      app.add_subcommand("plan", "Find a plan; write it (after validating it) to the plan file");
  plan->add_option("domain", o.domain, "Domain file")->required();
  plan->add_option("problem", o.problem, "Problem file")->required();
  plan->add_option(
      "--search", o.search,
      "astar | wastar | gbfs | lazy_gbfs (default lazy_gbfs: lazy greedy best-first with preferred "
      "operators)");
  plan->add_option(
      "--heuristic", o.heuristic,
      "blind | goalcount | hmax | hadd | ff | lmcut | lmcut-alt | lmcount; lazy_gbfs takes a "
      "comma-separated list whose heuristics alternate (default: lmcut with attachments, else "
      "ff,lmcount for lazy_gbfs, ff "
      "for gbfs and wastar, lmcut for astar)");
  plan->add_option(
      "--recheck", o.recheck,
      "astar | wastar | gbfs: a second heuristic asked for each state about to be expanded, the "
      "larger value counting, or none (default: lmcut-alt for astar with lmcut, else none)");
  plan->add_option(
          "--recheck-sample", o.recheck_sample,
          "With --recheck: after this many rechecks, keep only the heuristic that was never the "
          "smaller, if one was (0: keep both; default 1000)")
      ->check([](const std::string& v) -> std::string {
        return v.find('-') == std::string::npos ? "" : "a count, 0 or more";
      });
  plan->add_flag("--no-deferred", o.no_deferred,
                 "astar with lmcut: evaluate every generated state at once, instead of giving it "
                 "the bound its parent's landmarks imply until it is about to be expanded");
  plan->add_option("--rejections", o.rejections,
                   "With attachments, after the transition check rejects a step: learn (the "
                   "default; the next searches also leave out the steps a plugin knows it would "
                   "reject for the same reason) | exact (forbid only the rejected steps)")
      ->check(CLI::IsMember({"learn", "exact"}));
  plan->add_option("--weight", o.weight, "Weight of wastar (default 2)");
  plan->add_option(
      "--heuristic-costs", o.heuristic_costs,
      "normal | one | plusone: costs the heuristic sees (default: one for greedy searches, normal "
      "otherwise)");
  plan->add_flag("--no-preferred", o.no_preferred,
                 "Do not use preferred operators in greedy search");
  plan->add_option("--plan-file", o.plan_file, "Where the plan goes (default sas_plan)");
  plan->add_option("--world-plan", o.world_plan,
                   "With attachments: write the geometric plan (the world before every step and "
                   "after the last, as the plugins describe them) to this JSON file");
  plan->add_option("--render", o.render,
                   "With attachments: draw the plan into this directory, a storyboard (one SVG, "
                   "and PNG, per step) and a 3-D viewer page (docs/pictures.md)");
  plan->add_option("--time-limit", o.time_limit,
                   "Wall-clock limit for the whole run, wherever the time goes (plugin calls "
                   "included): 30, 30s, 5m, 1h; exit 23");
  plan->add_option("--memory-limit", o.memory_limit,
                   "Memory limit, counted as address space (docs/cli.md): 512 (MiB), 512M, 2G; "
                   "exit 22");
  plan->add_flag("--quiet", o.quiet, "No progress lines on stderr");
  add_plugin_options(plan, o.plugins);
  return plan;
}

int run_plan(const PlanOptions& o) {
  // However the run ends, the watchdog must not fire after it (tools/limits.h).
  struct Disarm {
    ~Disarm() { limits::Watchdog::disarm(); }
  } disarm_at_return;
  auto t0 = std::chrono::steady_clock::now();
  auto since_start = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  planner::SearchOptions so;
  if (o.search == "astar") {
    so.algorithm = planner::SearchAlgorithm::kAStar;
  } else if (o.search == "wastar") {
    so.algorithm = planner::SearchAlgorithm::kWeightedAStar;
  } else if (o.search == "gbfs") {
    so.algorithm = planner::SearchAlgorithm::kEagerGreedy;
  } else if (o.search == "lazy_gbfs") {
    so.algorithm = planner::SearchAlgorithm::kLazyGreedy;
  } else {
    std::cerr << "error: unknown search '" << o.search
              << "' (known: astar, wastar, gbfs, lazy_gbfs)\n";
    return exit_code::kUsageError;
  }
  bool greedy = so.algorithm == planner::SearchAlgorithm::kEagerGreedy ||
                so.algorithm == planner::SearchAlgorithm::kLazyGreedy;
  std::string heuristics = !o.heuristic.empty()                                    ? o.heuristic
                           : so.algorithm == planner::SearchAlgorithm::kAStar      ? "lmcut"
                           : so.algorithm == planner::SearchAlgorithm::kLazyGreedy ? "ff,lmcount"
                                                                                   : "ff";
  for (size_t start = 0; start <= heuristics.size();) {
    size_t comma = heuristics.find(',', start);
    std::string name =
        heuristics.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (start == 0) {
      so.heuristic = name;
    } else {
      so.secondary_heuristics.push_back(name);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (o.recheck.empty()) {
    // A* with LM-cut asks both tie-breakings (docs/search.md): never more expansions, and the
    // recheck sample drops the second where it adds nothing.
    if (so.algorithm == planner::SearchAlgorithm::kAStar && so.heuristic == "lmcut" &&
        so.secondary_heuristics.empty()) {
      so.recheck_heuristic = "lmcut-alt";
    }
  } else if (o.recheck != "none") {
    so.recheck_heuristic = o.recheck;
  }
  so.recheck_sample = o.recheck_sample;
  so.deferred_evaluation = !o.no_deferred;
  so.learn_rejections = o.rejections == "learn";
  so.weight = o.weight;
  so.preferred_operators = !o.no_preferred;
  std::string costs = !o.heuristic_costs.empty() ? o.heuristic_costs : greedy ? "one" : "normal";
  if (costs == "normal") {
    so.heuristic_cost_type = planner::CostType::kNormal;
  } else if (costs == "one") {
    so.heuristic_cost_type = planner::CostType::kOne;
  } else if (costs == "plusone") {
    so.heuristic_cost_type = planner::CostType::kPlusOne;
  } else {
    std::cerr << "error: --heuristic-costs takes normal, one or plusone, not '" << costs << "'\n";
    return exit_code::kUsageError;
  }
  double time_limit = std::numeric_limits<double>::infinity();
  if (!o.time_limit.empty() && !parse_duration(o.time_limit, time_limit)) {
    std::cerr << "error: --time-limit '" << o.time_limit
              << "' is not a positive duration (e.g. 30, 30s, 5m)\n";
    return exit_code::kUsageError;
  }
  size_t memory_limit = 0;
  if (!o.memory_limit.empty() && !parse_memory(o.memory_limit, memory_limit)) {
    std::cerr << "error: --memory-limit '" << o.memory_limit
              << "' is not a positive size (e.g. 512M, 2G)\n";
    return exit_code::kUsageError;
  }
  so.time_limit_seconds = time_limit;
  so.memory_limit_bytes = memory_limit;
  if (std::string why = planner::check_options(so); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return exit_code::kUsageError;
  }
  // The limits hold for the whole run (tools/limits.h): a watchdog ends the process shortly after
  // the deadline wherever the time goes, and the address space is capped at the memory limit (plus
  // what is mapped but not resident at start).
  if (std::isfinite(time_limit)) {
    limits::Watchdog::start(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(time_limit)));
  }
  limits::Watchdog::phase("parsing");
  size_t memory_allowance = 0;
  if (memory_limit) {
    memory_allowance = limits::set_memory_ceiling(memory_limit);
    size_t allowance = memory_allowance;
    if (!o.quiet) {
      std::fprintf(stderr, "memory limit: %.1f MiB (address space capped at %.1f MiB: %s)\n",
                   memory_limit / 1048576.0, (memory_limit + allowance) / 1048576.0,
                   allowance ? "the limit plus the program's mapped but non-resident pages"
                             : "not capped; only the search checks its resident size");
    }
  }

  // Refuse an unwritable plan file now rather than after a long search. A regular (or new) plan
  // file is written to a temporary file beside it and renamed into place, so that it is never
  // left half-written; anything else (/dev/null, a pipe) is written directly.
  std::filesystem::path plan_path(o.plan_file);
  bool plan_via_rename = true;
  {
    std::filesystem::path dir =
        plan_path.has_parent_path() ? plan_path.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    std::filesystem::file_status st = std::filesystem::status(plan_path, ec);
    bool exists = std::filesystem::exists(st);
    plan_via_rename = !exists || std::filesystem::is_regular_file(st);
    bool dir_writable = std::filesystem::is_directory(dir, ec) && ::access(dir.c_str(), W_OK) == 0;
    bool writable =
        !std::filesystem::is_directory(st) &&
        (plan_via_rename ? dir_writable && (!exists || ::access(plan_path.c_str(), W_OK) == 0)
                         : ::access(plan_path.c_str(), W_OK) == 0);
    if (!writable) {
      std::cerr << "error: cannot write the plan file " << o.plan_file << "\n";
      return exit_code::kUsageError;
    }
  }

  if (std::string why; !o.render.empty() && !prepare_output_directory(o.render, why)) {
    std::cerr << "error: --render: " << why << "\n";
    return exit_code::kUsageError;
  }

  pddl::Domain d = pddl::parse_domain_file(o.domain);
  pddl::Problem p = pddl::parse_problem_file(o.problem, d);
  print_warnings(d, &p);
  planner::GroundingStats gs;
  limits::Watchdog::phase("grounding");
  planner::Task task = planner::ground(d, p, &gs);
  if (!o.quiet) {
    std::fprintf(stderr, "grounded: %zu facts, %zu operators, %zu axioms in %.3f s\n",
                 task.num_facts(), task.operators.size(), task.axioms.size(), gs.seconds);
  }
  limits::Watchdog::phase("starting the plugins");
  std::string usage_error;
  std::unique_ptr<attachments::PluginWorld> world = make_world(d, p, o.plugins, usage_error);
  if (!usage_error.empty()) {
    std::cerr << "error: " << usage_error << "\n";
    return exit_code::kUsageError;
  }
  if (world) {
    if (!o.quiet) {
      std::fprintf(stderr, "attachments: %zu attached facts, %zu plugin(s)\n",
                   task.num_attached_facts, d.plugins.size());
    }
    so.world = world.get();
    // With attachments the default heuristic is LM-cut, whatever the search (docs/search.md):
    // plugin calls cost far more than a heuristic evaluation, so the better-informed heuristic
    // pays for itself (on problems/betty/two-sticks h_FF finds no plan in 60 s), and LM-cut sees
    // negative preconditions where h_FF drops them.
    if (o.heuristic.empty()) {
      so.heuristic = "lmcut";
      so.secondary_heuristics.clear();
    }
  }
  if (since_start() > time_limit) {
    std::fprintf(stderr, "out of time while grounding\n");
    return exit_code::kOutOfTime;
  }
  so.time_limit_seconds = time_limit - since_start();
  if (!o.quiet) {
    so.progress = &std::cerr;
    // The heuristics the search uses (with attachments the default differs from the one parsed).
    std::string used = so.heuristic;
    for (const std::string& h : so.secondary_heuristics) used += "," + h;
    std::fprintf(stderr, "search: %s with %s%s%s (heuristic costs: %s)\n", o.search.c_str(),
                 used.c_str(), so.recheck_heuristic.empty() ? "" : ", rechecked with ",
                 so.recheck_heuristic.c_str(), costs.c_str());
  }

  limits::Watchdog::phase("search (with its heuristics and plugin calls)");
  planner::SearchResult r = planner::search(task, so);
  limits::Watchdog::phase("the report of the search");
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  const auto& st = r.stats;
  std::printf(
      "expanded: %llu\nevaluated: %llu\ngenerated: %llu\nreopened: %llu\ndead ends: %llu\n",
      static_cast<unsigned long long>(st.expanded), static_cast<unsigned long long>(st.evaluated),
      static_cast<unsigned long long>(st.generated), static_cast<unsigned long long>(st.reopened),
      static_cast<unsigned long long>(st.dead_ends));
  std::printf("initial h: %lld\n", static_cast<long long>(st.initial_h));
  if (!so.recheck_heuristic.empty()) {
    std::printf("rechecked: %llu (raised %llu, lower %llu; %llu not asked: their value was h+)\n",
                static_cast<unsigned long long>(st.rechecked),
                static_cast<unsigned long long>(st.raised),
                static_cast<unsigned long long>(st.recheck_lower),
                static_cast<unsigned long long>(st.recheck_skipped));
    using Choice = planner::SearchStatistics::RecheckChoice;
    if (st.recheck_choice == Choice::kPair) {
      std::printf("recheck choice: both heuristics\n");
    } else {
      std::printf("recheck choice: %s alone after %llu expansions\n",
                  st.recheck_choice == Choice::kRecheckAlone ? so.recheck_heuristic.c_str()
                                                             : so.heuristic.c_str(),
                  static_cast<unsigned long long>(st.recheck_choice_expanded));
    }
  }
  if (st.deferred > 0) {
    std::printf("deferred: %llu (evaluated when about to be expanded; %llu then went back)\n",
                static_cast<unsigned long long>(st.deferred),
                static_cast<unsigned long long>(st.deferred_raised));
  }
  if (so.algorithm == planner::SearchAlgorithm::kAStar) {
    std::printf("expanded until last jump: %llu\n",
                static_cast<unsigned long long>(st.expanded_until_last_jump));
  }
  std::printf("states: %zu\nsearch time: %.3f s\ntotal time: %.3f s\npeak memory: %ld KB\n",
              st.states, st.search_seconds, since_start(), ru.ru_maxrss);
  if (memory_limit) {
    std::printf("peak address space: %zu KB (capped at %zu KB)\n", peak_address_space_kb(),
                (memory_limit + memory_allowance) >> 10);
  }
  if (world) {
    std::printf(
        "searches: %llu\nrejected transitions: %llu\nknown rejections: %llu (of %llu asked)\n"
        "worlds: %zu\n",
        static_cast<unsigned long long>(st.searches),
        static_cast<unsigned long long>(st.rejected_transitions),
        static_cast<unsigned long long>(st.known_rejections),
        static_cast<unsigned long long>(st.asked_rejections), world->num_worlds());
    if (st.raised_transitions > 0) {
      std::printf("costed transitions: %llu (%llu dearer than their outcomes said)\n",
                  static_cast<unsigned long long>(st.costed_transitions),
                  static_cast<unsigned long long>(st.raised_transitions));
    }
    for (const std::string& why : r.rejections) std::printf("rejected: %s\n", why.c_str());
    if (o.plugins.stats) world->print_stats(std::cout);
  }

  switch (r.status) {
    case planner::SearchStatus::kSolved:
      break;
    case planner::SearchStatus::kUnsolvable:
      if (st.rejected_transitions > 0) {
        std::printf(
            "result: unsolvable with the %llu rejected transition(s) forbidden (and %llu known "
            "rejection(s); the search space was exhausted; without them forbidden there were "
            "plans, which the transition check rejected)\n",
            static_cast<unsigned long long>(st.rejected_transitions),
            static_cast<unsigned long long>(st.known_rejections));
      } else {
        std::printf("result: unsolvable (%s)\n",
                    task.goal_unreachable ? "the goal can never hold: proved while grounding"
                                          : "the search space was exhausted");
      }
      return exit_code::kUnsolvable;
    case planner::SearchStatus::kUnsolvedIncomplete:
      std::printf("result: no plan found (incomplete search)\n");
      return exit_code::kUnsolvedIncomplete;
    case planner::SearchStatus::kOutOfTime:
      std::printf("result: out of time\n");
      return exit_code::kOutOfTime;
    case planner::SearchStatus::kOutOfMemory:
      std::printf("result: out of memory\n");
      return exit_code::kOutOfMemory;
  }

  // Validate against the lifted task before anything is written.
  limits::Watchdog::phase("validating the plan");
  std::string text;
  for (uint32_t op : r.plan) text += task.operator_name(op) + "\n";
  const validator::Plan vp = validator::parse_plan(text, o.plan_file);
  validator::Result vr = validator::validate(d, p, vp, world.get(), world ? &r.worlds : nullptr);
  if (!vr.valid || vr.cost != r.cost) {
    std::cerr << "critical error: the plan found does not validate ("
              << (vr.valid ? "cost differs: " + std::to_string(vr.cost) + " validated, " +
                                 std::to_string(r.cost) + " found"
                           : vr.message)
              << "); nothing written\n";
    return exit_code::kCriticalError;
  }
  text += "; cost = " + std::to_string(r.cost) +
          (vr.unit_cost ? " (unit cost)\n" : " (general cost)\n");
  // The plugins' word on each step (ABI version 5): the motion that realises it, or why there is
  // none (the geometry plugin's motion=plan, its default, accepts such steps and says so here).
  std::vector<std::string> trajectories, blocked;
  if (world) {
    limits::Watchdog::phase("planning the motions between the worlds");
    size_t explained = 0;
    for (size_t i = 0; i < r.plan.size(); ++i) {
      const planner::Operator& op = task.operators[r.plan[i]];
      attachments::PluginWorld::Explanation e =
          world->explain(op.action, op.args, r.worlds[i], r.worlds[i + 1]);
      trajectories.push_back(e.trajectory);
      std::string why;
      for (const std::string& reason : e.reasons) why += (why.empty() ? "" : "; ") + reason;
      blocked.push_back(why);
      if (!e.trajectory.empty() || !why.empty()) ++explained;
      if (!why.empty())
        std::fprintf(stderr, "warning: step %zu %s: %s\n", i + 1,
                     task.operator_name(r.plan[i]).c_str(), why.c_str());
    }
    size_t without = std::count_if(blocked.begin(), blocked.end(),
                                   [](const std::string& b) { return !b.empty(); });
    if (explained > 0 && !o.quiet)
      std::fprintf(stderr, "motion: %zu of %zu step(s) with a collision-free motion%s\n",
                   r.plan.size() - without, r.plan.size(),
                   without ? " (the others above: the plan holds at its poses only; "
                             "--plugin-option geometry:motion=require searches for motions)"
                           : "");
  }
  limits::Watchdog::phase("writing the plan");
  std::string written = o.plan_file;
  if (plan_via_rename) {
    written = (plan_path.has_parent_path() ? plan_path.parent_path().string() + "/" : "") + "." +
              plan_path.filename().string() + ".betty-" + std::to_string(::getpid()) + ".tmp";
    limits::Watchdog::temporary_file(written.c_str());
  } else {
    limits::Watchdog::disarm();
  }
  std::ofstream out(written);
  out << text;
  out.close();
  bool ok = static_cast<bool>(out);
  if (plan_via_rename) {
    limits::Watchdog::disarm();  // in time: the plan goes into place, whatever the clock says now
    std::error_code ec;
    if (ok) std::filesystem::rename(written, plan_path, ec);
    if (!ok || ec) std::filesystem::remove(written, ec);
    ok = ok && !ec;
  }
  if (!ok) {
    std::cerr << "error: cannot write the plan to " << o.plan_file << "\n";
    return exit_code::kCriticalError;
  }
  if ((!o.world_plan.empty() || !o.render.empty()) && !world) {
    std::cerr << "warning: --world-plan/--render: the domain has no attachments, no world plan "
                 "written and nothing drawn\n";
  } else if (!o.world_plan.empty() || !o.render.empty()) {
    std::vector<std::string> actions;
    for (uint32_t op : r.plan) actions.push_back(task.operator_name(op));
    std::string json = world_plan_json(o.domain, o.problem, r.cost, actions, *world, r.worlds,
                                       trajectories, blocked);
    if (!o.world_plan.empty()) {
      std::ofstream wp(o.world_plan);
      wp << json;
      wp.close();
      if (!wp) {
        std::cerr << "error: cannot write the world plan to " << o.world_plan << "\n";
        return exit_code::kCriticalError;
      }
      std::printf("world plan: %zu worlds written to %s\n", r.worlds.size(), o.world_plan.c_str());
    }
    if (!o.render.empty()) {
      std::string name = o.world_plan.empty() ? "the world plan of " + o.plan_file : o.world_plan;
      if (int rc = render_world_plan(json, name, o.render, 1000, true); rc != 0) return rc;
    }
  }
  std::printf(
      "plan length: %zu\nplan cost: %lld\nresult: solved, plan validated and written to %s\n",
      r.plan.size(), static_cast<long long>(r.cost), o.plan_file.c_str());
  return exit_code::kSuccess;
}

}  // namespace betty::cli
