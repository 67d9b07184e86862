#include "validator/validator.h"

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <unordered_set>

#include "pddl/lexer.h"
#include "pddl/printer.h"

namespace betty::validator {

namespace {

using pddl::Formula;
using pddl::Term;
using AtomKey = std::vector<int32_t>;  // predicate, then objects

struct KeyHash {
  size_t operator()(const AtomKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (int32_t x : k) {
      h ^= static_cast<uint32_t>(x);
      h *= 1099511628211ull;
    }
    return static_cast<size_t>(h ^ (h >> 29));
  }
};
using AtomSet = std::unordered_set<AtomKey, KeyHash>;

// A derived-predicate rule instantiated for one head atom: a small tree over ground atoms.
struct AtomTree {
  enum class Kind : uint8_t { kTrue, kFalse, kAtom, kNegAtom, kAnd, kOr };
  Kind kind = Kind::kTrue;
  AtomKey atom;
  std::vector<AtomTree> ch;
};

// A call of an attached effect made by a step: effect index and objects.
struct AttachedCall {
  int effect;
  std::vector<int> args;
};

// Executes steps on one lifted state (and, with attachments, one world). Copyable, so that the
// validator can follow several outcomes of attached effects at once.
class Executor {
 public:
  Executor(const pddl::Domain& d, const pddl::Problem& p, planner::WorldModel* world)
      : d_(d), p_(p), world_model_(world) {
    if (world_model_) world_ = world_model_->initial_world();
    fluent_.assign(d.predicates.size(), 0);
    std::function<void(const pddl::Effect&)> mark = [&](const pddl::Effect& e) {
      if (e.kind == pddl::Effect::Kind::kAdd || e.kind == pddl::Effect::Kind::kDelete)
        fluent_[e.predicate] = 1;
      for (const auto& s : e.sub) mark(s);
    };
    for (const auto& a : d.actions) mark(a.effect);
    for (size_t i = 0; i < d.predicates.size(); ++i) {
      if (d.predicates[i].derived || d.predicates[i].attached()) fluent_[i] = 1;
    }
    for (const auto& a : p.init) {
      AtomKey k{a.predicate};
      k.insert(k.end(), a.args.begin(), a.args.end());
      if (fluent_[a.predicate]) {
        state_.insert(k);
      } else {
        static_.insert(std::move(k));
      }
    }
    for (const auto& v : p.init_values) {
      AtomKey k{v.function};
      k.insert(k.end(), v.args.begin(), v.args.end());
      values_.emplace_back(std::move(k), v.value);
    }
    std::sort(values_.begin(), values_.end());
    prepare_derived();
    compute_derived();
  }

  // Returns an empty string if the step applies (and applies its symbolic effects, appending its
  // attached effects to `calls`), else the reason it does not. The caller then sets the world
  // (set_world) if there are attached effects and recomputes derived predicates
  // (compute_derived).
  std::string apply(const PlanStep& step, int64_t& cost, std::vector<AttachedCall>& calls) {
    auto it = d_.action_index.find(step.action);
    if (it == d_.action_index.end()) return "unknown action " + pddl::quote(step.action);
    const pddl::Action& a = d_.actions[it->second];
    if (static_cast<int>(step.args.size()) != a.num_params) {
      return "action " + pddl::quote(a.name) + " takes " + std::to_string(a.num_params) +
             " argument(s), the plan gives " + std::to_string(step.args.size());
    }
    std::vector<int> bind(a.variables.size(), -1);
    for (int i = 0; i < a.num_params; ++i) {
      auto o = p_.object_index.find(step.args[i]);
      if (o == p_.object_index.end()) return "unknown object " + pddl::quote(step.args[i]);
      if (!has_type(o->second, a.variables[i].types)) {
        return "object " + pddl::quote(step.args[i]) + " does not have the type of parameter " +
               a.variables[i].name;
      }
      bind[i] = o->second;
    }
    vars_ = &a.variables;
    last_action_ = it->second;
    last_args_.assign(bind.begin(), bind.begin() + a.num_params);
    if (!holds(a.precondition, bind)) {
      return "precondition not satisfied: " + first_failure(a.precondition, bind, a.variables);
    }
    std::vector<AtomKey> adds, dels;
    int64_t step_cost = 0;
    collect_effects(a.effect, bind, adds, dels, step_cost, calls);
    for (const auto& k : dels) state_.erase(k);
    for (auto& k : adds) state_.insert(std::move(k));
    cost += p_.minimize_total_cost ? step_cost : 1;
    return {};
  }

  planner::WorldId world() const { return world_; }
  void set_world(planner::WorldId w) { world_ = w; }
  // The action (index into Domain::actions) and objects of the last step applied.
  int last_action() const { return last_action_; }
  const std::vector<int>& last_args() const { return last_args_; }
  // World and state, to merge branches that reached the same place.
  std::vector<int32_t> fingerprint() const {
    std::vector<AtomKey> atoms(state_.begin(), state_.end());
    std::sort(atoms.begin(), atoms.end());
    std::vector<int32_t> out{static_cast<int32_t>(world_)};
    for (const AtomKey& k : atoms) {
      out.push_back(-1 - static_cast<int32_t>(k.size()));
      out.insert(out.end(), k.begin(), k.end());
    }
    return out;
  }

  std::string check_goal() {
    std::vector<int> bind(p_.goal_variables.size(), -1);
    vars_ = &p_.goal_variables;
    if (holds(p_.goal, bind)) return {};
    return "goal not satisfied: " + first_failure(p_.goal, bind, p_.goal_variables);
  }

 private:
  bool has_type(int obj, const std::vector<int>& types) const {
    for (int t : types) {
      const auto& v = p_.objects_of_type[t];
      if (std::binary_search(v.begin(), v.end(), obj)) return true;
    }
    return false;
  }

  AtomKey key(int pred, const std::vector<Term>& args, const std::vector<int>& bind) const {
    AtomKey k{pred};
    for (const Term& t : args) k.push_back(t.kind == Term::Kind::kObject ? t.index : bind[t.index]);
    return k;
  }

  bool atom_true(const AtomKey& k) const {
    if (!fluent_[k[0]]) return static_.count(k) > 0;
    if (d_.predicates[k[0]].attached()) {
      return world_model_->holds(k[0], std::vector<int>(k.begin() + 1, k.end()), world_);
    }
    if (d_.predicates[k[0]].derived) return derived_.count(k) > 0;
    return state_.count(k) > 0;
  }

  template <typename Body>
  bool quantify(const Formula& f, std::vector<int>& bind, bool exists, Body body) const {
    size_t n = f.vars.size();
    std::vector<std::vector<int>> doms(n);
    for (size_t i = 0; i < n; ++i) doms[i] = p_.objects_of((*vars_)[f.vars[i]].types);
    for (auto& dv : doms) {
      if (dv.empty()) return !exists;
    }
    std::vector<size_t> idx(n, 0);
    bool result = !exists;
    while (true) {
      for (size_t i = 0; i < n; ++i) bind[f.vars[i]] = doms[i][idx[i]];
      if (body() == exists) {
        result = exists;
        break;
      }
      size_t i = 0;
      while (i < n && ++idx[i] == doms[i].size()) idx[i++] = 0;
      if (i == n) break;
    }
    for (size_t i = 0; i < n; ++i) bind[f.vars[i]] = -1;
    return result;
  }

  bool holds(const Formula& f, std::vector<int>& bind) const {
    using K = Formula::Kind;
    auto val = [&](const Term& t) {
      return t.kind == Term::Kind::kObject ? t.index : bind[t.index];
    };
    switch (f.kind) {
      case K::kTrue:
        return true;
      case K::kFalse:
        return false;
      case K::kAtom:
        return atom_true(key(f.predicate, f.args, bind));
      case K::kEqual:
        return val(f.args[0]) == val(f.args[1]);
      case K::kNot:
        return !holds(f.sub[0], bind);
      case K::kAnd:
        for (const Formula& s : f.sub) {
          if (!holds(s, bind)) return false;
        }
        return true;
      case K::kOr:
        for (const Formula& s : f.sub) {
          if (holds(s, bind)) return true;
        }
        return false;
      case K::kImply:
        return !holds(f.sub[0], bind) || holds(f.sub[1], bind);
      case K::kExists:
      case K::kForall:
        return quantify(f, bind, f.kind == K::kExists, [&] { return holds(f.sub[0], bind); });
    }
    return false;
  }

  std::string first_failure(const Formula& f, std::vector<int>& bind,
                            const std::vector<pddl::Variable>& vars) {
    if (f.kind == Formula::Kind::kAnd) {
      for (const Formula& s : f.sub) {
        if (!holds(s, bind)) return first_failure(s, bind, vars);
      }
    }
    return pddl::to_pddl(f, d_, &p_, vars, &bind);
  }

  void collect_effects(const pddl::Effect& e, std::vector<int>& bind, std::vector<AtomKey>& adds,
                       std::vector<AtomKey>& dels, int64_t& cost,
                       std::vector<AttachedCall>& calls) {
    using K = pddl::Effect::Kind;
    switch (e.kind) {
      case K::kAnd:
        for (const auto& s : e.sub) collect_effects(s, bind, adds, dels, cost, calls);
        return;
      case K::kAttached: {
        AtomKey k = key(e.predicate, e.args, bind);
        calls.push_back({e.predicate, std::vector<int>(k.begin() + 1, k.end())});
        return;
      }
      case K::kAdd:
        adds.push_back(key(e.predicate, e.args, bind));
        return;
      case K::kDelete:
        dels.push_back(key(e.predicate, e.args, bind));
        return;
      case K::kWhen:
        if (holds(e.condition, bind)) collect_effects(e.sub[0], bind, adds, dels, cost, calls);
        return;
      case K::kForall: {
        Formula q;
        q.vars = e.vars;
        quantify(q, bind, false, [&] {
          collect_effects(e.sub[0], bind, adds, dels, cost, calls);
          return true;
        });
        return;
      }
      case K::kIncrease: {
        if (e.increase_function < 0) {
          cost += e.increase_value;
          return;
        }
        AtomKey k = key(e.increase_function, e.args, bind);
        auto it = std::lower_bound(values_.begin(), values_.end(), std::make_pair(k, INT64_MIN));
        if (it != values_.end() && it->first == k)
          cost += it->second;
        else
          undefined_cost_ = true;
        return;
      }
    }
  }

  // ---- derived predicates ----
  AtomTree ground(const Formula& f, std::vector<int>& bind) {
    using K = Formula::Kind;
    auto val = [&](const Term& t) {
      return t.kind == Term::Kind::kObject ? t.index : bind[t.index];
    };
    AtomTree g;
    auto constant = [](bool b) {
      AtomTree c;
      c.kind = b ? AtomTree::Kind::kTrue : AtomTree::Kind::kFalse;
      return c;
    };
    switch (f.kind) {
      case K::kTrue:
        return constant(true);
      case K::kFalse:
        return constant(false);
      case K::kEqual:
        return constant(val(f.args[0]) == val(f.args[1]));
      case K::kAtom: {
        AtomKey k = key(f.predicate, f.args, bind);
        if (!fluent_[f.predicate]) return constant(static_.count(k) > 0);
        g.kind = AtomTree::Kind::kAtom;
        g.atom = std::move(k);
        return g;
      }
      case K::kNot: {
        AtomTree s = ground(f.sub[0], bind);
        return negate(std::move(s));
      }
      case K::kImply: {
        Formula o;
        o.kind = K::kOr;
        Formula n;
        n.kind = K::kNot;
        n.sub.push_back(f.sub[0]);
        o.sub.push_back(std::move(n));
        o.sub.push_back(f.sub[1]);
        return ground(o, bind);
      }
      case K::kAnd:
      case K::kOr:
      case K::kExists:
      case K::kForall: {
        bool conj = f.kind == K::kAnd || f.kind == K::kForall;
        g.kind = conj ? AtomTree::Kind::kAnd : AtomTree::Kind::kOr;
        bool decided = false;
        auto absorb = [&](AtomTree c) {
          if (c.kind == (conj ? AtomTree::Kind::kTrue : AtomTree::Kind::kFalse)) return true;
          if (c.kind == (conj ? AtomTree::Kind::kFalse : AtomTree::Kind::kTrue)) {
            decided = true;
            return false;
          }
          g.ch.push_back(std::move(c));
          return true;
        };
        if (f.kind == K::kAnd || f.kind == K::kOr) {
          for (const Formula& s : f.sub) {
            if (!absorb(ground(s, bind))) break;
          }
        } else {
          quantify(f, bind, true, [&] { return !absorb(ground(f.sub[0], bind)); });
        }
        if (decided) return constant(!conj);
        if (g.ch.empty()) return constant(conj);
        if (g.ch.size() == 1) return std::move(g.ch[0]);
        return g;
      }
    }
    return g;
  }

  static AtomTree negate(AtomTree g) {
    switch (g.kind) {
      case AtomTree::Kind::kTrue:
        g.kind = AtomTree::Kind::kFalse;
        return g;
      case AtomTree::Kind::kFalse:
        g.kind = AtomTree::Kind::kTrue;
        return g;
      case AtomTree::Kind::kAtom:
        g.kind = AtomTree::Kind::kNegAtom;
        return g;
      case AtomTree::Kind::kNegAtom:
        g.kind = AtomTree::Kind::kAtom;
        return g;
      case AtomTree::Kind::kAnd:
      case AtomTree::Kind::kOr:
        g.kind = g.kind == AtomTree::Kind::kAnd ? AtomTree::Kind::kOr : AtomTree::Kind::kAnd;
        for (auto& c : g.ch) c = negate(std::move(c));
        return g;
    }
    return g;
  }

  bool eval(const AtomTree& g) const {
    switch (g.kind) {
      case AtomTree::Kind::kTrue:
        return true;
      case AtomTree::Kind::kFalse:
        return false;
      case AtomTree::Kind::kAtom:
        return atom_true(g.atom);
      case AtomTree::Kind::kNegAtom:
        return !atom_true(g.atom);
      case AtomTree::Kind::kAnd:
        for (const auto& c : g.ch) {
          if (!eval(c)) return false;
        }
        return true;
      case AtomTree::Kind::kOr:
        for (const auto& c : g.ch) {
          if (eval(c)) return true;
        }
        return false;
    }
    return false;
  }

  static void derived_deps(const Formula& f, const pddl::Domain& d, bool neg,
                           std::vector<std::pair<int, bool>>& out) {
    if (f.kind == Formula::Kind::kAtom && d.predicates[f.predicate].derived)
      out.emplace_back(f.predicate, neg);
    bool flip = f.kind == Formula::Kind::kNot;
    for (size_t i = 0; i < f.sub.size(); ++i) {
      bool sub_neg = flip ? !neg : neg;
      if (f.kind == Formula::Kind::kImply && i == 0) sub_neg = !neg;
      derived_deps(f.sub[i], d, sub_neg, out);
    }
  }

  void prepare_derived() {
    std::vector<DerivedRule> rules;
    size_t np = d_.predicates.size();
    std::vector<int> stratum(np, 0);
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& r : d_.derived_rules) {
        std::vector<std::pair<int, bool>> deps;
        derived_deps(r.body, d_, false, deps);
        for (auto [q, neg] : deps) {
          int need = stratum[q] + (neg ? 1 : 0);
          if (stratum[r.predicate] < need && need <= static_cast<int>(np)) {
            stratum[r.predicate] = need;
            changed = true;
          }
        }
      }
    }
    for (const auto& r : d_.derived_rules) {
      vars_ = &r.variables;
      size_t arity = d_.predicates[r.predicate].params.size();
      std::vector<std::vector<int>> doms(arity);
      bool empty = false;
      for (size_t i = 0; i < arity; ++i) {
        doms[i] = p_.objects_of(r.variables[i].types);
        if (doms[i].empty()) empty = true;
      }
      if (empty) continue;
      std::vector<size_t> idx(arity, 0);
      std::vector<int> bind(r.variables.size(), -1);
      while (true) {
        for (size_t i = 0; i < arity; ++i) bind[i] = doms[i][idx[i]];
        AtomTree g = ground(r.body, bind);
        if (g.kind != AtomTree::Kind::kFalse) {
          AtomKey head{r.predicate};
          for (size_t i = 0; i < arity; ++i) head.push_back(bind[i]);
          rules.push_back({stratum[r.predicate], std::move(head), std::move(g)});
        }
        size_t i = 0;
        while (i < arity && ++idx[i] == doms[i].size()) idx[i++] = 0;
        if (i == arity) break;
      }
    }
    std::stable_sort(rules.begin(), rules.end(), [](const DerivedRule& a, const DerivedRule& b) {
      return a.stratum < b.stratum;
    });
    rules_ = std::make_shared<const std::vector<DerivedRule>>(std::move(rules));
  }

 public:
  void compute_derived() {
    const std::vector<DerivedRule>& rules = *rules_;
    derived_.clear();
    size_t begin = 0;
    while (begin < rules.size()) {
      size_t end = begin;
      while (end < rules.size() && rules[end].stratum == rules[begin].stratum) ++end;
      for (bool changed = true; changed;) {
        changed = false;
        for (size_t i = begin; i < end; ++i) {
          if (derived_.count(rules[i].head)) continue;
          if (eval(rules[i].body)) {
            derived_.insert(rules[i].head);
            changed = true;
          }
        }
      }
      begin = end;
    }
  }

 private:
  struct DerivedRule {
    int stratum;
    AtomKey head;
    AtomTree body;
  };

  const pddl::Domain& d_;
  const pddl::Problem& p_;
  const std::vector<pddl::Variable>* vars_ = nullptr;
  std::vector<char> fluent_;
  AtomSet static_, state_, derived_;
  std::vector<std::pair<AtomKey, int64_t>> values_;
  std::shared_ptr<const std::vector<DerivedRule>> rules_;  // shared by copies
  planner::WorldModel* world_model_ = nullptr;
  planner::WorldId world_ = 0;
  int last_action_ = -1;
  std::vector<int> last_args_;
  bool undefined_cost_ = false;

 public:
  // True once a step used a cost function value that :init does not define.
  bool undefined_cost() const { return undefined_cost_; }
};

}  // namespace

Plan parse_plan(const std::string& text, const std::string& file) {
  Plan plan;
  plan.file = file;
  // An empty plan (only comments) is a valid plan file.
  bool only_space = true;
  {
    bool comment = false;
    for (char c : text) {
      if (comment) {
        if (c == '\n') comment = false;
        continue;
      }
      if (c == ';')
        comment = true;
      else if (!std::isspace(static_cast<unsigned char>(c)))
        only_space = false;
    }
  }
  if (only_space) return plan;
  pddl::LexedFile lf = pddl::lex(file, text);
  const auto& t = lf.tokens;
  size_t i = 0;
  while (t[i].kind != pddl::TokenKind::kEnd) {
    if (t[i].kind == pddl::TokenKind::kNumber && i + 1 < t.size() && t[i].text.back() == ':') {
      ++i;  // a time stamp "0.000:" as temporal planners print
      continue;
    }
    if (t[i].kind != pddl::TokenKind::kOpen) {
      throw pddl::InputError(file, t[i].loc, "expected '(' to start a plan step");
    }
    PlanStep step;
    step.loc = t[i].loc;
    ++i;
    if (t[i].kind != pddl::TokenKind::kName)
      throw pddl::InputError(file, t[i].loc, "expected an action name");
    step.action = std::string(t[i++].text);
    while (t[i].kind == pddl::TokenKind::kName || t[i].kind == pddl::TokenKind::kNumber) {
      step.args.emplace_back(t[i++].text);
    }
    if (t[i].kind != pddl::TokenKind::kClose) {
      throw pddl::InputError(file, t[i].loc, "expected an object name or ')' in a plan step");
    }
    ++i;
    plan.steps.push_back(std::move(step));
  }
  return plan;
}

Plan parse_plan_file(const std::string& path) {
  return parse_plan(pddl::read_file(path), path);
}

namespace {

std::string step_text(const PlanStep& s) {
  std::string text = "(" + s.action;
  for (const auto& a : s.args) text += " " + a;
  return text + ")";
}

}  // namespace

namespace {

// One branch per combination of attached-effect outcomes still possible (one without).
struct Branch {
  Executor ex;
  int64_t cost, outcome_cost;
  std::vector<planner::WorldId> path;  // the worlds so far, the initial one first
};

// validate(): the plan's steps applied to every branch in turn, branches in the same state and
// world merged, and beyond kMaxBranches the kBeam cheapest followed.
class PlanRun {
 public:
  PlanRun(const Plan& plan, planner::WorldModel* world, const std::vector<planner::WorldId>* worlds)
      : plan_(plan), world_(world), worlds_(worlds) {}

  Result run(const pddl::Domain& domain, const pddl::Problem& problem) {
    Result r;
    if (!can_start(domain, problem, r)) return r;
    std::vector<Branch> frontier;
    frontier.push_back({Executor(domain, problem, world_), 0, 0, {}});
    frontier[0].path.push_back(frontier[0].ex.world());
    if (worlds_ && !worlds_->empty() && (*worlds_)[0] != frontier[0].ex.world()) {
      r.message = "the plan's first world is not the initial world";
      return r;
    }
    for (size_t i = 0; i < plan_.steps.size(); ++i) {
      const PlanStep& s = plan_.steps[i];
      std::vector<Branch> next;
      std::string why;
      for (Branch& b : frontier) apply(b, s, i, next, why);
      if (next.empty()) {
        r.failed_step = static_cast<int>(i);
        r.undecided = pruned_at_ >= 0;  // the combinations set aside might have gone on
        r.message = r.undecided ? undecided() + "; every one followed fails at step " +
                                      std::to_string(i + 1) + " " + step_text(s) + ": " + why
                                : pddl::format_position(plan_.file, s.loc) + "step " +
                                      std::to_string(i + 1) + " " + step_text(s) + ": " + why;
        return r;
      }
      merge(next);
      if (next.size() > kMaxBranches) keep_cheapest(next, i);
      frontier = std::move(next);
    }
    return finish(frontier, r);
  }

  // Follow::kFirst (validator.h): depth first over the steps' outcomes.
  Result run_first(const pddl::Domain& domain, const pddl::Problem& problem) {
    Result r;
    if (!can_start(domain, problem, r)) return r;
    struct Frame {
      Branch b;
      std::vector<int32_t> key;                 // b's state and world before the step
      std::vector<planner::WorldOutcome> next;  // the step's outcomes, in the order to try
      size_t tried = 0;
    };
    std::vector<Frame> stack;
    stack.push_back({{Executor(domain, problem, world_), 0, 0, {}}, {}, {}, 0});
    stack[0].b.path.push_back(stack[0].b.ex.world());
    stack[0].key = stack[0].b.ex.fingerprint();
    std::set<std::pair<size_t, std::vector<int32_t>>> failed;  // (step, fingerprint)
    size_t checks = 0, deepest = 0;
    bool untried = false;
    std::string why;  // the reason at the deepest step that failed
    auto fail_at = [&](size_t i, const std::string& w) {
      if (i >= deepest || why.empty()) {
        deepest = i;
        why = w;
      }
    };
    // The step's outcomes from branch b (before it is taken), into f.next; "" or why not.
    auto expand = [&](Frame& f, size_t i) -> std::string {
      const PlanStep& s = plan_.steps[i];
      calls_.clear();
      int64_t cost = f.b.cost;
      std::string w = f.b.ex.apply(s, cost, calls_);
      if (w.empty() && f.b.ex.undefined_cost()) w = "its cost is not defined in :init";
      if (!w.empty()) return w;
      f.b.cost = cost;  // the step's own cost; the outcomes' come with them
      if (calls_.empty()) {
        f.next.assign(1, {f.b.ex.world(), 0});
        return "";
      }
      outcomes_of_calls(f.b.ex.world());
      if (outcomes_.empty())
        return "its attached effects have no outcome in this world (the step is impossible "
               "there)";
      f.next = outcomes_;
      std::stable_sort(f.next.begin(), f.next.end(),
                       [](const planner::WorldOutcome& a, const planner::WorldOutcome& b) {
                         return a.cost < b.cost;
                       });
      if (worlds_ && i + 1 < worlds_->size()) {
        auto named = std::find_if(f.next.begin(), f.next.end(),
                                  [&](const auto& o) { return o.world == (*worlds_)[i + 1]; });
        if (named != f.next.end()) std::rotate(f.next.begin(), named, named + 1);
      }
      return "";
    };
    if (!plan_.steps.empty()) {
      if (std::string w = expand(stack[0], 0); !w.empty()) {
        fail_at(0, w);
        stack.clear();
      }
    }
    while (!stack.empty()) {
      Frame& f = stack.back();
      const size_t i = stack.size() - 1;  // the step this frame takes
      if (i == plan_.steps.size()) {
        std::string w = f.b.ex.check_goal();
        if (w.empty()) break;  // valid
        fail_at(i, w);
        failed.insert({i, f.key});
        stack.pop_back();
        continue;
      }
      if (f.tried == f.next.size()) {
        failed.insert({i, f.key});
        stack.pop_back();
        continue;
      }
      const planner::WorldOutcome o = f.next[f.tried++];
      // One pass along the plan, and kMaxBranches checks besides for the ways back.
      if (checks >= kMaxBranches + plan_.steps.size()) {
        r.undecided = true;
        r.failed_step = static_cast<int>(deepest);
        r.message = "after " + std::to_string(checks) +
                    " transition checks of outcomes the validator stops; none of the "
                    "combinations of outcomes followed made the plan valid, the furthest failing "
                    "at " +
                    (deepest < plan_.steps.size() ? "step " + std::to_string(deepest + 1) + " " +
                                                        step_text(plan_.steps[deepest])
                                                  : std::string("the goal")) +
                    ": " + why;
        return r;
      }
      std::string rejected;
      ++checks;
      note_step(i, f.b.ex);
      if (!accepts(f.b.ex, o.world, rejected)) {
        fail_at(i, "the transition check rejects it: " + rejected);
        continue;
      }
      const int64_t e = extra_cost(f.b.ex, o.world);
      Frame child{
          {f.b.ex, f.b.cost + o.cost + e, f.b.outcome_cost + o.cost + e, f.b.path}, {}, {}, 0};
      child.b.ex.set_world(o.world);
      child.b.ex.compute_derived();
      child.b.path.push_back(o.world);
      child.key = child.b.ex.fingerprint();
      if (failed.count({i + 1, child.key})) continue;
      if (i + 1 < plan_.steps.size()) {
        if (std::string w = expand(child, i + 1); !w.empty()) {
          fail_at(i + 1, w);
          failed.insert({i + 1, child.key});
          continue;
        }
      }
      stack.push_back(std::move(child));
    }
    if (stack.empty()) {
      r.failed_step = deepest < plan_.steps.size() ? static_cast<int>(deepest) : -1;
      r.message = deepest < plan_.steps.size()
                      ? pddl::format_position(plan_.file, plan_.steps[deepest].loc) + "step " +
                            std::to_string(deepest + 1) + " " + step_text(plan_.steps[deepest]) +
                            ": " + why
                      : "after " + std::to_string(plan_.steps.size()) + " step(s): " + why;
      return r;
    }
    for (const Frame& f : stack)
      if (f.tried < f.next.size()) untried = true;
    const Branch& best = stack.back().b;
    r.cost = best.cost;
    r.followed_all = !untried;
    if (best.outcome_cost > 0) r.unit_cost = false;
    if (world_) r.worlds = best.path;
    r.actions = actions_;
    r.args = args_;
    r.valid = true;
    return r;
  }

 private:
  // The result's start: unit cost unless the problem has a metric; false (with the message) for
  // a domain with attachments and no plugins.
  bool can_start(const pddl::Domain& domain, const pddl::Problem& problem, Result& r) const {
    r.unit_cost = !problem.minimize_total_cost;
    if (domain.has_attachments() && !world_) {
      r.message = "the domain has semantic attachments: validating needs its plugins";
      return false;
    }
    return true;
  }
  // The plugins' transition check of the step `ex` last applied, into world `to` (as planning
  // does: docs/plugins.md, "Refinement"), and what it costs beyond its outcome's cost (plugins'
  // transition_cost, as the search adds it).
  // Step i's action and objects, as its executor applied them (the same in every branch).
  void note_step(size_t i, const Executor& ex) {
    if (i < actions_.size() && actions_[i] >= 0) return;  // noted once: the same in every branch
    if (actions_.size() <= i) {
      actions_.resize(i + 1, -1);
      args_.resize(i + 1);
    }
    actions_[i] = ex.last_action();
    args_[i] = ex.last_args();
  }
  bool accepts(const Executor& ex, planner::WorldId to, std::string& rejected) const {
    return !world_ || world_->accepts(ex.last_action(), ex.last_args(), ex.world(), to, rejected);
  }
  int64_t extra_cost(const Executor& ex, planner::WorldId to) const {
    return world_ && world_->has_extra_costs()
               ? world_->extra_cost(ex.last_action(), ex.last_args(), ex.world(), to)
               : 0;
  }

  // Applies step `s` (number i) to branch `b`: its successors, one per outcome the plugins
  // accept (and the plan's worlds allow), go to `next`; `why` gets the first reason a branch
  // fails.
  void apply(Branch& b, const PlanStep& s, size_t i, std::vector<Branch>& next, std::string& why) {
    calls_.clear();
    int64_t cost = b.cost;
    std::string w = b.ex.apply(s, cost, calls_);
    if (w.empty() && b.ex.undefined_cost()) w = "its cost is not defined in :init";
    if (!w.empty()) {
      if (why.empty()) why = w;
      return;
    }
    // The plugins' transition checks, as in planning (docs/plugins.md, "Refinement"): every
    // step, also one that leaves the world unchanged.
    std::string rejected;
    note_step(i, b.ex);
    auto accepted = [&](planner::WorldId to) { return accepts(b.ex, to, rejected); };
    auto extra = [&](planner::WorldId to) { return extra_cost(b.ex, to); };
    if (calls_.empty()) {
      if (!accepted(b.ex.world())) {
        if (why.empty()) why = "the transition check rejects it: " + rejected;
        return;
      }
      const int64_t e = extra(b.ex.world());
      b.ex.compute_derived();
      b.path.push_back(b.ex.world());
      next.push_back({std::move(b.ex), cost + e, b.outcome_cost + e, std::move(b.path)});
      return;
    }
    outcomes_of_calls(b.ex.world());
    bool any = false, reached = false;
    for (const planner::WorldOutcome& o : outcomes_) {
      if (worlds_ && i + 1 < worlds_->size() && o.world != (*worlds_)[i + 1]) continue;
      reached = true;
      if (!accepted(o.world)) continue;
      any = true;
      const int64_t e = extra(o.world);
      Executor ex = b.ex;
      ex.set_world(o.world);
      ex.compute_derived();
      std::vector<planner::WorldId> path = b.path;
      path.push_back(o.world);
      next.push_back(
          {std::move(ex), cost + o.cost + e, b.outcome_cost + o.cost + e, std::move(path)});
    }
    if (!any && why.empty()) {
      why = outcomes_.empty() ? "its attached effects have no outcome in this world (the step is "
                                "impossible there)"
            : !reached        ? "its attached effects cannot reach the world the plan says"
                              : "the transition check rejects every outcome: " + rejected;
    }
  }

  // The outcomes of the attached effects in calls_, one after the other, from world `from`.
  void outcomes_of_calls(planner::WorldId from) {
    outcomes_.assign(1, {from, 0});
    for (const AttachedCall& c : calls_) {
      next_outcomes_.clear();
      for (const planner::WorldOutcome& o : outcomes_) {
        const size_t first = next_outcomes_.size();
        world_->apply(c.effect, c.args, o.world, next_outcomes_);
        for (size_t k = first; k < next_outcomes_.size(); ++k) next_outcomes_[k].cost += o.cost;
      }
      outcomes_.swap(next_outcomes_);
    }
  }

  // Branches in the same state and world become one, the cheapest.
  static void merge(std::vector<Branch>& next) {
    if (next.size() < 2) return;
    std::map<std::vector<int32_t>, size_t> seen;
    std::vector<Branch> merged;
    for (Branch& b : next) {
      auto [it, fresh] = seen.emplace(b.ex.fingerprint(), merged.size());
      if (fresh) {
        merged.push_back(std::move(b));
      } else if (b.cost < merged[it->second].cost) {
        merged[it->second].cost = b.cost;
        merged[it->second].outcome_cost = b.outcome_cost;
        merged[it->second].path = std::move(b.path);
      }
    }
    next = std::move(merged);
  }

  // Follows the cheapest so far (a beam) after step i: a plan they make valid is valid; one they
  // do not is undecided, since the combinations set aside might have.
  void keep_cheapest(std::vector<Branch>& next, size_t i) {
    std::vector<size_t> order(next.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return next[a].cost < next[b].cost; });
    std::vector<Branch> kept;
    kept.reserve(kBeam);
    for (size_t k = 0; k < kBeam; ++k) kept.push_back(std::move(next[order[k]]));
    next = std::move(kept);
    if (pruned_at_ < 0) pruned_at_ = static_cast<int>(i);
  }

  // The goal test on every branch left: valid with the cheapest branch that reaches the goal.
  Result& finish(std::vector<Branch>& frontier, Result& r) const {
    std::string why;
    const Branch* best = nullptr;
    for (Branch& b : frontier) {
      std::string w = b.ex.check_goal();
      if (w.empty()) {
        if (!best || b.cost < best->cost) best = &b;
      } else if (why.empty()) {
        why = w;
      }
    }
    if (!best) {
      r.undecided = pruned_at_ >= 0;
      r.message = r.undecided ? undecided() + "; none of them reaches the goal: " + why
                              : "after " + std::to_string(plan_.steps.size()) + " step(s): " + why;
      return r;
    }
    r.cost = best->cost;
    r.followed_all = pruned_at_ < 0;
    if (best->outcome_cost > 0) r.unit_cost = false;
    if (world_) r.worlds = best->path;
    r.actions = actions_;
    r.args = args_;
    r.valid = true;
    return r;
  }

  std::string undecided() const {
    return "after step " + std::to_string(pruned_at_ + 1) + " more than " +
           std::to_string(kMaxBranches) +
           " distinct combinations of attached-effect outcomes were possible, and the validator "
           "followed the " +
           std::to_string(kBeam) + " cheapest on from there";
  }

  const Plan& plan_;
  planner::WorldModel* world_;
  const std::vector<planner::WorldId>* worlds_;
  std::vector<int> actions_;
  std::vector<std::vector<int>> args_;
  int pruned_at_ = -1;  // the step after which combinations were first set aside (-1: none was)
  std::vector<AttachedCall> calls_;
  std::vector<planner::WorldOutcome> outcomes_, next_outcomes_;
};

}  // namespace

Result validate(const pddl::Domain& domain, const pddl::Problem& problem, const Plan& plan,
                planner::WorldModel* world, const std::vector<planner::WorldId>* worlds,
                Follow follow) {
  PlanRun run(plan, world, worlds);
  return follow == Follow::kFirst ? run.run_first(domain, problem) : run.run(domain, problem);
}

}  // namespace betty::validator
