add_library(betty_planner
  task.cc
  grounder.cc
  pair_reachability.cc
  grounding/normal_form.cc
  grounding/strata.cc
  grounding/datalog.cc
  grounding/rules.cc
  grounding/conditions.cc
  grounding/instantiate.cc
  grounding/relevance.cc
  grounding/renumber.cc
  state.cc
  successors.cc
  heuristics/basic.cc
  heuristics/relaxation.cc
  heuristics/lmcut.cc
  heuristics/landmarks.cc
  search/search.cc
  search/engine.cc
  search/eager_search.cc
  search/lazy_search.cc
  search/algorithms.cc
  search/anytime.cc
  search/defaults.cc
  world.cc)
betty_include_root(betty_planner planner)
target_link_libraries(betty_planner PUBLIC betty_pddl)
