#include "tools/chain_layout.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <vector>

namespace betty::chain {

namespace {

// Sizes, assumed (the crow's are those of problems/betty/two-sticks.yaml), in metres.
constexpr double kHeadRadius = 0.02, kBeakLength = 0.04, kBeakRadius = 0.003;
constexpr double kBeak = kHeadRadius + kBeakLength;  // head centre to beak tip
constexpr double kRegionMinX = 0.0, kRegionMaxX = 0.14, kRegionMinZ = 0.13, kRegionMaxZ = 0.17;
constexpr double kRegionMinY = -0.25;
// The table is 5 cm thick, so that a cage on it is shut from below too (geometry/enclosure.h).
constexpr double kTableMinX = 0.12, kTableBottom = 0.055, kTableTop = 0.105;
constexpr double kFloorTop = kTableTop - 0.3;  // catches what is let go beyond the table's edge
constexpr double kResolution = 0.005;
constexpr double kRadius = 0.004;                    // every stick
constexpr double kFirstLength = 0.10, kStep = 0.03;  // cylinder lengths: 10 cm, then 3 cm more each
constexpr double kLieZ = kTableTop + kRadius + 0.001;  // a stick's axis, 1 mm above the table
constexpr double kMeatRadius = 0.01, kMeatZ = kTableTop + kMeatRadius + 0.001;
constexpr double kContactSlack = 0.003;  // Steps' reach bounds: 2 x contact tolerance + 1 mm
// How far inside its reach a tool's target lies, and how far beyond the reach bound of the tools
// too short for it.
constexpr double kInside = 0.010, kBeyond = 0.008;
constexpr double kStick1Y = -0.06, kStick1HandleX = kRegionMaxX + 0.045;
// Cages: a gap around the stick, then walls and lid, thick enough for the plugin to see the
// stick shut in (geometry/enclosure.h: more than twice the largest jump of a tool, 14 mm for the
// meat, plus a voxel; Layout::cage_wall).
constexpr double kCageGap = 0.006;
constexpr double kCagedHookY = -0.20;  // a caged stick lies on the -y side, its hook here

double cylinder(int i) {
  return kFirstLength + kStep * (i - 1);
}  // stick i, 1-based
double tool_length(double cyl) {
  return cyl + 2 * kRadius;
}  // handle to tip

// Horizontal reach beyond the region's edge of a beak tip at height z: the head is at least at
// kRegionMinZ.
double beak_reach_at(double z) {
  double dz = std::max(0.0, kRegionMinZ - z);
  return std::sqrt(kBeak * kBeak - dz * dz);
}
// The plugin's reach bound for a tool of `length` (geometry::Steps::connectable_bound): a hook
// within kBeak + length + kContactSlack of the region box, as a distance along x from its edge
// for a hook at height z (straight ahead, within the box's y range).
double bound_reach_at(double length, double z) {
  double r = kBeak + length + kContactSlack, dz = std::max(0.0, kRegionMinZ - z);
  return std::sqrt(r * r - dz * dz);
}

constexpr double kHookZ = kLieZ + kRadius;  // a lying stick's hook: the top of its tip end
constexpr double kMeatHookZ = kMeatZ + kMeatRadius;

// Where rung i (2..k) lies: x of its axis. Stick i-1's tip reaches it kInside short of its full
// reach.
double rung_x(int i) {
  return kRegionMaxX + beak_reach_at(kHookZ) + tool_length(cylinder(i - 1)) - kInside;
}

struct Box {
  std::string name;
  double min[3], max[3];
};

// A closed cage (four walls and a lid, `wall` thick) around a stick lying along y at x, from y0
// to y1.
void cage(std::vector<Box>& out, const std::string& name, double x, double y0, double y1,
          double wall) {
  double in = kRadius + kCageGap, outer = in + wall;
  double top = kLieZ + kRadius + kCageGap;
  double xs[2] = {x - outer, x + outer}, ys[2] = {y0 - kCageGap - wall, y1 + kCageGap + wall};
  out.push_back({name + "-wall-near", {xs[0], ys[0], kTableTop}, {x - in, ys[1], top + wall}});
  out.push_back({name + "-wall-far", {x + in, ys[0], kTableTop}, {xs[1], ys[1], top + wall}});
  out.push_back(
      {name + "-wall-left", {xs[0], ys[0], kTableTop}, {xs[1], y0 - kCageGap, top + wall}});
  out.push_back(
      {name + "-wall-right", {xs[0], y1 + kCageGap, kTableTop}, {xs[1], ys[1], top + wall}});
  out.push_back({name + "-lid", {xs[0], ys[0], top}, {xs[1], ys[1], top + wall}});
}
// A stick lying along y (yaw +pi/2: its tip, and hook, at the +y end), its hook at (x, y_hook).
double caged_centre_y(double cyl, double y_hook) {
  return y_hook - cyl / 2;
}

struct Stick {
  std::string name;
  double cyl;        // cylinder length
  double x, y, yaw;  // pose of the centre (z = kLieZ)
  bool tip_hook;     // the hook on top of the tip end (else the default, the middle)
  std::string comment;
};

struct World {
  std::vector<Stick> sticks;
  double meat_x = 0;
  std::vector<Box> boxes;  // table, floor, cages
  double region_max_y = 0.15;
  double table_min_y = -0.2, table_max_y = 0.2, table_max_x = 0.6;
};

std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

World build(const Layout& L) {
  World w;
  const int k = L.sticks;
  const double pi = std::acos(-1.0);
  w.sticks.push_back({"stick-1", cylinder(1), kStick1HandleX + tool_length(cylinder(1)) / 2,
                      kStick1Y, 0, true, "along x, its handle within beak reach"});
  double far_x = kRegionMaxX;
  for (int i = 2; i <= k; ++i) {
    double c = cylinder(i);
    // Along y (yaw -pi/2: the body's +x, its tip, points to -y), the hook (top of the tip end,
    // body (c/2, 0, r)) at y = 0, the handle at y = c + r.
    w.sticks.push_back({"stick-" + std::to_string(i), c, rung_x(i), c / 2, -pi / 2, true,
                        "across the table, its hook at its tip end (y = 0)"});
    far_x = rung_x(i);
  }
  double reach_k = beak_reach_at(kMeatHookZ) + tool_length(cylinder(k));
  w.meat_x = kRegionMaxX + reach_k - kInside;
  if (L.variant == Variant::kTooShort)
    w.meat_x = kRegionMaxX + bound_reach_at(tool_length(cylinder(k)), kMeatHookZ) + 3 * kBeyond;
  far_x = w.meat_x;
  double min_y = kRegionMinY, max_y = 0;
  for (const Stick& s : w.sticks) max_y = std::max(max_y, s.y + s.cyl / 2 + kRadius);
  if (L.variant == Variant::kDistractor) {
    // A long stick beyond every reach, at the far end.
    double c = cylinder(k) + 2 * kStep;
    double x = w.meat_x + 0.04;
    w.sticks.push_back({"far-stick", c, x, c / 2, -pi / 2, true,
                        "the longest, beyond every reach (a distractor)"});
    far_x = x;
    max_y = std::max(max_y, c + 2 * kRadius);
    // A stick that would reach the meat at once, within stick 1's reach, shut in a cage.
    double cc = cylinder(k) + kStep;
    double cx = rung_x(2), cy = caged_centre_y(cc, kCagedHookY);
    w.sticks.push_back({"caged-stick", cc, cx, cy, pi / 2, true,
                        "long enough for the meat, within stick 1's reach, shut in a cage"});
    cage(w.boxes, "cage", cx, cy - cc / 2 - kRadius, cy + cc / 2 + kRadius, L.cage_wall);
    min_y = std::min(min_y, cy - cc / 2 - kRadius - kCageGap - L.cage_wall);
  }
  if (L.variant == Variant::kWall) {
    // Stick b leaves the ladder for the -y side, where its hook is as far out as its rung's
    // would be, shut in a cage.
    int b = L.blocked ? L.blocked : k;
    Stick& s = w.sticks[b - 1];
    s.y = caged_centre_y(s.cyl, kCagedHookY);
    s.yaw = pi / 2;
    s.comment = "as far out as its rung, but shut in a cage";
    cage(w.boxes, "cage", s.x, s.y - s.cyl / 2 - kRadius, s.y + s.cyl / 2 + kRadius, L.cage_wall);
    min_y = std::min(min_y, s.y - s.cyl / 2 - kRadius - kCageGap - L.cage_wall);
  }
  // The region reaches out along the edge as far as a dragged chain needs: the handle of stick
  // i+1 hanging on stick i's tip lies sqrt(D^2 + a^2) from the head (D: head to stick i's tip,
  // a: hook to handle), and must come within beak reach.
  double need = 0.15;
  for (int i = 2; i <= k; ++i) {
    double d = kBeak + tool_length(cylinder(i - 1)), a = cylinder(i) + kRadius;
    need = std::max(need, std::sqrt(d * d + a * a) + 0.05);
  }
  need = std::max(need, kBeak + tool_length(cylinder(k)) + 0.05);  // the meat
  w.region_max_y = need;
  w.table_min_y = min_y - 0.05;
  w.table_max_y = std::max(max_y, need) + 0.1;
  w.table_max_x = far_x + 0.08;
  w.boxes.insert(
      w.boxes.begin(),
      {{"table",
        {kTableMinX, w.table_min_y, kTableBottom},
        {w.table_max_x, w.table_max_y, kTableTop}},
       {"floor", {-0.4, w.table_min_y, kFloorTop - 0.01}, {kTableMinX, w.table_max_y, kFloorTop}}});
  return w;
}

bool pddl_name(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

}  // namespace

const char* variant_name(Variant v) {
  switch (v) {
    case Variant::kChain:
      return "chain";
    case Variant::kDistractor:
      return "distractor";
    case Variant::kTooShort:
      return "too-short";
    case Variant::kWall:
      return "wall";
  }
  return "?";
}

bool parse_variant(const std::string& text, Variant& out) {
  for (Variant v : {Variant::kChain, Variant::kDistractor, Variant::kTooShort, Variant::kWall}) {
    if (text == variant_name(v)) {
      out = v;
      return true;
    }
  }
  return false;
}

std::string check(const Layout& L) {
  if (L.sticks < 1 || L.sticks > kMaxSticks)
    return "the number of sticks must be 1 to " + std::to_string(kMaxSticks) + ", not " +
           std::to_string(L.sticks);
  if (L.variant == Variant::kWall) {
    if (L.sticks < 2) return "the wall variant needs at least 2 sticks (stick 1 is never caged)";
    if (L.blocked != 0 && (L.blocked < 2 || L.blocked > L.sticks))
      return "the caged stick must be one of 2 to " + std::to_string(L.sticks) + ", not " +
             std::to_string(L.blocked);
  } else if (L.blocked != 0) {
    return "a caged stick (--blocked) belongs to the wall variant only";
  }
  if (!(L.cage_wall >= kResolution && L.cage_wall <= 0.1))
    return "the cage wall must be 0.005 to 0.1 m thick (a voxel at least)";
  if (!L.name.empty() && !pddl_name(L.name))
    return "the problem name '" + L.name +
           "' is no PDDL name (a letter, then letters, digits, '-' or '_')";
  return "";
}

std::string problem_name(const Layout& L) {
  if (!L.name.empty()) return L.name;
  std::string k = std::to_string(L.sticks);
  switch (L.variant) {
    case Variant::kChain:
      return "chain-" + k;
    case Variant::kDistractor:
      return "chain-" + k + "-distractor";
    case Variant::kTooShort:
      return "too-short-" + k;
    case Variant::kWall:
      return "wall-" + k + "-" + std::to_string(L.blocked ? L.blocked : L.sticks);
  }
  return "chain";
}

std::string world_yaml(const Layout& L) {
  World w = build(L);
  std::string out;
  const std::string k = std::to_string(L.sticks);
  out += "# " + problem_name(L) + ": a chain of " + k + (L.sticks == 1 ? " stick" : " sticks") +
         " for domains/betty.\n"
         "# Written by tools/chain_world (the layout: tools/chain_layout.h; the scenarios:\n"
         "# docs/tool-use.md). A crow at the near edge of a table, its head anywhere in a strip "
         "along the\n# edge; stick i, held, reaches stick i+1's hook and not stick i+2's, stick " +
         k +
         " the meat.\n# Units: metres and radians; sizes are assumed; gravity is ignored, as in "
         "the seed.\n";
  switch (L.variant) {
    case Variant::kChain:
      break;
    case Variant::kDistractor:
      out +=
          "# Distractors: far-stick lies beyond every reach; caged-stick would reach the meat "
          "at once and lies\n# within stick 1's reach, but in a closed cage.\n";
      break;
    case Variant::kTooShort:
      out += "# Unsolvable: the meat lies beyond stick " + k +
             "'s reach (and the plugin's reach bound).\n";
      break;
    case Variant::kWall:
      out += "# Unsolvable: stick " + std::to_string(L.blocked ? L.blocked : L.sticks) +
             " lies in a closed cage, walls and lid " + fmt("%g", L.cage_wall * 1000) +
             " mm thick, so the chain breaks there.\n";
      break;
  }
  out += "notes: " + problem_name(L) + " (tools/chain_world " + std::to_string(L.sticks) +
         " --variant " + variant_name(L.variant) +
         (L.blocked ? " --blocked " + std::to_string(L.blocked) : std::string()) +
         (L.cage_wall != Layout{}.cage_wall ? fmt(" --cage-wall %g", L.cage_wall) : std::string()) +
         ")\n";
  out += "tolerances: {contact: 0.001}\n";
  out += "environment:\n";
  out += fmt("  resolution: %g\n", kResolution);
  out += "  boxes:\n";
  for (const Box& b : w.boxes) {
    out += fmt("    - {name: %s, min: [%.4f, %.4f, %.4f], max: [%.4f, %.4f, %.4f]}\n",
               b.name.c_str(), b.min[0], b.min[1], b.min[2], b.max[0], b.max[1], b.max[2]);
  }
  out += "actor:\n  name: base\n  kind: crow\n";
  out += fmt("  head-radius: %g\n  beak-length: %g\n  beak-radius: %g\n", kHeadRadius, kBeakLength,
             kBeakRadius);
  out += "  pose: {xyz: [0.05, 0.0, 0.15]}\n";
  out += "  region:                          # the head's centre: along the near edge\n";
  out += fmt("    - {min: [%.4f, %.4f, %.4f], max: [%.4f, %.4f, %.4f]}\n", kRegionMinX, kRegionMinY,
             kRegionMinZ, kRegionMaxX, w.region_max_y, kRegionMaxZ);
  out += "bodies:\n";
  for (const Stick& s : w.sticks) {
    out += "  " + s.name + ":  # " + s.comment + "\n";
    out += fmt("    capsule: {radius: %g, length: %.4f}\n", kRadius, s.cyl);
    out += fmt("    pose: {xyz: [%.4f, %.4f, %.4f], rpy: [0, 0, %.7f]}\n", s.x, s.y, kLieZ, s.yaw);
    if (s.tip_hook) out += fmt("    frames: {hook: [%.4f, 0, %g]}\n", s.cyl / 2, kRadius);
  }
  out += "  meat:\n";
  out += fmt("    sphere: {radius: %g}\n", kMeatRadius);
  out += fmt("    pose: {xyz: [%.4f, 0.0, %.4f]}\n", w.meat_x, kMeatZ);
  return out;
}

std::string problem_pddl(const Layout& L) {
  World w = build(L);
  std::string name = problem_name(L);
  std::vector<std::string> tools, all;
  for (const Stick& s : w.sticks) tools.push_back(s.name);
  all = tools;
  all.push_back("meat");
  std::string out = "; " + name + ": written by tools/chain_world; world: " + name +
                    ".yaml\n; (the layout: tools/chain_layout.h).\n";
  out += "(define (problem " + name + ")\n  (:domain betty)\n  (:objects base";
  for (const std::string& o : all) out += " " + o;
  out += ")\n  (:init (isBase base)";
  for (const std::string& t : tools) out += "\n         (isTool " + t + ")";
  out += "\n         (freeToBind base) (freeToBeUnbound base)";
  for (const std::string& o : all)
    out +=
        "\n         (freeToBind " + o + ") (freeToBeBound " + o + ") (freeToBeUnbound " + o + ")";
  out +=
      "\n         (= (total-cost) 0))\n  (:goal (grabbed meat base))\n"
      "  (:metric minimize (total-cost)))\n";
  return out;
}

std::string summary(const Layout& L) {
  World w = build(L);
  std::string out;
  for (const Stick& s : w.sticks) {
    double len = tool_length(s.cyl);
    double hx = s.x + std::cos(s.yaw) * s.cyl / 2, hy = s.y + std::sin(s.yaw) * s.cyl / 2;
    out +=
        fmt("%-12s %.3f m handle to tip; hook at (%.3f, %.3f), %.3f m beyond the edge; held, "
            "reaches %.3f m (bound %.3f m)\n",
            s.name.c_str(), len, hx, hy, hx - kRegionMaxX, beak_reach_at(kHookZ) + len,
            bound_reach_at(len, kHookZ));
  }
  out += fmt("%-12s at (%.3f, 0.000), %.3f m beyond the edge\n", "meat", w.meat_x,
             w.meat_x - kRegionMaxX);
  return out;
}

}  // namespace betty::chain
