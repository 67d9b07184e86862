add_executable(betty betty.cc common.cc limits.cc plan_command.cc render_command.cc simulate_command.cc world_plan.cc)
target_link_libraries(betty PRIVATE betty_planner betty_validator betty_attachments betty_render CLI11::CLI11 nlohmann_json::nlohmann_json)
betty_include_root(betty tools)
# Default plugin directories, relative to the betty executable: in the build tree (build/plugins)
# and installed (<prefix>/<libdir>/betty/plugins).
include(GNUInstallDirs)
target_compile_definitions(betty PRIVATE
  BETTY_PLUGIN_DIRS_FROM_EXE="../plugins:../${CMAKE_INSTALL_LIBDIR}/betty/plugins")

# k-tool chains for domains/betty (docs/tool-use.md): the layout as a library, for the generator
# and the bench.
add_library(betty_chain STATIC chain_layout.cc)
betty_include_root(betty_chain tools)
add_executable(chain_world chain_world.cc)
target_link_libraries(chain_world PRIVATE betty_chain CLI11::CLI11)

# Generated tool-use worlds (tools/tool_worlds.h): the families as a library, for the generator and
# the bench.
add_library(betty_tool_worlds STATIC tool_worlds.cc)
betty_include_root(betty_tool_worlds tools)
add_executable(tool_world tool_world.cc)
target_link_libraries(tool_world PRIVATE betty_tool_worlds CLI11::CLI11)
target_compile_definitions(tool_world PRIVATE
  BETTY_ARM_URDF="${PROJECT_SOURCE_DIR}/robots/betty-arm.urdf")
