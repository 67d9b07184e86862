add_executable(ground_bench ground_bench.cc)
target_link_libraries(ground_bench PRIVATE betty_planner)
target_compile_definitions(ground_bench PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks")

add_executable(search_bench search_bench.cc)
target_compile_definitions(search_bench PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks"
  BETTY_BINARY="$<TARGET_FILE:betty>")
add_dependencies(search_bench betty)
