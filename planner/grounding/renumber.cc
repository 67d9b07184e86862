// Grounding's last phase: the facts renumbered. The relevant symbolic facts keep their order and
// come first, then the attached facts (they have no bits in states); irrelevant facts go, and
// every condition, effect, axiom head and the initial state is mapped to the new numbers.
#include <algorithm>

#include "planner/grounding/grounder.h"

namespace betty::planner::grounding {

void Grounder::renumber(const std::vector<char>& relevant) {
  size_t n = task_.facts.size();
  constexpr FactId kGone = 0xffffffffu;
  std::vector<FactId> to(n, kGone);
  FactId next = 0;
  for (size_t f = 0; f < n; ++f) {
    if (!task_.facts[f].attached && relevant[f]) to[f] = next++;
  }
  size_t symbolic = next;
  for (size_t f = 0; f < n; ++f) {
    if (task_.facts[f].attached) to[f] = next++;
  }
  irrelevant_facts_ = n - next;
  task_.num_attached_facts = next - symbolic;
  std::vector<FactInfo> facts(next);
  for (size_t f = 0; f < n; ++f) {
    if (to[f] != kGone) facts[to[f]] = std::move(task_.facts[f]);
  }
  task_.facts = std::move(facts);
  auto remap = [&](std::vector<FactId>& v) {
    for (FactId& f : v) f = to[f];
    std::sort(v.begin(), v.end());
  };
  task_.for_each_condition(remap);
  for (Operator& op : task_.operators) {
    for (Effect& e : op.effects) e.fact = to[e.fact];
  }
  for (Axiom& a : task_.axioms) a.head = to[a.head];
  remap(task_.init);
}

}  // namespace betty::planner::grounding
