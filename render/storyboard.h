// The storyboard of a geometric plan: one SVG picture per step, showing the world before the
// step, and one of the final world (docs/pictures.md).
//
//   std::vector<Picture> pictures = storyboard(plan);   // plan: render/world_plan.h
//   pictures[0].file == "step-01.svg", pictures.back().file == "final.svg"
//
// Each picture has a caption (the step's number and action, who holds what, what moves) and two
// orthographic views on one scale, x aligned: the top view (group id "top": x right, y up) above
// the side view (group id "side": seen from -y, x right, z up). In each: the environment's voxels
// as shaded rectangles (view_raster: height in the top view, nearness in the side view), the
// actor's head region (dashed), the bodies in their poses with their names, held bodies outlined
// in red with the point they are held by, the actor (head and beak), and the step's motion:
// where the step moves something, its pose after the step dashed and an arrow from centre to
// centre, or, where the plan has the step's trajectory, the swept poses along it.
//
// The output depends only on the plan and the options: the same plan gives the same bytes.
//
// storyboard.cc composes each picture of small drawing functions (the caption, a view, its frame,
// the environment's raster, the region, the motion, a body, the actor, the labels, the legend);
// the shapes' outlines are render/silhouette.h's, the labels' placement render/labels.h's.
#pragma once

#include <string>
#include <vector>

#include "render/world_plan.h"

namespace betty::render {

struct StoryboardOptions {
  int width = 1000;      // px, the whole picture
  int max_cells = 1024;  // environment raster cells a side at most (also at most one a pixel)
  int levels = 8;        // shades of the environment
};

struct Picture {
  std::string file;  // "step-01.svg" ... "final.svg"
  std::string caption;
  std::string svg;
};

std::vector<Picture> storyboard(const WorldPlan& plan, const StoryboardOptions& options = {});

}  // namespace betty::render
