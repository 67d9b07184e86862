#include "render/mesh_outline.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>
#include <utility>

namespace betty::render {

namespace {

constexpr double kGrid = 10;              // grid points a px: the SVG's 0.1 px
constexpr size_t kMaxArrangement = 1000;  // edges at most for step 2 (its cost is quadratic)
constexpr int kMaxPasses = 64;            // of splitting, in step 2

using GridPoint = std::array<int64_t, 2>;

GridPoint minus(const GridPoint& a, const GridPoint& b) {
  return {a[0] - b[0], a[1] - b[1]};
}
int64_t cross(const GridPoint& a, const GridPoint& b) {
  return a[0] * b[1] - a[1] * b[0];
}
int64_t dot(const GridPoint& a, const GridPoint& b) {
  return a[0] * b[0] + a[1] * b[1];
}

// A segment between two grid points (a < b) and how much the winding number changes across it:
// the net count of edges from a to b less those from b to a.
struct Edge {
  GridPoint a, b;
  int64_t weight;
};

// Directed pieces (from, to) merged into edges: equal segments summed, zero sums dropped; sorted.
std::vector<Edge> merge(std::vector<std::pair<GridPoint, GridPoint>> pieces,
                        const std::vector<int64_t>& weights) {
  std::vector<Edge> all;
  all.reserve(pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) {
    auto [p, q] = pieces[i];
    if (p == q) continue;
    all.push_back(p < q ? Edge{p, q, weights[i]} : Edge{q, p, -weights[i]});
  }
  std::sort(all.begin(), all.end(),
            [](const Edge& x, const Edge& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  std::vector<Edge> out;
  for (const Edge& e : all) {
    if (!out.empty() && out.back().a == e.a && out.back().b == e.b) {
      out.back().weight += e.weight;
    } else {
      out.push_back(e);
    }
    if (out.back().weight == 0) out.pop_back();
  }
  return out;
}

// Step 1: the triangles' boundaries added up.
std::vector<Edge> triangle_boundaries(const std::vector<GridPoint>& p,
                                      const std::vector<std::array<int, 3>>& triangles) {
  std::vector<std::pair<GridPoint, GridPoint>> pieces;
  pieces.reserve(3 * triangles.size());
  for (std::array<int, 3> t : triangles) {
    int64_t area = cross(minus(p[t[1]], p[t[0]]), minus(p[t[2]], p[t[0]]));
    if (area == 0) continue;  // flat in this view, or flattened by the grid
    if (area < 0) std::swap(t[1], t[2]);
    for (int k = 0; k < 3; ++k) pieces.push_back({p[t[k]], p[t[(k + 1) % 3]]});
  }
  std::vector<int64_t> weights(pieces.size(), 1);
  return merge(std::move(pieces), weights);
}

// p on segment e's line strictly between its ends.
bool strictly_inside(const Edge& e, const GridPoint& p) {
  int64_t along = dot(minus(p, e.a), minus(e.b, e.a));
  return along > 0 && along < dot(minus(e.b, e.a), minus(e.b, e.a));
}

// Where segments e and f cross or touch: the point goes into the split list of each that it lies
// strictly inside (a crossing point snapped to the grid; an end point as it is).
void split_where_they_meet(const Edge& e, const Edge& f, std::vector<GridPoint>& split_e,
                           std::vector<GridPoint>& split_f) {
  for (int k = 0; k < 2; ++k) {
    if (std::max(e.a[k], e.b[k]) < std::min(f.a[k], f.b[k]) ||
        std::max(f.a[k], f.b[k]) < std::min(e.a[k], e.b[k]))
      return;
  }
  const GridPoint d = minus(e.b, e.a), g = minus(f.b, f.a), r = minus(f.a, e.a);
  int64_t den = cross(d, g);
  if (den == 0) {
    if (cross(r, d) != 0) return;  // parallel, apart
    for (const GridPoint& p : {f.a, f.b})
      if (strictly_inside(e, p)) split_e.push_back(p);
    for (const GridPoint& p : {e.a, e.b})
      if (strictly_inside(f, p)) split_f.push_back(p);
    return;
  }
  int64_t t = cross(r, g), u = cross(r, d);  // e.a + d t / den = f.a + g u / den
  if (den < 0) {
    den = -den;
    t = -t;
    u = -u;
  }
  if (t < 0 || t > den || u < 0 || u > den) return;
  GridPoint x;
  if (t == 0 || t == den) {
    x = t == 0 ? e.a : e.b;
  } else if (u == 0 || u == den) {
    x = u == 0 ? f.a : f.b;
  } else {
    const double s = static_cast<double>(t) / static_cast<double>(den);
    x = {e.a[0] + std::llround(static_cast<double>(d[0]) * s),
         e.a[1] + std::llround(static_cast<double>(d[1]) * s)};
  }
  if (t > 0 && t < den) split_e.push_back(x);
  if (u > 0 && u < den) split_f.push_back(x);
}

// Step 2a, one pass: the edges split where they meet, merged again; `split_any` says whether any
// was split.
std::vector<Edge> split_at_crossings(const std::vector<Edge>& edges, bool& split_any) {
  std::vector<std::vector<GridPoint>> split(edges.size());
  for (size_t i = 0; i < edges.size(); ++i)
    for (size_t j = i + 1; j < edges.size(); ++j)
      split_where_they_meet(edges[i], edges[j], split[i], split[j]);
  split_any = std::any_of(split.begin(), split.end(), [](const auto& s) { return !s.empty(); });
  std::vector<std::pair<GridPoint, GridPoint>> pieces;
  std::vector<int64_t> weights;
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    std::vector<GridPoint>& s = split[i];
    s.push_back(e.a);
    s.push_back(e.b);
    const GridPoint d = minus(e.b, e.a);
    std::sort(s.begin(), s.end(), [&](const GridPoint& p, const GridPoint& q) {
      return std::pair(dot(minus(p, e.a), d), p) < std::pair(dot(minus(q, e.a), d), q);
    });
    s.erase(std::unique(s.begin(), s.end()), s.end());
    for (size_t k = 0; k + 1 < s.size(); ++k) {
      pieces.push_back({s[k], s[k + 1]});
      weights.push_back(e.weight);
    }
  }
  return merge(std::move(pieces), weights);
}

// The winding number of all edges but `skip` about point m (in doubled coordinates: 2 m is the
// given m), counted along the ray from m in direction r: exact, for an m on no other edge.
int64_t winding_along(const std::vector<Edge>& edges, size_t skip, const GridPoint& m2,
                      const GridPoint& r) {
  int64_t w = 0;
  for (size_t i = 0; i < edges.size(); ++i) {
    if (i == skip) continue;
    const GridPoint a = {2 * edges[i].a[0], 2 * edges[i].a[1]},
                    b = {2 * edges[i].b[0], 2 * edges[i].b[1]};
    // Sides of the ray's line; an end on the line counts as below it.
    const int64_t ya = cross(r, minus(a, m2)), yb = cross(r, minus(b, m2));
    const int64_t side = cross(minus(b, a), minus(m2, a));  // > 0: m left of a -> b
    if (ya <= 0 && yb > 0 && side > 0) w += edges[i].weight;
    if (ya > 0 && yb <= 0 && side < 0) w -= edges[i].weight;
  }
  return w;
}

// Step 2b: the pieces with the union on one side only, directed with it on their left (as the
// grid's axes go). The winding number just left of a piece is counted from its midpoint along
// its left normal, leaving the piece out; just right of it, it is that less the piece's weight.
std::vector<std::pair<GridPoint, GridPoint>> union_boundary(const std::vector<Edge>& edges) {
  std::vector<std::pair<GridPoint, GridPoint>> out;
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    const GridPoint d = minus(e.b, e.a), left_normal = {-d[1], d[0]};
    const GridPoint m2 = {e.a[0] + e.b[0], e.a[1] + e.b[1]};
    const int64_t left = winding_along(edges, i, m2, left_normal), right = left - e.weight;
    if ((left != 0) != (right != 0))
      out.push_back(left != 0 ? std::pair{e.a, e.b} : std::pair{e.b, e.a});
  }
  return out;
}

// Every point with as many edges in as out.
bool balanced(const std::vector<std::pair<GridPoint, GridPoint>>& edges) {
  std::vector<std::pair<GridPoint, int>> ends;
  for (const auto& [from, to] : edges) {
    ends.push_back({from, 1});
    ends.push_back({to, -1});
  }
  std::sort(ends.begin(), ends.end());
  for (size_t i = 0; i < ends.size();) {
    int sum = 0;
    size_t j = i;
    for (; j < ends.size() && ends[j].first == ends[i].first; ++j) sum += ends[j].second;
    if (sum != 0) return false;
    i = j;
  }
  return true;
}

// Step 2: the boundary of the union, from step 1's edges: split until no two pieces meet but at
// their ends (a crossing point snapped to the grid can move a piece across another, so a few
// passes), then the pieces with the union on one side only. Empty where that fails: too many
// edges, pieces that still meet after the passes, or a boundary that does not close.
std::vector<std::pair<GridPoint, GridPoint>> arrangement_boundary(const std::vector<Edge>& edges) {
  if (edges.size() > kMaxArrangement) return {};
  std::vector<Edge> pieces = edges;
  bool split_any = true;
  for (int pass = 0; pass < kMaxPasses && split_any; ++pass)
    pieces = split_at_crossings(pieces, split_any);
  if (split_any) return {};
  std::vector<std::pair<GridPoint, GridPoint>> boundary = union_boundary(pieces);
  if (!balanced(boundary)) return {};
  return boundary;
}

// Step 1's cycle as directed edges, once per unit of weight (the common divisor taken out).
std::vector<std::pair<GridPoint, GridPoint>> cycle(const std::vector<Edge>& edges) {
  int64_t divisor = 0;
  for (const Edge& e : edges) divisor = std::gcd(divisor, std::abs(e.weight));
  std::vector<std::pair<GridPoint, GridPoint>> out;
  for (const Edge& e : edges)
    for (int64_t k = 0; k < std::abs(e.weight) / divisor; ++k)
      out.push_back(e.weight > 0 ? std::pair{e.a, e.b} : std::pair{e.b, e.a});
  return out;
}

// Step 3: directed edges chained into closed loops: from the first unused edge on along the first
// unused edge out of each point reached, until back at the start. Every point has as many edges
// in as out, so each walk closes (one that does not, after a snapping, ends where it stops).
std::vector<std::vector<GridPoint>> chain(std::vector<std::pair<GridPoint, GridPoint>> edges) {
  std::sort(edges.begin(), edges.end());
  std::vector<bool> used(edges.size(), false);
  std::vector<std::vector<GridPoint>> loops;
  for (size_t e = 0; e < edges.size(); ++e) {
    if (used[e]) continue;
    std::vector<GridPoint> loop;
    const GridPoint start = edges[e].first;
    GridPoint at = start;
    do {
      // The first unused edge out of `at`.
      auto it = std::lower_bound(edges.begin(), edges.end(),
                                 std::pair{at, GridPoint{INT64_MIN, INT64_MIN}});
      size_t i = static_cast<size_t>(it - edges.begin());
      while (i < edges.size() && edges[i].first == at && used[i]) ++i;
      if (i >= edges.size() || edges[i].first != at) break;
      used[i] = true;
      loop.push_back(at);
      at = edges[i].second;
    } while (at != start);
    loops.push_back(std::move(loop));
  }
  return loops;
}

// A loop without the points where it runs straight on.
std::vector<GridPoint> corners(const std::vector<GridPoint>& loop) {
  std::vector<GridPoint> out;
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    const GridPoint in = minus(loop[i], loop[(i + n - 1) % n]),
                    on = minus(loop[(i + 1) % n], loop[i]);
    if (cross(in, on) != 0 || dot(in, on) <= 0) out.push_back(loop[i]);
  }
  return out;
}

}  // namespace

std::vector<std::vector<Eigen::Vector2d>> union_outline(
    const std::vector<Eigen::Vector2d>& points, const std::vector<std::array<int, 3>>& triangles) {
  std::vector<GridPoint> grid(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    grid[i] = {std::llround(points[i].x() * kGrid), std::llround(points[i].y() * kGrid)};
  const std::vector<Edge> edges = triangle_boundaries(grid, triangles);
  std::vector<std::pair<GridPoint, GridPoint>> outline = arrangement_boundary(edges);
  if (outline.empty() && !edges.empty()) outline = cycle(edges);
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const std::vector<GridPoint>& loop : chain(std::move(outline))) {
    std::vector<GridPoint> c = corners(loop);
    if (c.size() < 3) continue;
    std::vector<Eigen::Vector2d>& o = out.emplace_back();
    for (const GridPoint& p : c)
      o.emplace_back(static_cast<double>(p[0]) / kGrid, static_cast<double>(p[1]) / kGrid);
  }
  return out;
}

}  // namespace betty::render
