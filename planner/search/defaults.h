// What `betty plan` chooses where its user does not, and what it reports after a search: in one
// place, so that the CLI and the benches configure and describe a search alike.
//
//   SearchOptions so;
//   so.algorithm = algorithm_named("astar")->algorithm;             // planner/search/algorithms.h
//   set_heuristics(so, default_heuristics(so.algorithm, /*attachments=*/false));  // "lmcut"
//   so.recheck_heuristic = default_recheck(so);                                   // "lmcut-alt"
//   so.heuristic_cost_type = default_heuristic_costs(so.algorithm);               // normal
//   SearchResult r = search(task, so);
//   print_search_statistics(stdout, r.stats, so);
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "planner/search/algorithms.h"
#include "planner/search/search.h"

namespace betty::planner {

// The heuristics where none are given, as a comma-separated list (the first guides the search,
// the others are lazy greedy search's further open lists): the algorithm's (algorithms.h: lmcut
// for A*, ff,lmcount-gn for the lazy searches, ff for the other two). With semantic attachments
// lmcut whatever the algorithm (docs/search.md): plugin calls cost far more than a heuristic
// evaluation, so the better-informed heuristic pays for itself.
std::string default_heuristics(SearchAlgorithm algorithm, bool attachments);
// "a,b,c": heuristic a, secondary heuristics b and c (names are checked by check_options).
void set_heuristics(SearchOptions& options, const std::string& list);
// The heuristics of `options` as such a list.
std::string heuristics_of(const SearchOptions& options);

// The recheck heuristic where none is given: lmcut-alt for A* with lmcut alone (both
// tie-breakings: never more expansions, and the recheck sample drops the second where it adds
// nothing; docs/search.md), else none ("").
std::string default_recheck(const SearchOptions& options);

// How heuristics count operator costs where it is not given: the algorithm's (one for the greedy
// searches: they look for a short plan first; the costs themselves for A* and weighted A*).
CostType default_heuristic_costs(SearchAlgorithm algorithm);
// normal, one, plusone; none for another name.
std::optional<CostType> cost_type_named(std::string_view name);
const char* cost_type_name(CostType type);

// The counts of a search, a line each ("expanded: N", ...; the recheck's and the deferred
// evaluation's where they took part, A*'s expansions until its last f-layer), as `betty plan`
// prints them before its times.
void print_search_statistics(std::FILE* out, const SearchStatistics& stats,
                             const SearchOptions& options);
// With a world model: the refinement's counts (searches, rejected and known rejections, the
// worlds, costed transitions where one was dearer) and every rejection's reason.
void print_refinement_statistics(std::FILE* out, const SearchResult& result, size_t worlds);

}  // namespace betty::planner
