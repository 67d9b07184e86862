#include "tools/world_plan.h"

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "attachments/plugin_world.h"
#include "pddl/parser.h"
#include "tools/exit_codes.h"

namespace betty::cli {

std::string world_plan_json(const std::string& domain, const std::string& problem, int64_t cost,
                            const std::vector<std::string>& actions,
                            attachments::PluginWorld& world,
                            const std::vector<planner::WorldId>& worlds,
                            const std::vector<std::string>& trajectories,
                            const std::vector<std::string>& blocked) {
  if (worlds.size() != actions.size() + 1)
    throw std::logic_error("a world plan needs one world more than it has steps");
  // The plugins' descriptions are JSON texts already: spliced in, not parsed again.
  std::string json = "{\"domain\":" + nlohmann::json(domain).dump() +
                     ",\"problem\":" + nlohmann::json(problem).dump() +
                     ",\"cost\":" + std::to_string(cost) + ",\"scene\":" + world.describe_scene() +
                     ",\"steps\":[";
  for (size_t i = 0; i < actions.size(); ++i) {
    if (i) json += ",";
    json += "{\"action\":" + nlohmann::json(actions[i]).dump() +
            ",\"world\":" + world.describe(worlds[i]);
    if (i < trajectories.size() && !trajectories[i].empty())
      json += ",\"trajectory\":" + trajectories[i];
    if (i < blocked.size() && !blocked[i].empty())
      json += ",\"blocked\":" + nlohmann::json(blocked[i]).dump();
    json += "}";
  }
  json += "],\"final\":" + world.describe(worlds.back()) + "}\n";
  return json;
}

int validate_plan_with_world(const std::string& domain_file, const std::string& problem_file,
                             const std::string& plan_file, const PluginOptions& plugins,
                             const std::string& no_world, int no_world_code, ValidatedPlan& out) {
  out.domain = std::make_unique<pddl::Domain>(pddl::parse_domain_file(domain_file));
  out.problem =
      std::make_unique<pddl::Problem>(pddl::parse_problem_file(problem_file, *out.domain));
  print_warnings(*out.domain, out.problem.get());
  out.plan = validator::parse_plan_file(plan_file);
  std::string usage_error;
  out.world = make_world(*out.domain, *out.problem, plugins, usage_error);
  if (!usage_error.empty()) {
    std::cerr << "error: " << usage_error << "\n";
    return exit_code::kUsageError;
  }
  if (!out.world) {
    std::cerr << "error: " << no_world << "\n";
    return no_world_code;
  }
  out.result = validator::validate(*out.domain, *out.problem, out.plan, out.world.get(), nullptr,
                                   validator::Follow::kFirst);
  if (!out.result.valid) {
    std::printf("%s: %s\n", out.result.undecided ? "cannot validate" : "plan invalid",
                out.result.message.c_str());
    return out.result.undecided ? exit_code::kUnsupported : exit_code::kPlanInvalid;
  }
  for (const validator::PlanStep& s : out.plan.steps) {
    std::string text = "(" + s.action;
    for (const std::string& a : s.args) text += " " + a;
    out.texts.push_back(text + ")");
  }
  std::printf("plan valid: %zu step(s), cost %lld\n", out.plan.steps.size(),
              static_cast<long long>(out.result.cost));
  return exit_code::kSuccess;
}

}  // namespace betty::cli
