#include "tools/world_plan.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "attachments/plugin_world.h"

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

}  // namespace betty::cli
