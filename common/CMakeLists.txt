# Header-only pieces that layers which link nothing else in common share (geometry and render).
add_library(betty_common INTERFACE)
betty_include_root(betty_common common)
target_link_libraries(betty_common INTERFACE Eigen3::Eigen)
