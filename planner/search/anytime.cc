#include "planner/search/anytime.h"

#include <chrono>
#include <cstdio>
#include <ostream>

#include "planner/search/algorithms.h"

namespace betty::planner {

namespace {

// The cost of `r`'s plan as its search found it, before the reduction and the neighbourhood search.
int64_t found_cost(const SearchResult& r) {
  return r.cost + r.stats.reduced_cost + r.stats.neighbourhood_cost;
}

}  // namespace

AnytimeResult anytime_search(const Task& task, const SearchOptions& first_options,
                             const AnytimeOptions& anytime,
                             const std::function<bool(const SearchResult&, size_t)>& on_plan) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  AnytimeResult out;
  out.best = search(task, first_options);
  out.searches = 1;
  out.total = out.best.stats;
  if (out.best.status != SearchStatus::kSolved) return out;
  out.plans = 1;
  if (!on_plan(out.best, 1)) return out;
  // The neighbourhood search's graph held every state (SearchOptions::neighbourhood_states): no
  // plan is cheaper.
  out.proved_optimal = out.best.stats.neighbourhood_optimal;

  // The improvement searches are pruned at the cheapest plan as the search found it, before plan
  // reduction (SearchOptions::reduce_plan): a bound that the reduction tightened would send the
  // weighted searches, the first ones above all, through the whole space under it (blocks-15: the
  // first plan of 170 steps reduced to 56, and no plan cheaper in 60 s, where the bound of 170 led
  // to 44). A plan is passed on when its reduced cost beats the best one.
  int64_t bound = found_cost(out.best);
  SearchOptions next = first_options;
  next.algorithm = anytime.algorithm;
  next.heuristic = anytime.heuristic;
  next.secondary_heuristics = anytime.secondary_heuristics;
  next.recheck_heuristic.clear();
  next.heuristic_cost_type = anytime.heuristic_cost_type;
  for (size_t round = 0; !anytime.weights.empty() && !out.proved_optimal; ++round) {
    const double left = first_options.time_limit_seconds - elapsed();
    if (!(left > 0)) break;
    next.time_limit_seconds = left;
    next.weight = anytime.weights[std::min(round, anytime.weights.size() - 1)];
    next.cost_bound = bound;
    if (next.progress) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "[anytime t=%.2fs] %s with weight %d for a plan cheaper than %lld\n", elapsed(),
                    algorithm_info(next.algorithm).name, next.weight,
                    static_cast<long long>(bound));
      *next.progress << line << std::flush;
    }
    SearchResult r = search(task, next);
    ++out.searches;
    const double seconds = out.total.search_seconds + r.stats.search_seconds;
    out.total.add_round(r.stats);
    out.total.search_seconds = seconds;           // each search has a clock of its own
    if (r.status == SearchStatus::kUnsolvable) {  // no plan below the bound: the best is optimal
      out.proved_optimal = true;
      break;
    }
    if (r.status != SearchStatus::kSolved) break;  // out of time or memory
    bound = found_cost(r);                         // below the last bound: the bound prunes
    // r's plan is optimal: the best is too, once r's replaces it when cheaper.
    out.proved_optimal = r.stats.neighbourhood_optimal;
    if (r.cost >= out.best.cost) continue;  // reduced, still not cheaper than the best
    out.best = std::move(r);
    ++out.plans;
    if (!on_plan(out.best, out.plans)) break;
  }
  out.total.searches = out.searches;
  // What the reduction and the neighbourhood search did for the plan reported, not the sums over
  // the searches.
  out.total.reduced_steps = out.best.stats.reduced_steps;
  out.total.reduced_cost = out.best.stats.reduced_cost;
  out.total.neighbourhood_cost = out.best.stats.neighbourhood_cost;
  out.total.neighbourhood_rounds = out.best.stats.neighbourhood_rounds;
  out.total.neighbourhood_generated = out.best.stats.neighbourhood_generated;
  out.total.neighbourhood_optimal = out.best.stats.neighbourhood_optimal;
  return out;
}

}  // namespace betty::planner
