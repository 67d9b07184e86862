// Helpers shared by the tests: a parsed and grounded task that keeps its domain and problem alive.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "pddl/parser.h"
#include "planner/grounder.h"

namespace betty::testing {

// Gripper with adjacent rooms: a robot moves between rooms and carries balls in its grippers.
inline constexpr const char* kGripper = R"(
(define (domain g) (:requirements :strips :typing :equality :negative-preconditions)
  (:types room ball gripper)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?g - gripper)
               (carry ?b - ball ?g - gripper) (adjacent ?a ?b - room))
  (:action move :parameters (?from ?to - room)
    :precondition (and (at-robby ?from) (adjacent ?from ?to) (not (= ?from ?to)))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (at ?b ?r) (at-robby ?r) (free ?g))
    :effect (and (carry ?b ?g) (not (at ?b ?r)) (not (free ?g))))
  (:action drop :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (carry ?b ?g) (at-robby ?r))
    :effect (and (at ?b ?r) (free ?g) (not (carry ?b ?g)))))
)";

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
