// Grounding: from a lifted domain and problem to a propositional Task.
//
//   pddl::Domain d = ...; pddl::Problem p = ...;
//   planner::GroundingStats stats;
//   planner::Task task = planner::ground(d, p, &stats);
//
// Steps (docs/grounding.md has the details; planner/grounding/ has one file per phase):
//  1. Conditions are put in negation normal form; `imply` becomes `or`.
//  2. A Datalog program over-approximates what is reachable when delete effects and negative
//     conditions are ignored: one rule per action (its necessary positive atoms, with parameter
//     types as unary atoms, equalities substituted, inequalities as filters), one per add effect
//     and one per derived-predicate rule. A semi-naive fixpoint with indexed joins computes it.
//  3. Every reachable action instance gets its precondition and effects instantiated: quantifiers
//     are expanded over the objects of their type, static atoms are evaluated against the
//     initial state, unreachable atoms are false. Instances whose precondition is false vanish.
//  4. Conditions that are not conjunctions of literals (disjunctions, nested quantifiers) are
//     compiled into auxiliary derived facts with their own axioms, so that operators, effect
//     conditions and the goal are conjunctions of literals.
//  5. Derived predicates are stratified (negation must not pass through recursion).
//  6. What cannot matter for the goal is pruned (backward relevance): operators that change no
//     relevant fact, effects on irrelevant facts, irrelevant facts and their axioms.
//  7. Invariant synthesis finds the task's mutex groups (planner/invariants.h).
//
// The Task keeps pointers to the domain and problem, which must outlive it.
#pragma once

#include <cstddef>

#include "planner/task.h"

namespace betty::planner {

struct GroundingStats {
  double seconds = 0;
  size_t relaxed_facts = 0;     // facts of the Datalog fixpoint (atoms, types, action instances)
  size_t action_instances = 0;  // reachable action instances before instantiation
  size_t auxiliary_facts = 0;
  size_t irrelevant_operators = 0, irrelevant_facts = 0;  // pruned: they cannot matter for the goal
  size_t invariant_candidates = 0;  // candidates the invariant synthesis checked
  bool invariants_truncated = false;  // its work limit stopped it (the groups found are sound)
  double invariant_seconds = 0;       // its share of `seconds`
};

// Throws pddl::InputError for problems only found while grounding (an undefined action cost, a
// negative derived-predicate cycle).
Task ground(const pddl::Domain& domain, const pddl::Problem& problem,
            GroundingStats* stats = nullptr);

}  // namespace betty::planner
