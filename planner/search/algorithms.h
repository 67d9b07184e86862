// The search algorithms by name: the one table of them, which `betty plan --search`, the
// defaults (defaults.h), check_options and search() read.
//
//   const AlgorithmInfo* a = algorithm_named("wastar");   // nullptr for an unknown name
//   if (a->weighted) ...;                                  // takes --weight
//
// Adding an algorithm: a SearchAlgorithm value, a file with its SearchEngine subclass and factory
// (planner/search/engine.h), and a row in algorithms.cc.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "planner/heuristics/heuristic.h"
#include "planner/search/search.h"

namespace betty::planner {

class SearchEngine;
struct SearchSetup;

struct AlgorithmInfo {
  SearchAlgorithm algorithm;
  const char* name;                  // as `--search` takes it
  const char* default_heuristics;    // without semantic attachments (defaults.h)
  CostType default_heuristic_costs;  // how heuristics count operator costs by default
  // Optimal with admissible heuristics: refuses others and costs other than the task's, counts
  // expansions until the last f-layer, and searches again when a plan's step cost more than its
  // outcome said (with attachments).
  bool optimal;
  bool weighted;            // f = g + weight * h (SearchOptions::weight)
  bool recheck;             // takes a recheck heuristic
  bool several_heuristics;  // takes secondary heuristics (alternating open lists)
  std::unique_ptr<SearchEngine> (*make)(const SearchSetup& setup);
};

const std::vector<AlgorithmInfo>& algorithms();
const AlgorithmInfo& algorithm_info(SearchAlgorithm algorithm);
const AlgorithmInfo* algorithm_named(std::string_view name);  // nullptr for an unknown name
// The names, comma-separated, in algorithms() order.
std::string algorithm_names();

}  // namespace betty::planner
