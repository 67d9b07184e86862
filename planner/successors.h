// Successor generation and operator application over packed states.
//
// Operators are flattened into contiguous arrays. Applicable operators are found through an index
// instead of testing every operator: each operator is filed under one of its positive
// preconditions (the one that occurs in the fewest operators' preconditions, a proxy for "rarely
// true"), so a state only tests the operators filed under its true facts, plus those without
// positive preconditions.
//
//   SuccessorGenerator gen(task);
//   gen.applicable(bits, ops);                 // ascending operator ids
//   gen.apply(op, bits, out); axioms.evaluate(out);
//
// Application follows PDDL: effect conditions read the state before the step, deletes are applied
// before adds. The caller evaluates axioms on the result.
//
// Attached literals (semantic attachments) are kept apart from the symbolic ones: `applicable`
// tests only symbolic preconditions, and the caller then asks `attached_hold` (which asks the
// plugins, through AttachedFacts, only for operators that passed the cheap tests). Effect
// conditions with attached literals are evaluated in `apply` through the same AttachedFacts.
#pragma once

#include <cstdint>
#include <vector>

#include "planner/state.h"
#include "planner/task.h"

namespace betty::planner {

class SuccessorGenerator {
 public:
  explicit SuccessorGenerator(const Task& task);

  // Appends the applicable operators of `bits`, in ascending id order, to `out` (cleared first).
  void applicable(const uint64_t* bits, std::vector<uint32_t>& out) const;
  bool is_applicable(uint32_t op, const uint64_t* bits) const;
  // The attached preconditions of `op` in the world of `attached` (true if it has none).
  bool attached_hold(uint32_t op, AttachedFacts& attached) const {
    const Op& o = ops_[op];
    for (uint32_t i = o.att_begin; i < o.att_end; ++i) {
      if (!attached.holds_literal(attached_conds_[i])) return false;
    }
    return true;
  }
  // Writes the successor's symbolic bits (without derived facts) into `out` (words() long).
  // `attached` (in the world before the step) is needed when an effect condition is attached.
  void apply(uint32_t op, const uint64_t* bits, uint64_t* out,
             AttachedFacts* attached = nullptr) const;
  size_t words() const { return words_; }

 private:
  struct Op {
    uint32_t pre_begin, pre_end, neg_begin, neg_end;  // into conds_
    uint32_t eff_begin, eff_end;                      // into effects_
    uint32_t att_begin, att_end;                      // into attached_conds_
  };
  struct Eff {
    uint32_t cond_begin, cond_pos_end, cond_end;  // into conds_: positive, then negative
    uint32_t att_begin, att_end;                  // into attached_conds_
    FactId fact;
    bool add;
  };
  bool effect_fires(const Eff& e, const uint64_t* bits, AttachedFacts* attached) const;
  bool holds(const uint64_t* bits, uint32_t begin, uint32_t pos_end, uint32_t end) const {
    for (uint32_t i = begin; i < pos_end; ++i) {
      if (!test_bit(bits, conds_[i])) return false;
    }
    for (uint32_t i = pos_end; i < end; ++i) {
      if (test_bit(bits, conds_[i])) return false;
    }
    return true;
  }

  size_t words_;
  std::vector<Op> ops_;
  std::vector<Eff> effects_;
  std::vector<FactId> conds_;
  std::vector<uint32_t> attached_conds_;         // literals, see AttachedFacts
  std::vector<std::vector<uint32_t>> watchers_;  // fact -> operators filed under it
  std::vector<uint32_t> unconditioned_;          // operators without positive preconditions
};

}  // namespace betty::planner
