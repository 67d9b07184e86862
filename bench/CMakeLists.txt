add_executable(ground_bench ground_bench.cc)
target_link_libraries(ground_bench PRIVATE betty_planner)
target_include_directories(ground_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ground_bench PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks")

add_executable(search_bench search_bench.cc)
target_compile_definitions(search_bench PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks"
  BETTY_BINARY="$<TARGET_FILE:betty>")
target_include_directories(search_bench PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(search_bench betty)

add_executable(attachment_bench attachment_bench.cc)
target_link_libraries(attachment_bench PRIVATE betty_attachments betty_planner)
target_include_directories(attachment_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(attachment_bench PRIVATE BETTY_BENCHMARKS_DIR="${BETTY_SHARED_DIR}/benchmarks"
  BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRIDWORLD_PLUGIN="$<TARGET_FILE:gridworld>")
add_dependencies(attachment_bench gridworld)

add_executable(heuristic_bench heuristic_bench.cc)
target_link_libraries(heuristic_bench PRIVATE betty_planner)
target_include_directories(heuristic_bench PRIVATE ${PROJECT_SOURCE_DIR})

# The geometry layer against the raw FCL floor (links FCL directly for the floor).
add_executable(geometry_bench geometry_bench.cc)
target_link_libraries(geometry_bench PRIVATE betty_geometry betty_attachments betty_planner fcl ccd
  octomap octomath)
target_include_directories(geometry_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(geometry_bench PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GEOMETRY_PLUGIN="$<TARGET_FILE:geometry>")
add_dependencies(geometry_bench geometry)

# The pictures against the size of the environment (up to a million voxels).
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE betty_render octomap octomath nlohmann_json::nlohmann_json)

# domains/betty on the shipped worlds and on k-tool chains (tools/chain_layout.h), in process.
add_executable(chain_bench chain_bench.cc)
target_link_libraries(chain_bench PRIVATE betty_attachments betty_planner betty_validator betty_chain)
target_include_directories(chain_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(chain_bench PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GEOMETRY_PLUGIN="$<TARGET_FILE:geometry>")
add_dependencies(chain_bench geometry)

# The arm model (geometry/arm.h): forward kinematics, IK solves and link collision checks.
add_executable(arm_bench arm_bench.cc)
target_link_libraries(arm_bench PRIVATE betty_geometry Ceres::ceres)
target_include_directories(arm_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(arm_bench PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# domains/betty on generated tool-use worlds (tools/tool_worlds.h), one betty process per world.
add_executable(tool_world_bench tool_world_bench.cc)
target_link_libraries(tool_world_bench PRIVATE betty_tool_worlds)
target_include_directories(tool_world_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tool_world_bench PRIVATE BETTY_BINARY="$<TARGET_FILE:betty>"
  BETTY_DOMAIN="${PROJECT_SOURCE_DIR}/domains/betty/domain.pddl"
  BETTY_ARM_URDF="${PROJECT_SOURCE_DIR}/robots/betty-arm.urdf")
add_dependencies(tool_world_bench betty geometry)

# The motion pipeline (geometry/motion_pipeline.h) on the plans of the shipped scenarios and the
# chains: coverage with and without the sampled try, and each try's share.
add_executable(motion_bench motion_bench.cc)
target_link_libraries(motion_bench PRIVATE betty_attachments betty_planner betty_geometry betty_chain)
target_include_directories(motion_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(motion_bench PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GEOMETRY_PLUGIN="$<TARGET_FILE:geometry>")
add_dependencies(motion_bench geometry)

# The physics (geometry/physics.h): the initial-world check and settling against lowering.
add_executable(physics_bench physics_bench.cc)
target_link_libraries(physics_bench PRIVATE betty_geometry nlohmann_json::nlohmann_json)
target_include_directories(physics_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(physics_bench PRIVATE BETTY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BETTY_BINARY="$<TARGET_FILE:betty>")
add_dependencies(physics_bench betty)
