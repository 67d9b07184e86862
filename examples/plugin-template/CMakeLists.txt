# A plugin built out of tree against an installed betty:
#   cmake -S examples/plugin-template -B build-plugin -DCMAKE_PREFIX_PATH=/where/betty/is/installed
#   cmake --build build-plugin
#   betty plugin-info build-plugin/libreach_plugin.so
cmake_minimum_required(VERSION 3.16)
project(reach_plugin LANGUAGES CXX)
find_package(betty REQUIRED)
betty_add_plugin(reach_plugin reach_plugin.cc)
