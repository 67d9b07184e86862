// Negation normal form of PDDL conditions, internal to grounding (planner/grounder.h is the
// public interface).
//
// `to_nnf(f, neg)` returns the NNF of `f` (of `not f` when `neg`): negations sit only on atoms
// and equalities, `imply` becomes `or`, and quantifiers keep their variables. The result does
// not refer to `f`. `is_literal_conjunction` tells whether a condition can be grounded literal by
// literal (planner/grounding/conditions.cc) without evaluating it as a tree.
#pragma once

#include <cstdint>
#include <vector>

#include "pddl/ast.h"

namespace betty::planner::grounding {

struct Nnf {
  enum class Kind : uint8_t {
    kTrue,
    kFalse,
    kAtom,
    kNegAtom,
    kEq,
    kNeq,
    kAnd,
    kOr,
    kExists,
    kForall
  };
  Kind kind = Kind::kTrue;
  int predicate = -1;
  std::vector<pddl::Term> args;
  std::vector<Nnf> sub;
  std::vector<int> vars;
};

Nnf to_nnf(const pddl::Formula& f, bool neg);

// True for a literal (or `true`) and for a conjunction of them.
bool is_literal_conjunction(const Nnf& n);

}  // namespace betty::planner::grounding
