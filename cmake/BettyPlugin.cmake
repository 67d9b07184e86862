# betty_add_plugin(NAME SOURCES...): a betty plugin, a MODULE library libNAME.so built against the
# plugin API (betty/plugin.h, betty/plugin.hpp) with every symbol hidden but the entry point.
# Used in tree and, installed, by find_package(betty).
function(betty_add_plugin name)
  if(ARGC LESS 2)
    message(FATAL_ERROR "betty_add_plugin(${name}) needs at least one source file")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE betty::plugin_api)
  target_compile_features(${name} PRIVATE cxx_std_17)
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()
