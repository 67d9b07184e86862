// `betty plan`: ground, search, validate, write the plan.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "tools/common.h"

namespace betty::cli {

struct PlanOptions {
  std::string domain, problem;
  std::string search = "lazy_gbfs";
  std::string heuristic;  // empty: the algorithm's default
  std::string recheck;    // empty: the default (lmcut-alt for astar with lmcut); "none": none
  uint64_t recheck_sample = 1000;
  bool no_deferred = false;
  bool anytime = false;              // keep improving after the first plan: PLAN_FILE.1, .2, ...
  std::string rejections = "learn";  // learn | exact
  int weight = 2;
  std::string plan_file = "sas_plan";
  std::string world_plan;  // --world-plan FILE: the world before and after every step, as JSON
  std::string render;      // --render DIR: the storyboard and the 3-D viewer of the plan
  bool simulate = false;   // --simulate: replay the plan found in the plugins' simulation
  double tolerance_mm = 5, tolerance_deg = 5;  // --tolerance-mm, --tolerance-deg: its verdict's
  std::string time_limit, memory_limit;
  std::string heuristic_costs;  // empty: the algorithm's default
  bool no_preferred = false;
  bool no_plan_reduction = false;             // keep the steps the plan does not need
  std::string neighbourhood_states = "auto";  // the plan neighbourhood search's budget
  bool quiet = false;
  PluginOptions plugins;
};

CLI::App* add_plan_command(CLI::App& app, PlanOptions& options);
int run_plan(const PlanOptions& options);

// Parses "30", "30s", "2m", "1h" (seconds) and "512", "512M", "2G", "100K" (bytes; plain numbers
// are MiB). Return false on malformed or non-positive values.
bool parse_duration(const std::string& text, double& seconds);
bool parse_memory(const std::string& text, size_t& bytes);

}  // namespace betty::cli
