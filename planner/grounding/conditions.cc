// Ground conditions, shared by the instantiation phases (planner/grounding/instantiate.cc):
// looking atoms up in the reachable model, evaluating a lifted condition on objects into a
// GroundCondition, and compiling one into a conjunction of literals with auxiliary derived facts
// and their axioms.
#include <algorithm>
#include <string>

#include "planner/grounding/grounder.h"

namespace betty::planner::grounding {

using pddl::Term;

namespace {

GroundCondition g_true() {
  return {};
}
GroundCondition g_false() {
  GroundCondition g;
  g.kind = GroundCondition::Kind::kFalse;
  return g;
}
GroundCondition g_literal(FactId fact, bool neg) {
  GroundCondition g;
  g.kind = GroundCondition::Kind::kLit;
  g.neg = neg;
  g.fact = fact;
  return g;
}

// The key under which equal conditions share one auxiliary fact.
void serialize(const GroundCondition& g, std::vector<int32_t>& out) {
  out.push_back(static_cast<int32_t>(g.kind) * 2 + (g.neg ? 1 : 0));
  if (g.kind == GroundCondition::Kind::kLit) out.push_back(static_cast<int32_t>(g.fact));
  if (g.kind == GroundCondition::Kind::kAnd || g.kind == GroundCondition::Kind::kOr) {
    out.push_back(static_cast<int32_t>(g.children.size()));
    for (const GroundCondition& c : g.children) serialize(c, out);
  }
}

}  // namespace

int64_t Grounder::lookup(int pred, const std::vector<Term>& args, const std::vector<int>& bind) {
  probe_.clear();
  probe_.push_back(pred);
  for (const Term& t : args) probe_.push_back(term_value(t, bind));
  return facts_->find(probe_);
}

int64_t Grounder::attached_fact(int pred, const std::vector<Term>& args,
                                const std::vector<int>& bind) {
  const pddl::PredicateDecl& decl = d_.predicates[pred];
  probe_.clear();
  probe_.push_back(pred);
  for (size_t i = 0; i < args.size(); ++i) {
    int o = term_value(args[i], bind);
    if (!has_type(o, decl.params[i].types)) return -1;
    probe_.push_back(o);
  }
  auto [kid, fresh] = attached_keys_.insert(probe_.data(), static_cast<uint32_t>(probe_.size()));
  if (!fresh) return attached_fact_of_key_[kid];
  FactId f = static_cast<FactId>(task_.facts.size());
  FactInfo info;
  info.predicate = pred;
  info.args.assign(probe_.begin() + 1, probe_.end());
  info.attached = true;
  task_.facts.push_back(std::move(info));
  fact_stratum_.push_back(-1);  // like a basic fact: fixed within a state
  attached_fact_of_key_.push_back(f);
  return f;
}

GroundCondition Grounder::eval(const Nnf& n, std::vector<int>& bind) {
  using K = Nnf::Kind;
  switch (n.kind) {
    case K::kTrue:
      return g_true();
    case K::kFalse:
      return g_false();
    case K::kEq:
      return term_value(n.args[0], bind) == term_value(n.args[1], bind) ? g_true() : g_false();
    case K::kNeq:
      return term_value(n.args[0], bind) != term_value(n.args[1], bind) ? g_true() : g_false();
    case K::kAtom:
    case K::kNegAtom:
      return eval_atom(n, bind);
    case K::kAnd:
    case K::kOr:
    case K::kExists:
    case K::kForall:
      return eval_junction(n, bind);
  }
  return g_true();
}

// Attached atoms are literals (false where an argument has the wrong type); other atoms are false
// outside the reachable model, decided by it when static, and literals otherwise.
GroundCondition Grounder::eval_atom(const Nnf& n, const std::vector<int>& bind) {
  bool neg = n.kind == Nnf::Kind::kNegAtom;
  if (d_.predicates[n.predicate].attached()) {
    int64_t f = attached_fact(n.predicate, n.args, bind);
    if (f < 0) return neg ? g_true() : g_false();
    return g_literal(static_cast<FactId>(f), neg);
  }
  int64_t id = lookup(n.predicate, n.args, bind);
  if (id < 0) return neg ? g_true() : g_false();
  if (!fluent_[n.predicate]) return neg ? g_false() : g_true();
  return g_literal(static_cast<FactId>(task_fact_[id]), neg);
}

// A conjunction (and, forall) or disjunction (or, exists): the parts that are not decided,
// flattened, or the constant that decides it.
GroundCondition Grounder::eval_junction(const Nnf& n, std::vector<int>& bind) {
  using K = Nnf::Kind;
  bool conj = n.kind == K::kAnd || n.kind == K::kForall;
  GroundCondition out;
  out.kind = conj ? GroundCondition::Kind::kAnd : GroundCondition::Kind::kOr;
  auto absorb = [&](GroundCondition g) -> bool {  // false: the whole node is decided
    if (g.kind == GroundCondition::Kind::kTrue) return conj;
    if (g.kind == GroundCondition::Kind::kFalse) return !conj;
    if (g.kind == out.kind) {
      for (auto& c : g.children) out.children.push_back(std::move(c));
    } else {
      out.children.push_back(std::move(g));
    }
    return true;
  };
  bool decided = false;
  if (n.kind == K::kAnd || n.kind == K::kOr) {
    for (const Nnf& s : n.sub) {
      if (!absorb(eval(s, bind))) {
        decided = true;
        break;
      }
    }
  } else {
    // An empty domain leaves `out` empty: exists is false, forall is true.
    for_each_binding(n.vars, bind, [&] {
      if (absorb(eval(n.sub[0], bind))) return true;
      decided = true;
      return false;
    });
  }
  if (decided) return conj ? g_false() : g_true();
  if (out.children.empty()) return conj ? g_true() : g_false();
  if (out.children.size() == 1) return std::move(out.children[0]);
  return out;
}

bool Grounder::ground_literals(const Nnf& n, const std::vector<int>& bind, std::vector<FactId>& pos,
                               std::vector<FactId>& neg) {
  if (n.kind == Nnf::Kind::kAnd) {
    for (const Nnf& s : n.sub) {
      if (!ground_literal(s, bind, pos, neg)) return false;
    }
    return true;
  }
  return ground_literal(n, bind, pos, neg);
}

// One literal of ground_literals: false when it is false, else its fact (if any) is added.
bool Grounder::ground_literal(const Nnf& x, const std::vector<int>& bind, std::vector<FactId>& pos,
                              std::vector<FactId>& neg) {
  using K = Nnf::Kind;
  switch (x.kind) {
    case K::kTrue:
      return true;
    case K::kEq:
      return term_value(x.args[0], bind) == term_value(x.args[1], bind);
    case K::kNeq:
      return term_value(x.args[0], bind) != term_value(x.args[1], bind);
    case K::kAtom:
    case K::kNegAtom: {
      bool ng = x.kind == K::kNegAtom;
      if (d_.predicates[x.predicate].attached()) {
        int64_t f = attached_fact(x.predicate, x.args, bind);
        if (f < 0) return ng;
        (ng ? neg : pos).push_back(static_cast<FactId>(f));
        return true;
      }
      int64_t id = lookup(x.predicate, x.args, bind);
      if (id < 0) return ng;
      if (!fluent_[x.predicate]) return !ng;
      (ng ? neg : pos).push_back(static_cast<FactId>(task_fact_[id]));
      return true;
    }
    default:
      return false;
  }
}

int Grounder::requirement(FactId f, bool negated) const {
  int s = fact_stratum_[f];
  if (s < 0) return 0;
  return negated ? s + 1 : s;
}

void Grounder::compile_conj(const GroundCondition& g, std::vector<FactId>& pos,
                            std::vector<FactId>& neg) {
  switch (g.kind) {
    case GroundCondition::Kind::kTrue:
      return;
    case GroundCondition::Kind::kLit:
      (g.neg ? neg : pos).push_back(g.fact);
      return;
    case GroundCondition::Kind::kAnd:
      for (const GroundCondition& c : g.children) compile_conj(c, pos, neg);
      return;
    case GroundCondition::Kind::kOr:
      pos.push_back(make_aux(g));
      return;
    case GroundCondition::Kind::kFalse:
      // Callers remove false conditions before compiling; an always-false aux fact is harmless.
      pos.push_back(make_aux(g));
      return;
  }
}

FactId Grounder::make_aux(const GroundCondition& g) {
  std::vector<int32_t> key;
  serialize(g, key);
  auto [kid, fresh] = aux_keys_.insert(key.data(), static_cast<uint32_t>(key.size()));
  if (!fresh) return aux_fact_of_key_[kid];
  FactId f = static_cast<FactId>(task_.facts.size());
  FactInfo info;
  info.derived = true;
  info.aux_name = "aux-" + std::to_string(aux_fact_of_key_.size());
  task_.facts.push_back(std::move(info));
  fact_stratum_.push_back(0);
  aux_fact_of_key_.push_back(f);
  int stratum = 0;
  std::vector<std::pair<std::vector<FactId>, std::vector<FactId>>> bodies;
  if (g.kind == GroundCondition::Kind::kOr) {
    for (const GroundCondition& c : g.children) {
      bodies.emplace_back();
      compile_conj(c, bodies.back().first, bodies.back().second);
    }
  } else if (g.kind != GroundCondition::Kind::kFalse) {
    bodies.emplace_back();
    compile_conj(g, bodies.back().first, bodies.back().second);
  }
  for (auto& [pos, neg] : bodies) {
    for (FactId x : pos) stratum = std::max(stratum, requirement(x, false));
    for (FactId x : neg) stratum = std::max(stratum, requirement(x, true));
  }
  fact_stratum_[f] = stratum;
  for (auto& [pos, neg] : bodies)
    task_.axioms.push_back({f, std::move(pos), std::move(neg), stratum});
  return f;
}

void Grounder::add_axioms_for(FactId head, const GroundCondition& body, int stratum) {
  if (body.kind == GroundCondition::Kind::kFalse) return;
  if (body.kind == GroundCondition::Kind::kOr) {
    for (const GroundCondition& c : body.children) add_axioms_for(head, c, stratum);
    return;
  }
  Axiom ax{head, {}, {}, stratum};
  compile_conj(body, ax.body_pos, ax.body_neg);
  task_.axioms.push_back(std::move(ax));
}

}  // namespace betty::planner::grounding
