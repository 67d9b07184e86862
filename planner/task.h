// The ground planning task that search and heuristics work on.
//
// A task is propositional: facts are numbered 0..num_facts()-1. Facts are either *basic* (changed
// by operators) or *derived* (computed from the basic facts by the axioms, in strata). A state
// assigns true/false to every fact; derived facts are a function of the basic ones.
//
//   Operator   precondition: facts that must be true (pre_pos) and false (pre_neg);
//              effects: each effect has its own condition (empty = unconditional) and either adds
//              or deletes one basic fact. Conditions are evaluated in the state before the step;
//              PDDL's rule holds: if a fact is both added and deleted, it ends up true.
//   Axiom      head :- body_pos, not body_neg. Axioms of stratum k may test derived facts of
//              stratum k positively and of strata < k negatively. Derived facts are false unless
//              an axiom makes them true (least fixpoint per stratum).
//   Goal       facts that must be true / false at the end.
//
// Facts keep their lifted origin (predicate and objects) so that plans and diagnostics can name
// them. Auxiliary derived facts created while compiling complex conditions have predicate -1 and
// a descriptive name.
//
// Semantic attachments (docs/plugins.md). A ground atom of an *attached* predicate is a fact too
// (FactInfo::attached), so conditions name it like any other fact, but its truth is not part of a
// symbolic state: it is what the plugin answers for the state's world. Attached facts are numbered
// last, from num_state_facts() on, so a packed state covers only the facts [0, num_state_facts()).
// An operator's attached effects map the world to zero or more successor worlds, each with a cost
// that adds to the operator's.
//
// A Task is an immutable value after grounding; search keeps its own per-node data elsewhere.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace betty::pddl {
struct Domain;
struct Problem;
}  // namespace betty::pddl

namespace betty::planner {

using FactId = uint32_t;

struct FactInfo {
  int predicate = -1;     // -1 for auxiliary facts
  std::vector<int> args;  // object indices
  bool derived = false;
  bool attached = false;  // an atom of an attached predicate (predicate and args say which)
  std::string aux_name;   // only for auxiliary facts
};

struct AttachedEffect {
  int effect = -1;        // index into Domain::attached_effects
  std::vector<int> args;  // object indices
};

struct Effect {
  std::vector<FactId> cond_pos, cond_neg;
  FactId fact;
  bool add;
};

struct Operator {
  int action = -1;        // index into Domain::actions
  std::vector<int> args;  // objects bound to the action's parameters
  std::vector<FactId> pre_pos, pre_neg;
  std::vector<Effect> effects;
  std::vector<AttachedEffect> attached_effects;  // applied to the world in this order
  int64_t cost = 1;
};

struct Axiom {
  FactId head;
  std::vector<FactId> body_pos, body_neg;
  int stratum = 0;
};

struct Task {
  const pddl::Domain* domain = nullptr;
  const pddl::Problem* problem = nullptr;

  std::vector<FactInfo> facts;
  size_t num_attached_facts = 0;  // the last facts; [0, num_state_facts()) are symbolic
  std::vector<Operator> operators;
  std::vector<Axiom> axioms;  // sorted by stratum
  int num_strata = 0;
  std::vector<FactId> init;  // basic facts true initially
  std::vector<FactId> goal_pos, goal_neg;
  bool unit_cost = true;          // no (:metric minimize (total-cost)): every operator costs 1
  bool goal_unreachable = false;  // grounding proved the goal unreachable
  // Sets of basic facts of which at most one holds in every reachable state (planner/invariants.h;
  // grounding finds them). Each is sorted and has two facts or more; groups may overlap.
  std::vector<std::vector<FactId>> mutex_groups;

  size_t num_facts() const { return facts.size(); }
  bool has_axioms() const { return !axioms.empty(); }
  size_t num_state_facts() const { return facts.size() - num_attached_facts; }
  bool is_attached(FactId f) const { return f >= num_state_facts(); }
  // The domain declares attached predicates or effects: states carry a world.
  bool has_attachments() const;
  bool has_conditional_effects() const;

  // Calls f(std::vector<FactId>&) on every condition of the task: operator preconditions, effect
  // conditions, axiom bodies and the goal (positive and negative lists).
  template <typename F>
  void for_each_condition(F f) {
    for (Operator& op : operators) {
      f(op.pre_pos);
      f(op.pre_neg);
      for (Effect& e : op.effects) {
        f(e.cond_pos);
        f(e.cond_neg);
      }
    }
    for (Axiom& a : axioms) {
      f(a.body_pos);
      f(a.body_neg);
    }
    f(goal_pos);
    f(goal_neg);
  }

  std::string fact_name(FactId f) const;       // "(on a b)"
  std::string operator_name(size_t op) const;  // "(pick-up a)", as in plan files
};

// The task that heuristics see when `task` has attachments: the same symbolic facts (without the
// attached ones) and every attached literal dropped from every condition. Dropping a literal can
// only make a condition easier to satisfy, so every heuristic of the projection is optimistic about
// attachments, and an admissible one stays admissible (attached effects only add costs).
Task optimistic_projection(const Task& task);

}  // namespace betty::planner
