#include "tools/render_command.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "attachments/plugin_world.h"
#include "pddl/parser.h"
#include "render/output.h"
#include "render/world_plan.h"
#include "tools/exit_codes.h"
#include "tools/world_plan.h"
#include "validator/validator.h"

namespace betty::cli {

CLI::App* add_render_command(CLI::App& app, RenderCommandOptions& o) {
  auto* render = app.add_subcommand(
      "render",
      "Draw a plan: a storyboard (one SVG, and PNG, per step) and a 3-D viewer page, from "
      "DOMAIN PROBLEM PLAN --world W or from --world-plan FILE");
  render->add_option("domain", o.domain, "Domain file");
  render->add_option("problem", o.problem, "Problem file");
  render->add_option("plan", o.plan, "Plan file (IPC format)");
  render->add_option("--world-plan", o.world_plan,
                     "A geometric plan (betty plan --world-plan) to draw, instead of DOMAIN "
                     "PROBLEM PLAN");
  render->add_option("--out", o.out, "Directory for the pictures (made if need be)")->required();
  render->add_option("--width", o.width, "Width of the storyboard's pictures in px (default 1000)")
      ->check(CLI::Range(300, 10000));
  render->add_flag("--no-png", o.no_png, "Only SVGs, even where rsvg-convert is installed");
  add_plugin_options(render, o.plugins);
  return render;
}

bool prepare_output_directory(const std::string& dir, std::string& why) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir, ec)) {
    why = "cannot make the directory " + dir;
    return false;
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    why = "cannot write into the directory " + dir;
    return false;
  }
  return true;
}

int render_world_plan(const std::string& json, const std::string& name, const std::string& dir,
                      int width, bool png) {
  render::WorldPlan plan = render::parse_world_plan(json, name);
  render::RenderOptions ro;
  ro.storyboard.width = width;
  ro.png = png;
  render::RenderReport r;
  try {
    r = render::render_to_directory(plan, dir, ro);
  } catch (const render::RenderOutputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_code::kUsageError;
  }
  std::printf("storyboard: %zu pictures in %s (%s ... %s) and %s, %.3f s\n", r.svgs.size(),
              dir.c_str(), std::filesystem::path(r.svgs.front()).filename().c_str(),
              std::filesystem::path(r.svgs.back()).filename().c_str(), r.storyboard_page.c_str(),
              r.storyboard_seconds);
  if (!r.pngs.empty()) {
    std::printf("storyboard PNGs: %zu by rsvg-convert, %.3f s\n", r.pngs.size(), r.png_seconds);
  } else if (png) {
    std::printf("storyboard PNGs: %s\n", r.png_note.c_str());
  }
  std::printf("viewer: %s (%.1f MB, %zu environment voxels; open it in a browser), %.3f s\n",
              r.viewer.c_str(), r.viewer_bytes / 1e6, plan.environment.leaves.size(),
              r.viewer_seconds);
  return exit_code::kSuccess;
}

int run_render(const RenderCommandOptions& o) {
  bool from_file = !o.world_plan.empty();
  bool from_task = !o.domain.empty() || !o.problem.empty() || !o.plan.empty();
  if (from_file == from_task || (from_task && (o.problem.empty() || o.plan.empty()))) {
    std::cerr << "error: betty render takes DOMAIN PROBLEM PLAN --world W, or --world-plan FILE "
                 "(one of the two)\n";
    return exit_code::kUsageError;
  }
  std::string why;
  if (!prepare_output_directory(o.out, why)) {
    std::cerr << "error: " << why << "\n";
    return exit_code::kUsageError;
  }
  if (from_file) {
    std::ifstream in(o.world_plan, std::ios::binary);
    if (!in) {
      std::cerr << o.world_plan << ": error: cannot read the world plan\n";
      return exit_code::kInputError;
    }
    std::ostringstream text;
    text << in.rdbuf();
    return render_world_plan(text.str(), o.world_plan, o.out, o.width, !o.no_png);
  }
  ValidatedPlan v;
  if (int rc = validate_plan_with_world(o.domain, o.problem, o.plan, o.plugins,
                                        o.domain + " has no semantic attachments: there is no "
                                                   "geometry to draw",
                                        exit_code::kInputError, v);
      rc != 0)
    return rc;
  std::string json =
      world_plan_json(o.domain, o.problem, v.result.cost, v.texts, *v.world, v.result.worlds);
  return render_world_plan(json, o.plan, o.out, o.width, !o.no_png);
}

}  // namespace betty::cli
