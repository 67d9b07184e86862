#include "planner/search/defaults.h"

namespace betty::planner {

std::string default_heuristics(SearchAlgorithm algorithm, bool attachments) {
  return attachments ? "lmcut" : algorithm_info(algorithm).default_heuristics;
}

void set_heuristics(SearchOptions& options, const std::string& list) {
  options.secondary_heuristics.clear();
  for (size_t start = 0; start <= list.size();) {
    const size_t comma = list.find(',', start);
    std::string name =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (start == 0) {
      options.heuristic = std::move(name);
    } else {
      options.secondary_heuristics.push_back(std::move(name));
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
}

std::string heuristics_of(const SearchOptions& options) {
  std::string out = options.heuristic;
  for (const std::string& h : options.secondary_heuristics) out += "," + h;
  return out;
}

std::string default_recheck(const SearchOptions& options) {
  return algorithm_info(options.algorithm).optimal && options.heuristic == "lmcut" &&
                 options.secondary_heuristics.empty()
             ? "lmcut-alt"
             : "";
}

CostType default_heuristic_costs(SearchAlgorithm algorithm) {
  return algorithm_info(algorithm).default_heuristic_costs;
}

std::optional<CostType> cost_type_named(std::string_view name) {
  if (name == "normal") return CostType::kNormal;
  if (name == "one") return CostType::kOne;
  if (name == "plusone") return CostType::kPlusOne;
  return std::nullopt;
}

const char* cost_type_name(CostType type) {
  switch (type) {
    case CostType::kNormal:
      return "normal";
    case CostType::kOne:
      return "one";
    case CostType::kPlusOne:
      return "plusone";
  }
  return "?";
}

namespace {
unsigned long long ull(uint64_t v) {
  return static_cast<unsigned long long>(v);
}
}  // namespace

void print_search_statistics(std::FILE* out, const SearchStatistics& st,
                             const SearchOptions& options) {
  std::fprintf(
      out, "expanded: %llu\nevaluated: %llu\ngenerated: %llu\nreopened: %llu\ndead ends: %llu\n",
      ull(st.expanded), ull(st.evaluated), ull(st.generated), ull(st.reopened), ull(st.dead_ends));
  std::fprintf(out, "initial h: %lld\n", static_cast<long long>(st.initial_h));
  if (!options.recheck_heuristic.empty()) {
    std::fprintf(out,
                 "rechecked: %llu (raised %llu, lower %llu; %llu not asked: their value was h+)\n",
                 ull(st.rechecked), ull(st.raised), ull(st.recheck_lower), ull(st.recheck_skipped));
    using Choice = SearchStatistics::RecheckChoice;
    if (st.recheck_choice == Choice::kPair) {
      std::fprintf(out, "recheck choice: both heuristics\n");
    } else {
      std::fprintf(out, "recheck choice: %s alone after %llu expansions\n",
                   st.recheck_choice == Choice::kRecheckAlone ? options.recheck_heuristic.c_str()
                                                              : options.heuristic.c_str(),
                   ull(st.recheck_choice_expanded));
    }
  }
  if (st.deferred > 0) {
    std::fprintf(out, "deferred: %llu (evaluated when about to be expanded; %llu then went back)\n",
                 ull(st.deferred), ull(st.deferred_raised));
  }
  if (algorithm_info(options.algorithm).optimal)
    std::fprintf(out, "expanded until last jump: %llu\n", ull(st.expanded_until_last_jump));
  if (st.reduced_steps > 0) {
    std::fprintf(out, "plan reduction: %llu step(s), cost %lld, left out\n", ull(st.reduced_steps),
                 static_cast<long long>(st.reduced_cost));
  }
  if (st.neighbourhood_rounds > 0) {
    std::fprintf(out, "plan neighbourhood search: cost %lld less (%llu round(s), %llu states%s)\n",
                 static_cast<long long>(st.neighbourhood_cost), ull(st.neighbourhood_rounds),
                 ull(st.neighbourhood_generated),
                 st.neighbourhood_optimal ? "; it held every state: the plan is optimal" : "");
  }
}

void print_refinement_statistics(std::FILE* out, const SearchResult& result, size_t worlds) {
  const SearchStatistics& st = result.stats;
  std::fprintf(out,
               "searches: %llu\nrejected transitions: %llu\nknown rejections: %llu (of %llu "
               "asked)\nworlds: %zu\n",
               ull(st.searches), ull(st.rejected_transitions), ull(st.known_rejections),
               ull(st.asked_rejections), worlds);
  if (st.raised_transitions > 0) {
    std::fprintf(out, "costed transitions: %llu (%llu dearer than their outcomes said)\n",
                 ull(st.costed_transitions), ull(st.raised_transitions));
  }
  for (const std::string& why : result.rejections) std::fprintf(out, "rejected: %s\n", why.c_str());
}

}  // namespace betty::planner
