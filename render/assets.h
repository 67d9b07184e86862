// Files built into betty for the viewer page: three.js and its OrbitControls from Debian's
// libjs-three (the paths CMake found at configure time), and the viewer's own script
// (render/viewer.js). Inlined into every viewer.html, so that the page opens offline.
#pragma once

#include <string_view>

namespace betty::render::assets {

std::string_view three_js();
std::string_view orbit_controls_js();
std::string_view viewer_js();

}  // namespace betty::render::assets
