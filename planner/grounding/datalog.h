// The Datalog engine of relaxed reachability, internal to grounding.
//
//   Datalog dl(num_preds);
//   dl.add_rule(rule);              // head :- body, with inequality filters
//   dl.add_fact(pred, {o1, o2});    // the initial facts
//   dl.run();                       // the least model (semi-naive fixpoint)
//   const TupleSet& model = dl.facts();   // [pred, objects...] in order of derivation
//
// Rules have no negated atoms (inequalities are filters). Terms are variables (>= 0, below the
// rule's num_vars) or objects (object_term). Each new fact is joined with the facts processed
// before it, with a greedy join order per body atom (join_plan) and indices on (predicate,
// argument, object). Fact ids are the TupleSet's: the initial facts first, then the derived ones in
// the order they were found, so the model's numbering depends only on the rules' and facts' order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "planner/tuple_set.h"

namespace betty::planner::grounding {

// A term of a rule: >= 0 is a variable, < 0 is the object -(t + 1).
using DTerm = int32_t;
inline DTerm object_term(int obj) {
  return -(obj + 1);
}
inline int term_object(DTerm t) {
  return -t - 1;
}

struct DAtom {
  int pred;
  std::vector<DTerm> args;
};

struct Rule {
  DAtom head;
  std::vector<DAtom> body;
  std::vector<std::pair<DTerm, DTerm>> neq;
  int num_vars = 0;
  std::vector<std::vector<int>> plans;  // plans[i]: join order of the other body atoms
};

// Greedy join order of the body atoms other than `first` (all of them when `first` < 0): next
// the atom with the most bound variables, then the fewest free ones.
std::vector<int> join_plan(const Rule& r, int first);

class Datalog {
 public:
  explicit Datalog(int num_preds) : by_pred_(num_preds), triggers_(num_preds) {}

  void add_rule(Rule r);
  void add_fact(int pred, const std::vector<int32_t>& args);
  void run();

  const TupleSet& facts() const { return facts_; }

 private:
  static uint64_t key(int pred, uint32_t pos, int32_t obj) {
    return (static_cast<uint64_t>(pred) << 40) | (static_cast<uint64_t>(pos) << 32) |
           static_cast<uint32_t>(obj);
  }

  // Binds the atom's variables to the fact's arguments; records new bindings in `trail`.
  static bool unify(const DAtom& a, const int32_t* fact, std::vector<int32_t>& bind,
                    std::vector<int>* trail);
  void emit(const Rule& r, const std::vector<int32_t>& bind);
  void join(const Rule& r, const std::vector<int>& plan, size_t k, std::vector<int32_t>& bind);

  TupleSet facts_;
  size_t processed_ = 0;
  std::vector<Rule> rules_;
  std::vector<std::vector<uint32_t>> by_pred_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> index_;
  std::vector<std::vector<std::pair<int, int>>> triggers_;
  std::vector<int32_t> scratch_, head_, probe_;
  std::vector<int> trail_;
};

}  // namespace betty::planner::grounding
