// Forward state-space search.
//
//   planner::SearchOptions opt;  // defaults: lazy greedy best-first with ff, preferred operators
//   opt.algorithm = planner::SearchAlgorithm::kAStar;
//   opt.heuristic = "lmcut";
//   planner::SearchResult r = planner::search(task, opt);
//   if (r.status == planner::SearchStatus::kSolved) ... r.plan (operator ids), r.cost
//
// Algorithms (docs/search.md):
//   kAStar          eager, f = g + h, ties broken by smaller h, then first in first out; reopens
//                   closed states reached more cheaply. Optimal with an admissible heuristic.
//   kWeightedAStar  eager, f = g + w * h, same tie-breaking and reopening.
//   kEagerGreedy    eager, ordered by h, first in first out; no reopening.
//   kLazyGreedy     lazy (successors are evaluated when taken from the open list, with their
//                   parent's h as key). One open list per heuristic and, with preferred
//                   operators, one list of preferred successors per heuristic; the lists take
//                   turns (lowest priority first), and every new best value of any heuristic
//                   boosts the preferred lists by `boost` turns (as in LAMA's first iteration).
//   kLazyWeightedAStar  the same lists and preferred operators, keyed by g + w * h (the parent's
//                   h, the successor's g), reopening states reached more cheaply (as LAMA's later
//                   iterations).
// Goal tests happen on expansion. The search is deterministic: same task, same options, same plan.
// The plan found then loses the steps it does not need (SearchOptions::reduce_plan).
//
// Every algorithm is complete on finite tasks: exhausting the space proves unsolvability.
//
// Semantic attachments: a task with attachments needs `world`. A state is then its symbolic facts
// and a world; attached preconditions are asked after the symbolic ones pass, an operator's
// attached effects give one successor per outcome (cost: operator cost + outcome cost), and
// heuristics see the optimistic projection of the task (planner/task.h), so A* with an admissible
// heuristic stays optimal for those costs. Refinement: once a plan is found, every step is put to
// the world's transition check; a rejected step (operator, world before, world after) is forbidden
// and the search starts again, in the same process and within the same limits, until every step of
// a plan is accepted or no plan is left.
#pragma once

#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "planner/heuristics/heuristic.h"
#include "planner/task.h"
#include "planner/world.h"

namespace betty::planner {

enum class SearchAlgorithm {
  kAStar,
  kWeightedAStar,
  kEagerGreedy,
  kLazyGreedy,
  kLazyWeightedAStar
};

inline constexpr int64_t kNoCostBound = std::numeric_limits<int64_t>::max();
inline constexpr uint64_t kNeighbourhoodAuto = std::numeric_limits<uint64_t>::max();

// The states the plan neighbourhood search may generate after a search that expanded `expanded`
// states, for SearchOptions::neighbourhood_states = `states`: that many, or for
// kNeighbourhoodAuto 200 per state expanded, at least 100 000 and at most 1 000 000.
inline uint64_t neighbourhood_budget(uint64_t states, uint64_t expanded) {
  if (states != kNeighbourhoodAuto) return states;
  constexpr uint64_t kPerExpansion = 200, kLeast = 100'000, kMost = 1'000'000;
  return expanded >= kMost / kPerExpansion ? kMost : std::max(kLeast, kPerExpansion * expanded);
}

struct SearchOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::kLazyGreedy;
  std::string heuristic = "ff";
  // The lazy searches: further heuristics, each with its own open list(s) in the alternation (as
  // LAMA alternates h_FF with its landmark heuristic). Preferred operators come from every
  // heuristic that provides them (ff, lmcount).
  std::vector<std::string> secondary_heuristics;
  // Eager searches (A*, weighted A*, eager GBFS): a second heuristic asked once for each state
  // about to be expanded; the larger value counts, and a state whose key rises goes back to the
  // open list instead (Fast Downward's "lazy evaluator"). Empty: none. With A* it must be
  // admissible too.
  std::string recheck_heuristic;
  // After this many recheck answers (0: never), the search keeps the pair only when each
  // heuristic was the larger on some state. When the recheck heuristic never gave a smaller value
  // and raised some, it alone evaluates the states generated from then on; when it raised none, it
  // is no longer asked.
  uint64_t recheck_sample = 1000;
  // A* with a heuristic that offers successor bounds (lmcut, lmcut-alt), without attachments: a
  // generated state gets the bound its parent's evaluation gives and is evaluated only when it is
  // about to be expanded; a state whose key then rises goes back to the open list.
  bool deferred_evaluation = true;
  int weight = 1;                   // kWeightedAStar, kLazyWeightedAStar
  bool preferred_operators = true;  // the lazy searches, with a heuristic that provides them
  int boost = 1000;                 // the lazy searches with preferred operators
  CostType heuristic_cost_type = CostType::kNormal;
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  // Prune every path whose cost reaches this bound (states with g >= cost_bound are not
  // generated): only plans cheaper than it are found. A* and weighted A*, which reopen states,
  // prove by exhausting the space that there is none (kUnsolvable; anytime improvement,
  // planner/search/anytime.h); the greedy searches, which do not, end kUnsolvedIncomplete.
  int64_t cost_bound = kNoCostBound;
  // After this many seconds of search without a plan, the goal is checked once by pairwise
  // reachability (planner/pair_reachability.h): a pair of goal facts that can never hold together
  // ends the search kUnsolvable. Later rather than at the start, since most tasks are solved
  // before it would pay off; negative: never.
  double pair_check_after_seconds = 5.0;
  size_t memory_limit_bytes = 0;     // 0: none
  std::ostream* progress = nullptr;  // progress lines, if given
  WorldModel* world = nullptr;       // required for a task with attachments
  // After the transition check rejected a step: ask the world, for every transition the next
  // searches are about to take, whether it knows it would reject it too (WorldModel::
  // known_rejected), and leave those out. False: forbid only the rejected transitions themselves.
  bool learn_rejections = true;
  // Measurement only (bench/attachment_bench): take the attachment code path (world word in
  // states, attached tests, outcomes, transition checks) on a task without attachments, with
  // `world` a model of one world.
  bool force_world_path = false;
  // A plan found (task without attachments) loses the steps the rest of it does not need
  // (planner/search/plan_reduction.h), within the time limit; `cost` is then the reduced plan's.
  bool reduce_plan = true;
  // Then (reduce_plan, and not for A*, whose plans are optimal) the plan neighbourhood graph
  // search (planner/search/plan_neighbourhood.h) looks for a cheaper plan among the states around
  // it, generating at most this many states; 0: none. kNeighbourhoodAuto: in proportion to the
  // search's effort, neighbourhood_budget() below.
  uint64_t neighbourhood_states = kNeighbourhoodAuto;
};

enum class SearchStatus { kSolved, kUnsolvable, kUnsolvedIncomplete, kOutOfTime, kOutOfMemory };

struct SearchStatistics {
  uint64_t expanded = 0, evaluated = 0, generated = 0, reopened = 0, dead_ends = 0;
  uint64_t expanded_until_last_jump = 0;  // A*: expansions before the last f-layer
  // recheck_heuristic: states asked, values raised, values the recheck put lower (the first
  // heuristic's counted), states not asked because their value was h+
  uint64_t rechecked = 0, raised = 0, recheck_lower = 0, recheck_skipped = 0;
  // What the recheck sample decided: kPair (kept both; also before or without a decision),
  // kRecheckAlone (the recheck heuristic evaluates the new states), kFirstAlone (no more
  // rechecks); and the expansions done when it decided.
  enum class RecheckChoice { kPair, kRecheckAlone, kFirstAlone };
  RecheckChoice recheck_choice = RecheckChoice::kPair;
  uint64_t recheck_choice_expanded = 0;
  // deferred_evaluation: states that got a bound instead of an evaluation, and deferred states
  // whose evaluation raised their key (they went back to the open list)
  uint64_t deferred = 0, deferred_raised = 0;
  int64_t initial_h = 0;
  double search_seconds = 0;
  size_t states = 0;
  size_t state_bytes = 0, unpacked_state_bytes = 0;  // a state in the registry, and unpacked
  uint64_t searches = 1;                             // 1 + refinements after rejected transitions
  uint64_t rejected_transitions = 0;                 // forbidden by the transition check
  uint64_t known_rejections = 0;        // left out: the world knew it would reject them
  uint64_t asked_rejections = 0;        // transitions asked about (WorldModel::known_rejected)
  uint64_t costed_transitions = 0;      // accepted steps asked for their extra cost
  uint64_t raised_transitions = 0;      // of those, the ones that cost more than their outcomes
  bool goal_pairs_unreachable = false;  // the pair check proved the task unsolvable
  // reduce_plan: the steps and the cost the reduction took out of the plan found (anytime_search:
  // out of the plan it reports)
  uint64_t reduced_steps = 0;
  int64_t reduced_cost = 0;
  // neighbourhood_states: the cost the neighbourhood search took off the reduced plan, its rounds,
  // the states they generated, and whether its graph held the whole space (the plan is optimal)
  int64_t neighbourhood_cost = 0;
  uint64_t neighbourhood_rounds = 0, neighbourhood_generated = 0;
  bool neighbourhood_optimal = false;

  // Adds the counts of one more search round (attachments: a refinement after rejected
  // transitions). The initial h is the first round's; the last round's expansions before its last
  // f-layer, recheck choice, time and round count stand; states is the largest round's.
  void add_round(const SearchStatistics& r);
};

struct SearchResult {
  SearchStatus status = SearchStatus::kUnsolvable;
  std::vector<uint32_t> plan;  // operator ids
  int64_t cost = 0;            // with the task's operator costs (plus attached effect costs)
  // With attachments: worlds[i] is the world before step i (plan.size() + 1 entries), and
  // step_costs[i] what step i costs (operator plus outcome).
  std::vector<WorldId> worlds;
  std::vector<int64_t> step_costs;
  std::vector<std::string> rejections;  // why each forbidden transition was rejected
  // kUnsolvable because the initial state is a dead end for the heuristic (nothing expanded):
  // which goal facts no relaxed plan reaches, and the facts behind them (planner/search/
  // dead_end.h); "" otherwise.
  std::string dead_end;
  SearchStatistics stats;
};

// Checks that the options fit together (a known heuristic, a positive weight, ...). Returns an
// empty string when they do, else what is wrong.
std::string check_options(const SearchOptions& options);

SearchResult search(const Task& task, const SearchOptions& options);

}  // namespace betty::planner
