// Grounding's instantiation phases, on the reachable model (make_facts to ground_goal). The task's
// facts, initial state and cost values; the axioms of the reachable derived facts; an operator for
// every reachable action instance whose precondition can hold; the goal. Conditions are grounded by
// planner/grounding/conditions.cc.
#include <algorithm>
#include <string>

#include "planner/grounding/grounder.h"

namespace betty::planner::grounding {

using pddl::Term;

namespace {

void sort_unique(std::vector<FactId>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

// Task facts: reachable atoms of fluent predicates, in order of discovery.
void Grounder::make_facts() {
  const TupleSet& facts = *facts_;
  task_fact_.assign(facts.size(), -1);
  for (uint32_t f = 0; f < facts.size(); ++f) {
    const int32_t* t = facts.get(f);
    if (t[0] >= num_domain_preds_ || !fluent_[t[0]]) continue;
    task_fact_[f] = static_cast<int32_t>(task_.facts.size());
    FactInfo info;
    info.predicate = t[0];
    info.args.assign(t + 1, t + facts.length(f));
    info.derived = d_.predicates[t[0]].derived;
    fact_stratum_.push_back(info.derived ? pred_stratum_[t[0]] : -1);
    task_.facts.push_back(std::move(info));
  }
}

void Grounder::make_initial_state() {
  for (const auto& atom : p_.init) {
    if (!fluent_[atom.predicate]) continue;
    std::vector<Term> args;
    for (int o : atom.args) args.push_back({Term::Kind::kObject, o});
    int64_t id = lookup(atom.predicate, args, {});
    task_.init.push_back(static_cast<FactId>(task_fact_[id]));
  }
  sort_unique(task_.init);
}

// The values of the cost functions in :init (the last one of a term counts).
void Grounder::read_cost_values() {
  for (const auto& v : p_.init_values) {
    std::vector<int32_t> key{v.function};
    key.insert(key.end(), v.args.begin(), v.args.end());
    auto [id, fresh] = cost_values_keys_.insert(key.data(), static_cast<uint32_t>(key.size()));
    if (fresh) {
      cost_values_.push_back(v.value);
    } else {
      cost_values_[id] = v.value;
    }
  }
  task_.unit_cost = !p_.minimize_total_cost;
}

// Each reachable derived atom: its rules' bodies instantiated, one axiom per disjunct.
void Grounder::instantiate_axioms() {
  const TupleSet& facts = *facts_;
  std::vector<int> bind;
  for (uint32_t f = 0; f < facts.size(); ++f) {
    const int32_t* t = facts.get(f);
    if (t[0] >= num_domain_preds_ || !d_.predicates[t[0]].derived) continue;
    int pred = t[0];
    for (int r : derived_rule_index_[pred]) {
      const auto& rule = d_.derived_rules[r];
      d_vars_ = &rule.variables;
      bind.assign(rule.variables.size(), -1);
      for (size_t i = 0; i < d_.predicates[pred].params.size(); ++i) bind[i] = t[i + 1];
      GroundCondition g = eval(rule_body_[r], bind);
      add_axioms_for(static_cast<FactId>(task_fact_[f]), g, pred_stratum_[pred]);
    }
  }
}

void Grounder::instantiate_operators() {
  const TupleSet& facts = *facts_;
  std::vector<int> bind;
  for (uint32_t f = 0; f < facts.size(); ++f) {
    const int32_t* t = facts.get(f);
    if (t[0] < first_action_pred_) continue;
    ++action_instances_;
    Operator op;
    if (instantiate_operator(t[0] - first_action_pred_, t + 1, bind, op))
      task_.operators.push_back(std::move(op));
  }
}

bool Grounder::instantiate_operator(int ai, const int32_t* args, std::vector<int>& bind,
                                    Operator& op) {
  const pddl::Action& a = d_.actions[ai];
  d_vars_ = &a.variables;
  bind.assign(a.variables.size(), -1);
  for (int i = 0; i < a.num_params; ++i) bind[i] = args[i];
  op.action = ai;
  op.args.assign(args, args + a.num_params);
  op.cost = 0;
  if (action_simple_[ai]) {
    if (!ground_literals(action_pre_[ai], bind, op.pre_pos, op.pre_neg)) return false;
  } else {
    GroundCondition g = eval(action_pre_[ai], bind);
    if (g.kind == GroundCondition::Kind::kFalse) return false;
    compile_conj(g, op.pre_pos, op.pre_neg);
  }
  instantiate_effect(a.effect, bind, {}, {}, op, false);
  if (task_.unit_cost) op.cost = 1;
  if (op.effects.empty() && op.attached_effects.empty()) return false;
  sort_unique(op.pre_pos);
  sort_unique(op.pre_neg);
  // A precondition both true and false can never hold.
  for (FactId x : op.pre_neg) {
    if (std::binary_search(op.pre_pos.begin(), op.pre_pos.end(), x)) return false;
  }
  return true;
}

// Adds the effects of `e` to `op`, under the condition `cpos`, not `cneg` (`conditional` inside
// `when` or `forall`).
void Grounder::instantiate_effect(const pddl::Effect& e, std::vector<int>& bind,
                                  const std::vector<FactId>& cpos, const std::vector<FactId>& cneg,
                                  Operator& op, bool conditional) {
  using K = pddl::Effect::Kind;
  switch (e.kind) {
    case K::kAnd:
      for (const auto& s : e.sub) instantiate_effect(s, bind, cpos, cneg, op, conditional);
      return;
    case K::kForall:
      for_each_binding(e.vars, bind, [&] {
        instantiate_effect(e.sub[0], bind, cpos, cneg, op, true);
        return true;
      });
      return;
    case K::kWhen: {
      GroundCondition g = eval(when_cond_.at(&e), bind);
      if (g.kind == GroundCondition::Kind::kFalse) return;
      std::vector<FactId> pos = cpos, neg = cneg;
      compile_conj(g, pos, neg);
      instantiate_effect(e.sub[0], bind, pos, neg, op, true);
      return;
    }
    case K::kAdd:
    case K::kDelete: {
      int64_t id = lookup(e.predicate, e.args, bind);
      if (id < 0) {
        if (e.kind == K::kDelete) return;  // deleting what can never hold
        throw pddl::InputError(
            d_.file, e.loc,
            "internal error: an add effect was not found reachable while grounding");
      }
      Effect eff;
      eff.cond_pos = cpos;
      eff.cond_neg = cneg;
      eff.fact = static_cast<FactId>(task_fact_[id]);
      eff.add = e.kind == K::kAdd;
      op.effects.push_back(std::move(eff));
      return;
    }
    case K::kAttached:
      op.attached_effects.push_back(ground_attached_effect(e, bind));
      return;
    case K::kIncrease:
      add_cost(e, bind, conditional, op);
      return;
  }
}

AttachedEffect Grounder::ground_attached_effect(const pddl::Effect& e,
                                                const std::vector<int>& bind) {
  AttachedEffect ae;
  ae.effect = e.predicate;
  for (const Term& t : e.args) ae.args.push_back(term_value(t, bind));
  const auto& params = d_.attached_effects[e.predicate].params;
  for (size_t i = 0; i < params.size(); ++i) {
    if (!has_type(ae.args[i], params[i].types)) {
      throw pddl::InputError(d_.file, e.loc,
                             "attached effect " +
                                 pddl::quote(d_.attached_effects[e.predicate].name) + ": object " +
                                 pddl::quote(p_.objects[ae.args[i]].name) +
                                 " does not have the type of parameter " + params[i].name);
    }
  }
  return ae;
}

// An `increase (total-cost)` effect: a constant, or a cost function's value in :init.
void Grounder::add_cost(const pddl::Effect& e, const std::vector<int>& bind, bool conditional,
                        Operator& op) {
  if (conditional) {
    throw pddl::InputError(d_.file, e.loc,
                           "a cost increase inside 'when' or 'forall' is not supported",
                           pddl::ErrorCategory::kUnsupported);
  }
  if (e.increase_function < 0) {
    op.cost += e.increase_value;
    return;
  }
  probe_.clear();
  probe_.push_back(e.increase_function);
  for (const Term& t : e.args) probe_.push_back(term_value(t, bind));
  int64_t vid = cost_values_keys_.find(probe_);
  if (vid < 0) {
    std::string fn = "(" + d_.functions[e.increase_function].name;
    for (size_t i = 1; i < probe_.size(); ++i) fn += " " + p_.objects[probe_[i]].name;
    fn += ")";
    throw pddl::InputError(p_.file, {},
                           "cost " + fn + " is used by action " + d_.actions[op.action].name +
                               " but has no value in :init");
  }
  op.cost += cost_values_[vid];
}

void Grounder::ground_goal() {
  d_vars_ = &p_.goal_variables;
  std::vector<int> bind(p_.goal_variables.size(), -1);
  GroundCondition g = eval(to_nnf(p_.goal, false), bind);
  if (g.kind == GroundCondition::Kind::kFalse) {
    task_.goal_unreachable = true;
  } else {
    compile_conj(g, task_.goal_pos, task_.goal_neg);
  }
}

}  // namespace betty::planner::grounding
