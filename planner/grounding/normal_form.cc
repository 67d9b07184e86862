// Grounding's first phase: negation normal form (planner/grounding/normal_form.h) and the
// normalisation of the domain's conditions (Grounder::normalise).
#include "planner/grounding/normal_form.h"

#include <algorithm>
#include <functional>

#include "planner/grounding/grounder.h"

namespace betty::planner::grounding {

using pddl::Formula;

Nnf to_nnf(const Formula& f, bool neg) {
  using K = Formula::Kind;
  Nnf n;
  switch (f.kind) {
    case K::kTrue:
      n.kind = neg ? Nnf::Kind::kFalse : Nnf::Kind::kTrue;
      return n;
    case K::kFalse:
      n.kind = neg ? Nnf::Kind::kTrue : Nnf::Kind::kFalse;
      return n;
    case K::kAtom:
      n.kind = neg ? Nnf::Kind::kNegAtom : Nnf::Kind::kAtom;
      n.predicate = f.predicate;
      n.args = f.args;
      return n;
    case K::kEqual:
      n.kind = neg ? Nnf::Kind::kNeq : Nnf::Kind::kEq;
      n.args = f.args;
      return n;
    case K::kNot:
      return to_nnf(f.sub[0], !neg);
    case K::kAnd:
    case K::kOr: {
      bool is_and = (f.kind == K::kAnd) != neg;
      n.kind = is_and ? Nnf::Kind::kAnd : Nnf::Kind::kOr;
      for (const Formula& s : f.sub) n.sub.push_back(to_nnf(s, neg));
      return n;
    }
    case K::kImply: {  // a -> b  ==  (not a) or b
      n.kind = neg ? Nnf::Kind::kAnd : Nnf::Kind::kOr;
      n.sub.push_back(to_nnf(f.sub[0], !neg));
      n.sub.push_back(to_nnf(f.sub[1], neg));
      return n;
    }
    case K::kExists:
    case K::kForall: {
      bool exists = (f.kind == K::kExists) != neg;
      n.kind = exists ? Nnf::Kind::kExists : Nnf::Kind::kForall;
      n.vars = f.vars;
      n.sub.push_back(to_nnf(f.sub[0], neg));
      return n;
    }
  }
  return n;
}

bool is_literal_conjunction(const Nnf& n) {
  using K = Nnf::Kind;
  auto lit = [](const Nnf& x) {
    return x.kind == K::kAtom || x.kind == K::kNegAtom || x.kind == K::kEq || x.kind == K::kNeq ||
           x.kind == K::kTrue;
  };
  if (n.kind == K::kAnd) return std::all_of(n.sub.begin(), n.sub.end(), lit);
  return lit(n);
}

void Grounder::normalise() {
  task_.domain = &d_;
  task_.problem = &p_;
  num_domain_preds_ = static_cast<int>(d_.predicates.size());
  fluent_.assign(num_domain_preds_, 0);
  for (const auto& pr : d_.predicates) {
    if (pr.derived) fluent_[&pr - d_.predicates.data()] = 1;
  }
  std::function<void(const pddl::Effect&)> mark = [&](const pddl::Effect& e) {
    if (e.kind == pddl::Effect::Kind::kAdd || e.kind == pddl::Effect::Kind::kDelete)
      fluent_[e.predicate] = 1;
    for (const auto& s : e.sub) mark(s);
  };
  std::function<void(const pddl::Effect&)> nnf_whens = [&](const pddl::Effect& e) {
    if (e.kind == pddl::Effect::Kind::kWhen) when_cond_.emplace(&e, to_nnf(e.condition, false));
    for (const auto& s : e.sub) nnf_whens(s);
  };
  for (const auto& a : d_.actions) {
    mark(a.effect);
    nnf_whens(a.effect);
    action_pre_.push_back(to_nnf(a.precondition, false));
    action_simple_.push_back(is_literal_conjunction(action_pre_.back()) ? 1 : 0);
  }
  derived_rule_index_.assign(num_domain_preds_, {});
  for (size_t r = 0; r < d_.derived_rules.size(); ++r) {
    const auto& rule = d_.derived_rules[r];
    rule_body_.push_back(to_nnf(rule.body, false));
    derived_rule_index_[rule.predicate].push_back(static_cast<int>(r));
  }
}

}  // namespace betty::planner::grounding
