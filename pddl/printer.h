// Printing lifted formulas back as PDDL text, for messages and exports.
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

}  // namespace betty::pddl
