add_library(betty_pddl diagnostics.cc lexer.cc parser.cc printer.cc)
betty_include_root(betty_pddl pddl)
