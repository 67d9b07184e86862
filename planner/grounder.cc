// planner::ground and the order of the grounding phases. The phases live in planner/grounding/,
// one file each (planner/grounding/grounder.h lists them).
#include "planner/grounder.h"

#include <chrono>

#include "planner/grounding/grounder.h"
#include "planner/invariants.h"

namespace betty::planner {

namespace grounding {

Task Grounder::run(GroundingStats* stats) {
  auto start = std::chrono::steady_clock::now();
  normalise();              // conditions in negation normal form; the fluent predicates
  stratify();               // strata of the derived predicates, on the lifted rules
  compile_rules();          // the Datalog program of relaxed reachability
  reach();                  // its model: the reachable atoms and action instances
  make_facts();             // task facts: the reachable atoms of fluent predicates
  make_initial_state();     // the initial facts among them
  read_cost_values();       // the cost functions' values; whether costs are unit
  instantiate_axioms();     // of the reachable derived atoms
  instantiate_operators();  // of the reachable action instances
  ground_goal();            // a conjunction of literals, or unreachable
  order_axioms();           // by stratum

  Relevance relevance = find_relevant();  // backward from the goal
  drop_irrelevant(relevance);             // operators, effects, axioms, initial facts
  renumber(relevance.facts);              // irrelevant facts go, attached facts come last
  InvariantStats invariants;
  task_.mutex_groups = find_mutex_groups(task_, &invariants);  // planner/invariants.h
  if (stats) {
    report(start, *stats);
    stats->invariant_candidates = invariants.candidates;
    stats->invariants_truncated = invariants.truncated;
    stats->invariant_seconds = invariants.seconds;
  }
  return std::move(task_);
}

void Grounder::report(std::chrono::steady_clock::time_point start, GroundingStats& stats) const {
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.relaxed_facts = facts_->size();
  stats.action_instances = action_instances_;
  stats.auxiliary_facts = aux_fact_of_key_.size();
  stats.irrelevant_operators = irrelevant_operators_;
  stats.irrelevant_facts = irrelevant_facts_;
}

}  // namespace grounding

Task ground(const pddl::Domain& domain, const pddl::Problem& problem, GroundingStats* stats) {
  return grounding::Grounder(domain, problem).run(stats);
}

}  // namespace betty::planner
