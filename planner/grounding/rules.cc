// Grounding's reachability phases: the Datalog program of relaxed reachability. Conditions and
// effects are compiled into rules (compile_rules), whose least model from the initial state is
// then computed (reach).
//
// Each action gives one rule per relaxed alternative of its precondition, with the action atom
// as head; each add effect one rule per alternative of its `when` conditions, with the action
// atom in the body; each derived-predicate rule one rule per alternative of its body. Types are
// unary predicates of their own, numbered after the domain's predicates; action predicates come
// after the type predicates.
#include <algorithm>
#include <numeric>

#include "planner/grounding/grounder.h"

namespace betty::planner::grounding {

using pddl::Term;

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

namespace {
constexpr size_t kMaxAlternatives = 16;
}  // namespace

// Relaxed alternatives of a condition: a bounded DNF of its positive atoms and equalities.
// Negative literals and universal quantifiers are relaxed away; a disjunction becomes one
// alternative per disjunct, and a conjunction the product of its parts' alternatives. Where the
// count would pass kMaxAlternatives, the part is relaxed away instead (still an
// over-approximation).
std::vector<Grounder::Collected> Grounder::collect(const Nnf& n) {
  using K = Nnf::Kind;
  switch (n.kind) {
    case K::kFalse:
      return {};
    case K::kAtom:
      return {collect_atom(n)};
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
    case K::kAnd:
      return collect_and(n);
    case K::kOr:
      return collect_or(n);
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

Grounder::Collected Grounder::collect_atom(const Nnf& n) {
  Collected c;
  const pddl::PredicateDecl& decl = d_.predicates[n.predicate];
  if (decl.attached()) {
    // Its truth depends on the world: relaxed to "true for arguments of the right types".
    for (size_t i = 0; i < n.args.size(); ++i) {
      const auto& types = decl.params[i].types;
      if (n.args[i].kind == Term::Kind::kVariable && !(types.size() == 1 && types[0] == 0))
        c.atoms.emplace_back(type_predicate(types), std::vector<Term>{n.args[i]});
    }
    return c;
  }
  c.atoms.emplace_back(n.predicate, n.args);
  return c;
}

std::vector<Grounder::Collected> Grounder::collect_and(const Nnf& n) {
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

std::vector<Grounder::Collected> Grounder::collect_or(const Nnf& n) {
  std::vector<Collected> out;
  for (const Nnf& s : n.sub) {
    std::vector<Collected> part = collect(s);
    out.insert(out.end(), part.begin(), part.end());
    if (out.size() > kMaxAlternatives) return {Collected{}};
  }
  return out;
}

// Union-find over a rule's variables, merged by its equalities; a class may be bound to one
// object.
class Grounder::EqualityClasses {
 public:
  explicit EqualityClasses(int num_vars) : parent_(num_vars), bound_obj_(num_vars, -1) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  int find(int x) { return parent_[x] == x ? x : parent_[x] = find(parent_[x]); }

  // The object bound to the class of which `root` is the representative, or -1.
  int object(int root) const { return bound_obj_[root]; }

  // Merges by `a = b`; false when that is statically false.
  bool add(const Term& a, const Term& b) {
    if (a.kind == Term::Kind::kObject && b.kind == Term::Kind::kObject) return a.index == b.index;
    if (a.kind == Term::Kind::kObject || b.kind == Term::Kind::kObject) {
      const Term& v = a.kind == Term::Kind::kVariable ? a : b;
      const Term& o = a.kind == Term::Kind::kObject ? a : b;
      int r = find(v.index);
      if (bound_obj_[r] >= 0 && bound_obj_[r] != o.index) return false;
      bound_obj_[r] = o.index;
      return true;
    }
    int ra = find(a.index), rb = find(b.index);
    if (ra == rb) return true;
    if (bound_obj_[ra] >= 0 && bound_obj_[rb] >= 0 && bound_obj_[ra] != bound_obj_[rb])
      return false;
    parent_[rb] = ra;
    if (bound_obj_[ra] < 0) bound_obj_[ra] = bound_obj_[rb];
    return true;
  }

  // The rule term of `t`: its class's object, or the class's representative variable.
  DTerm convert(const Term& t) {
    if (t.kind == Term::Kind::kObject) return object_term(t.index);
    int r = find(t.index);
    if (bound_obj_[r] >= 0) return object_term(bound_obj_[r]);
    return r;
  }

 private:
  std::vector<int> parent_;
  std::vector<int> bound_obj_;
};

void Grounder::make_rule(DAtom head, const std::vector<Term>& head_args,
                         const std::vector<pddl::Variable>& vars,
                         const std::vector<int>& typed_vars, Collected c,
                         std::vector<DAtom> extra_body) {
  int nv = static_cast<int>(vars.size());
  EqualityClasses classes(nv);
  for (auto& [a, b] : c.eqs) {
    if (!classes.add(a, b)) return;  // statically false
  }
  Rule rule;
  rule.num_vars = nv;
  rule.head.pred = head.pred;
  for (const Term& t : head_args) rule.head.args.push_back(classes.convert(t));
  std::vector<char> in_atom(nv, 0);
  for (auto& [pred, args] : c.atoms) {
    DAtom a{pred, {}};
    for (const Term& t : args) {
      DTerm x = classes.convert(t);
      a.args.push_back(x);
      if (x >= 0) in_atom[x] = 1;
    }
    rule.body.push_back(std::move(a));
  }
  for (DAtom& a : extra_body) {
    for (DTerm& t : a.args) {
      if (t >= 0) {
        Term tv{Term::Kind::kVariable, t};
        t = classes.convert(tv);
      }
      if (t >= 0) in_atom[t] = 1;
    }
  }
  // The variables the rule uses: in its head, its atoms or its inequalities.
  std::vector<char> used(nv, 0);
  auto use = [&](const DAtom& a) {
    for (DTerm t : a.args) {
      if (t >= 0) used[t] = 1;
    }
  };
  use(rule.head);
  for (auto& a : rule.body) use(a);
  for (auto& a : extra_body) use(a);
  for (auto& [a, b] : c.neqs) {
    DTerm x = classes.convert(a), y = classes.convert(b);
    if (x < 0 && y < 0) {
      if (x == y) return;  // statically false
      continue;
    }
    rule.neq.emplace_back(x, y);
    if (x >= 0) used[x] = 1;
    if (y >= 0) used[y] = 1;
  }
  if (!add_type_atoms(rule, vars, typed_vars, c.quantified, classes, in_atom, used)) return;
  for (auto& a : extra_body) rule.body.push_back(std::move(a));
  rules_.push_back(std::move(rule));
}

// Type atoms: for every variable the rule uses whose type is not `object`, or that no atom binds.
bool Grounder::add_type_atoms(Rule& rule, const std::vector<pddl::Variable>& vars,
                              const std::vector<int>& typed_vars,
                              const std::vector<int>& quantified, EqualityClasses& classes,
                              const std::vector<char>& in_atom, const std::vector<char>& used) {
  int nv = static_cast<int>(vars.size());
  std::vector<char> typed(nv, 0);
  for (int v : typed_vars) typed[classes.find(v)] = 1;
  for (int v : quantified) typed[classes.find(v)] = 1;
  for (int v = 0; v < nv; ++v) {
    if (classes.find(v) != v) continue;
    if (classes.object(v) >= 0) {
      // A variable equated with an object: that object must have the variable's type.
      if (!has_type(classes.object(v), vars[v].types)) return false;
      continue;
    }
    if (!used[v]) continue;
    // Types of all variables merged into this class.
    bool needs = !in_atom[v];
    for (int w = 0; w < nv; ++w) {
      if (classes.find(w) == v && typed[w] && !(vars[w].types.size() == 1 && vars[w].types[0] == 0))
        needs = true;
    }
    if (!needs) continue;
    for (int w = 0; w < nv; ++w) {
      if (classes.find(w) != v || (!typed[w] && w != v)) continue;
      rule.body.push_back({type_predicate(vars[w].types), {v}});
    }
  }
  return true;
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

// Type predicates are allocated while rules are built; action predicates follow them, so action
// atoms get the placeholder -1 - action here and are patched by reach().
void Grounder::compile_rules() {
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
}

// The model from the initial atoms and the objects' types.
void Grounder::reach() {
  first_action_pred_ = num_domain_preds_ + static_cast<int>(type_pred_types_.size());
  int num_preds = first_action_pred_ + static_cast<int>(d_.actions.size());
  auto patch = [&](int& pred) {
    if (pred < 0) pred = first_action_pred_ + (-pred - 1);
  };
  Datalog& dl = datalog_.emplace(num_preds);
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
}

}  // namespace betty::planner::grounding
