#include "render/silhouette.h"

#include <algorithm>
#include <cmath>

#include "render/mesh_outline.h"
#include "render/svg.h"

namespace betty::render {

namespace {

// The px points whose convex hull is the silhouette of a box, a cylinder or a mesh: a box's
// corners, a cylinder's rims (24 points each), a mesh's vertices.
std::vector<Eigen::Vector2d> hull_points(const Panel& v, const Shape& s,
                                         const Eigen::Isometry3d& X_WB) {
  std::vector<Eigen::Vector2d> points;
  if (s.kind == Shape::Kind::kBox) {
    for (int c = 0; c < 8; ++c) {
      Eigen::Vector3d p((c & 1 ? 0.5 : -0.5) * s.size.x(), (c & 2 ? 0.5 : -0.5) * s.size.y(),
                        (c & 4 ? 0.5 : -0.5) * s.size.z());
      points.push_back(v.px(X_WB * p));
    }
  } else if (s.kind == Shape::Kind::kCylinder) {
    constexpr int kSides = 24;
    for (int k = 0; k < kSides; ++k) {
      double a = 2 * M_PI * k / kSides;
      for (double x : {-s.length / 2, s.length / 2})
        points.push_back(
            v.px(X_WB * Eigen::Vector3d(x, s.radius * std::cos(a), s.radius * std::sin(a))));
    }
  } else {
    for (const Eigen::Vector3d& p : s.vertices) points.push_back(v.px(X_WB * p));
  }
  return points;
}

// A closed polygon as path data; `box` grows by its corners.
std::string polygon_path(const std::vector<Eigen::Vector2d>& corners, Bounds2& box) {
  if (corners.empty()) return "";
  std::string d = "M";
  for (size_t i = 0; i < corners.size(); ++i) {
    box.add(corners[i]);
    d += (i ? "L" : "") + pt(corners[i]);
  }
  return d + "Z";
}

// The outline of a mesh (render/mesh_outline.h) as path data; "" where no triangle has an area
// in the view.
std::string mesh_outline(const Panel& v, const Shape& s, const Eigen::Isometry3d& X_WB,
                         Bounds2& box) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(s.vertices.size());
  for (const Eigen::Vector3d& p : s.vertices) points.push_back(v.px(X_WB * p));
  std::string d;
  for (const std::vector<Eigen::Vector2d>& loop : union_outline(points, s.triangles)) {
    for (size_t i = 0; i < loop.size(); ++i) {
      box.add(loop[i]);
      d += (i ? "L" : "M") + pt(loop[i]);
    }
    d += "Z";
  }
  return d;
}

}  // namespace

std::string stadium(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r, Bounds2& box) {
  box.add(a, r);
  box.add(b, r);
  Eigen::Vector2d d = b - a;
  std::string R = num(r);
  if (d.norm() < 0.05) {
    return "M" + num(a.x() - r) + " " + num(a.y()) + "a" + R + " " + R + " 0 1 0 " + num(2 * r) +
           " 0a" + R + " " + R + " 0 1 0 " + num(-2 * r) + " 0Z";
  }
  d.normalize();
  Eigen::Vector2d n(-d.y(), d.x());
  Eigen::Vector2d p1 = a + n * r, p2 = b + n * r, p3 = b - n * r, p4 = a - n * r;
  return "M" + pt(p1) + "L" + pt(p2) + "A" + R + " " + R + " 0 0 0 " + pt(p3) + "L" + pt(p4) + "A" +
         R + " " + R + " 0 0 0 " + pt(p1) + "Z";
}

std::string silhouette(const Panel& v, const Shape& s, const Eigen::Isometry3d& X_WB,
                       Bounds2& box) {
  switch (s.kind) {
    case Shape::Kind::kSphere:
      return stadium(v.px(X_WB.translation()), v.px(X_WB.translation()), s.radius * v.scale, box);
    case Shape::Kind::kCapsule:
      return stadium(v.px(X_WB * Eigen::Vector3d(-s.length / 2, 0, 0)),
                     v.px(X_WB * Eigen::Vector3d(s.length / 2, 0, 0)), s.radius * v.scale, box);
    case Shape::Kind::kMesh:
      if (std::string d = mesh_outline(v, s, X_WB, box); !d.empty()) return d;
      break;  // no triangle with an area (a flat mesh seen edge on): its hull, a line
    default:
      break;
  }
  return polygon_path(convex_hull(hull_points(v, s, X_WB)), box);
}

}  // namespace betty::render
