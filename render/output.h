// Writes the pictures of a geometric plan into a directory (docs/pictures.md):
//
//   DIR/step-01.svg ... DIR/final.svg   the storyboard (render/storyboard.h), one per step + 1
//   DIR/step-01.png ... DIR/final.png   the same as PNG, where rsvg-convert is installed
//   DIR/storyboard.html                 the pictures on one page
//   DIR/viewer.html                     the interactive 3-D viewer (render/viewer.h)
//
// The directory is created if need be; files of an earlier run are overwritten.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "render/storyboard.h"
#include "render/world_plan.h"

namespace betty::render {

// A picture that cannot be written (the directory cannot be made, a file cannot be written).
class RenderOutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RenderOptions {
  StoryboardOptions storyboard;
  bool png = true;     // convert the SVGs where a converter is installed
  bool viewer = true;  // write viewer.html
};

struct RenderReport {
  std::vector<std::string> svgs, pngs;  // paths written
  std::string png_note;                 // why there are no PNGs, if there are none
  std::string storyboard_page, viewer;  // paths written ("" if not)
  size_t viewer_bytes = 0;
  double storyboard_seconds = 0, png_seconds = 0, viewer_seconds = 0;
};

RenderReport render_to_directory(const WorldPlan& plan, const std::string& dir,
                                 const RenderOptions& options = {});

// The SVG to PNG converter found on PATH (rsvg-convert), or "".
std::string find_png_converter();

}  // namespace betty::render
