// The environment's voxels reduced to what a picture needs, however many there are.
//
// Views (the storyboard): an orthographic view is a raster of cells (a power of two voxels a side,
// the smallest that keeps the raster within `max_cells` a side), each holding the nearest occupied
// surface along the view direction (top view: the highest top along z over (x, y); side view: the
// nearest face to a viewer at -y over (x, z)), quantised into `levels` shades and merged into
// rectangles of one shade. A 1000 x 1000 voxel terrain becomes a few thousand rectangles, not a
// million squares.
//
// Boxes (the 3-D viewer): the unit voxels merged greedily into boxes (runs along x, then equal
// runs along y, then equal rectangles along z); larger pruned leaves are boxes already.
#pragma once

#include <cstdint>
#include <vector>

#include "render/world_plan.h"

namespace betty::render {

struct ViewRaster {
  enum class Axis { kTop, kSide };
  int32_t cell = 1;  // voxels per cell side
  int levels = 1;
  // Rectangles in voxel indices, [u0, u1) x [v0, v1), with u along x and v along y (top) or z
  // (side); level 0 is the lowest (top) or farthest (side) surface, levels - 1 the highest or
  // nearest.
  struct Rect {
    int32_t u0, v0, u1, v1;
    int level;
  };
  std::vector<Rect> rects;
  int32_t depth_lo = 0, depth_hi = 0;  // the depth range the levels span, in voxel indices
  size_t cells = 0;                    // occupied cells of the raster
};

ViewRaster view_raster(const Environment& env, ViewRaster::Axis axis, int max_cells, int levels);

struct MergedBox {
  int32_t x, y, z;     // minimum corner, voxel indices
  int32_t sx, sy, sz;  // extent in voxels
};
std::vector<MergedBox> merged_boxes(const Environment& env);

}  // namespace betty::render
