add_library(betty_planner grounder.cc)
target_link_libraries(betty_planner PUBLIC betty_pddl)
