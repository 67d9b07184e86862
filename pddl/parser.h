// Recursive-descent parser for PDDL domains and problems.
//
//   Domain d = parse_domain_file("domain.pddl");
//   Problem p = parse_problem_file("p01.pddl", d);
//
// The fragment accepted is the one of docs/pddl.md: STRIPS, typing (with `either`), constants,
// negative and disjunctive preconditions, equality, existential and universal quantifiers,
// conditional effects, derived predicates and action costs. Everything else is refused with an
// InputError of category kUnsupported that names the feature and its place in the file.
// Requirements used but not declared produce warnings (Domain::warnings, Problem::warnings).
#pragma once

#include <string>

#include "pddl/ast.h"
#include "pddl/lexer.h"

namespace betty::pddl {

Domain parse_domain(const LexedFile& file);
Problem parse_problem(const LexedFile& file, const Domain& domain);

Domain parse_domain_file(const std::string& path);
Problem parse_problem_file(const std::string& path, const Domain& domain);

// Convenience for tests: parse from strings (the file names are used in messages).
Domain parse_domain_string(const std::string& text, const std::string& file = "domain.pddl");
Problem parse_problem_string(const std::string& text, const Domain& domain,
                             const std::string& file = "problem.pddl");

}  // namespace betty::pddl
