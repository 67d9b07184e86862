// Helpers of the search and heuristic tests: a search whose plan the lifted validator checks,
// and A* configurations.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "planner/search/search.h"
#include "tests/test_util.h"
#include "validator/validator.h"

namespace betty::planner {

// Checks a search's plan with the lifted validator: valid, and of the cost the search said.
inline void expect_valid(const testing::Loaded& l, const SearchResult& r) {
  validator::Plan plan;
  for (uint32_t op : r.plan) {
    validator::PlanStep s;
    s.action = l.d.actions[l.t.operators[op].action].name;
    for (int a : l.t.operators[op].args) s.args.push_back(l.p.objects[a].name);
    plan.steps.push_back(s);
  }
  validator::Result v = validator::validate(l.d, l.p, plan);
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_EQ(v.cost, r.cost);
}

// Runs the search and checks the plan with the lifted validator.
inline SearchResult solve(const testing::Loaded& l, SearchOptions o) {
  SearchResult r = search(l.t, o);
  if (r.status == SearchStatus::kSolved) expect_valid(l, r);
  return r;
}

// The rows of the shared set's reference.tsv, by column name.
inline std::vector<std::map<std::string, std::string>> reference_rows(const std::string& bench) {
  std::ifstream in(bench + "/reference.tsv");
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  std::getline(in, line);
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
      size_t tab = s.find('\t', start);
      out.push_back(s.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) return out;
      start = tab + 1;
    }
  };
  std::vector<std::string> header = split(line);
  while (std::getline(in, line)) {
    auto cols = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cols.size(); ++i) row[header[i]] = cols[i];
    rows.push_back(row);
  }
  return rows;
}

inline SearchOptions astar(const std::string& h) {
  SearchOptions o;
  o.algorithm = SearchAlgorithm::kAStar;
  o.heuristic = h;
  return o;
}

// A* with `h`, each state rechecked with `recheck` before expansion.
inline SearchOptions astar(const std::string& h, const std::string& recheck) {
  SearchOptions o = astar(h);
  o.recheck_heuristic = recheck;
  return o;
}

}  // namespace betty::planner
