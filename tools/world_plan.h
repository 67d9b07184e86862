// The geometric plan (`betty plan --world-plan`, `betty render`): the symbolic plan with the world
// before every step and after the last, as the plugins describe them (docs/geometry.md, "The
// geometric plan"), as one JSON text:
//
//   {"domain", "problem", "cost", "scene": {"<plugin>": ...},
//    "steps": [{"action", "world", "trajectory"?, "blocked"?}...], "final": world}
//
// where steps[i].world is the world before step i, steps[i].trajectory (where the plugins give
// one) the worlds between it and the next, and each world is {"<plugin>": ...}.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pddl/ast.h"
#include "planner/world.h"
#include "tools/common.h"
#include "validator/validator.h"

namespace betty::attachments {
class PluginWorld;
}

namespace betty::cli {

// `actions` are the steps' texts "(name arg...)"; `worlds` has one more entry than `actions`;
// `trajectories` is empty or has one JSON array text (or "") per step, `blocked` likewise what
// the plugins say against a step they accepted (written as the step's "blocked").
std::string world_plan_json(const std::string& domain, const std::string& problem, int64_t cost,
                            const std::vector<std::string>& actions,
                            attachments::PluginWorld& world,
                            const std::vector<planner::WorldId>& worlds,
                            const std::vector<std::string>& trajectories = {},
                            const std::vector<std::string>& blocked = {});

// A plan file of a domain with attachments, validated (first combination of outcomes, as `betty
// validate` does), for the commands that then work on its worlds (render, simulate).
struct ValidatedPlan {
  std::unique_ptr<pddl::Domain> domain;  // on the heap: the world model refers to them
  std::unique_ptr<pddl::Problem> problem;
  validator::Plan plan;
  std::unique_ptr<attachments::PluginWorld> world;
  validator::Result result;
  std::vector<std::string> texts;  // the steps as "(name arg...)"
};
// Reads and validates; prints "plan valid: ..." and returns 0, or prints why not and returns
// the exit code: 36 for a bad plugin option, `no_world_code` with "error: `no_world`" for a
// domain without attachments, 1 for an invalid plan, 34 for an undecided one.
int validate_plan_with_world(const std::string& domain_file, const std::string& problem_file,
                             const std::string& plan_file, const PluginOptions& plugins,
                             const std::string& no_world, int no_world_code, ValidatedPlan& out);

}  // namespace betty::cli
