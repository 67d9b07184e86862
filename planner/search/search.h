// Forward state-space search.
//
//   planner::SearchOptions opt;               // defaults: lazy greedy best-first with ff +
//   preferred ops opt.algorithm = planner::SearchAlgorithm::kAStar; opt.heuristic = "lmcut";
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
// Goal tests happen on expansion. The search is deterministic: same task, same options, same plan.
//
// Every algorithm is complete on finite tasks: exhausting the space proves unsolvability.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "planner/heuristics/heuristic.h"
#include "planner/task.h"

namespace betty::planner {

enum class SearchAlgorithm { kAStar, kWeightedAStar, kEagerGreedy, kLazyGreedy };

struct SearchOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::kLazyGreedy;
  std::string heuristic = "ff";
  // kLazyGreedy: further heuristics, each with its own open list(s) in the alternation (as LAMA
  // alternates h_FF with its landmark heuristic). Preferred operators come from `heuristic`.
  std::vector<std::string> secondary_heuristics;
  int weight = 1;                   // kWeightedAStar
  bool preferred_operators = true;  // greedy searches, with a heuristic that provides them
  int boost = 1000;                 // kLazyGreedy with preferred operators
  CostType heuristic_cost_type = CostType::kNormal;
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  size_t memory_limit_bytes = 0;     // 0: none
  std::ostream* progress = nullptr;  // progress lines, if given
};

enum class SearchStatus { kSolved, kUnsolvable, kUnsolvedIncomplete, kOutOfTime, kOutOfMemory };

struct SearchStatistics {
  uint64_t expanded = 0, evaluated = 0, generated = 0, reopened = 0, dead_ends = 0;
  uint64_t expanded_until_last_jump = 0;  // A*: expansions before the last f-layer
  int64_t initial_h = 0;
  double search_seconds = 0;
  size_t states = 0;
};

struct SearchResult {
  SearchStatus status = SearchStatus::kUnsolvable;
  std::vector<uint32_t> plan;  // operator ids
  int64_t cost = 0;            // with the task's operator costs
  SearchStatistics stats;
};

// Checks that the options fit together (a known heuristic, a positive weight, ...). Returns an
// empty string when they do, else what is wrong.
std::string check_options(const SearchOptions& options);

SearchResult search(const Task& task, const SearchOptions& options);

}  // namespace betty::planner
