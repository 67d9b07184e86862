add_library(betty_attachments loader.cc)
target_include_directories(betty_attachments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(betty_attachments PRIVATE ${CMAKE_DL_LIBS})

# The public plugin API alone, header-only: what a plugin links against.
add_library(betty_plugin_api INTERFACE)
target_include_directories(betty_plugin_api INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
