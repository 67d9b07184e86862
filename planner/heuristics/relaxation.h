// The delete relaxation shared by h_max, h_add, h_FF and LM-cut.
//
// Propositions are the task's facts, then one artificial "goal" proposition and one artificial
// "true" proposition that holds in every state (the precondition of otherwise unconditioned
// relaxed operators, so that every relaxed operator has at least one precondition).
// Relaxed (unary-effect or multi-effect) operators:
//   - per operator: one with its positive precondition and all unconditional add effects;
//   - per conditional add effect: one with precondition + effect condition and that add;
//   - per axiom: one with the positive body and the head, cost 0;
//   - the goal operator: the positive goal facts -> the goal proposition, cost 0.
// `source` names the task operator a relaxed operator stems from (-1 for axioms and the goal).
//
// Negative conditions are dropped, unless `negative_conditions` is set (every heuristic but
// lmcount-natural sets it): then each basic fact f that some precondition, effect condition, axiom
// body or the goal requires false gets a complement proposition "not f", numbered after the
// artificial ones. It holds in the states where f is false and is added by every (relaxed) operator
// that deletes f, with that delete's condition; the requirement "f false" becomes the precondition
// "not f". Every plan is still a relaxed plan (whenever f is false after having been true, a step
// deleted it), so h+ stays a lower bound, and operators that need f false are no longer free of
// that requirement: Fast Downward's translation gets the same from the "false" value of f's
// variable.
//
// Derived facts required false get complements as well with `derived_negations` (h_max, h_add,
// h_FF and LM-cut set it): "not d" holds in the states where d is false, and is reached once every
// axiom with head d has a false body literal (the complement of a positive body fact, itself
// reached the same way when that fact is derived, or a negative body fact made true); a proposition
// per axiom stands for "its body is false", so the negation takes no more operators than the
// axioms' bodies have literals. Whenever d turns false in a plan, each of its axioms has lost a
// body literal by then, so every plan is still a relaxed plan. A derived fact on a cycle of
// positive dependencies keeps its negation free (the relaxation cannot tell that it turns false),
// as do bodies with attached atoms. Without `derived_negations` (the landmarks), negative
// conditions on derived facts are dropped.
#pragma once

#include <cstdint>
#include <vector>

#include "planner/heuristics/heuristic.h"
#include "planner/task.h"

namespace betty::planner {

struct RelaxedTask {
  struct Op {
    uint32_t pre_begin, pre_end;  // into pre
    uint32_t eff_begin, eff_end;  // into eff
    int32_t source;               // task operator, or -1
    int64_t cost;                 // adjusted cost of the source (0 for axioms and the goal)
  };
  uint32_t num_props = 0;
  uint32_t goal_prop = 0, true_prop = 0;
  std::vector<Op> ops;
  std::vector<uint32_t> pre, eff;
  std::vector<uint32_t> precondition_of_begin;  // CSR: props -> ops with it as precondition
  std::vector<uint32_t> precondition_of;
  std::vector<uint32_t> achievers_begin;  // CSR: props -> ops that add it
  std::vector<uint32_t> achievers;
  // With negative_conditions: (basic fact, its complement proposition), by fact, numbered
  // contiguously from true_prop + 1 on; with derived_negations also (derived fact, complement),
  // numbered after them, and then the propositions "this axiom's body is false".
  std::vector<std::pair<uint32_t, uint32_t>> complements;
  std::vector<std::pair<uint32_t, uint32_t>> derived_complements;

  RelaxedTask(const Task& task, CostType cost_type, bool negative_conditions = false,
              bool derived_negations = false);

  // The propositions true in the state `bits`: its facts, the complements of the false ones, and
  // true_prop (f(p) for each, in that order; state_props collects them).
  template <typename F>
  void for_each_state_prop(const Task& task, const uint64_t* bits, F f) const {
    const size_t words = (task.num_facts() + 63) / 64;
    for (size_t w = 0; w < words; ++w) {
      for (uint64_t word = bits[w]; word; word &= word - 1)
        f(static_cast<uint32_t>(w * 64 + __builtin_ctzll(word)));
    }
    for (const auto& [fact, c] : complements) {
      if (!((bits[fact >> 6] >> (fact & 63)) & 1)) f(c);
    }
    for (const auto& [fact, c] : derived_complements) {
      if (!((bits[fact >> 6] >> (fact & 63)) & 1)) f(c);
    }
    f(true_prop);
  }
  void state_props(const Task& task, const uint64_t* bits, std::vector<uint32_t>& out) const;

 private:
  void add_derived_negations(const Task& task, const std::vector<int64_t>& complement,
                             const std::vector<std::vector<uint32_t>>& axioms_of);
};

// h_max, h_add and h_FF: one generalized Dijkstra exploration, parameterised.
class RelaxationHeuristic : public Heuristic {
 public:
  enum class Kind { kMax, kAdd, kFF };
  RelaxationHeuristic(const Task& task, CostType cost_type, Kind kind);

 protected:
  int64_t compute(uint32_t state, const uint64_t* bits, const EvaluationRequest& ask,
                  Evaluation& out) override;

 private:
  void explore(const uint64_t* bits);

  const Task& task_;
  RelaxedTask rt_;
  Kind kind_;
  std::vector<int64_t> cost_;         // per proposition
  std::vector<int32_t> supporter_;    // per proposition: relaxed op, or -1
  std::vector<int32_t> unsatisfied_;  // per relaxed op
  std::vector<int64_t> acc_;          // per relaxed op: max or sum of precondition costs
  std::vector<std::pair<int64_t, uint32_t>> heap_;
  std::vector<std::vector<uint32_t>> buckets_;
  std::vector<char> marked_op_;  // per task operator (FF)
  std::vector<char> marked_prop_;
  std::vector<uint32_t> stack_, marked_list_;
};

}  // namespace betty::planner
