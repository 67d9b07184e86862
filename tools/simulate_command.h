// `betty simulate DOMAIN PROBLEM PLAN --world W`: the plan validated, then replayed in the
// plugins' own simulation (ABI version 7, simulate_plan; the geometry plugin drives its actor
// along the plan's motions in MuJoCo), with a table of how far each body ended from where the
// plan has it, step by step (docs/physics.md, "Replay"). `betty plan --simulate` replays the plan
// it found the same way (replay_plan).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/world.h"
#include "tools/common.h"

namespace betty::attachments {
class PluginWorld;
}

namespace betty::cli {

// What a replay judges and writes.
struct ReplayOutputs {
  double tolerance_mm = 5;   // --tolerance-mm: a body farther than this after a step fails it
  double tolerance_deg = 5;  // --tolerance-deg
  std::string world_plan;    // --world-plan FILE: the planned worlds with the simulated ones
  std::string render;        // --render DIR: pictures of what the simulation did
};

struct SimulateOptions {
  std::string domain, problem, plan;
  ReplayOutputs out;
  PluginOptions plugins;
};

CLI::App* add_simulate_command(CLI::App& app, SimulateOptions& options);
// --tolerance-mm and --tolerance-deg (`betty simulate`, `betty plan --simulate`).
void add_replay_options(CLI::App* command, ReplayOutputs& out);
int run_simulate(const SimulateOptions& options);

// Replays a plan (actions[i] with args[i] from worlds[i] to worlds[i + 1]; `texts` its steps as
// "(name arg...)", `trajectories` the planned motions as world_plan_json takes them, may be
// empty), prints the replay's table, writes the outputs. Returns 0 where every step replayed,
// every body ended within the tolerances after every step and the actor holds at the end what
// the plan has it hold; 1 otherwise; 34 where no plugin of the domain simulates.
int replay_plan(attachments::PluginWorld& world, const std::string& domain,
                const std::string& problem, int64_t cost, const std::vector<std::string>& texts,
                const std::vector<int>& actions, const std::vector<std::vector<int>>& args,
                const std::vector<planner::WorldId>& worlds,
                const std::vector<std::string>& trajectories, const ReplayOutputs& out);

}  // namespace betty::cli
