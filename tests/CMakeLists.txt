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
