add_library(betty_planner
  task.cc
  grounder.cc
  state.cc
  successors.cc
  heuristics/basic.cc
  heuristics/relaxation.cc
  heuristics/lmcut.cc
  heuristics/landmarks.cc
  search/search.cc
  search/defaults.cc
  world.cc)
target_link_libraries(betty_planner PUBLIC betty_pddl)
