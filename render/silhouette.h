// The outlines of shapes in a storyboard view (render/panel.h), as SVG path data.
//
//   Bounds2 box;
//   std::string d = silhouette(panel, body.shape, body.X_WB, box);   // "M.. L.. Z", px
//
// Spheres are drawn as circles, capsules as rounded bars (the hull of the discs about their
// ends), boxes and cylinders as the convex hull of their projected corners or rims, meshes by
// their own outline, the union of their projected triangles (render/mesh_outline.h; a path of
// one or more loops, filled by the nonzero rule). `box` grows by the px bounds of what the path
// draws.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/convex_hull.h"
#include "render/panel.h"
#include "render/world_plan.h"

namespace betty::render {

// The convex hull of points (common/convex_hull.h).
using betty::convex_hull;

// The hull of two discs of radius r (px) about a and b: a circle when a and b (nearly) meet.
std::string stadium(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r, Bounds2& box);

// The silhouette of shape s at X_WB in view v.
std::string silhouette(const Panel& v, const Shape& s, const Eigen::Isometry3d& X_WB, Bounds2& box);

}  // namespace betty::render
