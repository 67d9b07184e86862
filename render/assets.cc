#include "render/assets.h"

// The files go into read-only data with the assembler's .incbin: no generated sources, and the
// build sees them as dependencies (render/CMakeLists.txt, OBJECT_DEPENDS). Each is followed by a
// NUL so that it also reads as a C string.
#define BETTY_EMBED(symbol, path)                                                       \
  __asm__(".section .rodata\n.global " #symbol "\n.type " #symbol                       \
          ", @object\n.balign 16\n" #symbol ":\n.incbin \"" path "\"\n.global " #symbol \
          "_end\n" #symbol "_end:\n.byte 0\n.previous\n")

BETTY_EMBED(betty_asset_three_js, BETTY_THREE_JS);
BETTY_EMBED(betty_asset_orbit_controls_js, BETTY_ORBIT_CONTROLS_JS);
BETTY_EMBED(betty_asset_viewer_js, BETTY_VIEWER_JS);

extern "C" {
extern const char betty_asset_three_js[], betty_asset_three_js_end[];
extern const char betty_asset_orbit_controls_js[], betty_asset_orbit_controls_js_end[];
extern const char betty_asset_viewer_js[], betty_asset_viewer_js_end[];
}

namespace betty::render::assets {

std::string_view three_js() {
  return {betty_asset_three_js,
          static_cast<size_t>(betty_asset_three_js_end - betty_asset_three_js)};
}
std::string_view orbit_controls_js() {
  return {betty_asset_orbit_controls_js,
          static_cast<size_t>(betty_asset_orbit_controls_js_end - betty_asset_orbit_controls_js)};
}
std::string_view viewer_js() {
  return {betty_asset_viewer_js,
          static_cast<size_t>(betty_asset_viewer_js_end - betty_asset_viewer_js)};
}

}  // namespace betty::render::assets
