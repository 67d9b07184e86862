#include "render/voxel_views.h"

#include <algorithm>
#include <limits>
#include <tuple>

namespace betty::render {

ViewRaster view_raster(const Environment& env, ViewRaster::Axis axis, int max_cells, int levels) {
  ViewRaster out;
  out.levels = std::max(1, levels);
  if (env.leaves.empty()) return out;
  const bool top = axis == ViewRaster::Axis::kTop;
  // (u, v, depth) of a leaf's minimum corner.
  auto uvd = [top](const VoxelBox& b) {
    return top ? std::tuple{b.x, b.y, b.z} : std::tuple{b.x, b.z, b.y};
  };
  int32_t u_lo = std::numeric_limits<int32_t>::max(), v_lo = u_lo;
  int32_t u_hi = std::numeric_limits<int32_t>::min(), v_hi = u_hi;
  for (const VoxelBox& b : env.leaves) {
    auto [u, v, d] = uvd(b);
    u_lo = std::min(u_lo, u);
    v_lo = std::min(v_lo, v);
    u_hi = std::max(u_hi, u + b.size);
    v_hi = std::max(v_hi, v + b.size);
  }
  int32_t cell = 1;
  while ((u_hi - u_lo + cell - 1) / cell > max_cells || (v_hi - v_lo + cell - 1) / cell > max_cells)
    cell *= 2;
  const int32_t w = (u_hi - u_lo + cell - 1) / cell, h = (v_hi - v_lo + cell - 1) / cell;
  // Top: the highest top face (max of z + size); side: the nearest face (min of y).
  constexpr int32_t kEmpty = std::numeric_limits<int32_t>::min();
  std::vector<int32_t> depth(static_cast<size_t>(w) * h, kEmpty);
  for (const VoxelBox& b : env.leaves) {
    auto [u, v, d] = uvd(b);
    int32_t value = top ? d + b.size : -d;  // larger is nearer the viewer
    for (int32_t cv = (v - v_lo) / cell; cv <= (v + b.size - 1 - v_lo) / cell; ++cv) {
      int32_t* row = depth.data() + static_cast<size_t>(cv) * w;
      for (int32_t cu = (u - u_lo) / cell; cu <= (u + b.size - 1 - u_lo) / cell; ++cu)
        row[cu] = std::max(row[cu], value);
    }
  }
  int32_t lo = std::numeric_limits<int32_t>::max(), hi = kEmpty;
  for (int32_t d : depth) {
    if (d == kEmpty) continue;
    ++out.cells;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  out.cell = cell;
  out.depth_lo = top ? lo : -hi;
  out.depth_hi = top ? hi : -lo;
  auto level_of = [&](int32_t d) {
    if (hi == lo) return out.levels - 1;
    int l = static_cast<int>(static_cast<int64_t>(d - lo) * out.levels / (int64_t(hi - lo) + 1));
    return std::clamp(l, 0, out.levels - 1);
  };

  // Runs of one level per row, merged with identical runs of the row before.
  struct Open {
    int32_t c0, c1, r0;
    int level;
  };
  std::vector<Open> open, next;
  auto close = [&](const Open& o, int32_t r1) {
    out.rects.push_back(
        {u_lo + o.c0 * cell, v_lo + o.r0 * cell, u_lo + o.c1 * cell, v_lo + r1 * cell, o.level});
  };
  for (int32_t r = 0; r <= h; ++r) {
    next.clear();
    size_t k = 0;
    for (int32_t c = 0; r < h && c < w;) {
      int32_t d = depth[static_cast<size_t>(r) * w + c];
      if (d == kEmpty) {
        ++c;
        continue;
      }
      int level = level_of(d);
      int32_t c1 = c + 1;
      while (c1 < w) {
        int32_t e = depth[static_cast<size_t>(r) * w + c1];
        if (e == kEmpty || level_of(e) != level) break;
        ++c1;
      }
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
