// Helpers shared by the tests: a parsed and grounded task that keeps its domain and problem alive.
#pragma once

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

// Heap-allocated so that the Task's pointers to the domain and problem stay valid.
inline std::unique_ptr<Loaded> load_strings(const std::string& domain, const std::string& problem) {
  auto l = std::make_unique<Loaded>();
  l->d = pddl::parse_domain_string(domain);
  l->p = pddl::parse_problem_string(problem, l->d);
  l->t = planner::ground(l->d, l->p);
  return l;
}

inline std::unique_ptr<Loaded> load_files(const std::string& domain, const std::string& problem) {
  auto l = std::make_unique<Loaded>();
  l->d = pddl::parse_domain_file(domain);
  l->p = pddl::parse_problem_file(problem, l->d);
  l->t = planner::ground(l->d, l->p);
  return l;
}

}  // namespace betty::testing
