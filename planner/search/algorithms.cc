#include "planner/search/algorithms.h"

#include "planner/search/engine.h"

namespace betty::planner {

// The factories, each in its algorithm's file.
std::unique_ptr<SearchEngine> make_astar(const SearchSetup& setup);           // eager_search.cc
std::unique_ptr<SearchEngine> make_weighted_astar(const SearchSetup& setup);  // eager_search.cc
std::unique_ptr<SearchEngine> make_eager_greedy(const SearchSetup& setup);    // eager_search.cc
std::unique_ptr<SearchEngine> make_lazy_greedy(const SearchSetup& setup);     // lazy_search.cc
std::unique_ptr<SearchEngine> make_lazy_weighted_astar(const SearchSetup& setup);  // lazy_search.cc

const std::vector<AlgorithmInfo>& algorithms() {
  using A = SearchAlgorithm;
  using C = CostType;
  // algorithm, name, default heuristics, heuristic costs, optimal, weighted, recheck, several
  // heuristics, factory
  static const std::vector<AlgorithmInfo> all = {
      {A::kAStar, "astar", "lmcut", C::kNormal, true, false, true, false, make_astar},
      {A::kWeightedAStar, "wastar", "ff", C::kNormal, false, true, true, false,
       make_weighted_astar},
      {A::kEagerGreedy, "gbfs", "ff", C::kOne, false, false, true, false, make_eager_greedy},
      {A::kLazyGreedy, "lazy_gbfs", "ff,lmcount-gn", C::kOne, false, false, false, true,
       make_lazy_greedy},
      {A::kLazyWeightedAStar, "lazy_wastar", "ff,lmcount-gn", C::kNormal, false, true, false, true,
       make_lazy_weighted_astar},
  };
  return all;
}

const AlgorithmInfo& algorithm_info(SearchAlgorithm algorithm) {
  for (const AlgorithmInfo& a : algorithms())
    if (a.algorithm == algorithm) return a;
  return algorithms().front();  // every SearchAlgorithm has its row
}

const AlgorithmInfo* algorithm_named(std::string_view name) {
  for (const AlgorithmInfo& a : algorithms())
    if (name == a.name) return &a;
  return nullptr;
}

std::string algorithm_names() {
  std::string out;
  for (const AlgorithmInfo& a : algorithms())
    out += (out.empty() ? "" : ", ") + std::string(a.name);
  return out;
}

}  // namespace betty::planner
