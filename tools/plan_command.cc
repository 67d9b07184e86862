#include "tools/plan_command.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "attachments/plugin_world.h"
#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/heuristics/heuristic.h"
#include "planner/search/algorithms.h"
#include "planner/search/anytime.h"
#include "planner/search/defaults.h"
#include "planner/search/search.h"
#include "tools/common.h"
#include "tools/exit_codes.h"
#include "tools/limits.h"
#include "tools/render_command.h"
#include "tools/simulate_command.h"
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
  plan->add_option("--search", o.search,
                   planner::algorithm_names() +
                       " (default lazy_gbfs: lazy greedy best-first with preferred operators)");
  // The defaults per algorithm, from the table of algorithms (planner/search/algorithms.cc).
  std::string defaults;
  for (const planner::AlgorithmInfo& a : planner::algorithms())
    defaults += std::string(defaults.empty() ? "" : ", ") + a.default_heuristics + " for " + a.name;
  plan->add_option("--heuristic", o.heuristic,
                   planner::heuristic_names() +
                       "; the lazy searches take a comma-separated list whose heuristics "
                       "alternate (default: lmcut with attachments, else " +
                       defaults + ")");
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
  plan->add_option("--weight", o.weight, "Weight of wastar and lazy_wastar (default 2)");
  plan->add_option(
      "--heuristic-costs", o.heuristic_costs,
      "normal | one | plusone: costs the heuristic sees (default: one for greedy searches, normal "
      "otherwise)");
  plan->add_flag("--anytime", o.anytime,
                 "After the first plan, keep looking for cheaper ones until the time limit (lazy "
                 "weighted A* with weights 5, 3, 2, 1, pruned at the best cost); each plan goes to "
                 "PLAN_FILE.1, PLAN_FILE.2, ... (without semantic attachments)");
  plan->add_flag("--no-preferred", o.no_preferred,
                 "Do not use preferred operators in lazy greedy search");
  plan->add_flag("--no-plan-reduction", o.no_plan_reduction,
                 "Keep the steps the rest of the plan does not need (by default each plan found "
                 "loses them, without semantic attachments)");
  plan->add_option("--neighbourhood-states", o.neighbourhood_states,
                   "After the plan reduction, search the states around the plan for a cheaper "
                   "one, generating at most N states (auto, the default: 200 per state the search "
                   "expanded, from 100000 to 1000000; 0: no such search; not for astar, whose "
                   "plans are optimal; off with --no-plan-reduction)")
      ->check([](const std::string& v) -> std::string {
        if (v == "auto") return "";
        if (v.empty() || v.size() > 18 || v.find_first_not_of("0123456789") != std::string::npos)
          return "auto or a count, 0 or more";
        return "";
      });
  plan->add_option("--plan-file", o.plan_file, "Where the plan goes (default sas_plan)");
  plan->add_option("--world-plan", o.world_plan,
                   "With attachments: write the geometric plan (the world before every step and "
                   "after the last, as the plugins describe them) to this JSON file");
  plan->add_option("--render", o.render,
                   "With attachments: draw the plan into this directory, a storyboard (one SVG, "
                   "and PNG, per step) and a 3-D viewer page (docs/pictures.md)");
  plan->add_flag("--simulate", o.simulate,
                 "With attachments: replay the plan found in the plugins' simulation (betty "
                 "simulate: the geometry plugin in MuJoCo) and print where every body ends "
                 "against the plan; with --world-plan the simulated worlds are written beside "
                 "the planned ones, with --render their pictures go to DIR/simulated");
  plan->add_option("--tolerance-mm", o.tolerance_mm,
                   "--simulate: how far (mm) a body may end from its planned pose (default 5)")
      ->check(CLI::Range(0.0, 1e6));
  plan->add_option("--tolerance-deg", o.tolerance_deg,
                   "--simulate: how far (degrees) a body may end turned (default 5)")
      ->check(CLI::Range(0.0, 180.0));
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

namespace {

// The search's configuration from the command line: names turned into enums, and the defaults
// of planner/search/defaults.h where a value is not given (the heuristics as without
// attachments: finish_configuration() knows whether there are any). Returns a usage error or "".
std::string configure(const PlanOptions& o, planner::SearchOptions& so) {
  const planner::AlgorithmInfo* algorithm = planner::algorithm_named(o.search);
  if (!algorithm)
    return "unknown search '" + o.search + "' (known: " + planner::algorithm_names() + ")";
  so.algorithm = algorithm->algorithm;
  planner::set_heuristics(
      so, o.heuristic.empty() ? planner::default_heuristics(so.algorithm, false) : o.heuristic);
  so.recheck_heuristic = o.recheck.empty()     ? planner::default_recheck(so)
                         : o.recheck == "none" ? ""
                                               : o.recheck;
  so.recheck_sample = o.recheck_sample;
  so.deferred_evaluation = !o.no_deferred;
  so.learn_rejections = o.rejections == "learn";
  so.weight = o.weight;
  so.preferred_operators = !o.no_preferred;
  so.reduce_plan = !o.no_plan_reduction;
  so.neighbourhood_states = o.neighbourhood_states == "auto" ? planner::kNeighbourhoodAuto
                                                             : std::stoull(o.neighbourhood_states);
  if (o.heuristic_costs.empty()) {
    so.heuristic_cost_type = planner::default_heuristic_costs(so.algorithm);
  } else if (auto costs = planner::cost_type_named(o.heuristic_costs)) {
    so.heuristic_cost_type = *costs;
  } else {
    return "--heuristic-costs takes normal, one or plusone, not '" + o.heuristic_costs + "'";
  }
  so.time_limit_seconds = std::numeric_limits<double>::infinity();
  if (!o.time_limit.empty() && !parse_duration(o.time_limit, so.time_limit_seconds))
    return "--time-limit '" + o.time_limit + "' is not a positive duration (e.g. 30, 30s, 5m)";
  so.memory_limit_bytes = 0;
  if (!o.memory_limit.empty() && !parse_memory(o.memory_limit, so.memory_limit_bytes))
    return "--memory-limit '" + o.memory_limit + "' is not a positive size (e.g. 512M, 2G)";
  return planner::check_options(so);
}

// With attachments the default heuristics are other ones (planner::default_heuristics), and
// with them the default recheck.
void finish_configuration(const PlanOptions& o, planner::SearchOptions& so, bool attachments) {
  if (!attachments || !o.heuristic.empty()) return;
  planner::set_heuristics(so, planner::default_heuristics(so.algorithm, true));
  if (o.recheck.empty()) so.recheck_heuristic = planner::default_recheck(so);
}

// The limits hold for the whole run (tools/limits.h): a watchdog ends the process shortly after
// the deadline wherever the time goes, and the address space is capped at the memory limit (plus
// what is mapped but not resident at start: the allowance, returned).
size_t start_limits(const planner::SearchOptions& so, std::chrono::steady_clock::time_point t0,
                    bool quiet) {
  if (std::isfinite(so.time_limit_seconds)) {
    limits::Watchdog::start(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(so.time_limit_seconds)));
  }
  limits::Watchdog::phase("parsing");
  if (!so.memory_limit_bytes) return 0;
  const size_t allowance = limits::set_memory_ceiling(so.memory_limit_bytes);
  if (!quiet) {
    std::fprintf(stderr, "memory limit: %.1f MiB (address space capped at %.1f MiB: %s)\n",
                 so.memory_limit_bytes / 1048576.0, (so.memory_limit_bytes + allowance) / 1048576.0,
                 allowance ? "the limit plus the program's mapped but non-resident pages"
                           : "not capped; only the search checks its resident size");
  }
  return allowance;
}

// Validates the plan found against the lifted task, along the worlds the search went through;
// its text (with the cost line) in `text`. False, said on stderr, if it does not validate or its
// cost differs: nothing may then be written.
bool validate_found(const pddl::Domain& d, const pddl::Problem& p, const planner::Task& task,
                    const planner::SearchResult& r, attachments::PluginWorld* world,
                    const std::string& plan_file, std::string& text) {
  text.clear();
  for (uint32_t op : r.plan) text += task.operator_name(op) + "\n";
  const validator::Plan vp = validator::parse_plan(text, plan_file);
  validator::Result vr = validator::validate(d, p, vp, world, world ? &r.worlds : nullptr);
  if (!vr.valid || vr.cost != r.cost) {
    std::cerr << "critical error: the plan found does not validate ("
              << (vr.valid ? "cost differs: " + std::to_string(vr.cost) + " validated, " +
                                 std::to_string(r.cost) + " found"
                           : vr.message)
              << "); nothing written\n";
    return false;
  }
  text += "; cost = " + std::to_string(r.cost) +
          (vr.unit_cost ? " (unit cost)\n" : " (general cost)\n");
  return true;
}

// Where the plan goes: a regular (or new) plan file is written to a temporary file beside it and
// renamed into place, so that it is never left half-written; anything else (/dev/null, a pipe)
// is written directly.
struct PlanFile {
  std::string name;
  std::filesystem::path path;
  bool via_rename = true;
};

// Refuses an unwritable plan file now rather than after a long search.
bool check_plan_file(const std::string& name, PlanFile& out) {
  out.name = name;
  out.path = name;
  std::filesystem::path dir =
      out.path.has_parent_path() ? out.path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::file_status st = std::filesystem::status(out.path, ec);
  bool exists = std::filesystem::exists(st);
  out.via_rename = !exists || std::filesystem::is_regular_file(st);
  bool dir_writable = std::filesystem::is_directory(dir, ec) && ::access(dir.c_str(), W_OK) == 0;
  return !std::filesystem::is_directory(st) &&
         (out.via_rename ? dir_writable && (!exists || ::access(out.path.c_str(), W_OK) == 0)
                         : ::access(out.path.c_str(), W_OK) == 0);
}

// Writes the plan (the watchdog removes a temporary file it interrupts); false if it could not.
bool write_plan(const PlanFile& file, const std::string& text) {
  std::string written = file.name;
  if (file.via_rename) {
    written = (file.path.has_parent_path() ? file.path.parent_path().string() + "/" : "") + "." +
              file.path.filename().string() + ".betty-" + std::to_string(::getpid()) + ".tmp";
    limits::Watchdog::temporary_file(written.c_str());
  } else {
    limits::Watchdog::disarm();
  }
  std::ofstream out(written);
  out << text;
  out.close();
  bool ok = static_cast<bool>(out);
  if (file.via_rename) {
    limits::Watchdog::disarm();  // in time: the plan goes into place, whatever the clock says now
    std::error_code ec;
    if (ok) std::filesystem::rename(written, file.path, ec);
    if (!ok || ec) std::filesystem::remove(written, ec);
    ok = ok && !ec;
  }
  return ok;
}

// The search's report on stdout: its counts and times, and the refinement's.
void print_report(const planner::SearchResult& r, const planner::SearchOptions& so,
                  const attachments::PluginWorld* world, bool plugin_stats) {
  planner::print_search_statistics(stdout, r.stats, so);
  std::printf("states: %zu\nstate size: %zu bytes (%zu unpacked)\n", r.stats.states,
              r.stats.state_bytes, r.stats.unpacked_state_bytes);
  std::printf("search time: %.3f s\n", r.stats.search_seconds);
  if (world) {
    planner::print_refinement_statistics(stdout, r, world->num_worlds());
    if (plugin_stats) world->print_stats(std::cout);
  }
}

// The whole run's time and memory, taken last (after validation, motions and pictures).
void print_totals(const planner::SearchOptions& so, double total_seconds, size_t memory_allowance) {
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  std::printf("total time: %.3f s\npeak memory: %ld KB\n", total_seconds, ru.ru_maxrss);
  if (so.memory_limit_bytes) {
    std::printf("peak address space: %zu KB (capped at %zu KB)\n", peak_address_space_kb(),
                (so.memory_limit_bytes + memory_allowance) >> 10);
  }
}

// The result line of a search that found no plan, and its exit code.
int report_no_plan(const planner::SearchResult& r, const planner::Task& task) {
  const planner::SearchStatistics& st = r.stats;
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
        const std::string why =
            task.goal_unreachable ? "the goal can never hold: proved while grounding"
            : st.goal_pairs_unreachable
                ? "two goal facts can never hold together: proved by pairwise reachability from "
                  "the initial state"
            : !r.dead_end.empty() ? "the initial state is a dead end: " + r.dead_end
                                  : "the search space was exhausted";
        std::printf("result: unsolvable (%s)\n", why.c_str());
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
  return exit_code::kCriticalError;  // (not reached: a solved search has a plan)
}

// The plugins' word on each step (ABI version 5): the motion that realises it, or why there is
// none (the geometry plugin's motion=plan, its default, accepts such steps and says so here).
// A step's motion may take this long (the geometry plugin's sampled try gives up after 2 s, the
// tries before it take less): with less of the time limit left, the motions of the remaining
// steps are not planned, so that the plan found is still written.
constexpr double kMotionReserveSeconds = 3.0;

void explain_steps(const planner::SearchResult& r, const planner::Task& task,
                   attachments::PluginWorld& world, bool quiet, double seconds_left_at_start,
                   const std::function<double()>& elapsed, std::vector<std::string>& trajectories,
                   std::vector<std::string>& blocked) {
  size_t explained = 0;
  for (size_t i = 0; i < r.plan.size(); ++i) {
    if (seconds_left_at_start - elapsed() < kMotionReserveSeconds) {
      std::fprintf(stderr,
                   "warning: the motions of steps %zu to %zu are not planned: less than %.0f s of "
                   "the time limit is left\n",
                   i + 1, r.plan.size(), kMotionReserveSeconds);
      for (; i < r.plan.size(); ++i) {
        trajectories.emplace_back();
        blocked.push_back("not planned: the time limit was near");
      }
      break;
    }
    const planner::Operator& op = task.operators[r.plan[i]];
    attachments::PluginWorld::Explanation e =
        world.explain(op.action, op.args, r.worlds[i], r.worlds[i + 1]);
    trajectories.push_back(e.trajectory);
    std::string why;
    for (const std::string& reason : e.reasons) why += (why.empty() ? "" : "; ") + reason;
    blocked.push_back(why);
    if (!e.trajectory.empty() || !why.empty()) ++explained;
    if (!why.empty())
      std::fprintf(stderr, "warning: step %zu %s: %s\n", i + 1,
                   task.operator_name(r.plan[i]).c_str(), why.c_str());
    for (const std::string& note : e.notes)
      if (!quiet)
        std::fprintf(stderr, "note: step %zu %s: %s\n", i + 1,
                     task.operator_name(r.plan[i]).c_str(), note.c_str());
  }
  size_t without = std::count_if(blocked.begin(), blocked.end(),
                                 [](const std::string& b) { return !b.empty(); });
  if (explained > 0 && !quiet)
    std::fprintf(stderr, "motion: %zu of %zu step(s) with a collision-free motion%s\n",
                 r.plan.size() - without, r.plan.size(),
                 without ? " (the others above: the plan holds at its poses only; "
                           "--plugin-option geometry:motion=require searches for motions)"
                         : "");
}

// --world-plan and --render: the world of every step as JSON, and its pictures.
int write_world_outputs(const PlanOptions& o, const planner::SearchResult& r,
                        const planner::Task& task, attachments::PluginWorld* world,
                        const std::vector<std::string>& trajectories,
                        const std::vector<std::string>& blocked) {
  if (o.world_plan.empty() && o.render.empty()) return exit_code::kSuccess;
  if (!world) {
    std::cerr << "warning: --world-plan/--render: the domain has no attachments, no world plan "
                 "written and nothing drawn\n";
    return exit_code::kSuccess;
  }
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
    return render_world_plan(json, name, o.render, 1000, true);
  }
  return exit_code::kSuccess;
}

// The grounded task, with its counts on stderr unless `quiet`.
planner::Task ground_task(const pddl::Domain& d, const pddl::Problem& p, bool quiet) {
  planner::GroundingStats gs;
  planner::Task task = planner::ground(d, p, &gs);
  if (!quiet) {
    std::fprintf(stderr, "grounded: %zu facts, %zu operators, %zu axioms in %.3f s\n",
                 task.num_facts(), task.operators.size(), task.axioms.size(), gs.seconds);
  }
  return task;
}

// "search: ALGORITHM with HEURISTICS ..." on stderr, and the progress lines after it.
void announce_search(const std::string& search, planner::SearchOptions& so) {
  so.progress = &std::cerr;
  std::fprintf(stderr, "search: %s with %s%s%s (heuristic costs: %s)\n", search.c_str(),
               planner::heuristics_of(so).c_str(),
               so.recheck_heuristic.empty() ? "" : ", rechecked with ",
               so.recheck_heuristic.c_str(), planner::cost_type_name(so.heuristic_cost_type));
}

// --anytime: every plan found is validated and written to PLAN_FILE.k as soon as it is found
// (the search goes on meanwhile); the report is the cheapest plan's, with the counts of all
// searches.
template <typename SinceStart>
int run_anytime(const PlanOptions& o, const pddl::Domain& d, const pddl::Problem& p,
                const planner::Task& task, const planner::SearchOptions& so,
                const SinceStart& since_start, size_t memory_allowance) {
  std::vector<std::string> written;
  bool failed = false;
  auto on_plan = [&](const planner::SearchResult& r, size_t k) {
    limits::Watchdog::phase("validating and writing an anytime plan");
    const std::string name = o.plan_file + "." + std::to_string(k);
    std::string text;
    PlanFile file;
    if (!validate_found(d, p, task, r, nullptr, name, text)) {
      failed = true;
      return false;
    }
    if (!check_plan_file(name, file) || !write_plan(file, text)) {
      std::cerr << "error: cannot write the plan to " << name << "\n";
      failed = true;
      return false;
    }
    written.push_back(name);
    if (!o.quiet) {
      std::fprintf(stderr, "[t=%.2fs] plan %zu: cost %lld, %zu steps, written to %s\n",
                   since_start(), k, static_cast<long long>(r.cost), r.plan.size(), name.c_str());
    }
    limits::Watchdog::phase("anytime search (with its heuristics)");
    return true;
  };
  limits::Watchdog::phase("anytime search (with its heuristics)");
  const planner::AnytimeOptions anytime;  // (not AnytimeOptions{}: GCC 12 fails on that here)
  planner::AnytimeResult a = planner::anytime_search(task, so, anytime, on_plan);
  limits::Watchdog::phase("the report of the search");
  planner::SearchResult& best = a.best;
  best.stats = a.total;
  print_report(best, so, nullptr, o.plugins.stats);
  print_totals(so, since_start(), memory_allowance);
  if (failed) return exit_code::kCriticalError;
  if (best.status != planner::SearchStatus::kSolved) return report_no_plan(best, task);
  std::printf("anytime searches: %zu\nplans: %zu\ncheapest proved optimal: %s\n", a.searches,
              a.plans, a.proved_optimal ? "yes" : "no");
  std::printf("plan length: %zu\nplan cost: %lld\n", best.plan.size(),
              static_cast<long long>(best.cost));
  if (written.size() == 1) {
    std::printf("result: solved, 1 plan validated and written to %s\n", written.back().c_str());
  } else {
    std::printf(
        "result: solved, %zu plans validated and written to %s.1 to %s (the last is the "
        "cheapest)\n",
        written.size(), o.plan_file.c_str(), written.back().c_str());
  }
  return exit_code::kSuccess;
}

}  // namespace

int run_plan(const PlanOptions& o) {
  // However the run ends, the watchdog must not fire after it (tools/limits.h).
  struct Disarm {
    ~Disarm() { limits::Watchdog::disarm(); }
  } disarm_at_return;
  const auto t0 = std::chrono::steady_clock::now();
  auto since_start = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto usage = [](const std::string& why) {
    std::cerr << "error: " << why << "\n";
    return exit_code::kUsageError;
  };

  planner::SearchOptions so;
  if (std::string why = configure(o, so); !why.empty()) return usage(why);
  const double time_limit = so.time_limit_seconds;
  const size_t memory_allowance = start_limits(so, t0, o.quiet);
  PlanFile plan_file;
  if (!check_plan_file(o.plan_file, plan_file))
    return usage("cannot write the plan file " + o.plan_file);
  if (std::string why; !o.render.empty() && !prepare_output_directory(o.render, why))
    return usage("--render: " + why);

  pddl::Domain d = pddl::parse_domain_file(o.domain);
  pddl::Problem p = pddl::parse_problem_file(o.problem, d);
  print_warnings(d, &p);
  limits::Watchdog::phase("grounding");
  planner::Task task = ground_task(d, p, o.quiet);
  limits::Watchdog::phase("starting the plugins");
  std::string usage_error;
  std::unique_ptr<attachments::PluginWorld> world = make_world(d, p, o.plugins, usage_error);
  if (!usage_error.empty()) return usage(usage_error);
  if (world && !o.quiet) {
    std::fprintf(stderr, "attachments: %zu attached facts, %zu plugin(s)\n",
                 task.num_attached_facts, d.plugins.size());
  }
  so.world = world.get();
  finish_configuration(o, so, world != nullptr);
  if (since_start() > time_limit) {
    std::fprintf(stderr, "out of time while grounding\n");
    return exit_code::kOutOfTime;
  }
  so.time_limit_seconds = time_limit - since_start();
  if (!o.quiet) announce_search(o.search, so);

  if (o.anytime) {
    if (world) return usage("--anytime is for tasks without semantic attachments");
    return run_anytime(o, d, p, task, so, since_start, memory_allowance);
  }
  limits::Watchdog::phase("search (with its heuristics and plugin calls)");
  planner::SearchResult r = planner::search(task, so);
  limits::Watchdog::phase("the report of the search");
  print_report(r, so, world.get(), o.plugins.stats);
  if (r.status != planner::SearchStatus::kSolved) {
    print_totals(so, since_start(), memory_allowance);
    return report_no_plan(r, task);
  }

  // Validate against the lifted task before anything is written.
  limits::Watchdog::phase("validating the plan");
  std::string text;
  if (!validate_found(d, p, task, r, world.get(), o.plan_file, text))
    return exit_code::kCriticalError;
  std::vector<std::string> trajectories, blocked;
  if (world) {
    limits::Watchdog::phase("planning the motions between the worlds");
    const double left = time_limit - since_start();
    const auto t_motions = std::chrono::steady_clock::now();
    explain_steps(
        r, task, *world, o.quiet, left,
        [&] {
          return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_motions)
              .count();
        },
        trajectories, blocked);
  }
  limits::Watchdog::phase("writing the plan");
  if (!write_plan(plan_file, text)) {
    std::cerr << "error: cannot write the plan to " << o.plan_file << "\n";
    return exit_code::kCriticalError;
  }
  if (int rc = write_world_outputs(o, r, task, world.get(), trajectories, blocked); rc != 0)
    return rc;
  if (o.simulate) {
    if (!world) {
      std::cerr << "warning: --simulate: the domain has no attachments, nothing to simulate\n";
    } else {
      // The plan's exit code stays the search's: the replay's verdict is its last line.
      limits::Watchdog::phase("replaying the plan in simulation");
      ReplayOutputs ro;
      ro.tolerance_mm = o.tolerance_mm;
      ro.tolerance_deg = o.tolerance_deg;
      ro.world_plan = o.world_plan;
      if (!o.render.empty()) ro.render = o.render + "/simulated";
      std::vector<std::string> texts;
      std::vector<int> actions;
      std::vector<std::vector<int>> args;
      for (uint32_t op : r.plan) {
        texts.push_back(task.operator_name(op));
        actions.push_back(task.operators[op].action);
        args.emplace_back(task.operators[op].args.begin(), task.operators[op].args.end());
      }
      const int rc = replay_plan(*world, o.domain, o.problem, r.cost, texts, actions, args,
                                 r.worlds, trajectories, ro);
      if (rc != exit_code::kSuccess && rc != exit_code::kPlanInvalid) return rc;
    }
  }
  print_totals(so, since_start(), memory_allowance);
  std::printf(
      "plan length: %zu\nplan cost: %lld\nresult: solved, plan validated and written to %s\n",
      r.plan.size(), static_cast<long long>(r.cost), o.plan_file.c_str());
  return exit_code::kSuccess;
}

}  // namespace betty::cli
