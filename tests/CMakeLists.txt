find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(betty_unit_tests parser_test.cc grounder_test.cc validator_test.cc search_test.cc)
target_link_libraries(betty_unit_tests PRIVATE betty_planner betty_validator GTest::gtest_main)
target_compile_definitions(betty_unit_tests PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(betty_unit_tests PROPERTIES TIMEOUT 600)

add_executable(betty_cli_tests cli_test.cc)
target_link_libraries(betty_cli_tests PRIVATE GTest::gtest_main)
target_compile_definitions(betty_cli_tests PRIVATE
  BETTY_BINARY="$<TARGET_FILE:betty>"
  BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(betty_cli_tests betty)
gtest_discover_tests(betty_cli_tests PROPERTIES TIMEOUT 600)

# The geometric tool chain (Eigen, FCL, libccd, OctoMap, Ceres) in a file of its own: FCL's headers
# are slow to compile and stay out of everything else.
add_executable(betty_toolchain_tests toolchain_test.cc)
target_link_libraries(betty_toolchain_tests PRIVATE fcl ccd octomap octomath Ceres::ceres Eigen3::Eigen GTest::gtest_main)
gtest_discover_tests(betty_toolchain_tests)
