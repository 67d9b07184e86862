add_library(betty_pddl diagnostics.cc lexer.cc parser.cc printer.cc)
target_include_directories(betty_pddl PUBLIC ${PROJECT_SOURCE_DIR})
