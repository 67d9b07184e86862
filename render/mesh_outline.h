// The outline of a union of triangles in the plane: how the storyboard draws a mesh (its
// silhouette in a view, render/silhouette.h), not its convex hull.
//
//   std::vector<Eigen::Vector2d> px = ...;   // the mesh's vertices projected into the view
//   auto loops = union_outline(px, mesh.triangles);
//   // "M" loops[0][0] "L" loops[0][1] ... "Z" "M" loops[1][0] ...: filled by the nonzero rule,
//   // the union of the triangles; stroked, its boundary and nothing inside it.
//
// The points are first snapped to the grid the SVG is written on (0.1 px), in integers: edges of
// neighbouring triangles meet exactly, triangles that the snapping flattens (a face seen edge on)
// drop out, and the arithmetic that follows is exact where it can be. Then:
//  1. every triangle is taken the same way round and the boundaries of all are added up as
//     weighted edges: an edge two triangles share in opposite directions cancels. What is left is
//     a cycle whose winding number about a point is the number of triangles covering it (on a
//     closed mesh: the contour between the faces turned towards the viewer and those turned away,
//     with the folds that lie behind other parts);
//  2. these edges are split where they cross or touch one another (again, while snapped crossing
//     points make pieces meet anew), and a piece is kept where the winding number, counted
//     exactly, is zero on one side and not on the other: the boundary of the union, with hidden
//     folds and shared stretches gone. (Where that cannot be had, more than 1000 edges or pieces
//     that still meet after 64 passes, step 1's cycle is kept: the same fill, any hidden folds
//     drawn too.)
//  3. the pieces are chained into closed loops, each running with the union on the same side,
//     and points where a loop runs straight on are dropped.
// The outline's size goes with its length on screen, not with the number of triangles. The same
// input gives the same loops.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace betty::render {

std::vector<std::vector<Eigen::Vector2d>> union_outline(
    const std::vector<Eigen::Vector2d>& points, const std::vector<std::array<int, 3>>& triangles);

}  // namespace betty::render
