// Strata of the derived predicates: computed on the lifted rules (stratify, before any rule is
// made) and used to sort the ground axioms once they are all made (order_axioms).
#include <algorithm>
#include <functional>

#include "planner/grounding/grounder.h"

namespace betty::planner::grounding {

// Lifted strata: stratum(p) >= stratum(q) for positive dependencies, > for negative ones.
void Grounder::stratify() {
  int np = static_cast<int>(d_.predicates.size());
  pred_stratum_.assign(np, 0);
  struct Dep {
    int head, body;
    bool neg;
    pddl::SourceLocation loc;
  };
  std::vector<Dep> deps;
  std::function<void(const Nnf&, int, pddl::SourceLocation)> walk = [&](const Nnf& n, int head,
                                                                        pddl::SourceLocation loc) {
    if ((n.kind == Nnf::Kind::kAtom || n.kind == Nnf::Kind::kNegAtom) &&
        d_.predicates[n.predicate].derived) {
      deps.push_back({head, n.predicate, n.kind == Nnf::Kind::kNegAtom, loc});
    }
    for (const Nnf& s : n.sub) walk(s, head, loc);
  };
  for (size_t r = 0; r < d_.derived_rules.size(); ++r) {
    const auto& rule = d_.derived_rules[r];
    walk(rule_body_[r], rule.predicate, rule.loc);
  }
  bool changed = true;
  while (changed) {
    changed = false;
    for (const Dep& dep : deps) {
      int need = pred_stratum_[dep.body] + (dep.neg ? 1 : 0);
      if (pred_stratum_[dep.head] < need) {
        pred_stratum_[dep.head] = need;
        changed = true;
        if (need > np) {
          throw pddl::InputError(
              d_.file, dep.loc,
              "derived predicate " + pddl::quote(d_.predicates[dep.head].name) +
                  " depends on its own negation (the axioms are not stratifiable)");
        }
      }
    }
  }
}

// Stable, so that the axioms of a stratum keep the order they were made in.
void Grounder::order_axioms() {
  std::stable_sort(task_.axioms.begin(), task_.axioms.end(),
                   [](const Axiom& a, const Axiom& b) { return a.stratum < b.stratum; });
  task_.num_strata = task_.axioms.empty() ? 0 : task_.axioms.back().stratum + 1;
}

}  // namespace betty::planner::grounding
