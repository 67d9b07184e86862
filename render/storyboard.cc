#include "render/storyboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/svg.h"
#include "render/voxel_views.h"

namespace betty::render {

namespace {

constexpr double kLeft = 56, kRight = 24, kCaption = 78, kTitle = 20, kTicks = 30, kFooter = 44;
constexpr double kFont = 12, kCharWidth = 7.0;

// Colours of the bodies, in name order (red is kept for "held").
const char* const kPalette[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b",
                                "#e377c2", "#17becf", "#bcbd22", "#ff7f0e"};
const char* const kHeld = "#d62728";
const char* const kActorFill = "#3b3b3b";

struct Panel {
  bool top = true;
  double scale = 1;       // px per m
  double x0 = 0, y0 = 0;  // px of the drawing area's top left corner
  double width = 0, height = 0;
  Eigen::AlignedBox3d ext;  // what it shows (x and y, or x and z)

  Eigen::Vector2d px(const Eigen::Vector3d& p) const {
    return {x0 + (p.x() - ext.min().x()) * scale,
            y0 + ((top ? ext.max().y() - p.y() : ext.max().z() - p.z())) * scale};
  }
  const char* id() const { return top ? "top" : "side"; }
};

struct Bounds2 {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(const Eigen::Vector2d& p, double r = 0) {
    x0 = std::min(x0, p.x() - r);
    y0 = std::min(y0, p.y() - r);
    x1 = std::max(x1, p.x() + r);
    y1 = std::max(y1, p.y() + r);
  }
  bool overlaps(const Bounds2& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  Eigen::Vector2d centre() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
};

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// An SVG path of a capsule's silhouette: the hull of two discs of radius r (px) about a and b.
std::string stadium(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r, Bounds2& box) {
  box.add(a, r);
  box.add(b, r);
  Eigen::Vector2d d = b - a;
  std::string R = num(r);
  if (d.norm() < 0.05) {
    return "M" + num(a.x() - r) + " " + num(a.y()) + "a" + R + " " + R + " 0 1 0 " + num(2 * r) +
           " 0a" + R + " " + R + " 0 1 0 " + num(-2 * r) + " 0Z";
  }
  d.normalize();
  Eigen::Vector2d n(-d.y(), d.x());
  Eigen::Vector2d p1 = a + n * r, p2 = b + n * r, p3 = b - n * r, p4 = a - n * r;
  return "M" + pt(p1) + "L" + pt(p2) + "A" + R + " " + R + " 0 0 0 " + pt(p3) + "L" + pt(p4) + "A" +
         R + " " + R + " 0 0 0 " + pt(p1) + "Z";
}

// The silhouette of a shape at X_WB in a panel, as an SVG path; `box` grows by its px bounds.
std::string silhouette(const Panel& v, const Shape& s, const Eigen::Isometry3d& X_WB,
                       Bounds2& box) {
  switch (s.kind) {
    case Shape::Kind::kSphere:
      return stadium(v.px(X_WB.translation()), v.px(X_WB.translation()), s.radius * v.scale, box);
    case Shape::Kind::kCapsule:
      return stadium(v.px(X_WB * Eigen::Vector3d(-s.length / 2, 0, 0)),
                     v.px(X_WB * Eigen::Vector3d(s.length / 2, 0, 0)), s.radius * v.scale, box);
    default:
      break;
  }
  std::vector<Eigen::Vector2d> points;
  if (s.kind == Shape::Kind::kBox) {
    for (int c = 0; c < 8; ++c) {
      Eigen::Vector3d p((c & 1 ? 0.5 : -0.5) * s.size.x(), (c & 2 ? 0.5 : -0.5) * s.size.y(),
                        (c & 4 ? 0.5 : -0.5) * s.size.z());
      points.push_back(v.px(X_WB * p));
    }
  } else if (s.kind == Shape::Kind::kCylinder) {
    constexpr int kSides = 24;
    for (int k = 0; k < kSides; ++k) {
      double a = 2 * M_PI * k / kSides;
      for (double x : {-s.length / 2, s.length / 2})
        points.push_back(
            v.px(X_WB * Eigen::Vector3d(x, s.radius * std::cos(a), s.radius * std::sin(a))));
    }
  } else {
    for (const Eigen::Vector3d& p : s.vertices) points.push_back(v.px(X_WB * p));
  }
  std::vector<Eigen::Vector2d> hull = convex_hull(points);
  if (hull.empty()) return "";
  std::string d = "M";
  for (size_t i = 0; i < hull.size(); ++i) {
    box.add(hull[i]);
    d += (i ? "L" : "") + pt(hull[i]);
  }
  return d + "Z";
}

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

bool moved(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  Eigen::AngleAxisd turn(a.linear().transpose() * b.linear());
  return (a.translation() - b.translation()).norm() > 5e-4 || std::abs(turn.angle()) > 0.01;
}

// Labels placed where they overlap no label placed before them and, where there is room, none
// of the things drawn.
class Labels {
 public:
  Labels(const Panel& v, std::vector<Bounds2> things) : v_(v), things_(std::move(things)) {}
  // A label for something whose px bounds are `near`; returns SVG.
  std::string place(const std::string& text, const Bounds2& near, const char* colour,
                    bool italic = false) {
    double w = kCharWidth * static_cast<double>(text.size()) + 4, h = kFont + 3;
    Eigen::Vector2d c = near.centre();
    // Candidates: above, below, right, left, then farther above and below.
    std::vector<Eigen::Vector2d> at = {{c.x() - w / 2, near.y0 - 3 - h},
                                       {c.x() - w / 2, near.y1 + 3},
                                       {near.x1 + 4, c.y() - h / 2},
                                       {near.x0 - 4 - w, c.y() - h / 2}};
    for (int k = 1; k <= 10; ++k) {
      at.push_back({c.x() - w / 2, near.y0 - 3 - h - k * h});
      at.push_back({c.x() - w / 2, near.y1 + 3 + k * h});
    }
    auto candidate = [&](size_t i) {
      Bounds2 b;
      b.x0 = std::clamp(at[i].x(), 2.0, v_.x0 + v_.width + kRight - w - 2);
      b.y0 = std::clamp(at[i].y(), v_.y0 - kTitle + 2, v_.y0 + v_.height + kTicks - h);
      b.x1 = b.x0 + w;
      b.y1 = b.y0 + h;
      return b;
    };
    auto clear_of = [](const std::vector<Bounds2>& all, const Bounds2& b) {
      return std::none_of(all.begin(), all.end(), [&](const Bounds2& p) { return p.overlaps(b); });
    };
    size_t pick = at.size();
    for (size_t i = 0; i < at.size() && pick == at.size(); ++i)
      if (clear_of(placed_, candidate(i)) && clear_of(things_, candidate(i))) pick = i;
    for (size_t i = 0; i < at.size() && pick == at.size(); ++i)
      if (clear_of(placed_, candidate(i))) pick = i;
    if (pick == at.size()) pick = 0;
    Bounds2 chosen = candidate(pick);
    placed_.push_back(chosen);
    std::string out;
    Eigen::Vector2d mid = chosen.centre();
    bool adjacent = mid.x() + 1 >= near.x0 - w / 2 && mid.x() - 1 <= near.x1 + w / 2 &&
                    mid.y() >= near.y0 - 1.5 * h - 4 && mid.y() <= near.y1 + 1.5 * h + 4;
    if (!adjacent) {  // away from the thing: a leader line to it
      Eigen::Vector2d from(mid.x(), mid.y() < c.y() ? chosen.y1 : chosen.y0);
      out += "<line class=\"leader\" x1=\"" + num(from.x()) + "\" y1=\"" + num(from.y()) +
             "\" x2=\"" + num(c.x()) + "\" y2=\"" + num(c.y()) + "\" stroke=\"" + colour +
             "\" stroke-width=\"0.8\" stroke-opacity=\"0.7\"/>";
    }
    out += "<text x=\"" + num(chosen.x0 + 2) + "\" y=\"" + num(chosen.y1 - 3.5) + "\" fill=\"" +
           colour + "\"" + (italic ? " font-style=\"italic\"" : "") + ">" + xml_escape(text) +
           "</text>";
    return out;
  }

 private:
  const Panel& v_;
  std::vector<Bounds2> things_;
  std::vector<Bounds2> placed_;
};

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

// The panel's frame, grid and axis labels.
std::string frame(const Panel& v) {
  std::string out = "<g class=\"grid\" stroke=\"#e6e6e6\" stroke-width=\"1\">";
  std::string labels;
  double step = nice_step(70 / v.scale);
  double lo = std::ceil(v.ext.min().x() / step - 1e-9),
         hi = std::floor(v.ext.max().x() / step + 1e-9);
  for (double k = lo; k <= hi; ++k) {
    double x = v.px({k * step, 0, 0}).x();
    out += "<line x1=\"" + num(x) + "\" y1=\"" + num(v.y0) + "\" x2=\"" + num(x) + "\" y2=\"" +
           num(v.y0 + v.height) + "\"/>";
    labels += "<text x=\"" + num(x) + "\" y=\"" + num(v.y0 + v.height + 14) +
              "\" text-anchor=\"middle\">" + metres(k * step) + "</text>";
  }
  int axis = v.top ? 1 : 2;
  lo = std::ceil(v.ext.min()[axis] / step - 1e-9);
  hi = std::floor(v.ext.max()[axis] / step + 1e-9);
  for (double k = lo; k <= hi; ++k) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p[axis] = k * step;
    double y = v.px(p).y();
    out += "<line x1=\"" + num(v.x0) + "\" y1=\"" + num(y) + "\" x2=\"" + num(v.x0 + v.width) +
           "\" y2=\"" + num(y) + "\"/>";
    labels += "<text x=\"" + num(v.x0 - 5) + "\" y=\"" + num(y + 4) + "\" text-anchor=\"end\">" +
              metres(k * step) + "</text>";
  }
  out += "</g><rect class=\"frame\" x=\"" + num(v.x0) + "\" y=\"" + num(v.y0) + "\" width=\"" +
         num(v.width) + "\" height=\"" + num(v.height) +
         "\" fill=\"none\" stroke=\"#999\" stroke-width=\"1\"/>";
  out += "<g class=\"axis\" fill=\"#777\" font-size=\"10\">" + labels + "<text x=\"" +
         num(v.x0 + v.width) + "\" y=\"" + num(v.y0 + v.height + 26) +
         "\" text-anchor=\"end\">x (m)</text><text x=\"" + num(v.x0 - 5) + "\" y=\"" +
         num(v.y0 - 4) + "\" text-anchor=\"end\">" + (v.top ? "y (m)" : "z (m)") + "</text></g>";
  return out;
}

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

// The environment of one panel: one path per shade of merged rectangles.
std::string environment_svg(const Panel& v, const Environment& env, const ViewRaster& r) {
  std::string out = "<g class=\"environment\" shape-rendering=\"crispEdges\">";
  double res = env.resolution;
  for (size_t i = 0; i < r.rects.size();) {
    int level = r.rects[i].level;
    std::string d;
    for (; i < r.rects.size() && r.rects[i].level == level; ++i) {
      const ViewRaster::Rect& q = r.rects[i];
      Eigen::Vector3d a, b;
      if (v.top) {
        a = {q.u0 * res, q.v1 * res, 0};
        b = {q.u1 * res, q.v0 * res, 0};
      } else {
        a = {q.u0 * res, 0, q.v1 * res};
        b = {q.u1 * res, 0, q.v0 * res};
      }
      Eigen::Vector2d pa = v.px(a), pb = v.px(b);
      // Absolute coordinates: neighbours round their shared edge alike, leaving no seam.
      std::string x0 = num(pa.x()), x1 = num(pb.x());
      d += "M" + x0 + " " + num(pa.y()) + "H" + x1 + "V" + num(pb.y()) + "H" + x0 + "Z";
    }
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

// One panel of one picture.
std::string panel_svg(const Panel& v, const WorldPlan& plan, const WorldView& w,
                      const Motion& motion, const std::string& environment) {
  std::string out = std::string("<g id=\"") + v.id() + "\" class=\"view\">";
  out += "<text class=\"view-title\" x=\"" + num(v.x0) + "\" y=\"" + num(v.y0 - 6) +
         "\" font-size=\"13\" font-weight=\"bold\" fill=\"#333\">" +
         (v.top ? std::string("Top view (from above)")
                : "Side view (from -y, the " + std::string(w.actor.links.empty() ? "crow" : "arm") +
                      "'s right)") +
         "</text>";
  out += frame(v);
  out += environment;
  out += region_svg(v, plan.region);

  const bool moving = motion.worlds.size() >= 2;
  const WorldView* after = moving ? motion.worlds.back() : nullptr;
  // The motion first (under everything): swept poses along a trajectory, dashed poses after.
  std::string motion_svg = "<g class=\"motion\">";
  auto sweep = [&](auto&& pose_of, auto&& shape_path, const char* colour) {
    std::vector<Eigen::Vector2d> centres;
    for (size_t k = 0; k < motion.worlds.size(); ++k) {
      const WorldView& m = *motion.worlds[k];
      centres.push_back(v.px(pose_of(m).translation()));
      if (k > 0 && k + 1 < motion.worlds.size())
        motion_svg += "<path class=\"swept\" fill=\"" + std::string(colour) +
                      "\" fill-opacity=\"0.12\" stroke=\"none\" d=\"" + shape_path(m) + "\"/>";
    }
    motion_svg += "<path class=\"after\" fill=\"none\" stroke=\"" + std::string(colour) +
                  "\" stroke-width=\"1.3\" stroke-dasharray=\"4 3\" d=\"" +
                  shape_path(*motion.worlds.back()) + "\"/>";
    if (motion.worlds.size() > 2) {
      motion_svg += polyline(centres, colour);
    } else {
      motion_svg += arrow(centres.front(), centres.back(), colour);
    }
  };
  if (moving) {
    for (size_t b = 0; b < w.bodies.size(); ++b) {
      if (!moved(w.bodies[b].X_WB, after->bodies[b].X_WB)) continue;
      Bounds2 ignore;
      sweep([b](const WorldView& m) -> const Eigen::Isometry3d& { return m.bodies[b].X_WB; },
            [&](const WorldView& m) {
              return silhouette(v, m.bodies[b].shape, m.bodies[b].X_WB, ignore);
            },
            kPalette[b % 8]);
    }
    if (moved(w.actor.X_WA, after->actor.X_WA)) {
      sweep([](const WorldView& m) -> const Eigen::Isometry3d& { return m.actor.X_WA; },
            [&](const WorldView& m) {
              ActorShapes s = actor_shapes(v, m.actor);
              return s.beak + s.head;
            },
            "#555555");
    }
  }
  out += motion_svg + "</g>";

  // The bodies, free ones first, then the actor, then what it holds (over the beak).
  std::string bodies_svg = "<g class=\"bodies\">", held_svg;
  std::vector<Bounds2> body_box(w.bodies.size());
  for (size_t b = 0; b < w.bodies.size(); ++b) {
    const BodyView& body = w.bodies[b];
    bool held = !body.held_by.empty();
    std::string d = silhouette(v, body.shape, body.X_WB, body_box[b]);
    std::string g = "<g class=\"body" + std::string(held ? " held" : "") + "\" data-name=\"" +
                    xml_escape(body.name) + "\"><path fill=\"" + kPalette[b % 8] +
                    "\" fill-opacity=\"0.85\" stroke=\"" + (held ? kHeld : "#222") +
                    "\" stroke-width=\"" + (held ? "2" : "0.8") + "\" d=\"" + d + "\"/>";
    if (held) {
      // Where it is held: its handle in the beak, its hook on another tool.
      auto f = body.frames.find(body.held_by == w.actor.name ? "handle" : "hook");
      if (f != body.frames.end()) {
        Eigen::Vector2d p = v.px(body.X_WB * f->second);
        g += "<circle class=\"grip\" cx=\"" + num(p.x()) + "\" cy=\"" + num(p.y()) +
             "\" r=\"3\" fill=\"" + kHeld + "\" stroke=\"#fff\" stroke-width=\"0.8\"/>";
      }
    }
    g += "</g>";
    (held ? held_svg : bodies_svg) += g;
  }
  ActorShapes a = actor_shapes(v, w.actor);
  bodies_svg += "<g class=\"actor\" data-name=\"" + xml_escape(w.actor.name) +
                "\"><path fill=\"#1a1a1a\" d=\"" + a.beak + "\"/><path fill=\"" + kActorFill +
                "\" fill-opacity=\"0.9\" stroke=\"#000\" stroke-width=\"0.8\" d=\"" + a.head +
                "\"/></g>";
  out += bodies_svg + held_svg + "</g>";

  // Labels: the environment's, the actor, then the bodies in name order.
  std::vector<Bounds2> things = body_box;
  things.push_back(a.box);
  Labels labels(v, things);
  std::string label_svg;
  for (const Environment::Label& l : plan.environment.labels) {
    Bounds2 b;
    b.add(v.px(l.box.min()));
    b.add(v.px(l.box.max()));
    Eigen::Vector2d c = b.centre();
    Bounds2 spot;
    spot.add(v.top ? Eigen::Vector2d(c.x(), b.y1 - 10) : Eigen::Vector2d(c.x(), b.y1 + 2));
    label_svg += labels.place(l.name, spot, "#6b5a45", true);
  }
  label_svg += labels.place(w.actor.name, a.box, "#222");
  for (size_t b = 0; b < w.bodies.size(); ++b) {
    const BodyView& body = w.bodies[b];
    std::string text = body.name + (body.held_by.empty() ? "" : " (held by " + body.held_by + ")");
    label_svg += labels.place(text, body_box[b], body.held_by.empty() ? "#222" : kHeld);
  }
  out +=
      "<g class=\"labels\" font-size=\"12\" stroke=\"#fff\" stroke-width=\"3\" "
      "paint-order=\"stroke\" stroke-linejoin=\"round\">" +
      label_svg + "</g>";
  return out + "</g>";
}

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

}  // namespace

std::vector<Picture> storyboard(const WorldPlan& plan, const StoryboardOptions& o) {
  // The captions first: the tallest sets the layout, one for all pictures.
  const size_t n = plan.steps.size();
  const int digits = std::max(2, static_cast<int>(std::to_string(n).size()));
  struct Text {
    std::vector<std::string> title, lines;
  };
  std::vector<Picture> out(n + 1);
  std::vector<Text> texts(n + 1);
  size_t title_lines = 1, small_lines = 1;
  for (size_t k = 0; k <= n; ++k) {
    Picture& pic = out[k];
    const WorldView& w = plan.world(k);
    std::string line3;
    if (k < n) {
      std::string number = std::to_string(k + 1);
      pic.file = "step-" + std::string(digits - std::min<size_t>(digits, number.size()), '0') +
                 number + ".svg";
      pic.caption = "Step " + std::to_string(k + 1) + " of " + std::to_string(n) + ": " +
                    plan.steps[k].action;
      line3 = motion_text(w, plan.world(k + 1));
      if (!plan.steps[k].trajectory.empty())
        line3 += " Swept along its trajectory of " +
                 std::to_string(plan.steps[k].trajectory.size()) + " waypoint(s).";
      if (!plan.steps[k].blocked.empty()) {
        // The first path's block is enough for a caption ("PLUGIN: no collision-free motion
        // found: straight, A passes through B ...; optimised, ...").
        std::string why = plan.steps[k].blocked;
        if (size_t cut = why.find(';'); cut != std::string::npos) why = why.substr(0, cut);
        if (size_t at = why.find("found: "); at != std::string::npos) why = why.substr(at + 7);
        line3 += " No collision-free motion found (" + why + "): the plan holds at its poses only.";
      }
    } else {
      pic.file = "final.svg";
      pic.caption = "The final world, after step " + std::to_string(n) + " of " +
                    std::to_string(n) + ": the goal holds";
      line3 = "Plan cost " + std::to_string(plan.cost) + ".";
    }
    size_t chars = static_cast<size_t>((o.width - kLeft - kRight) / 7.3);
    texts[k].title = wrap(pic.caption, static_cast<size_t>((o.width - kLeft - kRight) / 10.8));
    texts[k].lines = wrap(holds_text(w), chars);
    for (const std::string& l : wrap(line3, chars)) texts[k].lines.push_back(l);
    title_lines = std::max(title_lines, texts[k].title.size());
    small_lines = std::max(small_lines, texts[k].lines.size());
  }
  const double caption_h = 14 + 22.0 * title_lines + 18.0 * small_lines;

  // One frame for every picture, so that they compare at a glance.
  Eigen::AlignedBox3d ext = plan.extent();
  if (ext.isEmpty()) ext = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  double pad = std::max(0.01, 0.03 * ext.sizes().maxCoeff());
  ext.min().array() -= pad;
  ext.max().array() += pad;
  const double draw_w = o.width - kLeft - kRight;
  Eigen::Vector3d size = ext.sizes();
  // One scale for both views: the width fills the picture unless that makes it too tall.
  double scale = std::min(draw_w / size.x(), 1300.0 / std::max(size.y() + size.z(), 1e-9));
  Panel top, side;
  top.top = true;
  side.top = false;
  for (Panel* p : {&top, &side}) {
    p->scale = scale;
    p->ext = ext;
    p->x0 = kLeft;
    p->width = size.x() * scale;
  }
  top.y0 = caption_h + kTitle;
  top.height = size.y() * scale;
  side.y0 = top.y0 + top.height + kTicks + kTitle;
  side.height = size.z() * scale;
  const double height = side.y0 + side.height + kTicks + kFooter;

  // The environment, once for all pictures.
  const Environment& env = plan.environment;
  int cells = std::max(1, std::min(o.max_cells, static_cast<int>(draw_w)));
  std::string env_top, env_side, env_text;
  if (!env.empty()) {
    ViewRaster rt = view_raster(env, ViewRaster::Axis::kTop, cells, o.levels);
    ViewRaster rs = view_raster(env, ViewRaster::Axis::kSide, cells, o.levels);
    env_top = environment_svg(top, env, rt);
    env_side = environment_svg(side, env, rs);
    char t[320];
    std::snprintf(t, sizeof t,
                  "Environment: %zu voxel leaves of %.3g mm (%s) in %zu + %zu rectangles; "
                  "shades: height (%.3g to %.3g m) from above, nearness from the side.",
                  env.leaves.size(), env.resolution * 1000, env.source.c_str(), rt.rects.size(),
                  rs.rects.size(), rt.depth_lo * env.resolution, rt.depth_hi * env.resolution);
    env_text = t;
  } else {
    env_text = "No environment.";
  }

  for (size_t k = 0; k <= n; ++k) {
    Picture& pic = out[k];
    const WorldView& w = plan.world(k);
    Motion motion;
    if (k < n) {
      motion.worlds.push_back(&w);
      for (const WorldView& t : plan.steps[k].trajectory) motion.worlds.push_back(&t);
      motion.worlds.push_back(&plan.world(k + 1));
    }
    std::string svg =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
        "width=\"" +
        num(o.width) + "\" height=\"" + num(height) + "\" viewBox=\"0 0 " + num(o.width) + " " +
        num(height) + "\" font-family=\"DejaVu Sans, Verdana, sans-serif\">\n<title>" +
        xml_escape(pic.caption) +
        "</title>\n<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" "
        "markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0 0L10 "
        "5L0 10z\" fill=\"context-stroke\"/></marker></defs>\n<rect width=\"100%\" "
        "height=\"100%\" fill=\"#fff\"/>\n";
    svg += "<g id=\"caption\">";
    double y = 8;
    for (const std::string& l : texts[k].title) {
      y += 22;
      svg += "<text class=\"caption\" x=\"" + num(kLeft) + "\" y=\"" + num(y) +
             "\" font-size=\"18\" font-weight=\"bold\" fill=\"#111\">" + xml_escape(l) + "</text>";
    }
    y += 2;
    for (const std::string& l : texts[k].lines) {
      y += 18;
      svg += "<text x=\"" + num(kLeft) + "\" y=\"" + num(y) + "\" font-size=\"13\" fill=\"#333\">" +
             xml_escape(l) + "</text>";
    }
    svg += "</g>\n";
    svg += panel_svg(top, plan, w, motion, env_top) + "\n";
    svg += panel_svg(side, plan, w, motion, env_side) + "\n";
    svg += "<g id=\"legend\" font-size=\"11\" fill=\"#555\"><text x=\"" + num(kLeft) + "\" y=\"" +
           num(height - 24) + "\">" + xml_escape(env_text) + "</text><text x=\"" + num(kLeft) +
           "\" y=\"" + num(height - 9) +
           "\">Dashed blue: where the " + (w.actor.links.empty() ? "head" : "hand") +
           " may be. Red outline and dot: held, and where. "
           "Dashed: the pose after the step; arrow: the move of its centre.</text></g>\n";
    svg += "</svg>\n";
    pic.svg = std::move(svg);
  }
  return out;
}

}  // namespace betty::render
