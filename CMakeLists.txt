cmake_minimum_required(VERSION 3.22)
project(betty VERSION 0.1.0 DESCRIPTION "Task-and-motion planner for sequential tool use" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BETTY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BETTY_BUILD_BENCH "Build the benchmark programs" ON)
option(BETTY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BETTY_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports -Wrestrict false positives inside libstdc++ string concatenation (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(BETTY_FUZZ)
  # Coverage instrumentation for every library, so that the fuzzer sees inside them.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(BETTY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The whole tool chain is found from day one, so a missing package fails at configure time.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(ccd REQUIRED)
find_package(octomap REQUIRED)
find_package(fcl REQUIRED)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)

# Shared data (IPC benchmarks with reference results) lives beside the project folder.
set(BETTY_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Folder with benchmarks/")

# Each library's include root holds its own folder alone (a link to it), so that a target sees
# the headers of the libraries it links and no others: `#include "planner/task.h"` compiles only
# where betty_planner is linked, and the build enforces the layers (pddl <- planner <- validator,
# attachments <- tools; geometry and render beside them).
function(betty_include_root target folder)
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    target_include_directories(${target} PRIVATE ${root})
  elseif(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${root}>)
  else()
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
  endif()
endfunction()

add_subdirectory(common)
add_subdirectory(pddl)
add_subdirectory(planner)
add_subdirectory(validator)
add_subdirectory(attachments)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(tools)
# Plugins built in tree go to build/plugins, which betty searches by default (docs/plugins.md).
include(cmake/BettyPlugin.cmake)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
add_subdirectory(examples/gridworld)
add_subdirectory(attachments/geometry)
unset(CMAKE_LIBRARY_OUTPUT_DIRECTORY)
if(BETTY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BETTY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BETTY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installation: `cmake --install build --prefix P` puts the betty program, the plugin headers and a
# CMake package (find_package(betty), betty_add_plugin) under P.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(BETTY_PLUGIN_ABI_VERSION 4)
install(TARGETS betty RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT bettyTargets NAMESPACE betty:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/betty)
configure_package_config_file(cmake/bettyConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/bettyConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/betty PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bettyConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bettyConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/bettyConfigVersion.cmake
  cmake/BettyPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/betty)
install(TARGETS gridworld geometry LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/betty/plugins)
