#include "render/svg.h"

#include <cmath>
#include <cstdio>

namespace betty::render {

std::string num(double v) {
  double r = std::round(v * 10) / 10;
  if (r == 0) return "0";
  char b[32];
  int n = std::snprintf(b, sizeof b, "%.1f", r);
  if (n >= 2 && b[n - 2] == '.' && b[n - 1] == '0') n -= 2;
  return std::string(b, n);
}

std::string pt(const Eigen::Vector2d& p) {
  return num(p.x()) + " " + num(p.y());
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace betty::render
