#include "tools/simulate_command.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "attachments/plugin_world.h"
#include "tools/exit_codes.h"
#include "tools/render_command.h"
#include "tools/world_plan.h"
#include "validator/validator.h"

namespace betty::cli {

CLI::App* add_simulate_command(CLI::App& app, SimulateOptions& o) {
  auto* sim = app.add_subcommand(
      "simulate",
      "Replay a plan in the plugins' simulation (the geometry plugin: MuJoCo) and report where "
      "every body ends against the plan");
  sim->add_option("domain", o.domain, "Domain file")->required();
  sim->add_option("problem", o.problem, "Problem file")->required();
  sim->add_option("plan", o.plan, "Plan file (IPC format)")->required();
  add_replay_options(sim, o.out);
  sim->add_option("--world-plan", o.out.world_plan,
                  "Write the geometric plan with the simulated worlds beside the planned ones");
  sim->add_option("--render", o.out.render,
                  "Draw what the simulation did (storyboard and 3-D viewer) into this directory");
  add_plugin_options(sim, o.plugins);
  return sim;
}

void add_replay_options(CLI::App* command, ReplayOutputs& out) {
  command->add_option("--tolerance-mm", out.tolerance_mm,
                      "How far (mm) a body may end from its planned pose after a step (default 5)")
      ->check(CLI::Range(0.0, 1e6));
  command->add_option("--tolerance-deg", out.tolerance_deg,
                      "How far (degrees) a body may end turned from its planned pose (default 5)")
      ->check(CLI::Range(0.0, 180.0));
}

namespace {

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int replay_plan(attachments::PluginWorld& world, const std::string& domain,
                const std::string& problem, int64_t cost, const std::vector<std::string>& texts,
                const std::vector<int>& actions, const std::vector<std::vector<int>>& args,
                const std::vector<planner::WorldId>& worlds,
                const std::vector<std::string>& trajectories, const ReplayOutputs& out) {
  if (!world.can_simulate()) {
    std::cerr << "error: no plugin of this domain simulates a plan (the geometry plugin does)\n";
    return exit_code::kUnsupported;
  }
  const nlohmann::json sims = nlohmann::json::parse(world.simulate(actions, args, worlds));
  bool ok = true;
  std::printf("replay: %zu step(s)\n", texts.size());
  std::printf("%4s  %-36s %10s %9s  %-18s %10s  %s\n", "step", "action", "error mm", "deg",
              "body", "along mm", "events");
  for (const auto& [plugin, sim] : sims.items()) {
    const nlohmann::json& steps = sim.at("steps");
    for (size_t i = 0; i < steps.size(); ++i) {
      const nlohmann::json& s = steps[i];
      const double mm = s["error"]["mm"].get<double>(), deg = s["error"]["deg"].get<double>();
      const bool within = mm <= out.tolerance_mm && deg <= out.tolerance_deg;
      if (!within) ok = false;
      std::string events;
      for (const auto& e : s["events"]) events += (events.empty() ? "" : "; ") + e.get<std::string>();
      std::printf("%4zu  %-36s %10s %9s  %-18s %10s  %s%s\n", i + 1,
                  i < texts.size() ? texts[i].substr(0, 36).c_str() : "", fixed(mm, 1).c_str(),
                  fixed(deg, 1).c_str(), s["error"]["body"].get<std::string>().c_str(),
                  fixed(s["error_along"]["mm"].get<double>(), 1).c_str(),
                  within ? "" : "[beyond the tolerance] ", events.c_str());
    }
    if (!sim.value("complete", false) || !sim.value("holds", false)) ok = false;
    if (sim.contains("failure")) std::printf("%s: %s\n", plugin.c_str(), sim["failure"].get<std::string>().c_str());
    if (!sim["straight"].empty()) {
      std::string list;
      for (const auto& n : sim["straight"]) list += " " + n.get<std::string>();
      std::printf("%s: without a planned motion, driven along the straight path:%s\n",
                  plugin.c_str(), list.c_str());
    }
    std::printf("%s %s\n", plugin.c_str(), sim.value("summary", std::string()).c_str());
  }
  std::printf("simulation: %s (tolerance %s mm, %s deg)\n",
              ok ? "the plan holds up" : "the plan does not hold up",
              fixed(out.tolerance_mm, 1).c_str(), fixed(out.tolerance_deg, 1).c_str());

  if (!out.world_plan.empty() || !out.render.empty()) {
    nlohmann::json plan = nlohmann::json::parse(
        world_plan_json(domain, problem, cost, texts, world, worlds, trajectories));
    // The simulated world plan: the same steps, each starting where the simulation left the
    // last, moving as the simulation moved.
    nlohmann::json simulated = plan;
    for (const auto& [plugin, sim] : sims.items()) {
      const nlohmann::json& steps = sim.at("steps");
      nlohmann::json summary = sim;
      summary.erase("steps");
      plan["replay"][plugin] = summary;
      simulated["replay"][plugin] = summary;
      for (size_t i = 0; i < steps.size() && i < plan["steps"].size(); ++i) {
        const nlohmann::json& s = steps[i];
        nlohmann::json& p = plan["steps"][i];
        p["simulated"][plugin] = s.value("world", nlohmann::json());
        p["replay"][plugin] = {{"error", s["error"]},
                               {"error_along", s["error_along"]},
                               {"bodies", s["bodies"]},
                               {"events", s["events"]},
                               {"simulated_seconds", s.value("simulated_seconds", 0.0)}};
        if (s.contains("world")) {
          if (i + 1 < simulated["steps"].size())
            simulated["steps"][i + 1]["world"][plugin] = s["world"];
          else
            simulated["final"][plugin] = s["world"];
        }
        nlohmann::json& st = simulated["steps"][i];
        st.erase("trajectory");
        if (!s["trajectory"].empty()) {
          nlohmann::json path = nlohmann::json::array();
          for (const auto& w : s["trajectory"]) path.push_back({{plugin, w}});
          st["trajectory"] = path;
        }
        st["replay"] = p["replay"];
      }
    }
    if (!out.world_plan.empty()) {
      std::ofstream f(out.world_plan);
      f << plan.dump() << "\n";
      f.close();
      if (!f) {
        std::cerr << "error: cannot write the world plan to " << out.world_plan << "\n";
        return exit_code::kUsageError;
      }
      std::printf("world plan: planned and simulated worlds written to %s\n",
                  out.world_plan.c_str());
    }
    if (!out.render.empty()) {
      std::string caption = "as simulated, ";
      for (const auto& [plugin, sim] : sims.items())
        caption += sim.value("holds", false) ? "the actor holds what the plan has it hold"
                                             : "the actor does not hold what the plan has it hold";
      simulated["final_caption"] = caption;
      const int rc = render_world_plan(simulated.dump(), "the simulated plan", out.render, 1000,
                                       true);
      if (rc != 0) return rc;
    }
  }
  return ok ? exit_code::kSuccess : exit_code::kPlanInvalid;
}

int run_simulate(const SimulateOptions& o) {
  ValidatedPlan v;
  if (int rc = validate_plan_with_world(
          o.domain, o.problem, o.plan, o.plugins,
          "the domain has no semantic attachments: there is nothing to simulate",
          exit_code::kUnsupported, v);
      rc != 0)
    return rc;
  const validator::Result& r = v.result;
  std::vector<std::string> trajectories;
  for (size_t i = 0; i < v.texts.size(); ++i)
    trajectories.push_back(
        v.world->explain(r.actions[i], r.args[i], r.worlds[i], r.worlds[i + 1]).trajectory);
  const int rc = replay_plan(*v.world, o.domain, o.problem, r.cost, v.texts, r.actions, r.args,
                             r.worlds, trajectories, o.out);
  if (o.plugins.stats) v.world->print_stats(std::cout);
  return rc;
}

}  // namespace betty::cli
