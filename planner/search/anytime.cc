#include "planner/search/anytime.h"

#include <chrono>
#include <cstdio>
#include <ostream>

#include "planner/search/algorithms.h"

namespace betty::planner {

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

  SearchOptions next = first_options;
  next.algorithm = anytime.algorithm;
  next.heuristic = anytime.heuristic;
  next.secondary_heuristics = anytime.secondary_heuristics;
  next.recheck_heuristic.clear();
  next.heuristic_cost_type = anytime.heuristic_cost_type;
  for (size_t round = 0; !anytime.weights.empty(); ++round) {
    const double left = first_options.time_limit_seconds - elapsed();
    if (!(left > 0)) break;
    next.time_limit_seconds = left;
    next.weight = anytime.weights[std::min(round, anytime.weights.size() - 1)];
    next.cost_bound = out.best.cost;
    if (next.progress) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "[anytime t=%.2fs] %s with weight %d for a plan cheaper than %lld\n", elapsed(),
                    algorithm_info(next.algorithm).name, next.weight,
                    static_cast<long long>(out.best.cost));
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
    if (r.cost >= out.best.cost) break;            // (cannot happen: the bound prunes it)
    out.best = std::move(r);
    ++out.plans;
    if (!on_plan(out.best, out.plans)) break;
  }
  out.total.searches = out.searches;
  return out;
}

}  // namespace betty::planner
