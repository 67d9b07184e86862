// Grounding's relevance phase (find_relevant, drop_irrelevant): backward from the goal.
//
// A fact is relevant if the goal or a derived fact that is relevant mentions it, or if it is in
// the precondition of an operator that changes a relevant fact (or the world), or in the
// condition of such a change. Operators that change no relevant fact are dropped, as are effects
// on irrelevant facts and axioms for irrelevant derived facts: they can never matter for reaching
// the goal, and without them states that differ only in irrelevant facts are one state. (Fast
// Downward's translator prunes the same way on variables.) The facts themselves go when they are
// renumbered (planner/grounding/renumber.cc).
#include <algorithm>

#include "planner/grounding/grounder.h"

namespace betty::planner::grounding {

Grounder::Relevance Grounder::find_relevant() const {
  size_t n = task_.facts.size();
  Relevance out{std::vector<char>(n, 0), std::vector<char>(task_.operators.size(), 0)};
  std::vector<char>& relevant = out.facts;
  std::vector<char>& op_relevant = out.operators;
  std::vector<FactId> work;
  auto mark = [&](const std::vector<FactId>& v) {
    for (FactId f : v) {
      if (!relevant[f]) {
        relevant[f] = 1;
        work.push_back(f);
      }
    }
  };
  std::vector<std::vector<uint32_t>> changers(n), axioms_of(n);
  for (uint32_t o = 0; o < task_.operators.size(); ++o) {
    for (const Effect& e : task_.operators[o].effects) changers[e.fact].push_back(o);
  }
  for (uint32_t a = 0; a < task_.axioms.size(); ++a) axioms_of[task_.axioms[a].head].push_back(a);
  auto use_operator = [&](uint32_t o) {
    if (op_relevant[o]) return;
    op_relevant[o] = 1;
    mark(task_.operators[o].pre_pos);
    mark(task_.operators[o].pre_neg);
  };
  mark(task_.goal_pos);
  mark(task_.goal_neg);
  for (uint32_t o = 0; o < task_.operators.size(); ++o) {
    if (!task_.operators[o].attached_effects.empty()) use_operator(o);  // changes the world
  }
  while (!work.empty()) {
    FactId f = work.back();
    work.pop_back();
    for (uint32_t o : changers[f]) {
      use_operator(o);
      for (const Effect& e : task_.operators[o].effects) {
        if (e.fact == f) {
          mark(e.cond_pos);
          mark(e.cond_neg);
        }
      }
    }
    for (uint32_t a : axioms_of[f]) {
      mark(task_.axioms[a].body_pos);
      mark(task_.axioms[a].body_neg);
    }
  }
  return out;
}

void Grounder::drop_irrelevant(const Relevance& relevance) {
  const std::vector<char>& relevant = relevance.facts;
  size_t kept_ops = 0;
  for (uint32_t o = 0; o < task_.operators.size(); ++o) {
    if (!relevance.operators[o]) continue;
    Operator& op = task_.operators[o];
    op.effects.erase(std::remove_if(op.effects.begin(), op.effects.end(),
                                    [&](const Effect& e) { return !relevant[e.fact]; }),
                     op.effects.end());
    if (kept_ops != o) task_.operators[kept_ops] = std::move(op);
    ++kept_ops;
  }
  irrelevant_operators_ = task_.operators.size() - kept_ops;
  task_.operators.resize(kept_ops);
  task_.axioms.erase(std::remove_if(task_.axioms.begin(), task_.axioms.end(),
                                    [&](const Axiom& a) { return !relevant[a.head]; }),
                     task_.axioms.end());
  task_.init.erase(
      std::remove_if(task_.init.begin(), task_.init.end(),
                     [&](FactId f) { return !relevant[f] && !task_.facts[f].attached; }),
      task_.init.end());
}

}  // namespace betty::planner::grounding
