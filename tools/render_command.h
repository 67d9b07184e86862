// `betty render`: the storyboard and the 3-D viewer of a plan (docs/pictures.md), from the domain,
// problem, plan and world (the plan is validated and its worlds computed), or from a geometric
// plan file that `betty plan --world-plan` wrote. `betty plan --render DIR` calls
// render_world_plan after a successful plan.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "tools/common.h"

namespace betty::cli {

struct RenderCommandOptions {
  std::string domain, problem, plan;  // DOMAIN PROBLEM PLAN (with --world), or
  std::string world_plan;             // --world-plan FILE
  std::string out;                    // --out DIR
  int width = 1000;                   // --width: of the storyboard's pictures, px
  bool no_png = false;                // --no-png
  PluginOptions plugins;
};

CLI::App* add_render_command(CLI::App& app, RenderCommandOptions& options);
int run_render(const RenderCommandOptions& options);

// Draws a geometric plan (its JSON text; `name` says where it came from) into `dir` and prints
// what it wrote. Returns an exit code: 0, 31 for a world plan without geometry, 36 for a
// directory that cannot be written.
int render_world_plan(const std::string& json, const std::string& name, const std::string& dir,
                      int width, bool png);

// Whether `dir` is, or can be made, a writable directory (made if need be); else sets `why`.
bool prepare_output_directory(const std::string& dir, std::string& why);

}  // namespace betty::cli
