// Printing lifted formulas, domains and problems back as PDDL text, for messages and exports.
#pragma once

#include <string>
#include <vector>

#include "pddl/ast.h"

namespace betty::pddl {

// Prints `f`. Variables print as their names, or as the bound object where `binding` gives one
// (binding[i] >= 0). `problem` may be null for domain-level printing (constants then come from
// the domain).
std::string to_pddl(const Formula& f, const Domain& d, const Problem* problem,
                    const std::vector<Variable>& vars, const std::vector<int>* binding = nullptr);

// Whole files. With `plain`, semantic attachments are turned into standard PDDL: the
// :semantic-attachments requirement and the :attached-* sections go, attached predicates become
// ordinary predicates (in :predicates), and attached effects are left out of the actions. The
// problem then needs the attached atoms that hold initially, as `extra_init`.
struct WriteOptions {
  bool plain = false;
  std::vector<InitAtom> extra_init;  // problem only: further initial atoms
};
std::string domain_to_pddl(const Domain& d, const WriteOptions& options = {});
std::string problem_to_pddl(const Problem& p, const Domain& d, const WriteOptions& options = {});

}  // namespace betty::pddl
