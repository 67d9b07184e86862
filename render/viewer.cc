#include "render/viewer.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string_view>

#include "render/assets.h"
#include "render/base64.h"
#include "render/svg.h"
#include "render/voxel_views.h"

namespace betty::render {

namespace {

using nlohmann::json;

const char* const kPalette[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b",
                                "#e377c2", "#17becf", "#bcbd22", "#ff7f0e"};

double r6(double v) {
  return std::round(v * 1e6) / 1e6;
}

json pose(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.rotation());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {r6(X.translation().x()),
          r6(X.translation().y()),
          r6(X.translation().z()),
          r6(q.w()),
          r6(q.x()),
          r6(q.y()),
          r6(q.z())};
}

json world(const WorldView& w) {
  json bodies = json::array(), held = json::array();
  for (const BodyView& b : w.bodies) {
    bodies.push_back(pose(b.X_WB));
    held.push_back(b.held_by.empty() ? json() : json(b.held_by));
  }
  json out = {{"actor", pose(w.actor.X_WA)}, {"bodies", bodies}, {"held", held}};
  if (!w.actor.links.empty()) {
    json links = json::array();
    for (const BodyView& l : w.actor.links) links.push_back(pose(l.X_WB));
    out["links"] = links;
  }
  return out;
}

json shape(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox:
      return {{"kind", "box"}, {"size", {s.size.x(), s.size.y(), s.size.z()}}};
    case Shape::Kind::kSphere:
      return {{"kind", "sphere"}, {"radius", s.radius}};
    case Shape::Kind::kCylinder:
      return {{"kind", "cylinder"}, {"radius", s.radius}, {"length", s.length}};
    case Shape::Kind::kCapsule:
      return {{"kind", "capsule"}, {"radius", s.radius}, {"length", s.length}};
    case Shape::Kind::kMesh: {
      json v = json::array(), t = json::array();
      for (const auto& p : s.vertices) {
        v.push_back(r6(p.x()));
        v.push_back(r6(p.y()));
        v.push_back(r6(p.z()));
      }
      for (const auto& f : s.triangles) {
        t.push_back(f[0]);
        t.push_back(f[1]);
        t.push_back(f[2]);
      }
      return {{"kind", "mesh"}, {"vertices", v}, {"triangles", t}};
    }
  }
  return {};
}

// How far above a body's origin its label goes: the top of the shape at rest (body frame z up).
double lift(const Shape& s) {
  return s.world_bounds(Eigen::Isometry3d::Identity()).max().z() + 0.004;
}
// The shape's smallest half extent (a stick's radius): the size of the marks on it.
double thickness(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox:
      return s.size.minCoeff() / 2;
    case Shape::Kind::kMesh:
      return s.world_bounds(Eigen::Isometry3d::Identity()).sizes().minCoeff() / 2;
    default:
      return s.radius;
  }
}

json box6(const Eigen::AlignedBox3d& b) {
  return {b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()};
}

// The environment as merged boxes: six little-endian uint16 per box (minimum corner less the
// origin, extent less one), base64.
json environment(const Environment& env) {
  std::vector<MergedBox> boxes = merged_boxes(env);
  if (boxes.empty()) return json();
  int32_t ox = boxes[0].x, oy = boxes[0].y, oz = boxes[0].z;
  for (const MergedBox& b : boxes) {
    ox = std::min(ox, b.x);
    oy = std::min(oy, b.y);
    oz = std::min(oz, b.z);
  }
  std::string bytes;
  bytes.reserve(boxes.size() * 12);
  auto put = [&](int32_t v) {
    bytes.push_back(static_cast<char>(v & 0xff));
    bytes.push_back(static_cast<char>((v >> 8) & 0xff));
  };
  for (const MergedBox& b : boxes) {
    put(b.x - ox);
    put(b.y - oy);
    put(b.z - oz);
    put(b.sx - 1);
    put(b.sy - 1);
    put(b.sz - 1);
  }
  json labels = json::array();
  for (const Environment::Label& l : env.labels)
    labels.push_back({{"name", l.name}, {"box", box6(l.box)}});
  return {{"resolution", env.resolution}, {"origin", {ox, oy, oz}}, {"count", boxes.size()},
          {"leaves", env.leaves.size()},  {"source", env.source},   {"labels", labels},
          {"boxes", encode_base64(bytes)}};
}

// The bodies as the page draws them: shape, frames, colour, and sizes for labels and marks.
json bodies_data(const std::vector<BodyView>& all) {
  json bodies = json::array();
  for (size_t b = 0; b < all.size(); ++b) {
    const BodyView& v = all[b];
    json frames = json::object();
    for (const auto& [name, p] : v.frames) frames[name] = {p.x(), p.y(), p.z()};
    bodies.push_back({{"name", v.name},
                      {"shape", shape(v.shape)},
                      {"frames", frames},
                      {"colour", kPalette[b % 8]},
                      {"radius", v.shape.bounding_radius()},
                      {"lift", r6(lift(v.shape))},
                      {"thickness", r6(thickness(v.shape))}});
  }
  return bodies;
}

// The actor: a crow's head and beak sizes, an arm's link shapes (their poses are in every world).
json actor_data(const ActorView& a, double beak_length) {
  json actor = {{"name", a.name},
                {"head_radius", a.head_radius},
                {"beak_radius", a.beak_radius},
                {"beak_reach", a.head_radius + beak_length}};
  json links = json::array();
  for (const BodyView& l : a.links) links.push_back({{"name", l.name}, {"shape", shape(l.shape)}});
  actor["links"] = links;
  return actor;
}

// The plan's data for the page script (<script id="plan-data">): the steps, every world's poses,
// the bodies' shapes once, the actor, the region, the extent and the environment.
json plan_data(const WorldPlan& plan) {
  json data;
  data["domain"] = plan.domain;
  data["problem"] = plan.problem;
  data["cost"] = plan.cost;
  json steps = json::array(), worlds = json::array(), trajectories = json::array();
  for (const Step& s : plan.steps) {
    steps.push_back(s.action);
    worlds.push_back(world(s.before));
    json t = json::array();
    for (const WorldView& w : s.trajectory) t.push_back(world(w));
    trajectories.push_back(t);
  }
  worlds.push_back(world(plan.final));
  data["steps"] = steps;
  data["worlds"] = worlds;
  data["trajectories"] = trajectories;
  data["bodies"] = bodies_data(plan.final.bodies);
  data["actor"] = actor_data(plan.final.actor, plan.beak_length);
  json region = json::array();
  for (const Eigen::AlignedBox3d& b : plan.region) region.push_back(box6(b));
  data["region"] = region;
  Eigen::AlignedBox3d ext = plan.extent();
  if (ext.isEmpty()) ext = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  data["extent"] = box6(ext);
  data["environment"] = environment(plan.environment);
  return data;
}

// JSON inside <script>: "</" written as "<\/" (the same string to JSON), so that no text in the
// data ends the element.
std::string script_safe(std::string text) {
  for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  return text;
}

const char* const kHead = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>)";

// Installed before anything else runs, so that every error is seen.
const char* const kErrorHooks = R"(<script>
window.bettyErrors = [];
(function () {
  var original = console.error;
  console.error = function () {
    var parts = [];
    for (var i = 0; i < arguments.length; ++i) parts.push(String(arguments[i]));
    window.bettyErrors.push('console.error: ' + parts.join(' '));
    return original.apply(console, arguments);
  };
  window.addEventListener('error', function (e) {
    window.bettyErrors.push('uncaught: ' + (e.message || e) + ' at ' + (e.lineno || '?'));
  });
  window.addEventListener('unhandledrejection', function (e) {
    window.bettyErrors.push('unhandled rejection: ' + e.reason);
  });
})();
</script>
<style>
html, body { margin: 0; height: 100%; overflow: hidden; font-family: "DejaVu Sans", Verdana, sans-serif; color: #222; background: #fff; }
#app { display: flex; height: 100%; }
#view { position: relative; flex: 1 1 auto; min-width: 0; background: #f4f6f8; }
#view canvas { display: block; }
#labels { position: absolute; left: 0; top: 0; pointer-events: none; }
.label { position: absolute; font-size: 12px; white-space: nowrap; transform: translate(-50%, -100%); text-shadow: 0 0 3px #fff, 0 0 3px #fff, 0 0 2px #fff; }
.label.held { color: #c62020; font-weight: bold; }
.label.env { color: #6b5a45; font-style: italic; }
aside { flex: 0 0 340px; display: flex; flex-direction: column; border-left: 1px solid #ccc; background: #fff; }
aside h1 { font-size: 15px; margin: 12px 14px 2px 14px; }
aside .sub { font-size: 12px; color: #666; margin: 0 14px 8px 14px; }
#controls { padding: 8px 14px; border-top: 1px solid #eee; border-bottom: 1px solid #eee; }
#controls button { font-size: 13px; min-width: 34px; margin-right: 4px; }
#xray-label { display: block; font-size: 12px; color: #444; margin: 2px 0 6px 0; }
#slider { width: 100%; margin: 8px 0 4px 0; }
#status { font-size: 12px; color: #444; min-height: 32px; }
#plan { list-style: none; margin: 0; padding: 8px 0; overflow-y: auto; flex: 1 1 auto; font-family: "DejaVu Sans Mono", monospace; font-size: 12.5px; }
#plan li { padding: 3px 14px; cursor: pointer; }
#plan li .n { display: inline-block; width: 2.4em; color: #888; }
#plan li.current { background: #ffe9a8; font-weight: bold; }
#plan li.done { color: #777; }
#help { font-size: 11px; color: #777; padding: 8px 14px; border-top: 1px solid #eee; }
</style>
</head>
<body>
<div id="app">
  <div id="view"><div id="labels"></div></div>
  <aside>
    <h1 id="title"></h1>
    <div class="sub" id="subtitle"></div>
    <div id="controls">
      <button id="first" title="the first world">|&#x25C0;</button><button id="prev" title="the step before">&#x25C0;</button><button id="play" title="play the plan">&#x25B6; play</button><button id="next" title="the next step">&#x25B6;</button><button id="last" title="the final world">&#x25B6;|</button>
      <input id="slider" type="range" min="0" max="0" step="0.001" value="0">
      <label id="xray-label" title="bodies hidden behind something show through, paler"><input id="xray" type="checkbox" checked> x-ray: show hidden bodies</label>
      <div id="status"></div>
    </div>
    <ol id="plan"></ol>
    <div id="help">Drag to orbit, right-drag to pan, scroll to zoom. Keys: &larr; &rarr; step, space play. Red: held (the dot: where). Blue box: where the head (an arm: its hand) may be. Pale, with x-ray: a body seen through what hides it.</div>
  </aside>
</div>
<pre id="report" hidden></pre>
)";

}  // namespace

std::string three_js_revision() {
  std::string_view js = assets::three_js();
  size_t at = js.find("REVISION=\"");
  if (at == std::string_view::npos) return "?";
  at += 10;
  return std::string(js.substr(at, js.find('"', at) - at));
}

std::string viewer_html(const WorldPlan& plan) {
  std::string title = "betty: " + (plan.problem.empty() ? plan.file : plan.problem);
  std::string html = kHead + xml_escape(title) + "</title>\n" + kErrorHooks;
  html += "<script type=\"application/json\" id=\"plan-data\">" +
          script_safe(plan_data(plan).dump()) + "</script>\n";
  html += "<script>\n";
  html += assets::three_js();
  html += "\n</script>\n<script>\n";
  html += assets::orbit_controls_js();
  html += "\n</script>\n<script>\n";
  html += assets::viewer_js();
  html += "\n</script>\n</body></html>\n";
  return html;
}

}  // namespace betty::render
