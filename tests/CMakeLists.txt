find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(betty_unit_tests parser_test.cc grounder_test.cc validator_test.cc search_test.cc
  anytime_test.cc pair_reachability_test.cc invariants_test.cc
  heuristics_test.cc state_test.cc betty_strips_test.cc plan_reduction_test.cc)
target_link_libraries(betty_unit_tests PRIVATE betty_planner betty_validator GTest::gtest_main)
target_include_directories(betty_unit_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(betty_unit_tests PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(betty_unit_tests PROPERTIES TIMEOUT 600)

add_executable(betty_cli_tests cli_test.cc)
target_include_directories(betty_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(betty_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(betty_cli_tests PRIVATE
  BETTY_BINARY="$<TARGET_FILE:betty>"
  BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COUNTER_PLUGIN="$<TARGET_FILE:counter_plugin>" BROKEN_ABI_PLUGIN="$<TARGET_FILE:broken_plugin_1>"
  GARBAGE_PLUGIN="$<TARGET_FILE:broken_plugin_3>" SLOW_PLUGIN="$<TARGET_FILE:slow_plugin>"
  EXIT_PLUGIN="$<TARGET_FILE:broken_plugin_8>" CRASH_PLUGIN="$<TARGET_FILE:broken_plugin_9>"
  BATTERY_PLUGIN="$<TARGET_FILE:battery_plugin>")
add_dependencies(betty_cli_tests betty gridworld geometry counter_plugin broken_plugin_1 broken_plugin_3
  broken_plugin_8 broken_plugin_9 slow_plugin battery_plugin)
gtest_discover_tests(betty_cli_tests PROPERTIES TIMEOUT 600)

# The geometric tool chain (Eigen, FCL, libccd, OctoMap, Ceres) in a file of its own: FCL's headers
# are slow to compile and stay out of everything else.
add_executable(betty_toolchain_tests toolchain_test.cc)
target_link_libraries(betty_toolchain_tests PRIVATE fcl ccd octomap octomath Ceres::ceres Eigen3::Eigen GTest::gtest_main)
gtest_discover_tests(betty_toolchain_tests)

# Plugins for the loader tests: one through the C++ wrapper, and broken ones (kinds 0-5).
add_library(counter_plugin MODULE plugins/counter_plugin.cc)
target_link_libraries(counter_plugin PRIVATE betty_plugin_api)
set_target_properties(counter_plugin PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
# A plugin whose calls take seconds, or never return (the time-limit tests).
add_library(slow_plugin MODULE plugins/slow_plugin.cc)
target_link_libraries(slow_plugin PRIVATE betty_plugin_api)
set_target_properties(slow_plugin PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
# A plugin with relaxed forms (the heuristics' view of attachments, ABI version 3).
add_library(line_plugin MODULE plugins/line_plugin.cc)
target_link_libraries(line_plugin PRIVATE betty_plugin_api)
set_target_properties(line_plugin PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
# A plugin written from the documentation alone (a new user's first plugin).
add_library(battery_plugin MODULE plugins/battery_plugin.cc)
target_link_libraries(battery_plugin PRIVATE betty_plugin_api)
set_target_properties(battery_plugin PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
set(broken_plugin_defs "")
foreach(kind RANGE 0 9)
  add_library(broken_plugin_${kind} MODULE plugins/broken_plugins.cc)
  target_compile_definitions(broken_plugin_${kind} PRIVATE BROKEN_KIND=${kind})
  target_link_libraries(broken_plugin_${kind} PRIVATE betty_plugin_api)
  list(APPEND broken_plugin_defs "BROKEN_PLUGIN_${kind}=\"$<TARGET_FILE:broken_plugin_${kind}>\"")
endforeach()

add_executable(betty_loader_tests loader_test.cc)
target_link_libraries(betty_loader_tests PRIVATE betty_attachments GTest::gtest_main)
target_compile_definitions(betty_loader_tests PRIVATE COUNTER_PLUGIN="$<TARGET_FILE:counter_plugin>" ${broken_plugin_defs})
add_dependencies(betty_loader_tests counter_plugin broken_plugin_0 broken_plugin_1 broken_plugin_2 broken_plugin_3
  broken_plugin_4 broken_plugin_5 broken_plugin_6 broken_plugin_7)
gtest_discover_tests(betty_loader_tests)

add_executable(betty_attachment_tests attachments_test.cc)
target_link_libraries(betty_attachment_tests PRIVATE betty_attachments betty_planner betty_validator GTest::gtest_main)
target_include_directories(betty_attachment_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(betty_attachment_tests PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COUNTER_PLUGIN="$<TARGET_FILE:counter_plugin>" GRIDWORLD_PLUGIN="$<TARGET_FILE:gridworld>"
  LINE_PLUGIN="$<TARGET_FILE:line_plugin>")
add_dependencies(betty_attachment_tests counter_plugin gridworld line_plugin)
gtest_discover_tests(betty_attachment_tests)

# The installed package, from outside: build examples/plugin-template against it and load the result.
add_test(NAME CMakePackage.OutOfTreePlugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_package_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(CMakePackage.OutOfTreePlugin PROPERTIES TIMEOUT 300)

# The heuristic benchmark runs and prints its table (a smoke test: no timing is judged).
if(TARGET heuristic_bench)
  add_test(NAME Bench.HeuristicBenchPrintsATable
    COMMAND heuristic_bench ${BETTY_SHARED_DIR}/benchmarks/gripper/domain.pddl
      ${BETTY_SHARED_DIR}/benchmarks/gripper/prob03.pddl --states 50 --repeat 1)
  set_tests_properties(Bench.HeuristicBenchPrintsATable PROPERTIES
    PASS_REGULAR_EXPRESSION "lmcut-alt +[0-9]+ +0 +[0-9]+ +[0-9.]+ +[0-9.]+")
  add_test(NAME Bench.HeuristicBenchRefusesAnUnknownHeuristic
    COMMAND heuristic_bench ${BETTY_SHARED_DIR}/benchmarks/gripper/domain.pddl
      ${BETTY_SHARED_DIR}/benchmarks/gripper/prob03.pddl --heuristics nonsense)
  set_tests_properties(Bench.HeuristicBenchRefusesAnUnknownHeuristic PROPERTIES WILL_FAIL TRUE)
endif()

# The chain benchmark runs and prints its row for a one-stick chain (a smoke test: no timing judged).
if(TARGET chain_bench)
  add_test(NAME Bench.ChainBenchPrintsATable COMMAND chain_bench --kmax 1 --only chain-1)
  set_tests_properties(Bench.ChainBenchPrintsATable PROPERTIES
    PASS_REGULAR_EXPRESSION "generated chain-1 +solved +[0-9.]+ +[0-9.]+ +6 ")
endif()

# The geometric world against the real FCL, OctoMap and Ceres (no mocks).
add_executable(betty_geometry_tests geometry_test.cc)
target_link_libraries(betty_geometry_tests PRIVATE betty_geometry fcl ccd octomap octomath GTest::gtest_main)
target_compile_definitions(betty_geometry_tests PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(betty_geometry_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(betty_geometry_tests PROPERTIES TIMEOUT 300)

# The arm (geometry/arm.h): URDF through urdfdom, kinematics, IK with Ceres, link collisions
# checked again by FCL directly.
add_executable(betty_arm_tests arm_test.cc)
target_include_directories(betty_arm_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(betty_arm_tests PRIVATE betty_geometry fcl ccd octomap octomath Ceres::ceres
  GTest::gtest_main)
target_compile_definitions(betty_arm_tests PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(betty_arm_tests PROPERTIES TIMEOUT 300)
# The arm benchmark runs and prints its table (a smoke test: no timing is judged).
if(TARGET arm_bench)
  add_test(NAME Bench.ArmBenchPrintsATable COMMAND arm_bench --repeat 200 --targets 5)
  set_tests_properties(Bench.ArmBenchPrintsATable PROPERTIES
    PASS_REGULAR_EXPRESSION "IK: position, all solutions +5 +[0-9.]+ +[0-9]+  success")
endif()

# The plugin examples in betty/plugin.h, betty/plugin.hpp and docs/plugins.md compile and load.
add_test(NAME Docs.PluginExamplesCompileAndLoad
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/header_examples_test.sh ${CMAKE_CXX_COMPILER}
    $<TARGET_FILE:betty> ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.PluginExamplesCompileAndLoad PROPERTIES TIMEOUT 300)

# The geometric planner against the seed's rule set: every scenario's geometric plan, mapped onto
# domains/betty-strips with grabbable/connectable read off the initial world, must be valid there.
add_executable(betty_tool_use_tests tool_use_compare_test.cc)
target_link_libraries(betty_tool_use_tests PRIVATE betty_geometry betty_validator betty_planner
  fcl ccd octomap octomath nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(betty_tool_use_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(betty_tool_use_tests PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BETTY_BINARY="$<TARGET_FILE:betty>")
add_dependencies(betty_tool_use_tests betty geometry)
gtest_discover_tests(betty_tool_use_tests PROPERTIES TIMEOUT 600)

# Pictures of plans (render/): the library, and `betty render` / `betty plan --render` end to end
# (ctest -R render; the browser tests below: ctest -R browser).
add_executable(betty_render_tests render_test.cc)
target_include_directories(betty_render_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(betty_render_tests PRIVATE betty_render octomap octomath
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(betty_render_tests PRIVATE BETTY_BINARY="$<TARGET_FILE:betty>"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(betty_render_tests betty geometry)
gtest_discover_tests(betty_render_tests TEST_PREFIX "render." PROPERTIES TIMEOUT 300)

# The viewer page in headless Chromium (skipped where none is installed: ctest shows it skipped).
find_package(PNG REQUIRED)
add_executable(betty_browser_tests viewer_browser_test.cc)
target_link_libraries(betty_browser_tests PRIVATE betty_render octomap octomath PNG::PNG
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(betty_browser_tests PRIVATE BETTY_BINARY="$<TARGET_FILE:betty>"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(betty_browser_tests betty geometry)
# Only the test's own message makes it skipped, so that no failure passes for a skip.
gtest_discover_tests(betty_browser_tests TEST_PREFIX "browser." PROPERTIES TIMEOUT 300
  SKIP_REGULAR_EXPRESSION "Chromium is not installed")

# k-tool chains: the generator (tools/chain_world), the layout's promises against the geometry
# plugin's reach bounds, and plans of the shipped chains and unsolvable worlds.
add_executable(betty_chain_tests chain_test.cc)
target_include_directories(betty_chain_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(betty_chain_tests PRIVATE betty_chain betty_geometry GTest::gtest_main)
target_compile_definitions(betty_chain_tests PRIVATE
  BETTY_BINARY="$<TARGET_FILE:betty>" CHAIN_WORLD_BINARY="$<TARGET_FILE:chain_world>"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(betty_chain_tests betty chain_world geometry)
gtest_discover_tests(betty_chain_tests PROPERTIES TIMEOUT 600)

# The include roots enforce the layers: a planner header is not found with betty_pddl's root
# alone, and is with betty_planner's and betty_pddl's (its real dependencies).
add_test(NAME Build.LayersKeepPlannerOutOfPddl
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${CMAKE_BINARY_DIR}/include/betty_pddl
    ${CMAKE_CURRENT_SOURCE_DIR}/data/layers/includes_planner.cc)
set_tests_properties(Build.LayersKeepPlannerOutOfPddl PROPERTIES
  PASS_REGULAR_EXPRESSION "planner/task.h: No such file")
add_test(NAME Build.LayersLetPlannerSeePddl
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${CMAKE_BINARY_DIR}/include/betty_pddl
    -I${CMAKE_BINARY_DIR}/include/betty_planner ${CMAKE_CURRENT_SOURCE_DIR}/data/layers/includes_planner.cc)

# Generated tool-use worlds (tools/tool_world): valid, deterministic, labelled as their families
# say, and a few planned end to end.
add_executable(betty_tool_worlds_tests tool_worlds_test.cc)
target_include_directories(betty_tool_worlds_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(betty_tool_worlds_tests PRIVATE betty_tool_worlds betty_geometry GTest::gtest_main)
target_compile_definitions(betty_tool_worlds_tests PRIVATE BETTY_BINARY="$<TARGET_FILE:betty>"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(betty_tool_worlds_tests betty geometry)
gtest_discover_tests(betty_tool_worlds_tests PROPERTIES TIMEOUT 600)

# Hostile world inputs (OctoMap files, values the world bytes cannot hold, budgets), through the
# reader and through the program.
add_executable(betty_world_input_tests world_input_test.cc)
target_include_directories(betty_world_input_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(betty_world_input_tests PRIVATE betty_geometry octomap octomath GTest::gtest_main)
target_compile_definitions(betty_world_input_tests PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BETTY_BINARY="$<TARGET_FILE:betty>")
add_dependencies(betty_world_input_tests betty geometry)
gtest_discover_tests(betty_world_input_tests PROPERTIES TIMEOUT 300)

# The physics (geometry/physics.h) against the real MuJoCo.
add_executable(betty_physics_tests physics_test.cc replay_test.cc)
target_link_libraries(betty_physics_tests PRIVATE betty_geometry GTest::gtest_main)
target_compile_definitions(betty_physics_tests PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(betty_physics_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(betty_physics_tests PROPERTIES TIMEOUT 300)
# The physics benchmark runs and prints its table (a smoke test: no timing is judged).
if(TARGET physics_bench)
  add_test(NAME Bench.PhysicsBenchPrintsATable COMMAND physics_bench --repeat 1)
  set_tests_properties(Bench.PhysicsBenchPrintsATable PROPERTIES
    PASS_REGULAR_EXPRESSION "one-stick +[0-9.]+ +[0-9.]+ +[1-9][0-9]* +[0-9.]+ +[0-9.]+")
endif()
