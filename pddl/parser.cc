#include "pddl/parser.h"

#include <algorithm>
#include <charconv>
#include <functional>
#include <map>
#include <optional>
#include <set>

namespace betty::pddl {

namespace {

constexpr ErrorCategory kUnsupported = ErrorCategory::kUnsupported;

// Requirement usage, remembered at the first place a feature is used, for warnings.
struct Usage {
  std::optional<SourceLocation> typing, negative, disjunctive, equality, existential, universal,
      conditional, derived, costs;
  static void mark(std::optional<SourceLocation>& flag, SourceLocation loc) {
    if (!flag) flag = loc;
  }
};

class Parser {
 public:
  explicit Parser(const LexedFile& file) : file_(file), tokens_(file.tokens) {}

  Domain domain();
  Problem problem(const Domain& domain);

 private:
  // ---- token helpers ----
  const Token& peek(size_t ahead = 0) const {
    size_t i = std::min(pos_ + ahead, tokens_.size() - 1);
    return tokens_[i];
  }
  const Token& next() {
    const Token& t = tokens_[pos_];
    if (t.kind != TokenKind::kEnd) ++pos_;
    return t;
  }
  [[noreturn]] void fail(SourceLocation loc, const std::string& msg,
                         ErrorCategory cat = ErrorCategory::kInput) const {
    throw InputError(file_.file, loc, msg, cat);
  }
  static std::string describe(const Token& t) {
    switch (t.kind) {
      case TokenKind::kOpen:
        return "'('";
      case TokenKind::kClose:
        return "')'";
      case TokenKind::kEnd:
        return "end of file";
      default:
        return quote(t.text);
    }
  }
  void expect_open(const char* what) {
    const Token& t = next();
    if (t.kind != TokenKind::kOpen)
      fail(t.loc, std::string("expected '(' ") + what + ", found " + describe(t));
  }
  void expect_close(const char* what) {
    const Token& t = next();
    if (t.kind != TokenKind::kClose)
      fail(t.loc, std::string("expected ')' ") + what + ", found " + describe(t));
  }
  const Token& expect_name(const char* what) {
    const Token& t = next();
    if (t.kind != TokenKind::kName)
      fail(t.loc, std::string("expected ") + what + ", found " + describe(t));
    return t;
  }
  void expect_keyword(std::string_view kw) {
    const Token& t = next();
    if (t.kind != TokenKind::kName || t.text != kw) {
      fail(t.loc, "expected '" + std::string(kw) + "', found " + describe(t));
    }
  }
  bool at_close() const { return peek().kind == TokenKind::kClose; }
  // Skips one balanced expression (used only to step over parts we refuse anyway).
  // ---- typed lists ----
  struct RawTyped {
    const Token* name;
    std::vector<const Token*> types;  // empty: untyped
  };
  std::vector<RawTyped> typed_list(TokenKind item_kind, const char* what);
  std::vector<int> resolve_types(const std::vector<const Token*>& types) const;
  std::vector<Variable> variable_list(const char* what, bool allow_duplicates = false);

  // ---- sections ----
  void requirements(Requirements& req, SourceLocation loc);
  void types_section();
  void constants_section();
  void predicates_section();
  void functions_section();
  void action_section();
  void derived_section();
  void attachments_section(bool effects, SourceLocation loc);
  // Problem sections; p_ and cd_ are the problem and its domain.
  void objects_section();
  void init_section();
  void init_function_value();
  void init_atom(const Token& head);
  void metric_section();
  void type_objects();  // Problem::objects_of_type, through the type hierarchy

  // ---- formulas ----
  struct Scope {
    std::vector<Variable>* table;
    std::vector<std::pair<std::string_view, int>> visible;  // innermost last
  };
  int lookup_variable(const Token& t) const;
  Term term(const char* context);
  Formula goal_description(int depth);
  Formula atom_or_equality(const Token& head, SourceLocation loc);
  std::vector<int> declare_variables(const char* what);
  Effect effect(int depth, bool allow_cost);
  Effect literal_effect(SourceLocation loc, bool negated);
  // After "(increase": the cost increase into `e` (a number or a cost function term).
  void increase_effect(Effect& e);
  void check_arity(const char* kind, const std::string& name, size_t expected, size_t given,
                   SourceLocation loc) const;
  std::string definition_header(std::string_view kind, std::string_view other);

  void finish_domain_checks();
  void emit_requirement_warnings(const Requirements& req, std::vector<Warning>& out);

  const LexedFile& file_;
  const std::vector<Token>& tokens_;
  size_t pos_ = 0;
  Domain* d_ = nullptr;
  const Domain* cd_ = nullptr;  // domain while parsing a problem
  Problem* p_ = nullptr;
  Scope scope_{nullptr, {}};
  bool in_problem_ = false;
  bool in_precondition_ = false;  // for requirement tracking of negative preconditions
  Usage usage_;
  std::vector<std::pair<SourceLocation, int>> effect_atoms_;  // to check derived-in-effect
  int conditional_effect_depth_ = 0;  // inside 'when' or 'forall' (attached effects refused)
};

// ---------------------------------------------------------------------------------------------
// typed lists

std::vector<Parser::RawTyped> Parser::typed_list(TokenKind item_kind, const char* what) {
  std::vector<RawTyped> out;
  size_t untyped_from = 0;
  while (!at_close()) {
    const Token& t = peek();
    if (t.kind == TokenKind::kName && t.text == "-") {
      next();
      if (untyped_from == out.size())
        fail(t.loc, std::string("'-' without ") + what + " before it");
      usage_.mark(usage_.typing, t.loc);
      std::vector<const Token*> types;
      if (peek().kind == TokenKind::kOpen) {
        next();
        expect_keyword("either");
        while (!at_close()) types.push_back(&expect_name("a type name in 'either'"));
        if (types.empty()) fail(peek().loc, "'either' needs at least one type");
        next();
      } else {
        types.push_back(&expect_name("a type name after '-'"));
      }
      for (size_t i = untyped_from; i < out.size(); ++i) out[i].types = types;
      untyped_from = out.size();
      continue;
    }
    if (t.kind != item_kind) {
      fail(t.loc, std::string("expected ") + what + ", found " + describe(t));
    }
    out.push_back({&next(), {}});
  }
  return out;
}

std::vector<int> Parser::resolve_types(const std::vector<const Token*>& types) const {
  const Domain& d = d_ ? *d_ : *cd_;
  std::vector<int> out;
  if (types.empty()) return {0};
  for (const Token* t : types) {
    auto it = d.type_index.find(std::string(t->text));
    if (it == d.type_index.end()) fail(t->loc, "undeclared type " + quote(t->text));
    if (std::find(out.begin(), out.end(), it->second) == out.end()) out.push_back(it->second);
  }
  return out;
}

// Duplicate names are refused where they would be ambiguous (parameters of actions, rules and
// quantifiers); in predicate and function declarations the names are mere placeholders.
std::vector<Variable> Parser::variable_list(const char* what, bool allow_duplicates) {
  auto raw = typed_list(TokenKind::kVariable, what);
  std::vector<Variable> out;
  std::set<std::string_view> seen;
  for (auto& r : raw) {
    if (!seen.insert(r.name->text).second && !allow_duplicates) {
      fail(r.name->loc, "duplicate variable " + quote(r.name->text));
    }
    out.push_back({std::string(r.name->text), resolve_types(r.types)});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// domain

void Parser::requirements(Requirements& req, SourceLocation) {
  while (!at_close()) {
    const Token& t = expect_name("a requirement such as ':strips'");
    std::string_view r = t.text;
    if (r == ":strips") {
      req.strips = true;
    } else if (r == ":typing") {
      req.typing = true;
    } else if (r == ":negative-preconditions") {
      req.negative_preconditions = true;
    } else if (r == ":disjunctive-preconditions") {
      req.disjunctive_preconditions = true;
    } else if (r == ":equality") {
      req.equality = true;
    } else if (r == ":existential-preconditions") {
      req.existential_preconditions = true;
    } else if (r == ":universal-preconditions") {
      req.universal_preconditions = true;
    } else if (r == ":quantified-preconditions") {
      req.existential_preconditions = req.universal_preconditions = true;
    } else if (r == ":conditional-effects") {
      req.conditional_effects = true;
    } else if (r == ":derived-predicates") {
      req.derived_predicates = true;
    } else if (r == ":action-costs") {
      req.action_costs = true;
    } else if (r == ":semantic-attachments") {
      req.semantic_attachments = true;
    } else if (r == ":adl") {
      req.strips = req.typing = req.negative_preconditions = req.disjunctive_preconditions =
          req.equality = req.existential_preconditions = req.universal_preconditions =
              req.conditional_effects = true;
    } else if (r == ":durative-actions" || r == ":duration-inequalities" || r == ":fluents" ||
               r == ":numeric-fluents" || r == ":object-fluents" ||
               r == ":timed-initial-literals" || r == ":preferences" || r == ":constraints" ||
               r == ":continuous-effects" || r == ":time") {
      fail(t.loc,
           "requirement " + quote(r) + " is not supported (see docs/pddl.md for the fragment)",
           kUnsupported);
    } else {
      fail(t.loc, "unknown requirement " + quote(r));
    }
  }
}

void Parser::types_section() {
  Domain& d = *d_;
  auto raw = typed_list(TokenKind::kName, "a type name");
  // Names first (a parent may be declared later in the same list, or only as a parent).
  auto declare = [&](const Token& t) {
    std::string name(t.text);
    if (name == "object") return 0;
    auto it = d.type_index.find(name);
    if (it != d.type_index.end()) return it->second;
    int id = static_cast<int>(d.types.size());
    d.types.push_back({name, {}, t.loc});
    d.type_index.emplace(name, id);
    return id;
  };
  // A type declared twice, `(:types ... area - object ... area - surface)`, gets every parent it
  // is given (as in Fast Downward and VAL: an object of type area is also a surface), with a
  // warning. A cycle this makes is refused below, like any other.
  std::map<std::string_view, const Token*> first_declared;
  for (auto& r : raw) {
    if (r.name->text == "object") continue;  // "object - X" is meaningless but harmless
    auto [it, fresh] = first_declared.emplace(r.name->text, r.name);
    if (!fresh) {
      d.warnings.push_back({file_.file, r.name->loc,
                            "type " + quote(r.name->text) + " is declared twice (first at line " +
                                std::to_string(it->second->loc.line) +
                                "); it gets the parents of both declarations"});
    }
    declare(*r.name);
  }
  for (auto& r : raw) {
    for (const Token* p : r.types) declare(*p);
  }
  std::vector<char> given(d.types.size(), 0);
  for (auto& r : raw) {
    if (r.name->text == "object") continue;
    int id = d.type_index.at(std::string(r.name->text));
    std::vector<int>& parents = d.types[id].parents;
    if (!given[id]) parents.clear();
    given[id] = 1;
    std::vector<int> these;
    for (const Token* p : r.types) these.push_back(d.type_index.at(std::string(p->text)));
    if (these.empty()) these.push_back(0);
    for (int p : these) {
      if (std::find(parents.begin(), parents.end(), p) == parents.end()) parents.push_back(p);
    }
  }
  // A parent besides `object` makes `object` redundant (it is every type's ancestor).
  for (auto& t : d.types) {
    if (t.parents.size() > 1) std::erase(t.parents, 0);
  }
  for (auto& t : d.types) {
    if (t.parents.empty() && &t != &d.types[0]) t.parents.push_back(0);
  }
  // Reject cycles in the hierarchy.
  std::vector<int> state(d.types.size(), 0);  // 0 new, 1 on stack, 2 done
  std::function<void(int)> visit = [&](int t) {
    state[t] = 1;
    for (int p : d.types[t].parents) {
      if (state[p] == 1)
        fail(d.types[t].loc, "type " + quote(d.types[t].name) + " is its own ancestor");
      if (state[p] == 0) visit(p);
    }
    state[t] = 2;
  };
  for (size_t t = 0; t < d.types.size(); ++t) {
    if (state[t] == 0) visit(static_cast<int>(t));
  }
}

void Parser::constants_section() {
  Domain& d = *d_;
  auto raw = typed_list(TokenKind::kName, "a constant name");
  for (auto& r : raw) {
    std::string name(r.name->text);
    if (d.constant_index.count(name))
      fail(r.name->loc, "constant " + quote(name) + " is declared twice");
    d.constant_index.emplace(name, static_cast<int>(d.constants.size()));
    d.constants.push_back({name, resolve_types(r.types), r.name->loc});
  }
}

void Parser::predicates_section() {
  Domain& d = *d_;
  while (!at_close()) {
    expect_open("to start a predicate declaration");
    const Token& name = expect_name("a predicate name");
    std::string n(name.text);
    if (n == "=") fail(name.loc, "'=' is built in and cannot be declared");
    if (d.predicate_index.count(n)) fail(name.loc, "predicate " + quote(n) + " is declared twice");
    if (d.attached_effect_index.count(n))
      fail(name.loc, quote(n) + " is already declared as an attached effect");
    auto params = variable_list("a parameter variable", true);
    expect_close("to end the predicate declaration");
    d.predicate_index.emplace(n, static_cast<int>(d.predicates.size()));
    d.predicates.push_back({n, std::move(params), false, -1, name.loc});
  }
}

// (:attached-predicates PLUGIN (name ?x - t ...)...) or (:attached-effects PLUGIN ...).
void Parser::attachments_section(bool effects, SourceLocation loc) {
  Domain& d = *d_;
  const char* section = effects ? ":attached-effects" : ":attached-predicates";
  if (!d.requirements.semantic_attachments) {
    fail(loc, std::string("section ") + quote(section) +
                  " needs the requirement :semantic-attachments in :requirements");
  }
  const Token& plugin = expect_name("the name of the plugin that computes them");
  int pi = -1;
  for (size_t i = 0; i < d.plugins.size(); ++i) {
    if (d.plugins[i].name == plugin.text) pi = static_cast<int>(i);
  }
  if (pi < 0) {
    pi = static_cast<int>(d.plugins.size());
    d.plugins.push_back({std::string(plugin.text), plugin.loc});
  }
  while (!at_close()) {
    expect_open(effects ? "to start an attached effect declaration"
                        : "to start an attached predicate declaration");
    const Token& name = expect_name(effects ? "an attached effect name" : "a predicate name");
    std::string n(name.text);
    if (n == "=") fail(name.loc, "'=' is built in and cannot be declared");
    if (d.predicate_index.count(n)) fail(name.loc, "predicate " + quote(n) + " is declared twice");
    if (d.attached_effect_index.count(n))
      fail(name.loc, "attached effect " + quote(n) + " is declared twice");
    auto params = variable_list("a parameter variable", true);
    expect_close("to end the declaration");
    if (effects) {
      d.attached_effect_index.emplace(n, static_cast<int>(d.attached_effects.size()));
      d.attached_effects.push_back({n, std::move(params), pi, name.loc});
    } else {
      d.predicate_index.emplace(n, static_cast<int>(d.predicates.size()));
      d.predicates.push_back({n, std::move(params), false, pi, name.loc});
    }
  }
}

void Parser::functions_section() {
  Domain& d = *d_;
  usage_.mark(usage_.costs, peek().loc);
  while (!at_close()) {
    if (peek().kind == TokenKind::kName && peek().text == "-") {
      next();
      const Token& t = expect_name("'number' after '-'");
      if (t.text != "number") {
        fail(t.loc, "functions of type " + quote(t.text) + " (object fluents) are not supported",
             kUnsupported);
      }
      continue;
    }
    expect_open("to start a function declaration");
    const Token& name = expect_name("a function name");
    std::string n(name.text);
    if (d.function_index.count(n)) fail(name.loc, "function " + quote(n) + " is declared twice");
    auto params = variable_list("a parameter variable", true);
    expect_close("to end the function declaration");
    if (n == "total-cost") {
      if (!params.empty()) fail(name.loc, "'total-cost' takes no arguments");
      d.total_cost_function = static_cast<int>(d.functions.size());
    }
    d.function_index.emplace(n, static_cast<int>(d.functions.size()));
    d.functions.push_back({n, std::move(params), name.loc});
  }
}

int Parser::lookup_variable(const Token& t) const {
  for (auto it = scope_.visible.rbegin(); it != scope_.visible.rend(); ++it) {
    if (it->first == t.text) return it->second;
  }
  fail(t.loc, "undeclared variable " + quote(t.text));
}

Term Parser::term(const char* context) {
  const Token& t = next();
  if (t.kind == TokenKind::kVariable) {
    if (!scope_.table) fail(t.loc, "variable " + quote(t.text) + " outside of any scope");
    return {Term::Kind::kVariable, lookup_variable(t)};
  }
  if (t.kind == TokenKind::kName || t.kind == TokenKind::kNumber) {
    std::string name(t.text);
    if (in_problem_) {
      auto it = p_->object_index.find(name);
      if (it == p_->object_index.end()) fail(t.loc, "undeclared object " + quote(name));
      return {Term::Kind::kObject, it->second};
    }
    auto it = d_->constant_index.find(name);
    if (it == d_->constant_index.end()) fail(t.loc, "undeclared constant " + quote(name));
    return {Term::Kind::kObject, it->second};
  }
  if (t.kind == TokenKind::kOpen) {
    fail(t.loc, std::string("function terms ") + context + " are not supported (numeric fluents)",
         kUnsupported);
  }
  fail(t.loc, std::string("expected a term ") + context + ", found " + describe(t));
}

void Parser::check_arity(const char* kind, const std::string& name, size_t expected, size_t given,
                         SourceLocation loc) const {
  if (given != expected) {
    fail(loc, std::string(kind) + " " + quote(name) + " takes " + std::to_string(expected) +
                  " argument(s), given " + std::to_string(given));
  }
}

Formula Parser::atom_or_equality(const Token& head, SourceLocation loc) {
  const Domain& d = d_ ? *d_ : *cd_;
  Formula f;
  f.loc = loc;
  if (head.text == "=") {
    usage_.mark(usage_.equality, loc);
    f.kind = Formula::Kind::kEqual;
    while (!at_close()) f.args.push_back(term("in an equality"));
    if (f.args.size() != 2) fail(loc, "'=' takes exactly two terms");
    next();
    return f;
  }
  if (head.text == "<" || head.text == ">" || head.text == "<=" || head.text == ">=") {
    fail(head.loc, "numeric comparison " + quote(head.text) + " is not supported", kUnsupported);
  }
  auto it = d.predicate_index.find(std::string(head.text));
  if (it == d.predicate_index.end()) fail(head.loc, "unknown predicate " + quote(head.text));
  f.kind = Formula::Kind::kAtom;
  f.predicate = it->second;
  while (!at_close()) f.args.push_back(term("as a predicate argument"));
  next();
  check_arity("predicate", d.predicates[f.predicate].name, d.predicates[f.predicate].params.size(),
              f.args.size(), loc);
  return f;
}

// Reads a typed variable list up to and including its ')' (the '(' is already consumed), appends
// the variables to the current variable table and makes their names visible; returns their ids.
std::vector<int> Parser::declare_variables(const char* what) {
  size_t first = pos_;
  std::vector<Variable> vars = variable_list(what);
  next();
  std::vector<int> ids;
  for (const Variable& v : vars) {
    ids.push_back(static_cast<int>(scope_.table->size()));
    scope_.table->push_back(v);
  }
  // The visible names point into the lexer's buffer, which outlives parsing.
  size_t k = 0;
  for (size_t i = first; k < ids.size(); ++i) {
    if (tokens_[i].kind == TokenKind::kVariable)
      scope_.visible.emplace_back(tokens_[i].text, ids[k++]);
  }
  return ids;
}

Formula Parser::goal_description(int depth) {
  const Token& open = next();
  if (open.kind != TokenKind::kOpen)
    fail(open.loc, "expected '(' to start a condition, found " + describe(open));
  Formula f;
  f.loc = open.loc;
  if (at_close()) {  // "()" is the empty conjunction
    next();
    f.kind = Formula::Kind::kAnd;
    return f;
  }
  const Token& head = next();
  if (head.kind != TokenKind::kName)
    fail(head.loc, "expected a predicate or connective, found " + describe(head));
  std::string_view h = head.text;
  if (h == "and" || h == "or") {
    f.kind = h == "and" ? Formula::Kind::kAnd : Formula::Kind::kOr;
    if (f.kind == Formula::Kind::kOr) usage_.mark(usage_.disjunctive, head.loc);
    while (!at_close()) f.sub.push_back(goal_description(depth + 1));
    next();
  } else if (h == "not") {
    f.kind = Formula::Kind::kNot;
    if (in_precondition_) usage_.mark(usage_.negative, head.loc);
    f.sub.push_back(goal_description(depth + 1));
    expect_close("after the negated condition ('not' takes one condition)");
  } else if (h == "imply") {
    f.kind = Formula::Kind::kImply;
    usage_.mark(usage_.disjunctive, head.loc);
    f.sub.push_back(goal_description(depth + 1));
    f.sub.push_back(goal_description(depth + 1));
    expect_close("after the two conditions of 'imply'");
  } else if (h == "exists" || h == "forall") {
    f.kind = h == "exists" ? Formula::Kind::kExists : Formula::Kind::kForall;
    usage_.mark(h == "exists" ? usage_.existential : usage_.universal, head.loc);
    if (!scope_.table) fail(head.loc, "quantifier outside of any scope");
    expect_open("to start the quantified variables");
    size_t mark = scope_.visible.size();
    f.vars = declare_variables("a quantified variable");
    f.sub.push_back(goal_description(depth + 1));
    scope_.visible.resize(mark);
    expect_close("after the quantified condition");
  } else {
    return atom_or_equality(head, open.loc);
  }
  return f;
}

Effect Parser::literal_effect(SourceLocation loc, bool negated) {
  const Token& head = expect_name("a predicate name in an effect");
  auto ae = d_->attached_effect_index.find(std::string(head.text));
  if (ae != d_->attached_effect_index.end()) {
    const AttachedEffectDecl& decl = d_->attached_effects[ae->second];
    if (negated) fail(head.loc, "attached effect " + quote(decl.name) + " cannot be negated");
    if (conditional_effect_depth_ > 0) {
      fail(head.loc,
           "attached effect " + quote(decl.name) +
               " inside 'when' or 'forall' is not supported (name it at the top of the effect)",
           kUnsupported);
    }
    Effect e;
    e.kind = Effect::Kind::kAttached;
    e.predicate = ae->second;
    e.loc = loc;
    while (!at_close()) e.args.push_back(term("as an attached effect argument"));
    next();
    check_arity("attached effect", decl.name, decl.params.size(), e.args.size(), loc);
    return e;
  }
  Formula a = atom_or_equality(head, loc);
  if (a.kind != Formula::Kind::kAtom) fail(loc, "'=' cannot be an effect");
  Effect e;
  e.kind = negated ? Effect::Kind::kDelete : Effect::Kind::kAdd;
  e.predicate = a.predicate;
  e.args = std::move(a.args);
  e.loc = loc;
  effect_atoms_.emplace_back(loc, e.predicate);
  return e;
}

void Parser::increase_effect(Effect& e) {
  e.kind = Effect::Kind::kIncrease;
  expect_open("before 'total-cost'");
  const Token& fn = expect_name("'total-cost'");
  if (fn.text != "total-cost") {
    fail(fn.loc,
         "only (increase (total-cost) ...) is supported, not numeric fluent " + quote(fn.text),
         kUnsupported);
  }
  if (d_->total_cost_function < 0) fail(fn.loc, "'total-cost' is not declared in :functions");
  expect_close("after 'total-cost'");
  const Token& v = peek();
  if (v.kind == TokenKind::kNumber) {
    next();
    int64_t value = 0;
    auto [ptr, ec] = std::from_chars(v.text.data(), v.text.data() + v.text.size(), value);
    if (ec != std::errc() || ptr != v.text.data() + v.text.size()) {
      fail(v.loc, "action cost " + quote(v.text) + " is not an integer", kUnsupported);
    }
    if (value < 0) fail(v.loc, "action cost " + quote(v.text) + " is negative");
    e.increase_value = value;
  } else if (v.kind == TokenKind::kOpen) {
    next();
    const Token& f = expect_name("a cost function name");
    auto it = d_->function_index.find(std::string(f.text));
    if (it == d_->function_index.end()) fail(f.loc, "unknown function " + quote(f.text));
    if (it->second == d_->total_cost_function)
      fail(f.loc, "total-cost cannot be increased by itself");
    e.increase_function = it->second;
    while (!at_close()) e.args.push_back(term("as a function argument"));
    next();
    const FunctionDecl& fd = d_->functions[it->second];
    check_arity("function", fd.name, fd.params.size(), e.args.size(), f.loc);
  } else {
    fail(v.loc, "expected a number or a function term after (total-cost), found " + describe(v));
  }
}

Effect Parser::effect(int depth, bool allow_cost) {
  const Token& open = next();
  if (open.kind != TokenKind::kOpen)
    fail(open.loc, "expected '(' to start an effect, found " + describe(open));
  Effect e;
  e.loc = open.loc;
  if (at_close()) {
    next();
    return e;  // empty conjunction
  }
  const Token& head = expect_name("an effect");
  std::string_view h = head.text;
  if (h == "and") {
    while (!at_close()) e.sub.push_back(effect(depth + 1, allow_cost));
    next();
    return e;
  }
  if (h == "not") {
    expect_open("after 'not' in an effect");
    Effect del = literal_effect(open.loc, true);
    expect_close("after the deleted atom");
    return del;
  }
  if (h == "forall") {
    usage_.mark(usage_.conditional, head.loc);
    e.kind = Effect::Kind::kForall;
    expect_open("to start the quantified variables");
    size_t mark = scope_.visible.size();
    e.vars = declare_variables("a quantified variable");
    ++conditional_effect_depth_;
    e.sub.push_back(effect(depth + 1, allow_cost));
    --conditional_effect_depth_;
    scope_.visible.resize(mark);
    expect_close("after the quantified effect");
    return e;
  }
  if (h == "when") {
    usage_.mark(usage_.conditional, head.loc);
    e.kind = Effect::Kind::kWhen;
    bool was = in_precondition_;
    in_precondition_ = true;
    e.condition = goal_description(depth + 1);
    in_precondition_ = was;
    ++conditional_effect_depth_;
    e.sub.push_back(effect(depth + 1, allow_cost));
    --conditional_effect_depth_;
    expect_close("after the effect of 'when'");
    return e;
  }
  if (h == "increase") {
    usage_.mark(usage_.costs, head.loc);
    increase_effect(e);
    expect_close("after the increase");
    return e;
  }
  if (h == "decrease" || h == "assign" || h == "scale-up" || h == "scale-down") {
    fail(head.loc, "numeric effect " + quote(h) + " is not supported", kUnsupported);
  }
  // An atom: step back so literal_effect sees the predicate name.
  --pos_;
  return literal_effect(open.loc, false);
}

void Parser::action_section() {
  Domain& d = *d_;
  const Token& name = expect_name("an action name");
  std::string n(name.text);
  if (d.action_index.count(n)) fail(name.loc, "action " + quote(n) + " is declared twice");
  Action a;
  a.name = n;
  a.loc = name.loc;
  a.precondition.kind = Formula::Kind::kAnd;
  a.precondition.loc = name.loc;
  scope_ = {&a.variables, {}};
  bool seen_params = false, seen_pre = false, seen_eff = false;
  while (!at_close()) {
    const Token& key = expect_name("':parameters', ':precondition' or ':effect'");
    if (key.text == ":parameters") {
      if (seen_params) fail(key.loc, "duplicate ':parameters'");
      if (seen_pre || seen_eff)
        fail(key.loc, "':parameters' must come before ':precondition' and ':effect'");
      seen_params = true;
      expect_open("to start the parameter list");
      a.num_params = static_cast<int>(declare_variables("a parameter variable").size());
    } else if (key.text == ":precondition") {
      if (seen_pre) fail(key.loc, "duplicate ':precondition'");
      seen_pre = true;
      in_precondition_ = true;
      a.precondition = goal_description(0);
      in_precondition_ = false;
    } else if (key.text == ":effect") {
      if (seen_eff) fail(key.loc, "duplicate ':effect'");
      seen_eff = true;
      a.effect = effect(0, true);
    } else {
      fail(key.loc, "unexpected " + quote(key.text) + " in action " + quote(n));
    }
  }
  scope_ = {nullptr, {}};
  d.action_index.emplace(n, static_cast<int>(d.actions.size()));
  d.actions.push_back(std::move(a));
}

void Parser::derived_section() {
  Domain& d = *d_;
  usage_.mark(usage_.derived, peek().loc);
  DerivedRule r;
  expect_open("to start the derived predicate");
  const Token& name = expect_name("a derived predicate name");
  auto it = d.predicate_index.find(std::string(name.text));
  if (it == d.predicate_index.end()) {
    fail(name.loc, "derived predicate " + quote(name.text) + " is not declared in :predicates");
  }
  r.predicate = it->second;
  r.loc = name.loc;
  if (d.predicates[r.predicate].attached()) {
    fail(name.loc, "attached predicate " + quote(name.text) +
                       " is computed by its plugin and cannot have :derived rules");
  }
  scope_ = {&r.variables, {}};
  declare_variables("a parameter variable");
  const PredicateDecl& p = d.predicates[r.predicate];
  if (r.variables.size() != p.params.size()) {
    fail(name.loc, "derived predicate " + quote(p.name) + " takes " +
                       std::to_string(p.params.size()) + " argument(s), the rule has " +
                       std::to_string(r.variables.size()));
  }
  in_precondition_ = true;
  r.body = goal_description(0);
  in_precondition_ = false;
  scope_ = {nullptr, {}};
  d.predicates[r.predicate].derived = true;
  d.derived_rules.push_back(std::move(r));
}

void Parser::emit_requirement_warnings(const Requirements& req, std::vector<Warning>& out) {
  auto check = [&](const std::optional<SourceLocation>& used, bool declared, const char* name) {
    if (used && !declared) {
      out.push_back({file_.file, *used,
                     std::string("uses ") + name + " without declaring it in :requirements"});
    }
  };
  check(usage_.typing, req.typing, ":typing");
  check(usage_.negative, req.negative_preconditions, ":negative-preconditions");
  check(usage_.disjunctive, req.disjunctive_preconditions, ":disjunctive-preconditions");
  check(usage_.equality, req.equality, ":equality");
  check(usage_.existential, req.existential_preconditions, ":existential-preconditions");
  check(usage_.universal, req.universal_preconditions, ":universal-preconditions");
  check(usage_.conditional, req.conditional_effects, ":conditional-effects");
  check(usage_.derived, req.derived_predicates, ":derived-predicates");
  check(usage_.costs, req.action_costs, ":action-costs");
}

void Parser::finish_domain_checks() {
  for (auto& [loc, pred] : effect_atoms_) {
    const PredicateDecl& p = d_->predicates[pred];
    if (p.derived) {
      fail(loc, "derived predicate " + quote(p.name) + " cannot be changed by an effect");
    }
    if (p.attached()) {
      fail(loc, "attached predicate " + quote(p.name) + " is computed by plugin " +
                    quote(d_->plugins[p.plugin].name) +
                    " and cannot be changed by an effect (name an attached effect instead)");
    }
  }
}

// "(define (KIND NAME)"; a file of the OTHER kind gets its own message. Returns NAME.
std::string Parser::definition_header(std::string_view kind, std::string_view other) {
  std::string k(kind);
  expect_open(("to start the " + k + " definition").c_str());
  expect_keyword("define");
  expect_open(("before '" + k + "'").c_str());
  const Token& kw = next();
  if (kw.kind != TokenKind::kName || kw.text != kind) {
    if (kw.kind == TokenKind::kName && kw.text == other) {
      fail(kw.loc, "this is a " + std::string(other) + " file, expected a " + k);
    }
    fail(kw.loc, "expected '" + k + "', found " + describe(kw));
  }
  std::string name(expect_name(("the " + k + " name").c_str()).text);
  expect_close(("after the " + k + " name").c_str());
  return name;
}

Domain Parser::domain() {
  Domain d;
  d_ = &d;
  d.file = file_.file;
  d.types.push_back({"object", {}, {}});
  d.type_index.emplace("object", 0);
  d.name = definition_header("domain", "problem");
  std::set<std::string_view> once;
  while (!at_close()) {
    expect_open("to start a domain section");
    const Token& sec = expect_name("a section keyword such as ':predicates'");
    std::string_view s = sec.text;
    bool single = s == ":requirements" || s == ":types" || s == ":constants" ||
                  s == ":predicates" || s == ":functions";
    if (single && !once.insert(s).second) fail(sec.loc, "duplicate section " + quote(s));
    if (s == ":requirements") {
      requirements(d.requirements, sec.loc);
    } else if (s == ":types") {
      types_section();
    } else if (s == ":constants") {
      constants_section();
    } else if (s == ":predicates") {
      predicates_section();
    } else if (s == ":functions") {
      functions_section();
    } else if (s == ":action") {
      action_section();
    } else if (s == ":derived") {
      derived_section();
    } else if (s == ":attached-predicates" || s == ":attached-effects") {
      attachments_section(s == ":attached-effects", sec.loc);
    } else if (s == ":durative-action" || s == ":constraints" || s == ":process" || s == ":event") {
      fail(sec.loc, "section " + quote(s) + " is not supported", kUnsupported);
    } else {
      fail(sec.loc, "unknown domain section " + quote(s));
    }
    expect_close("to end the section");
  }
  next();
  if (peek().kind != TokenKind::kEnd)
    fail(peek().loc, "unexpected " + describe(peek()) + " after the domain definition");
  finish_domain_checks();
  if (!d.requirements.strips && !d.requirements.typing && !d.requirements.action_costs) {
    // No requirements line: STRIPS is implied. Nothing to warn about beyond usage checks.
  }
  emit_requirement_warnings(d.requirements, d.warnings);
  d_ = nullptr;
  return d;
}

// ---------------------------------------------------------------------------------------------
// problem

Problem Parser::problem(const Domain& domain) {
  Problem p;
  p_ = &p;
  cd_ = &domain;
  in_problem_ = true;
  p.file = file_.file;
  for (const ObjectDecl& c : domain.constants) {
    p.object_index.emplace(c.name, static_cast<int>(p.objects.size()));
    p.objects.push_back(c);
  }
  p.name = definition_header("problem", "domain");
  bool seen_goal = false;
  Requirements req = domain.requirements;
  std::set<std::string_view> once;
  while (!at_close()) {
    expect_open("to start a problem section");
    const Token& sec = expect_name("a section keyword such as ':init'");
    std::string_view s = sec.text;
    if (!once.insert(s).second) fail(sec.loc, "duplicate section " + quote(s));
    if (s == ":domain") {
      const Token& dn = expect_name("the domain name");
      p.domain_name = std::string(dn.text);
      if (p.domain_name != domain.name) {
        fail(dn.loc, "problem is for domain " + quote(p.domain_name) +
                         ", but the domain file defines " + quote(domain.name));
      }
    } else if (s == ":requirements") {
      requirements(req, sec.loc);
    } else if (s == ":objects") {
      objects_section();
    } else if (s == ":init") {
      init_section();
    } else if (s == ":goal") {
      seen_goal = true;
      scope_ = {&p.goal_variables, {}};
      in_precondition_ = true;
      p.goal = goal_description(0);
      in_precondition_ = false;
      scope_ = {nullptr, {}};
    } else if (s == ":metric") {
      metric_section();
    } else if (s == ":constraints") {
      fail(sec.loc, "problem constraints are not supported", kUnsupported);
    } else {
      fail(sec.loc, "unknown problem section " + quote(s));
    }
    expect_close("to end the section");
  }
  const Token& end = next();
  if (peek().kind != TokenKind::kEnd)
    fail(peek().loc, "unexpected " + describe(peek()) + " after the problem definition");
  if (p.domain_name.empty()) fail(end.loc, "problem has no (:domain ...) section");
  if (!seen_goal) fail(end.loc, "problem has no (:goal ...) section");
  type_objects();
  emit_requirement_warnings(req, p.warnings);
  return p;
}

void Parser::objects_section() {
  Problem& p = *p_;
  auto raw = typed_list(TokenKind::kName, "an object name");
  for (auto& r : raw) {
    std::string name(r.name->text);
    auto types = resolve_types(r.types);
    auto it = p.object_index.find(name);
    if (it != p.object_index.end()) {
      if (it->second < static_cast<int>(cd_->constants.size())) {
        p.warnings.push_back({file_.file, r.name->loc,
                              "object " + quote(name) + " is already a constant of the domain"});
        continue;
      }
      fail(r.name->loc, "object " + quote(name) + " is declared twice");
    }
    p.object_index.emplace(name, static_cast<int>(p.objects.size()));
    p.objects.push_back({name, std::move(types), r.name->loc});
  }
}

void Parser::init_section() {
  while (!at_close()) {
    expect_open("to start an initial fact");
    const Token& head = expect_name("a predicate name or '='");
    if (head.text == "=") {
      init_function_value();
    } else if (head.text == "not") {  // closed world: a negative initial literal says nothing new
      expect_open("after 'not'");
      while (!at_close()) next();
      next();
      expect_close("after the negated fact");
    } else {
      init_atom(head);
    }
  }
}

// (= (f o1 ... on) N), after the '='.
void Parser::init_function_value() {
  Problem& p = *p_;
  expect_open("before a function name");
  const Token& fn = expect_name("a function name");
  auto it = cd_->function_index.find(std::string(fn.text));
  if (it == cd_->function_index.end()) fail(fn.loc, "unknown function " + quote(fn.text));
  InitFunctionValue v;
  v.function = it->second;
  while (!at_close()) {
    const Token& o = expect_name("an object name");
    auto oi = p.object_index.find(std::string(o.text));
    if (oi == p.object_index.end()) fail(o.loc, "undeclared object " + quote(o.text));
    v.args.push_back(oi->second);
  }
  next();
  const FunctionDecl& fd = cd_->functions[v.function];
  check_arity("function", fd.name, fd.params.size(), v.args.size(), fn.loc);
  const Token& num = next();
  if (num.kind != TokenKind::kNumber) fail(num.loc, "expected a number, found " + describe(num));
  auto [ptr, ec] = std::from_chars(num.text.data(), num.text.data() + num.text.size(), v.value);
  if (ec != std::errc() || ptr != num.text.data() + num.text.size()) {
    fail(num.loc, "function value " + quote(num.text) + " is not an integer", kUnsupported);
  }
  p.init_values.push_back(std::move(v));
  expect_close("after the function value");
}

// (p o1 ... on), after the predicate's name.
void Parser::init_atom(const Token& head) {
  Problem& p = *p_;
  const Domain& domain = *cd_;
  if (head.text == "at" && peek().kind == TokenKind::kNumber) {
    fail(head.loc, "timed initial literals are not supported", kUnsupported);
  }
  auto it = domain.predicate_index.find(std::string(head.text));
  if (it == domain.predicate_index.end()) fail(head.loc, "unknown predicate " + quote(head.text));
  const PredicateDecl& pd = domain.predicates[it->second];
  if (pd.derived) fail(head.loc, "derived predicate " + quote(pd.name) + " cannot be in :init");
  if (pd.attached()) {
    fail(head.loc, "attached predicate " + quote(pd.name) + " is computed by plugin " +
                       quote(domain.plugins[pd.plugin].name) + " and cannot be in :init");
  }
  InitAtom a;
  a.predicate = it->second;
  while (!at_close()) {
    const Token& o = next();
    if (o.kind != TokenKind::kName && o.kind != TokenKind::kNumber) {
      fail(o.loc, "expected an object name, found " + describe(o));
    }
    auto oi = p.object_index.find(std::string(o.text));
    if (oi == p.object_index.end()) fail(o.loc, "undeclared object " + quote(o.text));
    a.args.push_back(oi->second);
  }
  check_arity("predicate", pd.name, pd.params.size(), a.args.size(), head.loc);
  next();
  p.init.push_back(std::move(a));
}

void Parser::metric_section() {
  const Token& dir = expect_name("'minimize'");
  if (dir.text != "minimize")
    fail(dir.loc, "only (:metric minimize (total-cost)) is supported", kUnsupported);
  expect_open("before 'total-cost'");
  const Token& fn = expect_name("'total-cost'");
  if (fn.text != "total-cost")
    fail(fn.loc, "only (:metric minimize (total-cost)) is supported", kUnsupported);
  expect_close("after 'total-cost'");
  if (cd_->total_cost_function < 0) fail(fn.loc, "the domain does not declare 'total-cost'");
  p_->minimize_total_cost = true;
}

void Parser::type_objects() {
  const Domain& domain = *cd_;
  Problem& p = *p_;
  size_t nt = domain.types.size();
  std::vector<std::vector<int>> ancestors(nt);
  for (size_t t = 0; t < nt; ++t) {
    std::vector<int> stack{static_cast<int>(t)};
    std::vector<char> seen(nt, 0);
    while (!stack.empty()) {
      int x = stack.back();
      stack.pop_back();
      if (seen[x]) continue;
      seen[x] = 1;
      ancestors[t].push_back(x);
      for (int par : domain.types[x].parents) stack.push_back(par);
    }
  }
  p.objects_of_type.assign(nt, {});
  for (size_t o = 0; o < p.objects.size(); ++o) {
    std::vector<char> added(nt, 0);
    for (int t : p.objects[o].types) {
      for (int a : ancestors[t]) {
        if (!added[a]) {
          added[a] = 1;
          p.objects_of_type[a].push_back(static_cast<int>(o));
        }
      }
    }
  }
}

}  // namespace

bool Domain::is_subtype(int type, int ancestor) const {
  if (type == ancestor || ancestor == 0) return true;
  for (int p : types[type].parents) {
    if (is_subtype(p, ancestor)) return true;
  }
  return false;
}

std::vector<int> Problem::objects_of(const std::vector<int>& types) const {
  if (types.size() == 1) return objects_of_type[types[0]];
  std::vector<int> out;
  for (int t : types) out.insert(out.end(), objects_of_type[t].begin(), objects_of_type[t].end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Domain parse_domain(const LexedFile& file) {
  return Parser(file).domain();
}
Problem parse_problem(const LexedFile& file, const Domain& domain) {
  return Parser(file).problem(domain);
}

Domain parse_domain_file(const std::string& path) {
  LexedFile lf = lex(path, read_file(path));
  return parse_domain(lf);
}

Problem parse_problem_file(const std::string& path, const Domain& domain) {
  LexedFile lf = lex(path, read_file(path));
  return parse_problem(lf, domain);
}

Domain parse_domain_string(const std::string& text, const std::string& file) {
  LexedFile lf = lex(file, text);
  return parse_domain(lf);
}

Problem parse_problem_string(const std::string& text, const Domain& domain,
                             const std::string& file) {
  LexedFile lf = lex(file, text);
  return parse_problem(lf, domain);
}

}  // namespace betty::pddl
