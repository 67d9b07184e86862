# The validator executes plans on the lifted task (pddl/); with semantic attachments it asks a
# planner::WorldModel (planner/world.h, in betty_planner) for the worlds.
add_library(betty_validator validator.cc)
betty_include_root(betty_validator validator)
target_link_libraries(betty_validator PUBLIC betty_pddl betty_planner)
