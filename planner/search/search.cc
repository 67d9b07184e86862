// search(): the refinement rounds around one algorithm's search (planner/search/engine.h), and
// the options' check.
#include "planner/search/search.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <new>
#include <ostream>
#include <stdexcept>

#include "planner/search/algorithms.h"
#include "planner/search/engine.h"
#include "planner/search/plan_neighbourhood.h"
#include "planner/search/plan_reduction.h"

namespace betty::planner {

std::string check_options(const SearchOptions& o) {
  std::vector<std::string> all{o.heuristic};
  all.insert(all.end(), o.secondary_heuristics.begin(), o.secondary_heuristics.end());
  if (!o.recheck_heuristic.empty()) all.push_back(o.recheck_heuristic);
  for (const std::string& h : all) {
    if (!heuristic_info(h))
      return "unknown heuristic '" + h + "' (known: " + heuristic_names() + ")";
  }
  const AlgorithmInfo& a = algorithm_info(o.algorithm);
  if (!o.secondary_heuristics.empty() && !a.several_heuristics) {
    return "several heuristics (alternating open lists) are supported by lazy_gbfs and lazy_wastar "
           "only";
  }
  if (!o.recheck_heuristic.empty()) {
    if (!a.recheck)
      return "a recheck heuristic is supported by the eager searches (astar, wastar, gbfs) only";
    if (heuristic_info(o.recheck_heuristic)->path_dependent)
      return o.recheck_heuristic + " depends on the path and cannot serve as a recheck heuristic";
  }
  if (a.weighted && o.weight < 1) return "the weight must be at least 1";
  if (a.optimal) {
    for (const std::string& h : {o.heuristic, o.recheck_heuristic}) {
      if (h.empty() || heuristic_info(h)->admissible) continue;
      return "A* guarantees optimal plans only with admissible heuristics (" +
             heuristic_names(true) + "); '" + h +
             "' is not admissible: use wastar or gbfs/lazy_gbfs for satisficing search";
    }
    if (o.heuristic_cost_type != CostType::kNormal)
      return "A* needs the heuristic to use the task's own costs";
  }
  if (!(o.time_limit_seconds > 0)) return "the time limit must be positive";
  return {};
}

void SearchStatistics::add_round(const SearchStatistics& r) {
  expanded += r.expanded;
  evaluated += r.evaluated;
  generated += r.generated;
  reopened += r.reopened;
  dead_ends += r.dead_ends;
  rechecked += r.rechecked;
  raised += r.raised;
  recheck_lower += r.recheck_lower;
  recheck_skipped += r.recheck_skipped;
  deferred += r.deferred;
  deferred_raised += r.deferred_raised;
  rejected_transitions += r.rejected_transitions;
  expanded_until_last_jump = r.expanded_until_last_jump;
  recheck_choice = r.recheck_choice;
  recheck_choice_expanded = r.recheck_choice_expanded;
  search_seconds = r.search_seconds;
  goal_pairs_unreachable = goal_pairs_unreachable || r.goal_pairs_unreachable;
  states = std::max(states, r.states);
}

namespace {

// "[t=1.23s] ": the time since the search began, for progress lines.
std::string timestamp(SearchClock::time_point start) {
  char t[32];
  std::snprintf(t, sizeof t, "[t=%.2fs] ",
                std::chrono::duration<double>(SearchClock::now() - start).count());
  return t;
}

// The refinement loop of a search with a world model: each round searches with what earlier
// rounds forbade, and the plan found is put to the world's transition check and asked its extra
// costs; a rejection (or, for an optimal search, a dearer step) starts the next round.
class Refiner {
 public:
  Refiner(const Task& task, const SearchOptions& options, SearchClock::time_point start)
      : task_(task), options_(options), start_(start) {}

  SearchResult run() {
    const HeuristicProjection projection = heuristic_projection(task_, *options_.world);
    const AlgorithmInfo& algorithm = algorithm_info(options_.algorithm);
    SearchStatistics total;
    for (uint64_t round = 1;; ++round) {
      refinement_.asked.clear();
      const SearchSetup setup{task_,    projection.task, projection.relaxed_facts,
                              options_, refinement_,     start_};
      SearchResult r = algorithm.make(setup)->run();
      if (round == 1) {
        total = r.stats;
      } else {
        total.add_round(r.stats);
      }
      total.searches = round;
      total.known_rejections = refinement_.known;
      total.asked_rejections = refinement_.asked_count;
      bool accepted = r.status != SearchStatus::kSolved || check_steps(r, total, round);
      // An optimal search looks again when a step grew dearer (costs only rise, and the
      // heuristics do not see them, so they stay admissible); the others report the plan at its
      // full cost.
      if (accepted && r.status == SearchStatus::kSolved && options_.world->has_extra_costs() &&
          add_extra_costs(r, total) > 0 && algorithm.optimal) {
        accepted = false;
        if (options_.progress) {
          *options_.progress << timestamp(start_) << raised_now_
                             << " step(s) of the plan cost more than their outcomes said; "
                                "searching again with those costs (round "
                             << round + 1 << ")\n"
                             << std::flush;
        }
      }
      if (accepted) {
        r.stats = total;
        r.rejections = std::move(rejections_);
        return r;
      }
    }
  }

 private:
  // Puts every step of the plan to the transition check; forbids the rejected ones. True when
  // all were accepted.
  bool check_steps(const SearchResult& r, SearchStatistics& total, uint64_t round) {
    const size_t rejected_before = rejections_.size();
    for (size_t i = 0; i < r.plan.size(); ++i) {
      const Operator& op = task_.operators[r.plan[i]];
      std::string why;
      if (options_.world->accepts(op.action, op.args, r.worlds[i], r.worlds[i + 1], why)) continue;
      refinement_.forbidden.insert({r.plan[i], r.worlds[i], r.worlds[i + 1]});
      rejections_.push_back("step " + std::to_string(i + 1) + " " + task_.operator_name(r.plan[i]) +
                            ", the outcome of step cost " + std::to_string(r.step_costs[i]) +
                            " into world #" + std::to_string(r.worlds[i + 1]) + ": " + why);
      ++total.rejected_transitions;
    }
    if (rejections_.size() == rejected_before) return true;
    refinement_.ask_world = options_.learn_rejections && options_.world->knows_rejections();
    if (options_.progress) {
      std::ostream& out = *options_.progress;
      out << timestamp(start_) << "transition check rejected " << rejections_.size()
          << " step(s) so far";
      if (refinement_.known > 0)
        out << ", " << refinement_.known << " more left out as known rejections";
      out << "; searching again (round " << round + 1 << ")\n";
      // What this round's plan ran into (the first few), so that a user sees why.
      for (size_t i = rejected_before; i < rejections_.size() && i < rejected_before + 2; ++i)
        out << "  rejected: " << rejections_[i] << "\n";
      out << std::flush;
    }
    return false;
  }

  // An accepted plan: what its steps cost beyond their outcomes' costs (motions longer than the
  // steps' estimates), asked once per transition and added to the plan's costs. Returns how many
  // transitions asked now cost more (also in raised_now_).
  uint64_t add_extra_costs(SearchResult& r, SearchStatistics& total) {
    raised_now_ = 0;
    // Asked now (a transition the plan takes twice counts twice); those known before are in the
    // plan's costs already.
    std::unordered_map<Transition, int64_t, TransitionHash> fresh;
    for (size_t i = 0; i < r.plan.size(); ++i) {
      const Transition t{r.plan[i], r.worlds[i], r.worlds[i + 1]};
      if (refinement_.extra.count(t)) continue;
      auto [it, is_new] = fresh.emplace(t, 0);
      if (is_new) {
        const Operator& op = task_.operators[r.plan[i]];
        it->second = options_.world->extra_cost(op.action, op.args, r.worlds[i], r.worlds[i + 1]);
        if (it->second > 0) ++raised_now_;
      }
      r.step_costs[i] += it->second;
      r.cost += it->second;
    }
    refinement_.extra.insert(fresh.begin(), fresh.end());
    refinement_.raised += raised_now_;
    total.costed_transitions = refinement_.extra.size();
    total.raised_transitions = refinement_.raised;
    return raised_now_;
  }

  const Task& task_;
  const SearchOptions& options_;
  SearchClock::time_point start_;
  Refinement refinement_;
  std::vector<std::string> rejections_;
  uint64_t raised_now_ = 0;
};

// The plan of `r` without the steps it does not need, then (not for an optimal search) the
// cheapest plan in its neighbourhood, within the time left.
void improve(const Task& task, const SearchOptions& options, SearchClock::time_point start,
             SearchResult& r) {
  auto deadline = SearchClock::time_point::max();
  if (options.time_limit_seconds < 1e9) {
    deadline = start + std::chrono::duration_cast<SearchClock::duration>(
                           std::chrono::duration<double>(options.time_limit_seconds));
  }
  const PlanReduction red = reduce_plan(task, r.plan, deadline);
  r.cost -= red.removed_cost;
  r.stats.reduced_steps = red.removed_steps;
  r.stats.reduced_cost = red.removed_cost;
  if (options.progress && red.removed_steps > 0) {
    *options.progress << timestamp(start) << "plan reduced by " << red.removed_steps
                      << " unneeded step(s), cost " << red.removed_cost << " less"
                      << (red.stopped_at_deadline ? " (stopped at the time limit)" : "") << "\n"
                      << std::flush;
  }
  if (options.neighbourhood_states == 0 || algorithm_info(options.algorithm).optimal) return;
  NeighbourhoodOptions no;
  no.max_generated = neighbourhood_budget(options.neighbourhood_states, r.stats.expanded);
  // Half the time left at most, so that the plan found is still validated and written in time.
  const SearchClock::time_point now = SearchClock::now();
  no.deadline = deadline == SearchClock::time_point::max() ? deadline
                : deadline > now                           ? now + (deadline - now) / 2
                                                           : now;
  if (options.memory_limit_bytes > 0)
    no.max_bytes = std::min(no.max_bytes, options.memory_limit_bytes / 4);
  std::vector<uint32_t> plan = r.plan;
  PlanNeighbourhood n;
  try {
    n = improve_plan(task, plan, no);
  } catch (const std::bad_alloc&) {
    return;  // the graph did not fit: the plan stays as it was
  }
  r.plan = std::move(plan);
  r.cost -= n.saved_cost;
  r.stats.neighbourhood_cost = n.saved_cost;
  r.stats.neighbourhood_rounds = n.rounds;
  r.stats.neighbourhood_generated = n.generated;
  r.stats.neighbourhood_optimal = n.optimal;
  if (options.progress && n.rounds > 0) {
    *options.progress << timestamp(start) << "plan neighbourhood search: cost " << n.saved_cost
                      << " less, " << r.plan.size() << " step(s) now (" << n.rounds << " round(s), "
                      << n.generated << " states generated"
                      << (n.optimal ? ", the plan is optimal" : "")
                      << (n.stopped_at_deadline ? ", stopped at the time limit" : "") << ")\n"
                      << std::flush;
  }
}

}  // namespace

SearchResult search(const Task& task, const SearchOptions& options) {
  const SearchClock::time_point start = SearchClock::now();
  if (!task.has_attachments() && !options.force_world_path) {
    static const std::vector<FactId> kNone;
    Refinement refinement;
    const SearchSetup setup{task, task, kNone, options, refinement, start};
    SearchResult r = algorithm_info(options.algorithm).make(setup)->run();
    if (r.status == SearchStatus::kSolved && options.reduce_plan) improve(task, options, start, r);
    return r;
  }
  if (!options.world) {
    throw std::invalid_argument("the task has semantic attachments but no world model was given");
  }
  return Refiner(task, options, start).run();
}

}  // namespace betty::planner
