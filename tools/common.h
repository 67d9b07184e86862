// Helpers shared by the `betty` subcommands.
#pragma once

#include "pddl/ast.h"

namespace betty::cli {

// Prints the parser's warnings (undeclared requirements, ...) to stderr; `problem` may be null.
void print_warnings(const pddl::Domain& domain, const pddl::Problem* problem);

}  // namespace betty::cli
