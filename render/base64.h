// Base64 (RFC 4648, with padding), for binary data inside JSON and HTML.
#pragma once

#include <string>
#include <string_view>

namespace betty::render {

std::string encode_base64(std::string_view bytes);
// Throws RenderInputError (render/world_plan.h) on text that is not base64.
std::string decode_base64(std::string_view text);

}  // namespace betty::render
