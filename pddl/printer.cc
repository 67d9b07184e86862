#include "pddl/printer.h"

namespace betty::pddl {

namespace {

struct Printer {
  const Domain& d;
  const Problem* p;
  const std::vector<Variable>& vars;
  const std::vector<int>* binding;

  std::string term(const Term& t) const {
    if (t.kind == Term::Kind::kObject)
      return p ? p->objects[t.index].name : d.constants[t.index].name;
    if (binding && t.index < static_cast<int>(binding->size()) && (*binding)[t.index] >= 0 && p) {
      return p->objects[(*binding)[t.index]].name;
    }
    return vars[t.index].name;
  }

  std::string var_list(const std::vector<int>& vs) const {
    std::string s = "(";
    for (size_t i = 0; i < vs.size(); ++i) {
      if (i) s += ' ';
      s += vars[vs[i]].name;
      const auto& types = vars[vs[i]].types;
      if (types.size() == 1 && types[0] != 0) {
        s += " - " + d.types[types[0]].name;
      } else if (types.size() > 1) {
        s += " - (either";
        for (int t : types) s += " " + d.types[t].name;
        s += ")";
      }
    }
    return s + ")";
  }

  std::string formula(const Formula& f) const {
    using K = Formula::Kind;
    switch (f.kind) {
      case K::kTrue:
        return "(and)";
      case K::kFalse:
        return "(or)";
      case K::kAtom: {
        std::string s = "(" + d.predicates[f.predicate].name;
        for (const Term& t : f.args) s += " " + term(t);
        return s + ")";
      }
      case K::kEqual:
        return "(= " + term(f.args[0]) + " " + term(f.args[1]) + ")";
      case K::kNot:
        return "(not " + formula(f.sub[0]) + ")";
      case K::kAnd:
      case K::kOr: {
        std::string s = f.kind == K::kAnd ? "(and" : "(or";
        for (const Formula& c : f.sub) s += " " + formula(c);
        return s + ")";
      }
      case K::kImply:
        return "(imply " + formula(f.sub[0]) + " " + formula(f.sub[1]) + ")";
      case K::kExists:
      case K::kForall:
        return std::string(f.kind == K::kExists ? "(exists " : "(forall ") + var_list(f.vars) +
               " " + formula(f.sub[0]) + ")";
    }
    return "";
  }
};

}  // namespace

std::string to_pddl(const Formula& f, const Domain& d, const Problem* problem,
                    const std::vector<Variable>& vars, const std::vector<int>* binding) {
  return Printer{d, problem, vars, binding}.formula(f);
}

}  // namespace betty::pddl
