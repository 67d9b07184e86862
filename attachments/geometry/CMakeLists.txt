# The built-in geometry plugin: libgeometry.so in build/plugins (where betty looks by default),
# an ordinary plugin against the public API, with betty_geometry linked in statically.
betty_add_plugin(geometry geometry_plugin.cc)
target_link_libraries(geometry PRIVATE betty_geometry nlohmann_json::nlohmann_json)
