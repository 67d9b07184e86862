// The interactive 3-D viewer of a geometric plan: one self-contained HTML page (three.js from
// Debian's libjs-three and its OrbitControls inlined, the plan's data embedded), which opens
// offline from disk (docs/pictures.md).
//
//   write(dir / "viewer.html", viewer_html(plan));
//
// The page shows the scene (the environment's voxels merged into boxes, drawn instanced in eight
// height bands; the actor's region; the bodies; the actor), a step slider, play and step
// buttons, the plan's text beside it with the current step highlighted, an orbit camera, and the
// motion of each step animated (along its trajectory where the plan has one, else a straight
// blend of the poses before and after, said so on the page).
//
// The URL's hash selects a step: viewer.html#step=0, #step=3, #step=last; #play (or
// #step=2&play) starts the animation; #noxray (or #step=2&noxray) starts with the x-ray off.
// With the x-ray on (the default), a body that something hides (a stick shut in a tube) is
// drawn again over it, flat and paler; labels that would cover one another move up, and are
// hidden where eight lines do not do.
// After its first picture the page reports on itself, for tests and for people: the element
// <pre id="report"> holds JSON {"status": "ok" | "error: ...", "errors": [...], "step",
// "nonblank" (the fraction of canvas pixels not of the background), "hash" (of the pixels),
// "canvas": [x, y, w, h] (CSS px in the page), "bodies": {name: [x0, y0, x1, y1]} (each body's
// bounds on the canvas, CSS px), "labels": [[text, left, top, right, bottom], ...] (the labels
// shown, CSS px in the page), "hiddenLabels" (how many were hidden for want of room), "xray"},
// and <body data-status> holds the status too. Every console
// error, uncaught exception or WebGL error makes the status an error.
#pragma once

#include <string>

#include "render/world_plan.h"

namespace betty::render {

std::string viewer_html(const WorldPlan& plan);

// The three.js build inlined into the page (its REVISION), for the report.
std::string three_js_revision();

}  // namespace betty::render
