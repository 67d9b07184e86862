// Helpers shared by the tests: a parsed and grounded task that keeps its domain and problem alive.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "pddl/parser.h"
#include "planner/grounder.h"

namespace betty::testing {

struct Loaded {
  pddl::Domain d;
  pddl::Problem p;
  planner::Task t;
};

// Grounds `domain` and `problem` into a heap-allocated Loaded, so that the Task's pointers to the
// domain and problem stay valid.
inline std::unique_ptr<Loaded> ground_into(
    pddl::Domain domain, const std::function<pddl::Problem(const pddl::Domain&)>& problem) {
  auto l = std::make_unique<Loaded>();
  l->d = std::move(domain);
  l->p = problem(l->d);
  l->t = planner::ground(l->d, l->p);
  return l;
}

inline std::unique_ptr<Loaded> load_strings(const std::string& domain, const std::string& problem) {
  return ground_into(pddl::parse_domain_string(domain),
                     [&](const pddl::Domain& d) { return pddl::parse_problem_string(problem, d); });
}

inline std::unique_ptr<Loaded> load_files(const std::string& domain, const std::string& problem) {
  return ground_into(pddl::parse_domain_file(domain),
                     [&](const pddl::Domain& d) { return pddl::parse_problem_file(problem, d); });
}

}  // namespace betty::testing
