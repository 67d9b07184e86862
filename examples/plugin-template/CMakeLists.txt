# A plugin built out of tree against an installed betty:
#   cmake -S examples/plugin-template -B build-plugin -DCMAKE_PREFIX_PATH=/where/betty/is/installed
#   cmake --build build-plugin
#   betty plugin-info build-plugin/libreach.so
#   betty plan domain.pddl problem.pddl --plugin build-plugin/libreach.so
# Name the target as the plugin names itself (BETTY_PLUGIN(..., "reach", ...)): betty finds a
# plugin by name as libNAME.so in the plugin path.
cmake_minimum_required(VERSION 3.16)
project(reach_plugin LANGUAGES CXX)
find_package(betty REQUIRED)
betty_add_plugin(reach reach_plugin.cc)
