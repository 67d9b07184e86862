// One orthographic view of a storyboard picture (render/storyboard.h) and boxes in its pixels.
//
//   Panel top;                        // top view: x right, y up; side view (top = false): x, z
//   Eigen::Vector2d p = top.px(X_WB.translation());   // W (metres) -> SVG px
//   Bounds2 box; box.add(p, r);                        // the px bounds of what is drawn
//
// A panel shows the box `ext` of W at `scale` px per metre, its drawing area's top left corner
// at (x0, y0) px. SVG's y grows downwards, so the larger y (top view) or z (side view) is drawn
// higher.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>

namespace betty::render {

struct Panel {
  bool top = true;
  double scale = 1;       // px per m
  double x0 = 0, y0 = 0;  // px of the drawing area's top left corner
  double width = 0, height = 0;
  Eigen::AlignedBox3d ext;  // what it shows (x and y, or x and z)

  Eigen::Vector2d px(const Eigen::Vector3d& p) const {
    return {x0 + (p.x() - ext.min().x()) * scale,
            y0 + ((top ? ext.max().y() - p.y() : ext.max().z() - p.z())) * scale};
  }
  const char* id() const { return top ? "top" : "side"; }
};

// An axis-aligned box in px; empty (x0 > x1) until something is added.
struct Bounds2 {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(const Eigen::Vector2d& p, double r = 0) {
    x0 = std::min(x0, p.x() - r);
    y0 = std::min(y0, p.y() - r);
    x1 = std::max(x1, p.x() + r);
    y1 = std::max(y1, p.y() + r);
  }
  // Open boxes: touching edges do not overlap.
  bool overlaps(const Bounds2& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  Eigen::Vector2d centre() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
};

}  // namespace betty::render
