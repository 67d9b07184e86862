#include "tools/tool_worlds.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace betty::worlds {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The crow's sizes (those of problems/betty), metres.
constexpr double kHeadRadius = 0.02, kBeakLength = 0.04, kBeakRadius = 0.003;
constexpr double kBeak = kHeadRadius + kBeakLength;  // head centre to beak tip
constexpr double kRegionBottom = 0.13, kRegionTop = 0.17, kRegionFront = 0.14;
// The table (5 cm thick, so that a cage on it is shut from below), the crow standing on it.
constexpr double kTop = 0.105, kBottom = 0.055;
constexpr double kResolution = 0.005;
constexpr double kStickRadius = 0.004;
constexpr double kLieZ = kTop + kStickRadius + 0.001;  // a lying stick's axis
constexpr double kHookZ = kLieZ + kStickRadius;        // a hook on top of a lying stick
constexpr double kFoodRadius = 0.01, kFoodZ = kTop + kFoodRadius + 0.001;
constexpr double kFoodHookZ = kFoodZ + kFoodRadius;  // a sphere's default hook: its top
constexpr double kSlack = 0.003;   // the plugin's reach bounds: 2 x contact tolerance + 1 mm
constexpr double kInside = 0.010;  // how far inside a tool's reach its target lies
constexpr double kLongest = 1.6;   // m: no stick longer (the ratio is drawn below that)
constexpr double kWall = 0.005;    // a tube's walls: one voxel (every box is put on the grid)

std::string fmt(const char* f, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// How far beyond the region's edge the beak tip reaches at height z (the head at least at the
// region's bottom), and a tool of `length` (handle to tip) held level in it.
double beak_reach(double z) {
  const double dz = std::max(0.0, kRegionBottom - z);
  return std::sqrt(kBeak * kBeak - dz * dz);
}
double tool_reach(double length, double z) {
  return beak_reach(z) + length;
}
// The plugin's reach bound for the tool (geometry::Steps::connectable_bound).
double bound_reach(double length, double z) {
  const double r = kBeak + length + kSlack, dz = std::max(0.0, kRegionBottom - z);
  return std::sqrt(r * r - dz * dz);
}
double tool_length(const Stick& s) {
  return s.length + 2 * s.radius;
}

class Draw {
 public:
  explicit Draw(uint32_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool coin(double p = 0.5) { return uniform(0, 1) < p; }
  template <typename T>
  void shuffle(std::vector<T>& v) {
    for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[integer(0, int(i) - 1)]);
  }

 private:
  std::mt19937 rng_;
};

// Plane geometry of what lies on the table, for keeping things apart.
struct Segment {
  double ax, ay, bx, by;
};
Segment axis_of(const Stick& s) {
  const double c = std::cos(s.yaw), n = std::sin(s.yaw), h = s.length / 2;
  return {s.x - c * h, s.y - n * h, s.x + c * h, s.y + n * h};
}
double point_segment(double px, double py, const Segment& s) {
  const double dx = s.bx - s.ax, dy = s.by - s.ay, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((px - s.ax) * dx + (py - s.ay) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(s.ax + t * dx - px, s.ay + t * dy - py);
}
double segment_segment(const Segment& a, const Segment& b) {
  // Exact enough for keeping sticks apart: the least of the four end-to-segment distances, or 0
  // where they cross.
  auto side = [](double ax, double ay, double bx, double by, double px, double py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
  };
  const double d1 = side(a.ax, a.ay, a.bx, a.by, b.ax, b.ay);
  const double d2 = side(a.ax, a.ay, a.bx, a.by, b.bx, b.by);
  const double d3 = side(b.ax, b.ay, b.bx, b.by, a.ax, a.ay);
  const double d4 = side(b.ax, b.ay, b.bx, b.by, a.bx, a.by);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0;
  return std::min({point_segment(a.ax, a.ay, b), point_segment(a.bx, a.by, b),
                   point_segment(b.ax, b.ay, a), point_segment(b.bx, b.by, a)});
}
double segment_box(const Segment& s, const Box& b) {
  double best = 1e9;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n, x = s.ax + t * (s.bx - s.ax), y = s.ay + t * (s.by - s.ay);
    const double dx = std::max({b.min[0] - x, 0.0, x - b.max[0]});
    const double dy = std::max({b.min[1] - y, 0.0, y - b.max[1]});
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

// Whether stick s keeps `gap` from every stick and box of w (boxes above the table only).
bool clear(const World& w, const Stick& s, double gap) {
  const Segment a = axis_of(s);
  for (const Stick& o : w.sticks)
    if (segment_segment(a, axis_of(o)) < s.radius + o.radius + gap) return false;
  for (const Box& b : w.boxes)
    if (b.max[2] > kTop + 1e-9 && segment_box(a, b) < s.radius + gap) return false;
  return true;
}
bool clear_point(const World& w, double x, double y, double r, double gap) {
  for (const Stick& o : w.sticks)
    if (point_segment(x, y, axis_of(o)) < r + o.radius + gap) return false;
  for (const Box& b : w.boxes) {
    if (b.max[2] <= kTop + 1e-9) continue;
    const double dx = std::max({b.min[0] - x, 0.0, x - b.max[0]});
    const double dy = std::max({b.min[1] - y, 0.0, y - b.max[1]});
    if (std::hypot(dx, dy) < r + gap) return false;
  }
  return true;
}

// A stick lying along `yaw` whose handle end (its hook on top of it) is at (hx, hy).
Stick stick_from_handle(const std::string& name, double length, double hx, double hy, double yaw) {
  Stick s;
  s.name = name;
  s.length = length;
  s.x = hx + std::cos(yaw) * length / 2;
  s.y = hy + std::sin(yaw) * length / 2;
  s.z = kLieZ;
  s.yaw = yaw;
  return s;
}

// A closed cage (four walls and a lid, `wall` thick, on the table) around the plane box
// [x0, x1] x [y0, y1] of something `height` high.
void cage(World& w, const std::string& name, double x0, double x1, double y0, double y1,
          double height, double wall) {
  const double gap = 0.006, top = kTop + height + gap;
  const double X0 = x0 - gap - wall, X1 = x1 + gap + wall, Y0 = y0 - gap - wall,
               Y1 = y1 + gap + wall;
  w.boxes.push_back({name + "-near", {X0, Y0, kTop}, {x0 - gap, Y1, top + wall}});
  w.boxes.push_back({name + "-far", {x1 + gap, Y0, kTop}, {X1, Y1, top + wall}});
  w.boxes.push_back({name + "-left", {X0, Y0, kTop}, {X1, y0 - gap, top + wall}});
  w.boxes.push_back({name + "-right", {X0, y1 + gap, kTop}, {X1, Y1, top + wall}});
  w.boxes.push_back({name + "-lid", {X0, Y0, top}, {X1, Y1, top + wall}});
}
// A stick's plane bounding box.
void bounds_of(const Stick& s, double& x0, double& x1, double& y0, double& y1) {
  const Segment a = axis_of(s);
  x0 = std::min(a.ax, a.bx) - s.radius;
  x1 = std::max(a.ax, a.bx) + s.radius;
  y0 = std::min(a.ay, a.by) - s.radius;
  y1 = std::max(a.ay, a.by) + s.radius;
}

// The chain's sticks' lengths (cylinders): the first 8-12 cm, each `ratio` times the one before.
std::vector<double> lengths(Draw& d, const Spec& spec, int k, double& ratio) {
  const double first = d.uniform(0.08, 0.12);
  const double top = k > 1 ? std::min(2.0, std::pow(kLongest / first, 1.0 / (k - 1))) : 2.0;
  ratio = spec.ratio > 0 ? spec.ratio : d.uniform(1.2, std::max(1.2, top));
  std::vector<double> out;
  for (int i = 0; i < k; ++i) out.push_back(first * std::pow(ratio, i));
  return out;
}

// The table under everything, the perch the crow stands on included, and the head's region: a
// strip along the table's near edge `depth` deep (room to pull a tool that long) and `width`
// wide either side.
void table_and_region(World& w, double depth, double width, double far_x) {
  w.region.push_back(
      {"perch", {kRegionFront - depth, -width, kRegionBottom}, {kRegionFront, width, kRegionTop}});
  w.boxes.insert(w.boxes.begin(), {"table",
                                   {kRegionFront - depth - 0.1, -width - 0.3, kBottom},
                                   {far_x + 0.1, width + 0.3, kTop}});
  w.head[0] = kRegionFront - 0.09;
  w.head[1] = 0;
  w.head[2] = 0.15;
}

// Places the target `reach` from the region's front along a ray at `angle` (as the sticks).
void place_food(World& w, double distance, double angle) {
  w.target.x = kRegionFront + distance;
  w.target.y = distance * std::tan(angle);
  w.target.z = kFoodZ;
}

// The fan: stick 1 within beak reach, stick i+1's hook (on top of its handle end) 1 cm inside the
// reach of stick i, the food 1 cm inside the reach of stick k, each on a ray of its own from the
// perch's front, pointing away from the crow (so that a pull straight back brings its handle into
// beak reach). `order`: the rays' order (a permutation of 0..k); `turn`: how far each stick may be
// turned off its ray. Returns false where the draw leaves two things too close.
bool fan(World& w, Draw& d, const std::vector<double>& cyl, const std::vector<int>& order,
         double turn, double spread) {
  const int k = static_cast<int>(cyl.size());
  std::vector<double> angle(k + 1);
  for (int j = 0; j <= k; ++j)
    angle[j] = k == 0 ? 0 : -spread + 2 * spread * order[j] / std::max(1, k);
  double far_x = kRegionFront + 0.2, max_y = 0.15;
  for (int i = 0; i < k; ++i) {
    const std::string name = "stick-" + std::to_string(i + 1);
    // Distance ahead (along x) of the hook from the region's front.
    const double ahead =
        i == 0 ? 0.045 : tool_reach(cyl[i - 1] + 2 * kStickRadius, kHookZ) - kInside;
    const double hx = kRegionFront + ahead, hy = ahead * std::tan(angle[i]);
    const double yaw = angle[i] + d.uniform(-turn, turn);
    Stick s = stick_from_handle(name, cyl[i], hx, hy, yaw);
    s.comment = i == 0 ? "within beak reach" : fmt("its hook 1 cm inside stick-%d's reach", i);
    if (!clear(w, s, 0.006)) return false;
    w.sticks.push_back(s);
    const Segment a = axis_of(s);
    far_x = std::max({far_x, a.ax, a.bx});
    max_y = std::max({max_y, std::abs(a.ay), std::abs(a.by)});
  }
  const double food =
      tool_reach(cyl[k - 1] + 2 * kStickRadius, kFoodHookZ) - kInside;  // ahead, along x
  place_food(w, food, angle[k]);
  if (!clear_point(w, w.target.x, w.target.y, kFoodRadius, 0.006)) return false;
  far_x = std::max(far_x, w.target.x);
  max_y = std::max(max_y, std::abs(w.target.y));
  // Room to pull the longest tool's catch straight back, and to stand before every ray.
  const double longest = cyl.back() + 2 * kStickRadius;
  table_and_region(w, longest + 0.15, max_y + 0.05, far_x);
  return true;
}

World fan_family(const Spec& spec, Draw& d, bool scattered) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    World w;
    const int k = spec.tools > 0 ? spec.tools : d.integer(1, 12);
    double ratio = 0;
    const std::vector<double> cyl = lengths(d, spec, k, ratio);
    std::vector<int> order(k + 1);
    for (int j = 0; j <= k; ++j) order[j] = j;
    if (scattered) d.shuffle(order);
    if (!fan(w, d, cyl, order, scattered ? 0.35 : 0.0, scattered ? 1.0 : 0.9)) continue;
    w.chain = k;
    w.label = Label::kSolvable;
    w.argument = fmt(
        "constructed: stick 1 within beak reach, each next stick's hook and the food 1 cm inside "
        "the reach of the stick before, pulled straight back over open table");
    w.summary = fmt("%d stick(s), ratio %.2f, longest %.2f m%s", k, ratio, cyl.back(),
                    scattered ? ", rays in random order" : "");
    return w;
  }
  throw std::runtime_error("no layout found for the fan (200 draws)");
}

World too_short_once(const Spec& spec, Draw& d);

World too_short_family(const Spec& spec, Draw& d) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    World w = too_short_once(spec, d);
    if (clear_point(w, w.target.x, w.target.y, kFoodRadius, 0.006)) return w;
  }
  throw std::runtime_error("no layout found for too-short (200 draws)");
}

World too_short_once(const Spec& spec, Draw& d) {
  World w = fan_family(spec, d, d.coin());
  const Stick& longest = w.sticks.back();
  // The food beyond the reach bound of the longest stick, by 2.4 cm.
  const double ahead = bound_reach(tool_length(longest), kFoodHookZ) + 0.024;
  const double angle = std::atan2(w.target.y, w.target.x - kRegionFront);
  w.boxes.erase(w.boxes.begin());
  w.region.clear();
  place_food(w, ahead, angle);
  double far_x = w.target.x, max_y = std::abs(w.target.y);
  for (const Stick& s : w.sticks) {
    const Segment a = axis_of(s);
    far_x = std::max({far_x, a.ax, a.bx});
    max_y = std::max({max_y, std::abs(a.ay), std::abs(a.by), 0.15});
  }
  // The perch may be larger than the region needs: it changes no reach (the table's front).
  table_and_region(w, tool_length(longest) + 0.15, max_y + 0.05, far_x);
  // The food's distance from the region's front is along x; being off to the side only makes it
  // farther from the region (whose width covers every ray).
  w.label = Label::kUnsolvable;
  w.argument = fmt(
      "reach: the food lies %.3f m ahead of the region, beyond the beak with the longest stick "
      "(%.3f m handle to tip: bound %.3f m); a tool is one only in the beak, so no chain reaches "
      "farther",
      ahead, tool_length(longest), bound_reach(tool_length(longest), kFoodHookZ));
  w.summary = "too short: " + w.summary;
  return w;
}

// Puts stick s beside the fan on one side (side = +1 or -1), lying across (pointing away from the
// fan), its hook (on top of its handle end) `ahead` in front of the region's front; widens the
// region and the table to stand before it, and shuts it in a closed cage of walls `wall` thick.
// False where the cage comes near anything else.
bool side_cage(World& w, Stick s, int side, double ahead, double wall) {
  double max_y = 0.15;
  for (const Stick& o : w.sticks) {
    const Segment a = axis_of(o);
    max_y = std::max({max_y, std::abs(a.ay), std::abs(a.by)});
  }
  max_y = std::max(max_y, std::abs(w.target.y));
  const double hy = side * (max_y + 0.08);
  s = stick_from_handle(s.name, s.length, kRegionFront + ahead, hy, side * kPi / 2);
  double x0, x1, y0, y1;
  bounds_of(s, x0, x1, y0, y1);
  World caged;
  cage(caged, "cage", x0, x1, y0, y1, 2 * kStickRadius + 0.001, wall);
  for (const Stick& o : w.sticks)
    if (o.name != s.name && !clear(caged, o, 0.004)) return false;
  if (!clear_point(caged, w.target.x, w.target.y, kFoodRadius, 0.004)) return false;
  for (Stick& o : w.sticks)
    if (o.name == s.name) o = s;
  if (std::none_of(w.sticks.begin(), w.sticks.end(),
                   [&](const Stick& o) { return o.name == s.name; }))
    w.sticks.push_back(s);
  w.boxes.insert(w.boxes.end(), caged.boxes.begin(), caged.boxes.end());
  // The region's side before the stick's hook; the table under the cage.
  Box& region = w.region[0];
  region.min[1] = std::min(region.min[1], hy);
  region.max[1] = std::max(region.max[1], hy);
  Box& table = w.boxes[0];
  for (const Box& b : caged.boxes) {
    table.min[1] = std::min(table.min[1], b.min[1] - 0.05);
    table.max[1] = std::max(table.max[1], b.max[1] + 0.05);
    table.max[0] = std::max(table.max[0], b.max[0] + 0.05);
  }
  return true;
}

World caged_family(const Spec& spec, Draw& d, bool distract) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    Spec s = spec;
    if (!distract && s.tools == 0) s.tools = d.integer(2, 12);
    World w = fan_family(s, d, false);
    const int k = static_cast<int>(w.sticks.size());
    const double wall = 0.005 + 0.005 * d.integer(0, 8);  // 5-45 mm
    if (!distract) {
      // Stick j (2..k) beside the fan, as far ahead as its ray had it, shut in a closed cage.
      const int j = d.integer(2, k);
      const double ahead = tool_reach(tool_length(w.sticks[j - 2]), kHookZ) - kInside;
      Stick caged = w.sticks[j - 1];
      caged.comment = "as far ahead as its place in the fan, but shut in a closed cage";
      if (!side_cage(w, caged, d.coin() ? 1 : -1, ahead, wall)) continue;
      w.label = Label::kUnsolvable;
      w.argument = fmt(
          "reach: stick-%d lies in a closed cage (walls and lid %.0f mm), and every stick beyond "
          "it and the food lie beyond the reach bound of the sticks before it (each stick's hook "
          "is 1 cm inside the reach of the stick before it only)",
          j, wall * 1000);
      w.summary = fmt("%s; stick-%d caged, walls %.0f mm", w.summary.c_str(), j, wall * 1000);
      return w;
    }
    // Distractors, none on the way of the chain: a stick too short to reach anything beyond beak
    // reach, a long stick beyond every reach, and a stick long enough for the food at once within
    // stick 1's reach, in a closed cage.
    const int side = d.coin() ? 1 : -1;
    Stick s1 = stick_from_handle("short-stick", 0.03, kRegionFront + 0.02, -side * 0.02, 0);
    s1.comment = "a distractor: too short to reach anything the beak does not";
    const double far = w.target.x + 0.1;
    Stick s2 = stick_from_handle("far-stick", w.sticks[k - 1].length * 1.3, far,
                                 d.uniform(-0.1, 0.1), d.uniform(-0.5, 0.5));
    s2.comment = "a distractor: beyond every reach";
    if (!clear(w, s1, 0.006)) continue;
    w.sticks.push_back(s1);
    if (!clear(w, s2, 0.006)) continue;
    w.sticks.push_back(s2);
    w.boxes[0].max[0] = std::max(w.boxes[0].max[0], s2.x + s2.length);
    Stick s3;
    s3.name = "caged-stick";
    s3.length = w.sticks[k - 1].length * 1.2;
    s3.comment = "a distractor: long enough for the food, within stick-1's reach, caged";
    const double ahead = tool_reach(tool_length(w.sticks[0]), kHookZ) - kInside;
    if (!side_cage(w, s3, side, ahead, wall)) continue;
    w.summary += fmt("; distractors: too short, out of reach, caged (walls %.0f mm)", wall * 1000);
    return w;
  }
  throw std::runtime_error("no layout found for the cage (200 draws)");
}

World tubes_family(const Spec& spec, Draw& d) {
  World w;
  const int k = spec.tools > 0 ? spec.tools : d.integer(1, 8);
  double ratio = 0;
  const std::vector<double> cyl = lengths(d, spec, k, ratio);
  // Lanes along x, one per stick and the food, in random order across y.
  std::vector<int> lane(k + 1);
  for (int j = 0; j <= k; ++j) lane[j] = j;
  d.shuffle(lane);
  const double pitch = 0.06, bore = 0.03, height = 0.035;
  auto lane_y = [&](int j) { return (lane[j] - k / 2.0) * pitch; };
  double far_x = kRegionFront + 0.2;
  auto tube = [&](const std::string& name, double y, double mouth, double length) {
    const double y0 = y - bore / 2, y1 = y + bore / 2, top = kTop + height, end = mouth + length;
    w.boxes.push_back({name + "-left", {mouth, y0 - kWall, kTop}, {end + kWall, y0, top + kWall}});
    w.boxes.push_back({name + "-right", {mouth, y1, kTop}, {end + kWall, y1 + kWall, top + kWall}});
    w.boxes.push_back(
        {name + "-top", {mouth, y0 - kWall, top}, {end + kWall, y1 + kWall, top + kWall}});
    w.boxes.push_back({name + "-end", {end, y0, kTop}, {end + kWall, y1, top}});
    far_x = std::max(far_x, end + kWall);
  };
  for (int i = 0; i < k; ++i) {
    const std::string name = "stick-" + std::to_string(i + 1);
    const double y = lane_y(i);
    if (i == 0) {
      Stick s = stick_from_handle(name, cyl[0], kRegionFront + 0.045, y, 0);
      s.comment = "on the table, within beak reach";
      w.sticks.push_back(s);
      far_x = std::max(far_x, s.x + s.length);
      continue;
    }
    const double ahead = tool_reach(cyl[i - 1] + 2 * kStickRadius, kHookZ) - kInside;
    Stick s = stick_from_handle(name, cyl[i], kRegionFront + ahead, y, 0);
    s.comment = fmt("in a tube, its hook 1 cm inside stick-%d's reach", i);
    w.sticks.push_back(s);
    tube("tube-" + std::to_string(i + 1), y, kRegionFront + ahead - 0.008, cyl[i] + 0.03);
  }
  const double food = tool_reach(cyl[k - 1] + 2 * kStickRadius, kFoodHookZ) - kInside;
  w.target.x = kRegionFront + food;
  w.target.y = lane_y(k);
  w.target.z = kFoodZ;
  tube("tube-food", w.target.y, w.target.x - 0.02, 0.05);
  const double half = (k / 2.0 + 1) * pitch;
  table_and_region(w, cyl.back() + 2 * kStickRadius + 0.15, half, far_x);
  w.chain = k;
  w.label = Label::kSolvable;
  w.argument =
      "constructed: each tube open toward the crow, each stick's hook (and the food) 1 cm "
      "inside the reach of the stick before, pulled straight out along the bore";
  w.summary =
      fmt("%d stick(s) (%d in tubes), ratio %.2f, longest %.2f m", k, k - 1, ratio, cyl.back());
  return w;
}

World behind_family(const Spec& spec, Draw& d) {
  World w;
  // A shallow perch: the region no deeper than the head needs to turn, the target behind it.
  const bool with_stick = spec.tools > 0 || d.coin();
  const double depth = with_stick ? 0.0 : 0.14;
  const double angle = d.uniform(-0.5, 0.5);
  if (!with_stick) {
    w.region.push_back({"perch", {0.0, -0.15, kRegionBottom}, {kRegionFront, 0.15, kRegionTop}});
    // The food's near side (toward the crow) 4.5 cm behind the region's back face.
    const double ahead = 0.045 + kFoodRadius;
    w.target.x = 0.0 - ahead;
    w.target.y = ahead * std::tan(angle);
    w.target.z = kFoodZ;
    w.boxes.push_back({"table", {-0.3, -0.4, kBottom}, {0.6, 0.4, kTop}});
    w.label = Label::kSolvable;
    w.argument = "reach: the food's near side lies 4.5 cm behind the region, within beak reach";
    w.summary = "the food behind the crow, within beak reach once it turns round";
  } else {
    const double cyl = d.uniform(0.08, 0.16);
    const double deep = cyl + 2 * kStickRadius + 0.1;  // room to pull the food in
    w.region.push_back({"perch", {0.0, -0.15, kRegionBottom}, {deep, 0.15, kRegionTop}});
    Stick s = stick_from_handle("stick-1", cyl, deep + 0.045, d.uniform(-0.05, 0.05), 0);
    s.comment = "in front, within beak reach";
    w.sticks.push_back(s);
    const double behind = tool_reach(cyl + 2 * kStickRadius, kFoodHookZ) - kInside;
    w.target.x = 0.0 - behind;
    w.target.y = behind * std::tan(angle);
    w.target.z = kFoodZ;
    w.boxes.push_back({"table", {-behind - 0.2, -0.4, kBottom}, {deep + cyl + 0.3, 0.4, kTop}});
    w.chain = 1;
    w.label = Label::kSolvable;
    w.argument =
        "constructed: the stick within beak reach in front, the food behind the region 1 cm "
        "inside the stick's reach, pulled straight in over open table";
    w.summary = fmt("the food behind the crow, a %.2f m stick in front", cyl);
  }
  (void)depth;
  w.head[0] = 0.07;
  w.head[2] = 0.15;
  return w;
}

World hole_family(const Spec&, Draw& d) {
  World w;
  const bool bends = d.coin();
  // A vertical tube, the bucket at its bottom (after Weir et al. 2002; problems/betty/weir-2002).
  // On the voxel grid, so that the bore is 3 cm wide as voxelised.
  auto grid = [](double v) { return std::round(v / kResolution) * kResolution; };
  const double tube_x = grid(d.uniform(0.17, 0.21)), tube_y = grid(d.uniform(-0.05, 0.05));
  const double bore = 0.03, height = grid(d.uniform(0.08, 0.10)), wire = d.uniform(0.08, 0.10);
  const double x0 = tube_x - bore / 2, x1 = tube_x + bore / 2, y0 = tube_y - bore / 2,
               y1 = tube_y + bore / 2, top = kTop + height;
  w.boxes.push_back({"table", {-0.1, -0.3, kBottom - 0.03}, {0.45, 0.3, kTop}});
  w.boxes.push_back({"tube-front", {x0 - kWall, y0 - kWall, kTop}, {x0, y1 + kWall, top}});
  w.boxes.push_back({"tube-back", {x1, y0 - kWall, kTop}, {x1 + kWall, y1 + kWall, top}});
  w.boxes.push_back({"tube-left", {x0, y0 - kWall, kTop}, {x1, y0, top}});
  w.boxes.push_back({"tube-right", {x0, y1, kTop}, {x1, y1 + kWall, top}});
  // The head: before the tube and above its mouth (up to 22 cm above it: room to lift the
  // bucket out), never within beak reach of the bucket: from before, the wall and 2.5 cm lie
  // between; from above, the head (4 cm across) does not fit the 3 cm bore, so its centre stays
  // at least 13 mm above the rim, and the beak (6 cm) ends 4.7 cm below it.
  const double over = top - 0.01;
  w.region.push_back({"above", {0.04, -0.15, over}, {0.30, 0.15, over + 0.22}});
  w.region.push_back({"before", {0.04, -0.15, 0.13}, {x0 - kWall - 0.025, 0.15, over}});
  w.head[0] = 0.08;
  w.head[1] = -0.08;
  w.head[2] = 0.15;
  Stick s = stick_from_handle("wire", wire, 0.08, -0.08, 0);
  s.radius = 0.0015;
  s.z = kTop + s.radius + 0.0001;
  s.x = 0.08 + wire / 2;
  s.hook_at_handle = false;
  s.bends = bends;
  s.comment = bends ? "straight; bends into a hook" : "straight, and it does not bend";
  w.sticks.push_back(s);
  w.target.name = "bucket";
  w.target.sphere = false;
  w.target.size = 0.02;
  w.target.x = tube_x;
  w.target.y = tube_y;
  w.target.z = kTop + 0.0105;
  w.target.needs_hook = true;
  w.chain = 1;
  // The bucket's handle (its top) and the head's lowest place above the mouth: centred over the
  // bore, touching its rim.
  const double handle_z = kTop + 0.021;
  const double lowest = top + std::sqrt(kHeadRadius * kHeadRadius - (bore / 2) * (bore / 2));
  const double below = lowest - handle_z, shaft = wire * 5 / 6;
  if (bends) {
    w.label = below + kInside <= kBeak + shaft ? Label::kSolvable : Label::kUnknown;
    w.argument =
        fmt("reach: from above the mouth the beak and the bent wire's shaft (%.3f m) reach the "
            "handle %.3f m below the head's lowest place; the region rises 22 cm above the rim to "
            "lift the bucket out",
            kBeak + shaft, below);
  } else {
    w.label = Label::kUnsolvable;
    w.argument =
        fmt("the bucket needs a hook and no tool bends into one; the beak alone does not reach its "
            "handle (%.3f m below the head's lowest place above the mouth; from before the tube, "
            "behind its wall)",
            below);
  }
  w.summary = fmt("a bucket %.0f cm down a vertical tube, a %.0f mm wire that %s", height * 100,
                  wire * 1000, bends ? "bends" : "does not bend");
  return w;
}

World arm_family(const Spec&, Draw& d) {
  // After problems/betty/seed-s2-arm: the arm on a stand behind the table, a long stick within the
  // hand's region, a ball beyond it.
  World w;
  w.arm = true;
  w.boxes.push_back({"table", {0.12, -0.30, 0.085}, {0.70, 0.30, kTop}});
  w.region.push_back({"hand", {-0.05, -0.25, kTop}, {0.22, 0.25, 0.30}});
  Stick s = stick_from_handle("stick-1", d.uniform(0.22, 0.28), 0.15, d.uniform(-0.12, -0.04), 0);
  s.z = kTop + s.radius + 0.0005;
  s.hook_at_handle = false;
  s.comment = "within the hand's region";
  w.sticks.push_back(s);
  w.target.name = "ball";
  w.target.radius = 0.02;
  w.target.x = d.uniform(0.34, 0.40);
  w.target.y = d.uniform(-0.02, 0.08);
  w.target.z = kTop + 0.0205;
  w.chain = 1;
  w.label = Label::kUnknown;
  w.argument = "none independent of the planner (the arm's kinematics decide)";
  w.summary =
      fmt("the arm, a %.2f m stick, a ball at (%.2f, %.2f)", s.length, w.target.x, w.target.y);
  return w;
}

}  // namespace

const char* family_name(Family f) {
  switch (f) {
    case Family::kFan:
      return "fan";
    case Family::kScattered:
      return "scattered";
    case Family::kTubes:
      return "tubes";
    case Family::kDistract:
      return "distract";
    case Family::kCaged:
      return "caged";
    case Family::kTooShort:
      return "too-short";
    case Family::kBehind:
      return "behind";
    case Family::kHole:
      return "hole";
    case Family::kArm:
      return "arm";
  }
  return "?";
}

bool parse_family(const std::string& text, Family& out) {
  for (Family f : kAllFamilies) {
    if (text == family_name(f)) {
      out = f;
      return true;
    }
  }
  return false;
}

const char* label_name(Label l) {
  switch (l) {
    case Label::kSolvable:
      return "solvable";
    case Label::kUnsolvable:
      return "unsolvable";
    case Label::kUnknown:
      return "unlabelled";
  }
  return "?";
}

World generate(const Spec& spec) {
  if (spec.tools < 0 || spec.tools > 12) throw std::invalid_argument("tools must be 0 to 12");
  if (spec.ratio != 0 && !(spec.ratio >= 1.05 && spec.ratio <= 3))
    throw std::invalid_argument("the ratio must be 1.05 to 3");
  // The seed and the family together, so that families with one seed differ.
  Draw d(spec.seed * 2654435761u + static_cast<uint32_t>(spec.family) * 40503u + 12345u);
  World w;
  switch (spec.family) {
    case Family::kFan:
      w = fan_family(spec, d, false);
      break;
    case Family::kScattered:
      w = fan_family(spec, d, true);
      break;
    case Family::kTubes:
      w = tubes_family(spec, d);
      break;
    case Family::kDistract:
      w = caged_family(spec, d, true);
      break;
    case Family::kCaged:
      w = caged_family(spec, d, false);
      break;
    case Family::kTooShort:
      w = too_short_family(spec, d);
      break;
    case Family::kBehind:
      w = behind_family(spec, d);
      break;
    case Family::kHole:
      w = hole_family(spec, d);
      break;
    case Family::kArm:
      w = arm_family(spec, d);
      break;
  }
  // Every box of the environment on the voxel grid (to the nearest voxel face; at least a voxel
  // thick), so that walls and bores are as voxelised as written: a box between grid lines would
  // take the voxels whose centres it holds, and a wall could grow into a bore by half a voxel.
  for (Box& b : w.boxes) {
    for (int i = 0; i < 3; ++i) {
      b.min[i] = std::round(b.min[i] / kResolution) * kResolution;
      b.max[i] = std::round(b.max[i] / kResolution) * kResolution;
      if (b.max[i] < b.min[i] + kResolution / 2) b.max[i] = b.min[i] + kResolution;
    }
  }
  w.spec = spec;
  w.name = std::string(family_name(spec.family)) + "-" + std::to_string(spec.seed);
  return w;
}

std::string world_yaml(const World& w, const std::string& urdf) {
  std::string out =
      "# " + w.name + ": a generated tool-use world for domains/betty (tools/tool_world,\n";
  out += "# tools/tool_worlds.h). " + w.summary + ".\n";
  out += "# Label: " + std::string(label_name(w.label)) + " (" + w.argument + ").\n";
  out += "notes: " + w.name + " " + label_name(w.label) + "\n";
  out += "tolerances: {contact: 0.001}\n";
  out += "environment:\n";
  out += fmt("  resolution: %g\n", kResolution);
  out += "  boxes:\n";
  for (const Box& b : w.boxes)
    out += fmt("    - {name: %s, min: [%.4f, %.4f, %.4f], max: [%.4f, %.4f, %.4f]}\n",
               b.name.c_str(), b.min[0], b.min[1], b.min[2], b.max[0], b.max[1], b.max[2]);
  out += "actor:\n  name: base\n";
  if (w.arm) {
    out += "  kind: arm\n  urdf: " + urdf + "\n";
    out += "  base: {xyz: [-0.25, 0.0, 0.105]}\n";
    out += "  joints: [0, 0.4607, 1.9760, 0, 0.7049, 3.14159]\n";
  } else {
    out += "  kind: crow\n";
    out += fmt("  head-radius: %g\n  beak-length: %g\n  beak-radius: %g\n", kHeadRadius,
               kBeakLength, kBeakRadius);
    out += fmt("  pose: {xyz: [%.4f, %.4f, %.4f], rpy: [0, 0, %.7f]}\n", w.head[0], w.head[1],
               w.head[2], w.head_yaw);
  }
  out += "  region:\n";
  for (const Box& b : w.region)
    out += fmt("    - {min: [%.4f, %.4f, %.4f], max: [%.4f, %.4f, %.4f]}   # %s\n", b.min[0],
               b.min[1], b.min[2], b.max[0], b.max[1], b.max[2], b.name.c_str());
  out += "bodies:\n";
  for (const Stick& s : w.sticks) {
    out += "  " + s.name + ":  # " + s.comment + "\n";
    out += fmt("    capsule: {radius: %g, length: %.4f}\n", s.radius, s.length);
    out += fmt("    pose: {xyz: [%.4f, %.4f, %.4f], rpy: [0, 0, %.7f]}\n", s.x, s.y,
               s.z > 0 ? s.z : kLieZ, s.yaw);
    if (s.hook_at_handle)
      out += fmt("    frames: {hook: [%.4f, 0, %g]}\n", -s.length / 2, s.radius);
    if (s.bends) {
      // The bent form: the last sixth of the wire turned up into a hook at its tip.
      const double shaft = s.length * 5 / 6;
      out += "    bent:\n";
      out += fmt("      capsule: {radius: %g, length: %.4f}\n", s.radius, shaft);
      out += fmt("      frames: {handle: [%.4f, 0, 0], tip: [%.4f, 0, %.4f]}\n",
                 -(shaft / 2 + s.radius), shaft / 2 - 0.006, s.length / 7);
    }
  }
  const Target& t = w.target;
  out += "  " + t.name + ":" + (t.comment.empty() ? "" : "  # " + t.comment) + "\n";
  if (t.sphere) {
    out += fmt("    sphere: {radius: %g}\n", t.radius);
  } else {
    out += fmt("    box: {size: [%g, %g, %g]}\n", t.size, t.size, t.size);
    out += fmt("    frames: {handle: [0, 0, %g], hook: [0, 0, %g]}\n", t.size / 2 + 0.0005,
               t.size / 2 + 0.0005);
  }
  out += fmt("    pose: {xyz: [%.4f, %.4f, %.4f]}\n", t.x, t.y, t.z);
  if (t.needs_hook) out += "    needs-hook: true\n";
  return out;
}

std::string problem_pddl(const World& w) {
  std::vector<std::string> tools, all;
  for (const Stick& s : w.sticks) tools.push_back(s.name);
  all = tools;
  all.push_back(w.target.name);
  std::string out = "; " + w.name + ": a generated tool-use world (tools/tool_world); " +
                    label_name(w.label) + "\n";
  out += "(define (problem " + w.name + ")\n  (:domain betty)\n  (:objects base";
  for (const std::string& o : all) out += " " + o;
  out += ")\n  (:init (isBase base)";
  for (const std::string& t : tools) out += "\n         (isTool " + t + ")";
  out += "\n         (freeToBind base) (freeToBeUnbound base)";
  for (const std::string& o : all)
    out +=
        "\n         (freeToBind " + o + ") (freeToBeBound " + o + ") (freeToBeUnbound " + o + ")";
  out += "\n         (= (total-cost) 0))\n  (:goal (grabbed " + w.target.name +
         " base))\n  (:metric minimize (total-cost)))\n";
  return out;
}

}  // namespace betty::worlds
