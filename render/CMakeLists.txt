# betty_render: pictures of geometric plans (a storyboard of SVGs, a self-contained 3-D viewer
# page), read from the world-plan JSON. It knows neither PDDL nor FCL nor OctoMap: it reads the
# environment's OctoMap binary stream itself (world_plan.cc).
#
# The viewer inlines three.js and its OrbitControls from Debian's libjs-three (scripts/setup.sh
# installs it); they are built into the library (assets.cc).
find_file(BETTY_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
  DOC "three.js (Debian package libjs-three)")
find_file(BETTY_ORBIT_CONTROLS_JS OrbitControls.js
  PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH
  DOC "three.js OrbitControls, the non-module build (Debian package libjs-three)")
if(NOT BETTY_THREE_JS OR NOT BETTY_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found: install the Debian package libjs-three "
    "(scripts/setup.sh does), or set BETTY_THREE_JS and BETTY_ORBIT_CONTROLS_JS to three.min.js "
    "and examples/js/controls/OrbitControls.js")
endif()
set(BETTY_VIEWER_JS ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js)

add_library(betty_render STATIC world_plan.cc base64.cc voxel_views.cc storyboard.cc silhouette.cc
  mesh_outline.cc labels.cc svg.cc viewer.cc assets.cc output.cc)
betty_include_root(betty_render render)
target_link_libraries(betty_render PUBLIC Eigen3::Eigen betty_common
  PRIVATE nlohmann_json::nlohmann_json)
set_source_files_properties(assets.cc PROPERTIES
  COMPILE_DEFINITIONS "BETTY_THREE_JS=\"${BETTY_THREE_JS}\";BETTY_ORBIT_CONTROLS_JS=\"${BETTY_ORBIT_CONTROLS_JS}\";BETTY_VIEWER_JS=\"${BETTY_VIEWER_JS}\""
  OBJECT_DEPENDS "${BETTY_THREE_JS};${BETTY_ORBIT_CONTROLS_JS};${BETTY_VIEWER_JS}")
