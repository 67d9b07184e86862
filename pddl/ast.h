// The lifted PDDL representation produced by the parser.
//
// Names are resolved while parsing: a formula refers to predicates, objects and variables by
// index, never by string, so later stages need no symbol tables. All names are lower case.
//
//   Domain   types, constants, predicates (plain, derived and attached), functions, actions,
//            derived rules, and for :semantic-attachments the plugins and attached effects
//   Problem  objects (the domain's constants come first, with the same indices), the initial
//            atoms and function values, the goal, whether the metric minimises total-cost
//
// Type 0 is always `object`, the root. A variable or object may have a union of types
// (`either`); `Param::types` lists them. Every node keeps the location it was parsed from so
// that later checks and the validator can point at the source.
//
// Variables of an action (or derived rule, or goal) live in one table: the parameters first,
// then every quantified variable in order of appearance. Terms name them by that index.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "pddl/diagnostics.h"

namespace betty::pddl {

struct Term {
  enum class Kind : uint8_t { kVariable, kObject };
  Kind kind;
  int index;  // into the enclosing variable table, or into Problem::objects / Domain::constants
  bool operator==(const Term&) const = default;
};

struct Variable {
  std::string name;        // with the leading '?'
  std::vector<int> types;  // union of types; never empty
};

struct Formula {
  enum class Kind : uint8_t {
    kTrue,
    kFalse,
    kAtom,
    kEqual,
    kNot,
    kAnd,
    kOr,
    kImply,
    kExists,
    kForall
  };
  Kind kind = Kind::kTrue;
  int predicate = -1;        // kAtom
  std::vector<Term> args;    // kAtom (predicate arguments), kEqual (two terms)
  std::vector<Formula> sub;  // kNot: 1, kAnd/kOr: any, kImply: 2, quantifiers: 1 (the body)
  std::vector<int> vars;     // quantifiers: variable indices
  SourceLocation loc;
};

struct Effect {
  enum class Kind : uint8_t { kAnd, kAdd, kDelete, kWhen, kForall, kIncrease, kAttached };
  Kind kind = Kind::kAnd;
  int predicate = -1;       // kAdd, kDelete; kAttached: index into Domain::attached_effects
  std::vector<Term> args;   // kAdd, kDelete, kAttached; kIncrease: arguments of the cost function
  std::vector<Effect> sub;  // kAnd: children; kWhen, kForall: exactly one
  Formula condition;        // kWhen
  std::vector<int> vars;    // kForall
  int64_t increase_value = 0;  // kIncrease with a constant
  int increase_function = -1;  // kIncrease with a function term (index into Domain::functions)
  SourceLocation loc;
};

struct TypeDecl {
  std::string name;
  std::vector<int> parents;  // direct supertypes (several only through `either`)
  SourceLocation loc;
};

struct ObjectDecl {
  std::string name;
  std::vector<int> types;
  SourceLocation loc;
};

struct PredicateDecl {
  std::string name;
  std::vector<Variable> params;
  bool derived = false;  // has :derived rules; never in init or effects
  int plugin = -1;       // attached predicate: index into Domain::plugins; never in init or effects
  SourceLocation loc;
  bool attached() const { return plugin >= 0; }
};

// An attached effect (:semantic-attachments): computed by a plugin on the world state.
struct AttachedEffectDecl {
  std::string name;
  std::vector<Variable> params;
  int plugin = -1;  // index into Domain::plugins
  SourceLocation loc;
};

// A plugin named by :attached-predicates or :attached-effects, where it is first named.
struct PluginRef {
  std::string name;
  SourceLocation loc;
};

struct FunctionDecl {
  std::string name;
  std::vector<Variable> params;
  SourceLocation loc;
};

struct Action {
  std::string name;
  int num_params = 0;
  std::vector<Variable> variables;  // parameters first, then quantified variables
  Formula precondition;             // kTrue when absent
  Effect effect;
  SourceLocation loc;
};

struct DerivedRule {
  int predicate = -1;
  std::vector<Variable> variables;  // the predicate's parameters first, then quantified ones
  Formula body;
  SourceLocation loc;
};

// Requirement flags, as the file declares them (with :adl etc. expanded).
struct Requirements {
  bool strips = false, typing = false, negative_preconditions = false,
       disjunctive_preconditions = false, equality = false, existential_preconditions = false,
       universal_preconditions = false, conditional_effects = false, derived_predicates = false,
       action_costs = false, semantic_attachments = false;
};

struct Domain {
  std::string file;
  std::string name;
  Requirements requirements;
  std::vector<TypeDecl> types;  // types[0] is "object"
  std::vector<ObjectDecl> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<FunctionDecl>
      functions;  // "total-cost" is functions[total_cost_function] if declared
  int total_cost_function = -1;
  std::vector<Action> actions;
  std::vector<DerivedRule> derived_rules;
  std::vector<PluginRef> plugins;  // :semantic-attachments
  std::vector<AttachedEffectDecl> attached_effects;
  std::vector<Warning> warnings;

  std::unordered_map<std::string, int> type_index, constant_index, predicate_index, function_index,
      action_index, attached_effect_index;

  bool has_attachments() const { return !plugins.empty(); }

  // True if `type` equals `ancestor` or is a (transitive) subtype of it.
  bool is_subtype(int type, int ancestor) const;
};

struct InitAtom {
  int predicate;
  std::vector<int> args;
};

struct InitFunctionValue {
  int function;
  std::vector<int> args;
  int64_t value;
};

struct Problem {
  std::string file;
  std::string name;
  std::string domain_name;
  std::vector<ObjectDecl> objects;  // the domain's constants first, in the same order
  std::vector<InitAtom> init;
  std::vector<InitFunctionValue> init_values;
  std::vector<Variable> goal_variables;  // quantified variables of the goal
  Formula goal;
  bool minimize_total_cost = false;
  std::vector<Warning> warnings;
  std::unordered_map<std::string, int> object_index;

  // objects_of_type[t]: every object whose type is t or a subtype of t (ascending indices).
  std::vector<std::vector<int>> objects_of_type;
  // Objects of a union of types, without duplicates, ascending.
  std::vector<int> objects_of(const std::vector<int>& types) const;
};

}  // namespace betty::pddl
