add_library(betty_attachments loader.cc plugin_world.cc)
target_include_directories(betty_attachments PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
betty_include_root(betty_attachments attachments)
target_link_libraries(betty_attachments PUBLIC betty_planner
  PRIVATE ${CMAKE_DL_LIBS} nlohmann_json::nlohmann_json)

# The public plugin API alone, header-only: what a plugin links against.
add_library(betty_plugin_api INTERFACE)
add_library(betty::plugin_api ALIAS betty_plugin_api)
target_include_directories(betty_plugin_api INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

# Installed: the public headers and the header-only target plugins link against.
include(GNUInstallDirs)
target_include_directories(betty_plugin_api INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(betty_plugin_api PROPERTIES EXPORT_NAME plugin_api)
install(FILES include/betty/plugin.h include/betty/plugin.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/betty)
install(TARGETS betty_plugin_api EXPORT bettyTargets)
