#include "planner/grounder.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <numeric>
#include <unordered_map>

#include "pddl/ast.h"
#include "planner/tuple_set.h"

namespace betty::planner {

namespace {

using pddl::Formula;
using pddl::Term;

// ---------------------------------------------------------------------------------------------
// Negation normal form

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
  std::vector<Term> args;
  std::vector<Nnf> sub;
  std::vector<int> vars;
};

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

// ---------------------------------------------------------------------------------------------
// Datalog program for relaxed reachability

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

// Greedy join order: next the atom with the most bound variables, then the fewest free ones.
std::vector<int> join_plan(const Rule& r, int first) {
  std::vector<char> bound(r.num_vars, 0);
  auto bind_atom = [&](const DAtom& a) {
    for (DTerm t : a.args) {
      if (t >= 0) bound[t] = 1;
    }
  };
  std::vector<int> rest;
  if (first >= 0) bind_atom(r.body[first]);
  for (int i = 0; i < static_cast<int>(r.body.size()); ++i) {
    if (i != first) rest.push_back(i);
  }
  std::vector<int> plan;
  while (!rest.empty()) {
    int best = -1, best_bound = -1, best_free = 1 << 30;
    for (size_t k = 0; k < rest.size(); ++k) {
      const DAtom& a = r.body[rest[k]];
      int nb = 0, nf = 0;
      for (DTerm t : a.args) {
        if (t < 0 || bound[t]) {
          ++nb;
        } else {
          ++nf;
        }
      }
      bool all = nf == 0;
      int score = all ? 1000 : nb;
      if (score > best_bound || (score == best_bound && nf < best_free)) {
        best = static_cast<int>(k);
        best_bound = score;
        best_free = nf;
      }
    }
    plan.push_back(rest[best]);
    bind_atom(r.body[rest[best]]);
    rest.erase(rest.begin() + best);
  }
  return plan;
}

class Datalog {
 public:
  explicit Datalog(int num_preds) : by_pred_(num_preds), triggers_(num_preds) {}

  void add_rule(Rule r) {
    int id = static_cast<int>(rules_.size());
    for (int i = 0; i < static_cast<int>(r.body.size()); ++i) {
      r.plans.push_back(join_plan(r, i));
      triggers_[r.body[i].pred].emplace_back(id, i);
    }
    rules_.push_back(std::move(r));
  }

  void add_fact(int pred, const std::vector<int32_t>& args) {
    scratch_.clear();
    scratch_.push_back(pred);
    scratch_.insert(scratch_.end(), args.begin(), args.end());
    facts_.insert(scratch_.data(), static_cast<uint32_t>(scratch_.size()));
  }

  void run() {
    std::vector<int32_t> bind;
    for (size_t r = 0; r < rules_.size(); ++r) {
      if (rules_[r].body.empty()) {
        bind.assign(rules_[r].num_vars, -1);
        emit(rules_[r], bind);
      }
    }
    while (processed_ < facts_.size()) {
      uint32_t f = static_cast<uint32_t>(processed_++);
      const int32_t* t = facts_.get(f);
      uint32_t len = facts_.length(f);
      int pred = t[0];
      by_pred_[pred].push_back(f);
      for (uint32_t pos = 1; pos < len; ++pos) index_[key(pred, pos - 1, t[pos])].push_back(f);
      for (auto [ri, bi] : triggers_[pred]) {
        const Rule& r = rules_[ri];
        bind.assign(r.num_vars, -1);
        if (!unify(r.body[bi], facts_.get(f), bind, nullptr)) continue;
        join(r, r.plans[bi], 0, bind);
      }
    }
  }

  const TupleSet& facts() const { return facts_; }

 private:
  static uint64_t key(int pred, uint32_t pos, int32_t obj) {
    return (static_cast<uint64_t>(pred) << 40) | (static_cast<uint64_t>(pos) << 32) |
           static_cast<uint32_t>(obj);
  }

  // Binds the atom's variables to the fact's arguments; records new bindings in `trail`.
  static bool unify(const DAtom& a, const int32_t* fact, std::vector<int32_t>& bind,
                    std::vector<int>* trail) {
    for (size_t i = 0; i < a.args.size(); ++i) {
      DTerm t = a.args[i];
      int32_t v = fact[i + 1];
      if (t < 0) {
        if (term_object(t) != v) return false;
      } else if (bind[t] < 0) {
        bind[t] = v;
        if (trail) trail->push_back(t);
      } else if (bind[t] != v) {
        return false;
      }
    }
    return true;
  }

  void emit(const Rule& r, const std::vector<int32_t>& bind) {
    auto value = [&](DTerm t) { return t < 0 ? term_object(t) : bind[t]; };
    for (auto [a, b] : r.neq) {
      if (value(a) == value(b)) return;
    }
    head_.clear();
    head_.push_back(r.head.pred);
    for (DTerm t : r.head.args) head_.push_back(value(t));
    facts_.insert(head_.data(), static_cast<uint32_t>(head_.size()));
  }

  void join(const Rule& r, const std::vector<int>& plan, size_t k, std::vector<int32_t>& bind) {
    if (k == plan.size()) {
      emit(r, bind);
      return;
    }
    const DAtom& a = r.body[plan[k]];
    const std::vector<uint32_t>* best = nullptr;
    bool all_bound = true;
    for (size_t i = 0; i < a.args.size(); ++i) {
      DTerm t = a.args[i];
      int32_t v = t < 0 ? term_object(t) : bind[t];
      if (v < 0) {
        all_bound = false;
        continue;
      }
      auto it = index_.find(key(a.pred, static_cast<uint32_t>(i), v));
      if (it == index_.end()) return;  // no processed fact has that argument
      if (!best || it->second.size() < best->size()) best = &it->second;
    }
    if (all_bound) {
      probe_.clear();
      probe_.push_back(a.pred);
      for (DTerm t : a.args) probe_.push_back(t < 0 ? term_object(t) : bind[t]);
      int64_t id = facts_.find(probe_);
      if (id >= 0 && static_cast<size_t>(id) < processed_) join(r, plan, k + 1, bind);
      return;
    }
    const std::vector<uint32_t>& candidates = best ? *best : by_pred_[a.pred];
    size_t n = candidates.size();
    size_t mark = trail_.size();
    for (size_t c = 0; c < n; ++c) {
      if (unify(a, facts_.get(candidates[c]), bind, &trail_)) join(r, plan, k + 1, bind);
      for (size_t i = mark; i < trail_.size(); ++i) bind[trail_[i]] = -1;
      trail_.resize(mark);
    }
  }

  TupleSet facts_;
  size_t processed_ = 0;
  std::vector<Rule> rules_;
  std::vector<std::vector<uint32_t>> by_pred_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> index_;
  std::vector<std::vector<std::pair<int, int>>> triggers_;
  std::vector<int32_t> scratch_, head_, probe_;
  std::vector<int> trail_;
};

// ---------------------------------------------------------------------------------------------
// Ground conditions

struct GNode {
  enum class Kind : uint8_t { kTrue, kFalse, kLit, kAnd, kOr };
  Kind kind = Kind::kTrue;
  bool neg = false;
  FactId fact = 0;
  std::vector<GNode> ch;
};

GNode g_true() {
  return {};
}
GNode g_false() {
  GNode g;
  g.kind = GNode::Kind::kFalse;
  return g;
}

class Grounder {
 public:
  Grounder(const pddl::Domain& d, const pddl::Problem& p) : d_(d), p_(p) {}
  Task run(GroundingStats* stats);

 private:
  // ---- relaxed reachability ----
  int type_predicate(const std::vector<int>& types);
  struct Collected {
    std::vector<std::pair<int, std::vector<Term>>> atoms;
    std::vector<std::pair<Term, Term>> eqs, neqs;
    std::vector<int> quantified;  // existential variables that the atoms use
    void merge(const Collected& o) {
      atoms.insert(atoms.end(), o.atoms.begin(), o.atoms.end());
      eqs.insert(eqs.end(), o.eqs.begin(), o.eqs.end());
      neqs.insert(neqs.end(), o.neqs.begin(), o.neqs.end());
      quantified.insert(quantified.end(), o.quantified.begin(), o.quantified.end());
    }
  };
  std::vector<Collected> collect(const Nnf& n);
  // Builds a rule: substitutes equalities, adds type atoms. `vars` is the variable table.
  void make_rule(DAtom head_template, const std::vector<Term>& head_args,
                 const std::vector<pddl::Variable>& vars, const std::vector<int>& typed_vars,
                 Collected c, std::vector<DAtom> extra_body);
  void add_effect_rules(const pddl::Effect& e, int action_pred, const pddl::Action& a,
                        std::vector<int> forall_vars, std::vector<Collected> cond);

  // ---- instantiation ----
  // Binds `vars` to every combination of objects of their types and calls `body` (which returns
  // false to stop early); leaves the variables unbound afterwards.
  template <typename Body>
  void for_each_binding(const std::vector<int>& vars, std::vector<int>& bind, Body body) {
    size_t k = vars.size();
    std::vector<std::vector<int>> domains(k);
    for (size_t i = 0; i < k; ++i) {
      domains[i] = p_.objects_of(d_vars_->at(vars[i]).types);
      if (domains[i].empty()) return;
    }
    std::vector<size_t> idx(k, 0);
    while (true) {
      for (size_t i = 0; i < k; ++i) bind[vars[i]] = domains[i][idx[i]];
      if (!body()) break;
      size_t i = 0;
      while (i < k && ++idx[i] == domains[i].size()) idx[i++] = 0;
      if (i == k) break;
    }
    for (size_t i = 0; i < k; ++i) bind[vars[i]] = -1;
  }
  int64_t lookup(int pred, const std::vector<Term>& args, const std::vector<int>& bind);
  // The task fact of an attached atom, made on first use; -1 when an argument does not have the
  // type the attached predicate declares (the atom is then false, and no plugin is asked).
  int64_t attached_fact(int pred, const std::vector<Term>& args, const std::vector<int>& bind);
  bool has_type(int obj, const std::vector<int>& types) const {
    for (int t : types) {
      const auto& objs = p_.objects_of_type[t];
      if (std::binary_search(objs.begin(), objs.end(), obj)) return true;
    }
    return false;
  }
  void prune_and_renumber();
  GNode eval(const Nnf& n, std::vector<int>& bind);
  bool ground_literals(const Nnf& n, const std::vector<int>& bind, std::vector<FactId>& pos,
                       std::vector<FactId>& neg);
  void compile_conj(const GNode& g, std::vector<FactId>& pos, std::vector<FactId>& neg);
  FactId make_aux(const GNode& g);
  int requirement(FactId f, bool negated) const;
  void add_axioms_for(FactId head, const GNode& body, int stratum);
  void instantiate_effect(const pddl::Effect& e, std::vector<int>& bind,
                          const std::vector<FactId>& cpos, const std::vector<FactId>& cneg,
                          Operator& op, bool conditional);
  void stratify();

  const pddl::Domain& d_;
  const pddl::Problem& p_;
  std::vector<char> fluent_;
  int num_domain_preds_ = 0;
  std::map<std::vector<int>, int> type_preds_;
  std::vector<std::vector<int>> type_pred_types_;
  int first_action_pred_ = 0;
  std::vector<Rule> rules_;
  std::vector<Nnf> action_pre_;
  std::vector<char> action_simple_;
  std::unordered_map<const pddl::Effect*, Nnf> when_cond_;
  std::vector<Nnf> rule_body_;                           // per derived rule: NNF of its body
  std::vector<std::vector<int>> derived_rule_index_;     // per predicate: its derived rules
  const std::vector<pddl::Variable>* d_vars_ = nullptr;  // variable table of what is instantiated
  std::vector<int> pred_stratum_;

  const TupleSet* facts_ = nullptr;
  std::vector<int32_t> task_fact_;  // Datalog fact id -> task fact id, or -1
  std::vector<int32_t> probe_;
  Task task_;
  std::vector<int> fact_stratum_;  // per task fact: stratum for derived, -1 for basic
  TupleSet aux_keys_;
  std::vector<FactId> aux_fact_of_key_;
  TupleSet attached_keys_;  // predicate, objects -> index into attached_fact_of_key_
  std::vector<FactId> attached_fact_of_key_;
  TupleSet cost_values_keys_;
  size_t irrelevant_operators_ = 0, irrelevant_facts_ = 0;
  std::vector<int64_t> cost_values_;
};

int Grounder::type_predicate(const std::vector<int>& types) {
  std::vector<int> key = types;
  std::sort(key.begin(), key.end());
  auto it = type_preds_.find(key);
  if (it != type_preds_.end()) return it->second;
  int id = num_domain_preds_ + static_cast<int>(type_pred_types_.size());
  type_preds_.emplace(key, id);
  type_pred_types_.push_back(key);
  return id;
}

// Relaxed alternatives of a condition: a bounded DNF of its positive atoms and equalities.
// Negative literals and universal quantifiers are relaxed away; a disjunction becomes one
// alternative per disjunct, and a conjunction the product of its parts' alternatives. Where the
// count would pass kMaxAlternatives, the part is relaxed away instead (still an
// over-approximation).
std::vector<Grounder::Collected> Grounder::collect(const Nnf& n) {
  using K = Nnf::Kind;
  constexpr size_t kMaxAlternatives = 16;
  switch (n.kind) {
    case K::kFalse:
      return {};
    case K::kAtom: {
      Collected c;
      const pddl::PredicateDecl& decl = d_.predicates[n.predicate];
      if (decl.attached()) {
        // Its truth depends on the world: relaxed to "true for arguments of the right types".
        for (size_t i = 0; i < n.args.size(); ++i) {
          const auto& types = decl.params[i].types;
          if (n.args[i].kind == Term::Kind::kVariable && !(types.size() == 1 && types[0] == 0))
            c.atoms.emplace_back(type_predicate(types), std::vector<Term>{n.args[i]});
        }
        return {c};
      }
      c.atoms.emplace_back(n.predicate, n.args);
      return {c};
    }
    case K::kEq: {
      Collected c;
      c.eqs.emplace_back(n.args[0], n.args[1]);
      return {c};
    }
    case K::kNeq: {
      Collected c;
      c.neqs.emplace_back(n.args[0], n.args[1]);
      return {c};
    }
    case K::kAnd: {
      std::vector<Collected> acc(1);
      for (const Nnf& s : n.sub) {
        std::vector<Collected> part = collect(s);
        if (part.empty()) return {};
        if (part.size() == 1) {
          for (Collected& a : acc) a.merge(part[0]);
          continue;
        }
        if (acc.size() * part.size() > kMaxAlternatives) continue;  // relax this part away
        std::vector<Collected> next;
        for (const Collected& a : acc) {
          for (const Collected& b : part) {
            next.push_back(a);
            next.back().merge(b);
          }
        }
        acc = std::move(next);
      }
      return acc;
    }
    case K::kOr: {
      std::vector<Collected> out;
      for (const Nnf& s : n.sub) {
        std::vector<Collected> part = collect(s);
        out.insert(out.end(), part.begin(), part.end());
        if (out.size() > kMaxAlternatives) return {Collected{}};
      }
      return out;
    }
    case K::kExists: {
      std::vector<Collected> out = collect(n.sub[0]);
      for (Collected& c : out)
        c.quantified.insert(c.quantified.end(), n.vars.begin(), n.vars.end());
      return out;
    }
    default:  // true, negative literals, universal quantifiers: relaxed away
      return {Collected{}};
  }
}

void Grounder::make_rule(DAtom head, const std::vector<Term>& head_args,
                         const std::vector<pddl::Variable>& vars,
                         const std::vector<int>& typed_vars, Collected c,
                         std::vector<DAtom> extra_body) {
  int nv = static_cast<int>(vars.size());
  // Union-find over variables; a class may be bound to one object.
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> bound_obj(nv, -1);
  std::function<int(int)> find = [&](int x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  for (auto& [a, b] : c.eqs) {
    if (a.kind == Term::Kind::kObject && b.kind == Term::Kind::kObject) {
      if (a.index != b.index) return;  // statically false
      continue;
    }
    if (a.kind == Term::Kind::kObject || b.kind == Term::Kind::kObject) {
      const Term& v = a.kind == Term::Kind::kVariable ? a : b;
      const Term& o = a.kind == Term::Kind::kObject ? a : b;
      int r = find(v.index);
      if (bound_obj[r] >= 0 && bound_obj[r] != o.index) return;
      bound_obj[r] = o.index;
      continue;
    }
    int ra = find(a.index), rb = find(b.index);
    if (ra == rb) continue;
    if (bound_obj[ra] >= 0 && bound_obj[rb] >= 0 && bound_obj[ra] != bound_obj[rb]) return;
    parent[rb] = ra;
    if (bound_obj[ra] < 0) bound_obj[ra] = bound_obj[rb];
  }
  auto convert = [&](const Term& t) -> DTerm {
    if (t.kind == Term::Kind::kObject) return object_term(t.index);
    int r = find(t.index);
    if (bound_obj[r] >= 0) return object_term(bound_obj[r]);
    return r;
  };
  Rule rule;
  rule.num_vars = nv;
  rule.head.pred = head.pred;
  for (const Term& t : head_args) rule.head.args.push_back(convert(t));
  std::vector<char> in_atom(nv, 0);
  for (auto& [pred, args] : c.atoms) {
    DAtom a{pred, {}};
    for (const Term& t : args) {
      DTerm x = convert(t);
      a.args.push_back(x);
      if (x >= 0) in_atom[x] = 1;
    }
    rule.body.push_back(std::move(a));
  }
  for (DAtom& a : extra_body) {
    for (DTerm& t : a.args) {
      if (t >= 0) {
        Term tv{Term::Kind::kVariable, t};
        t = convert(tv);
      }
      if (t >= 0) in_atom[t] = 1;
    }
  }
  // Type atoms: for every variable the rule uses whose type is not `object`, or that no atom binds.
  std::vector<char> used(nv, 0);
  for (DTerm t : rule.head.args) {
    if (t >= 0) used[t] = 1;
  }
  for (auto& a : rule.body) {
    for (DTerm t : a.args) {
      if (t >= 0) used[t] = 1;
    }
  }
  for (auto& a : extra_body) {
    for (DTerm t : a.args) {
      if (t >= 0) used[t] = 1;
    }
  }
  for (auto& [a, b] : c.neqs) {
    DTerm x = convert(a), y = convert(b);
    if (x < 0 && y < 0) {
      if (x == y) return;  // statically false
      continue;
    }
    rule.neq.emplace_back(x, y);
    if (x >= 0) used[x] = 1;
    if (y >= 0) used[y] = 1;
  }
  std::vector<char> typed(nv, 0);
  for (int v : typed_vars) typed[find(v)] = 1;
  for (int v : c.quantified) typed[find(v)] = 1;
  for (int v = 0; v < nv; ++v) {
    if (find(v) != v) continue;
    if (bound_obj[v] >= 0) {
      // A variable equated with an object: that object must have the variable's type.
      bool ok = false;
      for (int t : vars[v].types) {
        const auto& objs = p_.objects_of_type[t];
        if (std::binary_search(objs.begin(), objs.end(), bound_obj[v])) ok = true;
      }
      if (!ok) return;
      continue;
    }
    if (!used[v]) continue;
    // Types of all variables merged into this class.
    bool needs = !in_atom[v];
    for (int w = 0; w < nv; ++w) {
      if (find(w) == v && typed[w] && !(vars[w].types.size() == 1 && vars[w].types[0] == 0))
        needs = true;
    }
    if (!needs) continue;
    for (int w = 0; w < nv; ++w) {
      if (find(w) != v || (!typed[w] && w != v)) continue;
      rule.body.push_back({type_predicate(vars[w].types), {v}});
    }
  }
  for (auto& a : extra_body) rule.body.push_back(std::move(a));
  rules_.push_back(std::move(rule));
}

void Grounder::add_effect_rules(const pddl::Effect& e, int action_pred, const pddl::Action& a,
                                std::vector<int> forall_vars, std::vector<Collected> cond) {
  using K = pddl::Effect::Kind;
  switch (e.kind) {
    case K::kAnd:
      for (const auto& s : e.sub) add_effect_rules(s, action_pred, a, forall_vars, cond);
      return;
    case K::kForall:
      forall_vars.insert(forall_vars.end(), e.vars.begin(), e.vars.end());
      add_effect_rules(e.sub[0], action_pred, a, forall_vars, cond);
      return;
    case K::kWhen: {
      std::vector<Collected> part = collect(when_cond_.at(&e));
      std::vector<Collected> next;
      for (const Collected& x : cond) {
        for (const Collected& y : part) {
          next.push_back(x);
          next.back().merge(y);
        }
      }
      add_effect_rules(e.sub[0], action_pred, a, forall_vars, std::move(next));
      return;
    }
    case K::kAdd: {
      DAtom action_atom{action_pred, {}};
      for (int i = 0; i < a.num_params; ++i) action_atom.args.push_back(i);
      for (const Collected& c : cond)
        make_rule({e.predicate, {}}, e.args, a.variables, forall_vars, c, {action_atom});
      return;
    }
    default:
      return;
  }
}

// ---------------------------------------------------------------------------------------------
// instantiation

int64_t Grounder::lookup(int pred, const std::vector<Term>& args, const std::vector<int>& bind) {
  probe_.clear();
  probe_.push_back(pred);
  for (const Term& t : args)
    probe_.push_back(t.kind == Term::Kind::kObject ? t.index : bind[t.index]);
  return facts_->find(probe_);
}

int64_t Grounder::attached_fact(int pred, const std::vector<Term>& args,
                                const std::vector<int>& bind) {
  const pddl::PredicateDecl& decl = d_.predicates[pred];
  probe_.clear();
  probe_.push_back(pred);
  for (size_t i = 0; i < args.size(); ++i) {
    int o = args[i].kind == Term::Kind::kObject ? args[i].index : bind[args[i].index];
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

// Relevance, backward from the goal: a fact is relevant if the goal or a derived fact that is
// relevant mentions it, or if it is in the precondition of an operator that changes a relevant
// fact (or the world), or in the condition of such a change. Operators that change no relevant
// fact are dropped, as are effects on irrelevant facts and axioms for irrelevant derived facts:
// they can never matter for reaching the goal, and without them states that differ only in
// irrelevant facts are one state. (Fast Downward's translator prunes the same way on variables.)
// Then facts are renumbered: irrelevant ones go, attached ones come last (they need no bits).
void Grounder::prune_and_renumber() {
  size_t n = task_.facts.size();
  std::vector<char> relevant(n, 0), op_relevant(task_.operators.size(), 0);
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
  // Drop what is irrelevant.
  size_t kept_ops = 0;
  for (uint32_t o = 0; o < task_.operators.size(); ++o) {
    if (!op_relevant[o]) continue;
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

  // Renumber: relevant symbolic facts in their order, then the attached facts.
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

GNode Grounder::eval(const Nnf& n, std::vector<int>& bind) {
  using K = Nnf::Kind;
  auto value = [&](const Term& t) {
    return t.kind == Term::Kind::kObject ? t.index : bind[t.index];
  };
  switch (n.kind) {
    case K::kTrue:
      return g_true();
    case K::kFalse:
      return g_false();
    case K::kEq:
      return value(n.args[0]) == value(n.args[1]) ? g_true() : g_false();
    case K::kNeq:
      return value(n.args[0]) != value(n.args[1]) ? g_true() : g_false();
    case K::kAtom:
    case K::kNegAtom: {
      bool neg = n.kind == K::kNegAtom;
      if (d_.predicates[n.predicate].attached()) {
        int64_t f = attached_fact(n.predicate, n.args, bind);
        if (f < 0) return neg ? g_true() : g_false();
        GNode g;
        g.kind = GNode::Kind::kLit;
        g.neg = neg;
        g.fact = static_cast<FactId>(f);
        return g;
      }
      int64_t id = lookup(n.predicate, n.args, bind);
      if (id < 0) return neg ? g_true() : g_false();
      if (!fluent_[n.predicate]) return neg ? g_false() : g_true();
      GNode g;
      g.kind = GNode::Kind::kLit;
      g.neg = neg;
      g.fact = static_cast<FactId>(task_fact_[id]);
      return g;
    }
    case K::kAnd:
    case K::kOr:
    case K::kExists:
    case K::kForall: {
      bool conj = n.kind == K::kAnd || n.kind == K::kForall;
      GNode out;
      out.kind = conj ? GNode::Kind::kAnd : GNode::Kind::kOr;
      auto absorb = [&](GNode g) -> bool {  // false: the whole node is decided
        if (g.kind == GNode::Kind::kTrue) return conj;
        if (g.kind == GNode::Kind::kFalse) return !conj;
        if (g.kind == out.kind) {
          for (auto& c : g.ch) out.ch.push_back(std::move(c));
        } else {
          out.ch.push_back(std::move(g));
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
      if (out.ch.empty()) return conj ? g_true() : g_false();
      if (out.ch.size() == 1) return std::move(out.ch[0]);
      return out;
    }
  }
  return g_true();
}

bool Grounder::ground_literals(const Nnf& n, const std::vector<int>& bind, std::vector<FactId>& pos,
                               std::vector<FactId>& neg) {
  using K = Nnf::Kind;
  auto one = [&](const Nnf& x) -> bool {
    auto value = [&](const Term& t) {
      return t.kind == Term::Kind::kObject ? t.index : bind[t.index];
    };
    switch (x.kind) {
      case K::kTrue:
        return true;
      case K::kEq:
        return value(x.args[0]) == value(x.args[1]);
      case K::kNeq:
        return value(x.args[0]) != value(x.args[1]);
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
  };
  if (n.kind == K::kAnd) {
    for (const Nnf& s : n.sub) {
      if (!one(s)) return false;
    }
    return true;
  }
  return one(n);
}

int Grounder::requirement(FactId f, bool negated) const {
  int s = fact_stratum_[f];
  if (s < 0) return 0;
  return negated ? s + 1 : s;
}

void Grounder::compile_conj(const GNode& g, std::vector<FactId>& pos, std::vector<FactId>& neg) {
  switch (g.kind) {
    case GNode::Kind::kTrue:
      return;
    case GNode::Kind::kLit:
      (g.neg ? neg : pos).push_back(g.fact);
      return;
    case GNode::Kind::kAnd:
      for (const GNode& c : g.ch) compile_conj(c, pos, neg);
      return;
    case GNode::Kind::kOr:
      pos.push_back(make_aux(g));
      return;
    case GNode::Kind::kFalse:
      // Callers remove false conditions before compiling; an always-false aux fact is harmless.
      pos.push_back(make_aux(g));
      return;
  }
}

void serialize(const GNode& g, std::vector<int32_t>& out) {
  out.push_back(static_cast<int32_t>(g.kind) * 2 + (g.neg ? 1 : 0));
  if (g.kind == GNode::Kind::kLit) out.push_back(static_cast<int32_t>(g.fact));
  if (g.kind == GNode::Kind::kAnd || g.kind == GNode::Kind::kOr) {
    out.push_back(static_cast<int32_t>(g.ch.size()));
    for (const GNode& c : g.ch) serialize(c, out);
  }
}

FactId Grounder::make_aux(const GNode& g) {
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
  if (g.kind == GNode::Kind::kOr) {
    for (const GNode& c : g.ch) {
      bodies.emplace_back();
      compile_conj(c, bodies.back().first, bodies.back().second);
    }
  } else if (g.kind != GNode::Kind::kFalse) {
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

void Grounder::add_axioms_for(FactId head, const GNode& body, int stratum) {
  if (body.kind == GNode::Kind::kFalse) return;
  if (body.kind == GNode::Kind::kOr) {
    for (const GNode& c : body.ch) add_axioms_for(head, c, stratum);
    return;
  }
  Axiom ax{head, {}, {}, stratum};
  compile_conj(body, ax.body_pos, ax.body_neg);
  task_.axioms.push_back(std::move(ax));
}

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
      GNode g = eval(when_cond_.at(&e), bind);
      if (g.kind == GNode::Kind::kFalse) return;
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
    case K::kAttached: {
      AttachedEffect ae;
      ae.effect = e.predicate;
      for (const Term& t : e.args)
        ae.args.push_back(t.kind == Term::Kind::kObject ? t.index : bind[t.index]);
      const auto& params = d_.attached_effects[e.predicate].params;
      for (size_t i = 0; i < params.size(); ++i) {
        if (!has_type(ae.args[i], params[i].types)) {
          throw pddl::InputError(d_.file, e.loc,
                                 "attached effect " +
                                     pddl::quote(d_.attached_effects[e.predicate].name) +
                                     ": object " + pddl::quote(p_.objects[ae.args[i]].name) +
                                     " does not have the type of parameter " + params[i].name);
        }
      }
      op.attached_effects.push_back(std::move(ae));
      return;
    }
    case K::kIncrease: {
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
      for (const Term& t : e.args)
        probe_.push_back(t.kind == Term::Kind::kObject ? t.index : bind[t.index]);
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
      return;
    }
  }
}

void Grounder::stratify() {
  // Lifted strata: stratum(p) >= stratum(q) for positive dependencies, > for negative ones.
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

Task Grounder::run(GroundingStats* stats) {
  auto start = std::chrono::steady_clock::now();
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
  stratify();

  // Rules. Type predicates are allocated while rules are built; action predicates follow them,
  // so action atoms get the placeholder -1 - action and are patched afterwards.
  for (size_t ai = 0; ai < d_.actions.size(); ++ai) {
    const auto& a = d_.actions[ai];
    std::vector<Term> head_args;
    std::vector<int> typed;
    for (int i = 0; i < a.num_params; ++i) {
      head_args.push_back({Term::Kind::kVariable, i});
      typed.push_back(i);
    }
    for (const Collected& c : collect(action_pre_[ai])) {
      make_rule({-1 - static_cast<int>(ai), {}}, head_args, a.variables, typed, c, {});
    }
    add_effect_rules(a.effect, -1 - static_cast<int>(ai), a, {}, {Collected{}});
  }
  for (size_t r = 0; r < d_.derived_rules.size(); ++r) {
    const auto& rule = d_.derived_rules[r];
    std::vector<Term> head_args;
    std::vector<int> typed;
    for (size_t i = 0; i < d_.predicates[rule.predicate].params.size(); ++i) {
      head_args.push_back({Term::Kind::kVariable, static_cast<int>(i)});
      typed.push_back(static_cast<int>(i));
    }
    for (const Collected& c : collect(rule_body_[r])) {
      make_rule({rule.predicate, {}}, head_args, rule.variables, typed, c, {});
    }
  }
  first_action_pred_ = num_domain_preds_ + static_cast<int>(type_pred_types_.size());
  int num_preds = first_action_pred_ + static_cast<int>(d_.actions.size());
  auto patch = [&](int& pred) {
    if (pred < 0) pred = first_action_pred_ + (-pred - 1);
  };
  Datalog dl(num_preds);
  for (Rule& r : rules_) {
    patch(r.head.pred);
    for (DAtom& a : r.body) patch(a.pred);
    dl.add_rule(std::move(r));
  }
  rules_.clear();
  for (const auto& atom : p_.init) {
    dl.add_fact(atom.predicate, std::vector<int32_t>(atom.args.begin(), atom.args.end()));
  }
  for (size_t t = 0; t < type_pred_types_.size(); ++t) {
    int pred = num_domain_preds_ + static_cast<int>(t);
    for (int o : p_.objects_of(type_pred_types_[t])) dl.add_fact(pred, {o});
  }
  dl.run();
  facts_ = &dl.facts();
  const TupleSet& facts = dl.facts();

  // Task facts: reachable atoms of fluent predicates, in order of discovery.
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
  // Initial state.
  for (const auto& atom : p_.init) {
    if (!fluent_[atom.predicate]) continue;
    std::vector<Term> args;
    for (int o : atom.args) args.push_back({Term::Kind::kObject, o});
    int64_t id = lookup(atom.predicate, args, {});
    task_.init.push_back(static_cast<FactId>(task_fact_[id]));
  }
  std::sort(task_.init.begin(), task_.init.end());
  task_.init.erase(std::unique(task_.init.begin(), task_.init.end()), task_.init.end());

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

  // Derived facts' axioms.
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
      GNode g = eval(rule_body_[r], bind);
      add_axioms_for(static_cast<FactId>(task_fact_[f]), g, pred_stratum_[pred]);
    }
  }

  // Operators.
  size_t instances = 0;
  for (uint32_t f = 0; f < facts.size(); ++f) {
    const int32_t* t = facts.get(f);
    if (t[0] < first_action_pred_) continue;
    ++instances;
    int ai = t[0] - first_action_pred_;
    const pddl::Action& a = d_.actions[ai];
    d_vars_ = &a.variables;
    bind.assign(a.variables.size(), -1);
    for (int i = 0; i < a.num_params; ++i) bind[i] = t[i + 1];
    Operator op;
    op.action = ai;
    op.args.assign(t + 1, t + 1 + a.num_params);
    op.cost = 0;
    if (action_simple_[ai]) {
      if (!ground_literals(action_pre_[ai], bind, op.pre_pos, op.pre_neg)) continue;
    } else {
      GNode g = eval(action_pre_[ai], bind);
      if (g.kind == GNode::Kind::kFalse) continue;
      compile_conj(g, op.pre_pos, op.pre_neg);
    }
    instantiate_effect(a.effect, bind, {}, {}, op, false);
    if (task_.unit_cost) op.cost = 1;
    if (op.effects.empty() && op.attached_effects.empty()) continue;
    auto sort_unique = [](std::vector<FactId>& v) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    sort_unique(op.pre_pos);
    sort_unique(op.pre_neg);
    // A precondition both true and false can never hold.
    bool contradictory = false;
    for (FactId x : op.pre_neg) {
      if (std::binary_search(op.pre_pos.begin(), op.pre_pos.end(), x)) contradictory = true;
    }
    if (contradictory) continue;
    task_.operators.push_back(std::move(op));
  }

  // Goal.
  {
    d_vars_ = &p_.goal_variables;
    bind.assign(p_.goal_variables.size(), -1);
    GNode g = eval(to_nnf(p_.goal, false), bind);
    if (g.kind == GNode::Kind::kFalse) {
      task_.goal_unreachable = true;
    } else {
      compile_conj(g, task_.goal_pos, task_.goal_neg);
    }
  }

  std::stable_sort(task_.axioms.begin(), task_.axioms.end(),
                   [](const Axiom& a, const Axiom& b) { return a.stratum < b.stratum; });
  task_.num_strata = task_.axioms.empty() ? 0 : task_.axioms.back().stratum + 1;
  prune_and_renumber();
  if (stats) {
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats->relaxed_facts = facts.size();
    stats->action_instances = instances;
    stats->auxiliary_facts = aux_fact_of_key_.size();
    stats->irrelevant_operators = irrelevant_operators_;
    stats->irrelevant_facts = irrelevant_facts_;
  }
  return std::move(task_);
}

}  // namespace

Task ground(const pddl::Domain& domain, const pddl::Problem& problem, GroundingStats* stats) {
  return Grounder(domain, problem).run(stats);
}

}  // namespace betty::planner
