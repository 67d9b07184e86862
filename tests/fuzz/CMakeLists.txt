add_executable(pddl_fuzz pddl_fuzz.cc)
target_compile_options(pddl_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(pddl_fuzz PRIVATE -fsanitize=fuzzer)
target_link_libraries(pddl_fuzz PRIVATE betty_planner betty_validator)

add_executable(world_fuzz world_fuzz.cc)
target_compile_options(world_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(world_fuzz PRIVATE -fsanitize=fuzzer)
target_link_libraries(world_fuzz PRIVATE betty_geometry)
# Inputs are read as a file of problems/betty, where the shipped worlds' relative paths resolve.
target_compile_definitions(world_fuzz PRIVATE
  WORLD_FUZZ_PATH="${PROJECT_SOURCE_DIR}/problems/betty/fuzz-input.yaml")

add_executable(octomap_fuzz octomap_fuzz.cc)
target_compile_options(octomap_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(octomap_fuzz PRIVATE -fsanitize=fuzzer)
target_link_libraries(octomap_fuzz PRIVATE betty_geometry octomap octomath)
