// Mutex groups: sets of facts of which at most one is true in every reachable state.
//
// Invariant synthesis in the manner of Helmert (2009, "Concise finite-domain representations for
// PDDL planning tasks", the synthesis of Fast Downward's translator), with the lifted candidates
// checked on the ground task:
//
//  - A *candidate* is a set of atoms over distinct predicates, each with k parameters of the
//    candidate bound to k of its argument positions and at most one argument left free (counted).
//    Its *instances* are the groups of facts that agree on the parameters: for the candidate
//    {at(p, ·), in(p, ·)} the instance for p = pkg1 holds every at(pkg1, x) and in(pkg1, y).
//  - An instance is a mutex group when at most one of its facts is true initially and no operator
//    can make a second one true: every operator that adds a fact of the group adds only one, and
//    either requires that fact already or requires and deletes (unconditionally) another fact of
//    the group. By induction over plans, at most one fact of the group holds in every reachable
//    state. Each instance is checked on its own, so an instance that passes is a group even where
//    other instances of its candidate fail.
//  - The candidates start from each predicate that operators change, with no counted argument or
//    one. When an instance fails because an operator adds a fact of it without deleting one, the
//    facts that the operator requires and deletes propose larger candidates (the predicate of such
//    a fact joins with its parameters bound where the instance's values sit), which are checked in
//    turn (Helmert's refinement).
//
// Conditional effects are judged conservatively: a conditional add counts as an add, a conditional
// delete never balances one. Derived and attached facts are in no group.
//
//   InvariantStats st;
//   task.mutex_groups = find_mutex_groups(task, &st);
//   std::vector<std::vector<FactId>> vars = choose_variables(task);  // disjoint, for packing
#pragma once

#include <cstddef>
#include <vector>

#include "planner/task.h"

namespace betty::planner {

struct InvariantStats {
  double seconds = 0;
  size_t candidates = 0;   // candidates checked
  size_t groups = 0;       // mutex groups found (of two facts or more, distinct)
  bool truncated = false;  // the work limit stopped the refinement early (the groups are sound)
};

// The mutex groups of `task` (of at least two facts each, each sorted, none repeated). Sound for
// the states reachable from the initial state by the operators.
std::vector<std::vector<FactId>> find_mutex_groups(const Task& task,
                                                   InvariantStats* stats = nullptr);

// Disjoint groups covering as many basic facts as possible, chosen greedily from
// task.mutex_groups (each time the group with the most facts not yet covered, as Fast Downward's
// translator does): the finite-domain variables of the task, each with a value per fact and one
// for "none of them". Facts in no chosen group are left out (each is a binary variable).
std::vector<std::vector<FactId>> choose_variables(const Task& task);

}  // namespace betty::planner
