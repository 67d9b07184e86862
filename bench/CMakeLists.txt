add_executable(ground_bench ground_bench.cc)
target_link_libraries(ground_bench PRIVATE betty_planner)
target_compile_definitions(ground_bench PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks")
