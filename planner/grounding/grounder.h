// The grounder's state and phases, internal to grounding (planner/grounder.h is the public
// interface; docs/grounding.md describes the phases).
//
// One Grounder grounds one task: `run` (planner/grounder.cc) calls the phases in order, each
// defined in the file named beside it below, and each reading what the earlier ones left in the
// members. A Grounder is used once; the Task it returns points to the domain and problem.
//
// Ground conditions. Instantiating a lifted condition (`eval`) gives a GroundCondition: a tree
// of literals over task facts under `and` and `or`, with static atoms, equalities and quantifiers
// already decided. `compile_conj` turns one into a conjunction of literals, giving each `or` in
// it an auxiliary derived fact (`make_aux`) whose axioms are the disjuncts.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "pddl/ast.h"
#include "planner/grounder.h"
#include "planner/grounding/datalog.h"
#include "planner/grounding/normal_form.h"
#include "planner/task.h"
#include "planner/tuple_set.h"

namespace betty::planner::grounding {

// A condition instantiated on objects. kLit is the literal `fact` (`not fact` when `neg`); kAnd
// and kOr have children: as `eval` builds them, at least two, none of the node's own kind.
struct GroundCondition {
  enum class Kind : uint8_t { kTrue, kFalse, kLit, kAnd, kOr };
  Kind kind = Kind::kTrue;
  bool neg = false;
  FactId fact = 0;
  std::vector<GroundCondition> children;
};

// The object a term stands for under `bind` (variable -> object).
inline int term_value(const pddl::Term& t, const std::vector<int>& bind) {
  return t.kind == pddl::Term::Kind::kObject ? t.index : bind[t.index];
}

class Grounder {
 public:
  Grounder(const pddl::Domain& d, const pddl::Problem& p) : d_(d), p_(p) {}
  Task run(GroundingStats* stats);  // planner/grounder.cc

 private:
  // Relaxed alternatives of a condition (rules.cc): positive atoms, equalities, inequalities.
  struct Collected {
    std::vector<std::pair<int, std::vector<pddl::Term>>> atoms;
    std::vector<std::pair<pddl::Term, pddl::Term>> eqs, neqs;
    std::vector<int> quantified;  // existential variables that the atoms use
    void merge(const Collected& o) {
      atoms.insert(atoms.end(), o.atoms.begin(), o.atoms.end());
      eqs.insert(eqs.end(), o.eqs.begin(), o.eqs.end());
      neqs.insert(neqs.end(), o.neqs.begin(), o.neqs.end());
      quantified.insert(quantified.end(), o.quantified.begin(), o.quantified.end());
    }
  };
  class EqualityClasses;  // rules.cc

  // ---- the phases, in the order run() calls them ----
  // normal_form.cc: the fluent predicates; the NNF of every condition.
  void normalise();
  // strata.cc: the strata of the derived predicates (pred_stratum_).
  void stratify();
  // rules.cc: the Datalog rules of relaxed reachability (rules_), then their model (reach).
  void compile_rules();
  void reach();
  // instantiate.cc: task facts, initial state and cost values; then axioms, operators and goal.
  void make_facts();
  void make_initial_state();
  void read_cost_values();
  void instantiate_axioms();
  void instantiate_operators();
  void ground_goal();
  // strata.cc: the axioms sorted by stratum.
  void order_axioms();
  // relevance.cc: the facts and operators that can matter for the goal; drops the operators,
  // effects, axioms and initial facts that cannot.
  struct Relevance {
    std::vector<char> facts;      // per task fact
    std::vector<char> operators;  // per operator: it changes a relevant fact or the world
  };
  Relevance find_relevant() const;
  void drop_irrelevant(const Relevance& relevance);
  // renumber.cc: relevant symbolic facts first, then the attached facts; the others go.
  void renumber(const std::vector<char>& relevant);
  // grounder.cc
  void report(std::chrono::steady_clock::time_point start, GroundingStats& stats) const;

  // ---- rules.cc: compiling conditions and effects into rules ----
  int type_predicate(const std::vector<int>& types);
  std::vector<Collected> collect(const Nnf& n);
  Collected collect_atom(const Nnf& n);
  std::vector<Collected> collect_and(const Nnf& n);
  std::vector<Collected> collect_or(const Nnf& n);
  // Builds a rule: substitutes equalities, adds type atoms. `vars` is the variable table.
  void make_rule(DAtom head_template, const std::vector<pddl::Term>& head_args,
                 const std::vector<pddl::Variable>& vars, const std::vector<int>& typed_vars,
                 Collected c, std::vector<DAtom> extra_body);
  // Adds the type atoms of the rule's variables; false when the rule can never fire.
  bool add_type_atoms(Rule& rule, const std::vector<pddl::Variable>& vars,
                      const std::vector<int>& typed_vars, const std::vector<int>& quantified,
                      EqualityClasses& classes, const std::vector<char>& in_atom,
                      const std::vector<char>& used);
  void add_effect_rules(const pddl::Effect& e, int action_pred, const pddl::Action& a,
                        std::vector<int> forall_vars, std::vector<Collected> cond);

  // ---- conditions.cc: ground conditions ----
  // Binds `vars` to every combination of objects of their types and calls `body` (which returns
  // false to stop early); leaves the variables unbound afterwards.
  template <typename Body>
  void for_each_binding(const std::vector<int>& vars, std::vector<int>& bind, Body body) {
    size_t k = vars.size();
    std::vector<std::vector<int>> domains(k);
    for (size_t i = 0; i < k; ++i) {
      domains[i] = p_.objects_of(d_vars_->at(vars[i]).types);
      if (domains[i].empty()) return;
    }
    std::vector<size_t> idx(k, 0);
    while (true) {
      for (size_t i = 0; i < k; ++i) bind[vars[i]] = domains[i][idx[i]];
      if (!body()) break;
      size_t i = 0;
      while (i < k && ++idx[i] == domains[i].size()) idx[i++] = 0;
      if (i == k) break;
    }
    for (size_t i = 0; i < k; ++i) bind[vars[i]] = -1;
  }
  // The Datalog fact of an atom, or -1 when it is not reachable.
  int64_t lookup(int pred, const std::vector<pddl::Term>& args, const std::vector<int>& bind);
  // The task fact of an attached atom, made on first use; -1 when an argument does not have the
  // type the attached predicate declares (the atom is then false, and no plugin is asked).
  int64_t attached_fact(int pred, const std::vector<pddl::Term>& args,
                        const std::vector<int>& bind);
  bool has_type(int obj, const std::vector<int>& types) const {
    for (int t : types) {
      const auto& objs = p_.objects_of_type[t];
      if (std::binary_search(objs.begin(), objs.end(), obj)) return true;
    }
    return false;
  }
  GroundCondition eval(const Nnf& n, std::vector<int>& bind);
  GroundCondition eval_atom(const Nnf& n, const std::vector<int>& bind);
  GroundCondition eval_junction(const Nnf& n, std::vector<int>& bind);  // and, or, quantifiers
  // Grounds a literal conjunction (is_literal_conjunction) without building a tree; false when
  // it is false.
  bool ground_literals(const Nnf& n, const std::vector<int>& bind, std::vector<FactId>& pos,
                       std::vector<FactId>& neg);
  bool ground_literal(const Nnf& x, const std::vector<int>& bind, std::vector<FactId>& pos,
                      std::vector<FactId>& neg);
  void compile_conj(const GroundCondition& g, std::vector<FactId>& pos, std::vector<FactId>& neg);
  FactId make_aux(const GroundCondition& g);
  // The lowest stratum of an axiom whose body has `f` (negated or not).
  int requirement(FactId f, bool negated) const;
  void add_axioms_for(FactId head, const GroundCondition& body, int stratum);

  // ---- instantiate.cc: one action instance ----
  // Fills `op` from the action instance `ai(args)`; false when it is not an operator of the task
  // (precondition false or contradictory, or no effect).
  bool instantiate_operator(int ai, const int32_t* args, std::vector<int>& bind, Operator& op);
  void instantiate_effect(const pddl::Effect& e, std::vector<int>& bind,
                          const std::vector<FactId>& cpos, const std::vector<FactId>& cneg,
                          Operator& op, bool conditional);
  AttachedEffect ground_attached_effect(const pddl::Effect& e, const std::vector<int>& bind);
  void add_cost(const pddl::Effect& e, const std::vector<int>& bind, bool conditional,
                Operator& op);

  const pddl::Domain& d_;
  const pddl::Problem& p_;

  // normalise
  std::vector<char> fluent_;  // per domain predicate: derived, or changed by an effect
  int num_domain_preds_ = 0;
  std::vector<Nnf> action_pre_;
  std::vector<char> action_simple_;  // per action: its precondition is a literal conjunction
  std::unordered_map<const pddl::Effect*, Nnf> when_cond_;
  std::vector<Nnf> rule_body_;                        // per derived rule: NNF of its body
  std::vector<std::vector<int>> derived_rule_index_;  // per predicate: its derived rules
  // stratify
  std::vector<int> pred_stratum_;
  // compile_rules: type predicates follow the domain's, action predicates the type predicates
  std::map<std::vector<int>, int> type_preds_;
  std::vector<std::vector<int>> type_pred_types_;
  int first_action_pred_ = 0;
  std::vector<Rule> rules_;
  // reach
  std::optional<Datalog> datalog_;
  const TupleSet* facts_ = nullptr;  // the reachable Datalog facts
  // make_facts and instantiation
  const std::vector<pddl::Variable>* d_vars_ = nullptr;  // variable table of what is instantiated
  std::vector<int32_t> task_fact_;                       // Datalog fact id -> task fact id, or -1
  std::vector<int32_t> probe_;
  Task task_;
  std::vector<int> fact_stratum_;  // per task fact: stratum for derived, -1 for basic
  TupleSet aux_keys_;
  std::vector<FactId> aux_fact_of_key_;
  TupleSet attached_keys_;  // predicate, objects -> index into attached_fact_of_key_
  std::vector<FactId> attached_fact_of_key_;
  TupleSet cost_values_keys_;
  std::vector<int64_t> cost_values_;
  size_t action_instances_ = 0;
  // drop_irrelevant, renumber
  size_t irrelevant_operators_ = 0, irrelevant_facts_ = 0;
};

}  // namespace betty::planner::grounding
