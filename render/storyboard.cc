#include "render/storyboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/labels.h"
#include "render/panel.h"
#include "render/silhouette.h"
#include "render/svg.h"
#include "render/voxel_views.h"

namespace betty::render {

namespace {

// The layout in px: the margins left and right of the views, a view's title above it, its tick
// labels below it, the legend at the foot, and a line of the legend's key (names with no room).
constexpr double kLeft = 56, kRight = 24, kTitle = 20, kTicks = 30, kFooter = 44, kKeyLine = 15;

// Colours of the bodies, in name order (red is kept for "held").
const char* const kPalette[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b",
                                "#e377c2", "#17becf", "#bcbd22", "#ff7f0e"};
const char* const kHeld = "#d62728";
const char* const kActorFill = "#3b3b3b";

bool moved(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  Eigen::AngleAxisd turn(a.linear().transpose() * b.linear());
  return (a.translation() - b.translation()).norm() > 5e-4 || std::abs(turn.angle()) > 0.01;
}

// --- the actor ---------------------------------------------------------------------------------

// The actor's head and beak at a pose: two paths (beak first).
struct ActorShapes {
  std::string beak, head;
  Bounds2 box;
};
ActorShapes actor_shapes(const Panel& v, const ActorView& a) {
  ActorShapes s;
  if (!a.links.empty()) {
    // An arm: its link shapes, one path (the beak's empty).
    for (const BodyView& l : a.links) s.head += silhouette(v, l.shape, l.X_WB, s.box);
    return s;
  }
  s.beak = stadium(v.px(a.X_WA.translation()), v.px(a.beak_tip),
                   std::max(a.beak_radius * v.scale, 1.0), s.box);
  s.head = stadium(v.px(a.X_WA.translation()), v.px(a.X_WA.translation()), a.head_radius * v.scale,
                   s.box);
  return s;
}

std::string actor_svg(const ActorView& actor, const ActorShapes& a) {
  return "<g class=\"actor\" data-name=\"" + xml_escape(actor.name) +
         "\"><path fill=\"#1a1a1a\" d=\"" + a.beak + "\"/><path fill=\"" + kActorFill +
         "\" fill-opacity=\"0.9\" stroke=\"#000\" stroke-width=\"0.8\" d=\"" + a.head + "\"/></g>";
}

// --- the frame: grid, axes ---------------------------------------------------------------------

double nice_step(double at_least) {
  double p = std::pow(10.0, std::floor(std::log10(at_least)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= at_least) return m * p;
  return 10 * p;
}

std::string metres(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

// The grid lines across the panel (into `lines`) and their tick labels (into `labels`): vertical
// lines at multiples of `step` along x, or horizontal ones along the panel's other axis.
void grid(const Panel& v, bool vertical, double step, std::string& lines, std::string& labels) {
  const int axis = vertical ? 0 : (v.top ? 1 : 2);
  const double lo = std::ceil(v.ext.min()[axis] / step - 1e-9),
               hi = std::floor(v.ext.max()[axis] / step + 1e-9);
  for (double k = lo; k <= hi; ++k) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p[axis] = k * step;
    if (vertical) {
      double x = v.px(p).x();
      lines += "<line x1=\"" + num(x) + "\" y1=\"" + num(v.y0) + "\" x2=\"" + num(x) + "\" y2=\"" +
               num(v.y0 + v.height) + "\"/>";
      labels += "<text x=\"" + num(x) + "\" y=\"" + num(v.y0 + v.height + 14) +
                "\" text-anchor=\"middle\">" + metres(k * step) + "</text>";
    } else {
      double y = v.px(p).y();
      lines += "<line x1=\"" + num(v.x0) + "\" y1=\"" + num(y) + "\" x2=\"" + num(v.x0 + v.width) +
               "\" y2=\"" + num(y) + "\"/>";
      labels += "<text x=\"" + num(v.x0 - 5) + "\" y=\"" + num(y + 4) + "\" text-anchor=\"end\">" +
                metres(k * step) + "</text>";
    }
  }
}

// The panel's frame, grid and axis labels.
std::string frame(const Panel& v) {
  std::string out = "<g class=\"grid\" stroke=\"#e6e6e6\" stroke-width=\"1\">";
  std::string labels;
  const double step = nice_step(70 / v.scale);
  grid(v, true, step, out, labels);
  grid(v, false, step, out, labels);
  out += "</g><rect class=\"frame\" x=\"" + num(v.x0) + "\" y=\"" + num(v.y0) + "\" width=\"" +
         num(v.width) + "\" height=\"" + num(v.height) +
         "\" fill=\"none\" stroke=\"#999\" stroke-width=\"1\"/>";
  out += "<g class=\"axis\" fill=\"#777\" font-size=\"10\">" + labels + "<text x=\"" +
         num(v.x0 + v.width) + "\" y=\"" + num(v.y0 + v.height + 26) +
         "\" text-anchor=\"end\">x (m)</text><text x=\"" + num(v.x0 - 5) + "\" y=\"" +
         num(v.y0 - 4) + "\" text-anchor=\"end\">" + (v.top ? "y (m)" : "z (m)") + "</text></g>";
  return out;
}

// --- the environment and the actor's region ----------------------------------------------------

// Shades of the environment: top view light (high) to dark (low); side view dark (near) to light
// (far).
std::string shade(bool top, int level, int levels) {
  double t = levels > 1 ? static_cast<double>(level) / (levels - 1) : 1.0;
  if (!top) t = 1 - t;
  // From a dark brown-grey to a light sand.
  const double lo[3] = {120, 106, 90}, hi[3] = {222, 210, 190};
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(lo[0] + t * (hi[0] - lo[0])),
                static_cast<int>(lo[1] + t * (hi[1] - lo[1])),
                static_cast<int>(lo[2] + t * (hi[2] - lo[2])));
  return b;
}

// One raster rectangle as path data, in absolute coordinates: neighbours round their shared edge
// alike, leaving no seam.
std::string raster_rect(const Panel& v, double res, const ViewRaster::Rect& q) {
  Eigen::Vector3d a, b;
  if (v.top) {
    a = {q.u0 * res, q.v1 * res, 0};
    b = {q.u1 * res, q.v0 * res, 0};
  } else {
    a = {q.u0 * res, 0, q.v1 * res};
    b = {q.u1 * res, 0, q.v0 * res};
  }
  Eigen::Vector2d pa = v.px(a), pb = v.px(b);
  std::string x0 = num(pa.x()), x1 = num(pb.x());
  return "M" + x0 + " " + num(pa.y()) + "H" + x1 + "V" + num(pb.y()) + "H" + x0 + "Z";
}

// The environment of one panel: one path per shade of merged rectangles.
std::string environment_svg(const Panel& v, const Environment& env, const ViewRaster& r) {
  std::string out = "<g class=\"environment\" shape-rendering=\"crispEdges\">";
  for (size_t i = 0; i < r.rects.size();) {
    const int level = r.rects[i].level;
    std::string d;
    for (; i < r.rects.size() && r.rects[i].level == level; ++i)
      d += raster_rect(v, env.resolution, r.rects[i]);
    out += "<path fill=\"" + shade(v.top, level, r.levels) + "\" d=\"" + d + "\"/>";
  }
  return out + "</g>";
}

std::string region_svg(const Panel& v, const std::vector<Eigen::AlignedBox3d>& region) {
  std::string out =
      "<g class=\"region\" fill=\"#4a7ab5\" fill-opacity=\"0.06\" stroke=\"#4a7ab5\" "
      "stroke-width=\"1\" stroke-dasharray=\"5 3\">";
  for (const Eigen::AlignedBox3d& b : region) {
    Eigen::Vector2d p = v.px({b.min().x(), b.max().y(), b.max().z()});
    Eigen::Vector2d q = v.px({b.max().x(), b.min().y(), b.min().z()});
    out += "<rect x=\"" + num(p.x()) + "\" y=\"" + num(p.y()) + "\" width=\"" + num(q.x() - p.x()) +
           "\" height=\"" + num(q.y() - p.y()) + "\"/>";
  }
  return out + "</g>";
}

// --- the step's motion -------------------------------------------------------------------------

struct Motion {
  std::vector<const WorldView*> worlds;  // before, the trajectory's, after; empty: final picture
};

std::string arrow(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const char* colour) {
  if ((b - a).norm() < 4) return "";
  return "<line class=\"arrow\" x1=\"" + num(a.x()) + "\" y1=\"" + num(a.y()) + "\" x2=\"" +
         num(b.x()) + "\" y2=\"" + num(b.y()) + "\" stroke=\"" + colour +
         "\" stroke-width=\"1.5\" marker-end=\"url(#arrow)\"/>";
}

std::string polyline(const std::vector<Eigen::Vector2d>& p, const char* colour) {
  std::string d;
  for (size_t i = 0; i < p.size(); ++i) d += (i ? " " : "") + pt(p[i]);
  return "<polyline class=\"trace\" points=\"" + d + "\" fill=\"none\" stroke=\"" + colour +
         "\" stroke-width=\"1.5\" marker-end=\"url(#arrow)\"/>";
}

// The motion of one thing: its poses along the trajectory swept (faint), its pose after the step
// dashed, and an arrow (or, along a trajectory, a trace) from centre to centre. `pose_of(world)`
// is the thing's pose, `path_of(world)` its silhouette there.
template <typename PoseOf, typename PathOf>
std::string sweep_svg(const Panel& v, const Motion& motion, PoseOf pose_of, PathOf path_of,
                      const char* colour) {
  std::string out;
  std::vector<Eigen::Vector2d> centres;
  for (size_t k = 0; k < motion.worlds.size(); ++k) {
    const WorldView& m = *motion.worlds[k];
    centres.push_back(v.px(pose_of(m).translation()));
    if (k > 0 && k + 1 < motion.worlds.size())
      out += "<path class=\"swept\" fill=\"" + std::string(colour) +
             "\" fill-opacity=\"0.12\" stroke=\"none\" d=\"" + path_of(m) + "\"/>";
  }
  out += "<path class=\"after\" fill=\"none\" stroke=\"" + std::string(colour) +
         "\" stroke-width=\"1.3\" stroke-dasharray=\"4 3\" d=\"" + path_of(*motion.worlds.back()) +
         "\"/>";
  if (motion.worlds.size() > 2) return out + polyline(centres, colour);
  return out + arrow(centres.front(), centres.back(), colour);
}

// What the step moves, drawn first (under everything): every body that moves, then the actor.
std::string motion_svg(const Panel& v, const WorldView& w, const Motion& motion) {
  std::string out = "<g class=\"motion\">";
  if (motion.worlds.size() < 2) return out + "</g>";
  const WorldView& after = *motion.worlds.back();
  for (size_t b = 0; b < w.bodies.size(); ++b) {
    if (!moved(w.bodies[b].X_WB, after.bodies[b].X_WB)) continue;
    out += sweep_svg(
        v, motion, [b](const WorldView& m) -> const Eigen::Isometry3d& { return m.bodies[b].X_WB; },
        [&](const WorldView& m) {
          Bounds2 ignore;
          return silhouette(v, m.bodies[b].shape, m.bodies[b].X_WB, ignore);
        },
        kPalette[b % 8]);
  }
  if (moved(w.actor.X_WA, after.actor.X_WA)) {
    out += sweep_svg(
        v, motion, [](const WorldView& m) -> const Eigen::Isometry3d& { return m.actor.X_WA; },
        [&](const WorldView& m) {
          ActorShapes s = actor_shapes(v, m.actor);
          return s.beak + s.head;
        },
        "#555555");
  }
  return out + "</g>";
}

// --- the bodies --------------------------------------------------------------------------------

// Where a held body is held: its handle in the beak, its hook on another tool (a red dot).
std::string grip_svg(const Panel& v, const BodyView& body, const std::string& actor) {
  auto f = body.frames.find(body.held_by == actor ? "handle" : "hook");
  if (f == body.frames.end()) return "";
  Eigen::Vector2d p = v.px(body.X_WB * f->second);
  return "<circle class=\"grip\" cx=\"" + num(p.x()) + "\" cy=\"" + num(p.y()) +
         "\" r=\"3\" fill=\"" + kHeld + "\" stroke=\"#fff\" stroke-width=\"0.8\"/>";
}

// One body in its pose, outlined in red where it is held; `box` grows by its px bounds.
std::string body_svg(const Panel& v, const BodyView& body, const char* colour,
                     const std::string& actor, Bounds2& box) {
  const bool held = !body.held_by.empty();
  std::string d = silhouette(v, body.shape, body.X_WB, box);
  std::string g = "<g class=\"body" + std::string(held ? " held" : "") + "\" data-name=\"" +
                  xml_escape(body.name) + "\"><path fill=\"" + colour +
                  "\" fill-opacity=\"0.85\" stroke=\"" + (held ? kHeld : "#222") +
                  "\" stroke-width=\"" + (held ? "2" : "0.8") + "\" d=\"" + d + "\"/>";
  if (held) g += grip_svg(v, body, actor);
  return g + "</g>";
}

// The px bounds of what a panel draws of the world, for the labels to keep clear of.
struct Drawn {
  std::vector<Bounds2> bodies;  // in the world's order
  Bounds2 actor;
};

// The bodies, free ones first, then the actor, then what is held (over the beak).
std::string bodies_svg(const Panel& v, const WorldView& w, Drawn& drawn) {
  std::string free = "<g class=\"bodies\">", held;
  drawn.bodies.assign(w.bodies.size(), Bounds2());
  for (size_t b = 0; b < w.bodies.size(); ++b) {
    const BodyView& body = w.bodies[b];
    (body.held_by.empty() ? free : held) +=
        body_svg(v, body, kPalette[b % 8], w.actor.name, drawn.bodies[b]);
  }
  ActorShapes a = actor_shapes(v, w.actor);
  drawn.actor = a.box;
  return free + actor_svg(w.actor, a) + held + "</g>";
}

// --- the labels --------------------------------------------------------------------------------

// Where a named environment box's label goes: in the top view just inside its near (lower) edge,
// in the side view just below it.
Bounds2 environment_label_spot(const Panel& v, const Environment::Label& l) {
  Bounds2 b;
  b.add(v.px(l.box.min()));
  b.add(v.px(l.box.max()));
  Eigen::Vector2d c = b.centre();
  Bounds2 spot;
  spot.add(v.top ? Eigen::Vector2d(c.x(), b.y1 - 10) : Eigen::Vector2d(c.x(), b.y1 + 2));
  return spot;
}

// Labels: the environment's, the actor, then the bodies in the world's order (the actor and the
// bodies placed first). The names with no room go into `unplaced`, for the legend.
std::string labels_svg(const Panel& v, const WorldPlan& plan, const WorldView& w,
                       const Drawn& drawn, std::vector<std::string>& unplaced) {
  std::vector<Bounds2> things = drawn.bodies;
  things.push_back(drawn.actor);
  Bounds2 area;
  area.x0 = 0;
  area.x1 = v.x0 + v.width + kRight;
  area.y0 = v.y0 - kTitle;
  area.y1 = v.y0 + v.height + kTicks;
  Labels labels(area, things);
  for (const Environment::Label& l : plan.environment.labels)
    labels.add(l.name, environment_label_spot(v, l), "#6b5a45", {.italic = true});
  labels.add(w.actor.name, drawn.actor, "#222", {.first = true});
  for (size_t b = 0; b < w.bodies.size(); ++b) {
    const BodyView& body = w.bodies[b];
    std::string text = body.name + (body.held_by.empty() ? "" : " (held by " + body.held_by + ")");
    labels.add(text, drawn.bodies[b], body.held_by.empty() ? "#222" : kHeld, {.first = true});
  }
  std::string out = labels.svg();
  unplaced = labels.unplaced();
  return "<g class=\"labels\" font-size=\"12\" stroke=\"#fff\" stroke-width=\"3\" "
         "paint-order=\"stroke\" stroke-linejoin=\"round\">" +
         out + "</g>";
}

// --- one view ----------------------------------------------------------------------------------

std::string view_title(const Panel& v, const WorldView& w) {
  return "<text class=\"view-title\" x=\"" + num(v.x0) + "\" y=\"" + num(v.y0 - 6) +
         "\" font-size=\"13\" font-weight=\"bold\" fill=\"#333\">" +
         (v.top ? std::string("Top view (from above)")
                : "Side view (from -y, the " + std::string(w.actor.links.empty() ? "crow" : "arm") +
                      "'s right)") +
         "</text>";
}

// One panel of one picture, bottom up: title, frame, environment, region, the motion, the bodies
// and the actor, the labels (the names with no room into `unplaced`).
std::string panel_svg(const Panel& v, const WorldPlan& plan, const WorldView& w,
                      const Motion& motion, const std::string& environment,
                      std::vector<std::string>& unplaced) {
  std::string out = std::string("<g id=\"") + v.id() + "\" class=\"view\">";
  out += view_title(v, w) + frame(v) + environment + region_svg(v, plan.region);
  out += motion_svg(v, w, motion);
  Drawn drawn;
  out += bodies_svg(v, w, drawn);
  out += labels_svg(v, plan, w, drawn, unplaced);
  return out + "</g>";
}

// --- the caption -------------------------------------------------------------------------------

std::string holds_text(const WorldView& w) {
  std::string out;
  auto holds = [&](const std::string& holder) {
    std::vector<std::string> held;
    for (const BodyView& b : w.bodies)
      if (b.held_by == holder) held.push_back(b.name);
    if (held.empty()) return;
    if (!out.empty()) out += "; ";
    out += holder + " holds ";
    for (size_t i = 0; i < held.size(); ++i) out += (i ? ", " : "") + held[i];
  };
  holds(w.actor.name);
  for (const BodyView& b : w.bodies) holds(b.name);
  return out.empty() ? "Nothing is held." : out + ".";
}

std::string motion_text(const WorldView& a, const WorldView& b) {
  std::vector<std::string> parts;
  auto add = [&](const std::string& name, const Eigen::Isometry3d& x, const Eigen::Isometry3d& y) {
    if (!moved(x, y)) return;
    char t[96];
    double mm = (x.translation() - y.translation()).norm() * 1000;
    double deg =
        std::abs(Eigen::AngleAxisd(x.linear().transpose() * y.linear()).angle()) * 180 / M_PI;
    if (deg >= 1) {
      std::snprintf(t, sizeof t, " %.0f mm, turning %.0f deg", mm, deg);
    } else {
      std::snprintf(t, sizeof t, " %.0f mm", mm);
    }
    parts.push_back(name + t);
  };
  add(a.actor.name, a.actor.X_WA, b.actor.X_WA);
  for (size_t i = 0; i < a.bodies.size(); ++i)
    add(a.bodies[i].name, a.bodies[i].X_WB, b.bodies[i].X_WB);
  if (parts.empty()) return "The step moves nothing.";
  std::string out = "The step moves ";
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? "; " : "") + parts[i];
  return out + " (dashed: after the step).";
}

// What a step's caption says after who holds what: what it moves, its trajectory, what blocks
// its motion.
std::string step_text(const WorldPlan& plan, size_t k) {
  const Step& step = plan.steps[k];
  std::string out = motion_text(step.before, plan.world(k + 1));
  if (!step.trajectory.empty())
    out += " Swept along its trajectory of " + std::to_string(step.trajectory.size()) +
           " waypoint(s).";
  if (!step.blocked.empty()) {
    // The first path's block is enough for a caption ("PLUGIN: no collision-free motion
    // found: straight, A passes through B ...; optimised, ...").
    std::string why = step.blocked;
    if (size_t cut = why.find(';'); cut != std::string::npos) why = why.substr(0, cut);
    if (size_t at = why.find("found: "); at != std::string::npos) why = why.substr(at + 7);
    out += " No collision-free motion found (" + why + "): the plan holds at its poses only.";
  }
  return out;
}

// Greedy word wrap at `width` characters.
std::vector<std::string> wrap(const std::string& text, size_t width) {
  std::vector<std::string> lines;
  std::string line;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find(' ', start);
    std::string word =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// A picture's caption, wrapped: its title (bold) and the lines below it.
struct Caption {
  std::vector<std::string> title, lines;
};

// Picture k's file name and caption (k = n: the final world), and its wrapped text.
Caption name_and_caption(const WorldPlan& plan, size_t k, const StoryboardOptions& o,
                         Picture& pic) {
  const size_t n = plan.steps.size();
  std::string detail;
  if (k < n) {
    const size_t digits = std::max<size_t>(2, std::to_string(n).size());
    std::string number = std::to_string(k + 1);
    pic.file =
        "step-" + std::string(digits - std::min(digits, number.size()), '0') + number + ".svg";
    pic.caption =
        "Step " + std::to_string(k + 1) + " of " + std::to_string(n) + ": " + plan.steps[k].action;
    detail = step_text(plan, k);
  } else {
    pic.file = "final.svg";
    pic.caption = "The final world, after step " + std::to_string(n) + " of " + std::to_string(n) +
                  ": " + plan.final_caption;
    detail = "Plan cost " + std::to_string(plan.cost) + ".";
  }
  Caption c;
  const size_t chars = static_cast<size_t>((o.width - kLeft - kRight) / 7.3);
  c.title = wrap(pic.caption, static_cast<size_t>((o.width - kLeft - kRight) / 10.8));
  c.lines = wrap(holds_text(plan.world(k)), chars);
  for (const std::string& l : wrap(detail, chars)) c.lines.push_back(l);
  return c;
}

std::string caption_svg(const Caption& c) {
  std::string out = "<g id=\"caption\">";
  double y = 8;
  for (const std::string& l : c.title) {
    y += 22;
    out += "<text class=\"caption\" x=\"" + num(kLeft) + "\" y=\"" + num(y) +
           "\" font-size=\"18\" font-weight=\"bold\" fill=\"#111\">" + xml_escape(l) + "</text>";
  }
  y += 2;
  for (const std::string& l : c.lines) {
    y += 18;
    out += "<text x=\"" + num(kLeft) + "\" y=\"" + num(y) + "\" font-size=\"13\" fill=\"#333\">" +
           xml_escape(l) + "</text>";
  }
  return out + "</g>\n";
}

// --- the layout, one for all pictures ----------------------------------------------------------

struct Layout {
  Panel top, side;
  double height = 0;  // px, the whole picture
};

// One frame for every picture, so that they compare at a glance: the plan's extent, padded, on
// one scale for both views, the top view under the tallest caption and the side view below it.
Layout layout(const WorldPlan& plan, const StoryboardOptions& o, double caption_h) {
  Eigen::AlignedBox3d ext = plan.extent();
  if (ext.isEmpty()) ext = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  double pad = std::max(0.01, 0.03 * ext.sizes().maxCoeff());
  ext.min().array() -= pad;
  ext.max().array() += pad;
  const double draw_w = o.width - kLeft - kRight;
  Eigen::Vector3d size = ext.sizes();
  // The width fills the picture unless that makes it too tall.
  double scale = std::min(draw_w / size.x(), 1300.0 / std::max(size.y() + size.z(), 1e-9));
  Layout l;
  l.top.top = true;
  l.side.top = false;
  for (Panel* p : {&l.top, &l.side}) {
    p->scale = scale;
    p->ext = ext;
    p->x0 = kLeft;
    p->width = size.x() * scale;
  }
  l.top.y0 = caption_h + kTitle;
  l.top.height = size.y() * scale;
  l.side.y0 = l.top.y0 + l.top.height + kTicks + kTitle;
  l.side.height = size.z() * scale;
  l.height = l.side.y0 + l.side.height + kTicks + kFooter;
  return l;
}

// The environment of both views, drawn once for all pictures, and the legend's line about it.
struct EnvironmentViews {
  std::string top, side, text;
};

EnvironmentViews environment_views(const Environment& env, const Layout& l,
                                   const StoryboardOptions& o) {
  EnvironmentViews out;
  if (env.empty()) {
    out.text = "No environment.";
    return out;
  }
  const int cells = std::max(1, std::min(o.max_cells, static_cast<int>(o.width - kLeft - kRight)));
  ViewRaster rt = view_raster(env, ViewRaster::Axis::kTop, cells, o.levels);
  ViewRaster rs = view_raster(env, ViewRaster::Axis::kSide, cells, o.levels);
  out.top = environment_svg(l.top, env, rt);
  out.side = environment_svg(l.side, env, rs);
  char t[320];
  std::snprintf(t, sizeof t,
                "Environment: %zu voxel leaves of %.3g mm (%s) in %zu + %zu rectangles; "
                "shades: height (%.3g to %.3g m) from above, nearness from the side.",
                env.leaves.size(), env.resolution * 1000, env.source.c_str(), rt.rects.size(),
                rs.rects.size(), rt.depth_lo * env.resolution, rt.depth_hi * env.resolution);
  out.text = t;
  return out;
}

// --- one picture -------------------------------------------------------------------------------

std::string svg_head(const StoryboardOptions& o, double height, const std::string& caption) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\"" +
         num(o.width) + "\" height=\"" + num(height) + "\" viewBox=\"0 0 " + num(o.width) + " " +
         num(height) + "\" font-family=\"DejaVu Sans, Verdana, sans-serif\">\n<title>" +
         xml_escape(caption) +
         "</title>\n<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" "
         "markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0 0L10 "
         "5L0 10z\" fill=\"context-stroke\"/></marker></defs>\n<rect width=\"100%\" "
         "height=\"100%\" fill=\"#fff\"/>\n";
}

// The legend at the foot: the names no view had room for (lines of the key, `key_lines` for
// every picture of the plan, so that all share one frame), the environment, what the marks mean.
std::string legend_svg(const WorldView& w, double height, const std::string& environment,
                       const std::vector<std::string>& key, size_t key_lines) {
  std::string out = "<g id=\"legend\" font-size=\"11\" fill=\"#555\">";
  for (size_t i = 0; i < key.size(); ++i)
    out += "<text class=\"key\" x=\"" + num(kLeft) + "\" y=\"" +
           num(height - 24 - kKeyLine * static_cast<double>(key_lines - i)) +
           "\" fill=\"#6b5a45\">" + xml_escape(key[i]) + "</text>";
  return out + "<text x=\"" + num(kLeft) + "\" y=\"" + num(height - 24) + "\">" +
         xml_escape(environment) + "</text><text x=\"" + num(kLeft) + "\" y=\"" + num(height - 9) +
         "\">Dashed blue: where the " + (w.actor.links.empty() ? "head" : "hand") +
         " may be. Red outline and dot: held, and where. "
         "Dashed: the pose after the step; arrow: the move of its centre.</text></g>\n";
}

// The worlds picture k's motion passes through: none for the final world.
Motion motion_of(const WorldPlan& plan, size_t k) {
  Motion motion;
  if (k < plan.steps.size()) {
    motion.worlds.push_back(&plan.steps[k].before);
    for (const WorldView& t : plan.steps[k].trajectory) motion.worlds.push_back(&t);
    motion.worlds.push_back(&plan.world(k + 1));
  }
  return motion;
}

// The two views of picture k, and the legend's key: the names they had no room for, wrapped.
struct Views {
  std::string top, side;
  std::vector<std::string> key;
};

Views views_of(const WorldPlan& plan, size_t k, const Layout& l, const EnvironmentViews& env,
               const StoryboardOptions& o) {
  const WorldView& w = plan.world(k);
  const Motion motion = motion_of(plan, k);
  Views out;
  std::vector<std::string> top, side;
  out.top = panel_svg(l.top, plan, w, motion, env.top, top);
  out.side = panel_svg(l.side, plan, w, motion, env.side, side);
  const size_t chars = static_cast<size_t>((o.width - kLeft - kRight) / (11 * 7.0 / 12));
  for (auto [view, names] : {std::pair{"Top view", &top}, {"Side view", &side}}) {
    if (names->empty()) continue;
    std::string text = std::string(view) + ", no room for the labels of ";
    for (size_t i = 0; i < names->size(); ++i) text += (i ? ", " : "") + (*names)[i];
    for (const std::string& line : wrap(text + ".", chars)) out.key.push_back(line);
  }
  return out;
}

std::string picture_svg(const WorldPlan& plan, size_t k, const Picture& pic, const Caption& c,
                        const Views& views, double height, size_t key_lines,
                        const EnvironmentViews& env, const StoryboardOptions& o) {
  return svg_head(o, height, pic.caption) + caption_svg(c) + views.top + "\n" + views.side + "\n" +
         legend_svg(plan.world(k), height, env.text, views.key, key_lines) + "</svg>\n";
}

}  // namespace

std::vector<Picture> storyboard(const WorldPlan& plan, const StoryboardOptions& o) {
  // The captions first: the tallest sets the layout, one for all pictures.
  const size_t n = plan.steps.size();
  std::vector<Picture> out(n + 1);
  std::vector<Caption> captions(n + 1);
  size_t title_lines = 1, small_lines = 1;
  for (size_t k = 0; k <= n; ++k) {
    captions[k] = name_and_caption(plan, k, o, out[k]);
    title_lines = std::max(title_lines, captions[k].title.size());
    small_lines = std::max(small_lines, captions[k].lines.size());
  }
  const Layout l = layout(plan, o, 14 + 22.0 * title_lines + 18.0 * small_lines);
  const EnvironmentViews env = environment_views(plan.environment, l, o);
  // The views next: the longest key below them sets the height, one for all pictures.
  std::vector<Views> views(n + 1);
  size_t key_lines = 0;
  for (size_t k = 0; k <= n; ++k) {
    views[k] = views_of(plan, k, l, env, o);
    key_lines = std::max(key_lines, views[k].key.size());
  }
  const double height = l.height + kKeyLine * static_cast<double>(key_lines);
  for (size_t k = 0; k <= n; ++k)
    out[k].svg = picture_svg(plan, k, out[k], captions[k], views[k], height, key_lines, env, o);
  return out;
}

}  // namespace betty::render
