// Anytime plan improvement (as LAMA 2011 does it): after the first plan, weighted A* searches
// with decreasing weights, the task's own costs and every path pruned at the best cost found (the
// cost the search found it at, before plan reduction: planner/search/anytime.cc says why), each
// from scratch, until the time is up or a search exhausts its space, which proves the best plan
// optimal (as does a plan neighbourhood search whose graph held every state:
// planner/search/plan_neighbourhood.h). By default the searches are lazy weighted A* (lazy_wastar)
// with h_FF and its preferred operators; LAMA's alternation with landmark counting did no better
// here (docs/measurements.md).
//
//   planner::AnytimeOptions a;                       // weights 5, 3, 2, 1, then 1 again
//   planner::AnytimeResult r = planner::anytime_search(task, first_options, a,
//       [&](const planner::SearchResult& plan, size_t k) { write plan k; return true; });
//   r.best: the cheapest plan (status kSolved) or why there was none; r.proved_optimal
//
// The first search is `first_options` as given; the improvement searches take its limits,
// progress stream and world, with `AnytimeOptions::heuristic`. Costs only fall: every plan passed
// to `on_plan` is cheaper than the one before.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "planner/search/search.h"

namespace betty::planner {

struct AnytimeOptions {
  // The weights of the improvement searches in turn; the last one repeats until the end.
  std::vector<int> weights = {5, 3, 2, 1};
  // Their algorithm (one that reopens states: kLazyWeightedAStar or kWeightedAStar, so that an
  // exhausted search proves that no cheaper plan exists), heuristics as `betty plan --heuristic`
  // takes them (the first gives the preferred operators), and how they count costs: plusone, as
  // LAMA's later iterations, so that zero-cost operators still count.
  SearchAlgorithm algorithm = SearchAlgorithm::kLazyWeightedAStar;
  std::string heuristic = "ff";
  std::vector<std::string> secondary_heuristics;
  CostType heuristic_cost_type = CostType::kPlusOne;
};

struct AnytimeResult {
  SearchResult best;    // the cheapest plan found (or the first search's failure)
  size_t plans = 0;     // plans passed to on_plan
  size_t searches = 0;  // the first one included
  // a search under the best cost exhausted its space, or a plan's neighbourhood held every state
  bool proved_optimal = false;
  SearchStatistics total;  // the counts of all searches (add_round)
};

// `on_plan(result, k)` gets the k-th plan (k from 1) as soon as it is found; returning false stops
// the improvement (the plan is then still the best one). The time limit of `first_options`
// covers all searches.
AnytimeResult anytime_search(const Task& task, const SearchOptions& first_options,
                             const AnytimeOptions& anytime,
                             const std::function<bool(const SearchResult&, size_t)>& on_plan);

}  // namespace betty::planner
