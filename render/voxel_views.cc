#include "render/voxel_views.h"

#include <algorithm>
#include <limits>
#include <tuple>

namespace betty::render {

namespace {

constexpr int32_t kEmpty = std::numeric_limits<int32_t>::min();

// The nearest occupied surface over each cell of a view, `cell` voxels a side: in the top view
// the highest top face (max of z + size), in the side view the nearest face to a viewer at -y
// (min of y, stored negated: larger is nearer the viewer); kEmpty where nothing is.
struct DepthRaster {
  int32_t u_lo = 0, v_lo = 0;  // voxel indices of cell (0, 0)'s corner
  int32_t cell = 1, w = 0, h = 0;
  std::vector<int32_t> depth;  // row by row, w a row
  int32_t at(int32_t c, int32_t r) const { return depth[static_cast<size_t>(r) * w + c]; }
};

// (u, v, depth) of a leaf's minimum corner in a view.
std::tuple<int32_t, int32_t, int32_t> uvd(bool top, const VoxelBox& b) {
  return top ? std::tuple{b.x, b.y, b.z} : std::tuple{b.x, b.z, b.y};
}

// The raster of the leaves, its cells the smallest power of two voxels that keeps it within
// max_cells a side.
DepthRaster depth_raster(const Environment& env, bool top, int max_cells) {
  int32_t u_lo = std::numeric_limits<int32_t>::max(), v_lo = u_lo;
  int32_t u_hi = std::numeric_limits<int32_t>::min(), v_hi = u_hi;
  for (const VoxelBox& b : env.leaves) {
    auto [u, v, d] = uvd(top, b);
    u_lo = std::min(u_lo, u);
    v_lo = std::min(v_lo, v);
    u_hi = std::max(u_hi, u + b.size);
    v_hi = std::max(v_hi, v + b.size);
  }
  DepthRaster r;
  r.u_lo = u_lo;
  r.v_lo = v_lo;
  while ((u_hi - u_lo + r.cell - 1) / r.cell > max_cells ||
         (v_hi - v_lo + r.cell - 1) / r.cell > max_cells)
    r.cell *= 2;
  const int32_t cell = r.cell;
  r.w = (u_hi - u_lo + cell - 1) / cell;
  r.h = (v_hi - v_lo + cell - 1) / cell;
  r.depth.assign(static_cast<size_t>(r.w) * r.h, kEmpty);
  for (const VoxelBox& b : env.leaves) {
    auto [u, v, d] = uvd(top, b);
    int32_t value = top ? d + b.size : -d;
    for (int32_t cv = (v - v_lo) / cell; cv <= (v + b.size - 1 - v_lo) / cell; ++cv) {
      int32_t* row = r.depth.data() + static_cast<size_t>(cv) * r.w;
      for (int32_t cu = (u - u_lo) / cell; cu <= (u + b.size - 1 - u_lo) / cell; ++cu)
        row[cu] = std::max(row[cu], value);
    }
  }
  return r;
}

// The raster's cells merged into rectangles of one level: runs of one level per row, each merged
// with an identical run of the row before. `level_of(depth)` gives a cell's level.
template <typename LevelOf>
std::vector<ViewRaster::Rect> merge_runs(const DepthRaster& raster, LevelOf level_of) {
  struct Open {
    int32_t c0, c1, r0;
    int level;
  };
  std::vector<ViewRaster::Rect> rects;
  std::vector<Open> open, next;
  const int32_t cell = raster.cell, w = raster.w, h = raster.h;
  auto close = [&](const Open& o, int32_t r1) {
    rects.push_back({raster.u_lo + o.c0 * cell, raster.v_lo + o.r0 * cell,
                     raster.u_lo + o.c1 * cell, raster.v_lo + r1 * cell, o.level});
  };
  for (int32_t r = 0; r <= h; ++r) {
    next.clear();
    size_t k = 0;
    for (int32_t c = 0; r < h && c < w;) {
      int32_t d = raster.at(c, r);
      if (d == kEmpty) {
        ++c;
        continue;
      }
      int level = level_of(d);
      int32_t c1 = c + 1;
      while (c1 < w && raster.at(c1, r) != kEmpty && level_of(raster.at(c1, r)) == level) ++c1;
      while (k < open.size() && open[k].c0 < c) close(open[k++], r);
      if (k < open.size() && open[k].c0 == c && open[k].c1 == c1 && open[k].level == level) {
        next.push_back(open[k++]);
      } else {
        next.push_back({c, c1, r, level});
      }
      c = c1;
    }
    while (k < open.size()) close(open[k++], r);
    open.swap(next);
  }
  return rects;
}

}  // namespace

ViewRaster view_raster(const Environment& env, ViewRaster::Axis axis, int max_cells, int levels) {
  ViewRaster out;
  out.levels = std::max(1, levels);
  if (env.leaves.empty()) return out;
  const bool top = axis == ViewRaster::Axis::kTop;
  const DepthRaster raster = depth_raster(env, top, max_cells);
  int32_t lo = std::numeric_limits<int32_t>::max(), hi = kEmpty;
  for (int32_t d : raster.depth) {
    if (d == kEmpty) continue;
    ++out.cells;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  out.cell = raster.cell;
  out.depth_lo = top ? lo : -hi;
  out.depth_hi = top ? hi : -lo;
  auto level_of = [&](int32_t d) {
    if (hi == lo) return out.levels - 1;
    int l = static_cast<int>(static_cast<int64_t>(d - lo) * out.levels / (int64_t(hi - lo) + 1));
    return std::clamp(l, 0, out.levels - 1);
  };
  out.rects = merge_runs(raster, level_of);
  // One order whatever the leaves' order: by level, then position.
  std::sort(out.rects.begin(), out.rects.end(), [](const ViewRaster::Rect& a, const auto& b) {
    return std::tie(a.level, a.v0, a.u0) < std::tie(b.level, b.v0, b.u0);
  });
  return out;
}

std::vector<MergedBox> merged_boxes(const Environment& env) {
  std::vector<MergedBox> out;
  std::vector<std::array<int32_t, 3>> unit;  // (z, y, x) of the unit voxels
  for (const VoxelBox& b : env.leaves) {
    if (b.size == 1) {
      unit.push_back({b.z, b.y, b.x});
    } else {
      out.push_back({b.x, b.y, b.z, b.size, b.size, b.size});
    }
  }
  std::sort(unit.begin(), unit.end());
  // Runs along x.
  std::vector<MergedBox> runs;
  for (size_t i = 0; i < unit.size();) {
    size_t j = i + 1;
    while (j < unit.size() && unit[j][0] == unit[i][0] && unit[j][1] == unit[i][1] &&
           unit[j][2] == unit[j - 1][2] + 1)
      ++j;
    runs.push_back({unit[i][2], unit[i][1], unit[i][0], static_cast<int32_t>(j - i), 1, 1});
    i = j;
  }
  // Equal runs in consecutive rows (y) of one layer (z) become rectangles.
  std::sort(runs.begin(), runs.end(), [](const MergedBox& a, const MergedBox& b) {
    return std::tie(a.z, a.x, a.sx, a.y) < std::tie(b.z, b.x, b.sx, b.y);
  });
  std::vector<MergedBox> rects;
  for (size_t i = 0; i < runs.size();) {
    MergedBox r = runs[i];
    size_t j = i + 1;
    while (j < runs.size() && runs[j].z == r.z && runs[j].x == r.x && runs[j].sx == r.sx &&
           runs[j].y == r.y + r.sy) {
      ++r.sy;
      ++j;
    }
    rects.push_back(r);
    i = j;
  }
  // Equal rectangles in consecutive layers become boxes.
  std::sort(rects.begin(), rects.end(), [](const MergedBox& a, const MergedBox& b) {
    return std::tie(a.x, a.y, a.sx, a.sy, a.z) < std::tie(b.x, b.y, b.sx, b.sy, b.z);
  });
  for (size_t i = 0; i < rects.size();) {
    MergedBox r = rects[i];
    size_t j = i + 1;
    while (j < rects.size() && rects[j].x == r.x && rects[j].y == r.y && rects[j].sx == r.sx &&
           rects[j].sy == r.sy && rects[j].z == r.z + r.sz) {
      ++r.sz;
      ++j;
    }
    out.push_back(r);
    i = j;
  }
  std::sort(out.begin(), out.end(), [](const MergedBox& a, const MergedBox& b) {
    return std::tie(a.z, a.y, a.x, a.sx, a.sy, a.sz) < std::tie(b.z, b.y, b.x, b.sx, b.sy, b.sz);
  });
  return out;
}

}  // namespace betty::render
