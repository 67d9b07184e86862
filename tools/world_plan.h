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
#include <string>
#include <vector>

#include "planner/world.h"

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

}  // namespace betty::cli
