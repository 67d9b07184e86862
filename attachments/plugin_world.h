// The world model of a domain with semantic attachments, over loaded plugins.
//
//   attachments::PluginWorld::Config config;
//   config.plugin_files = {"build/examples/gridworld/libgridworld.so"};  // --plugin
//   config.search_path = attachments::plugin_path_from_environment();     // BETTY_PLUGIN_PATH
//   config.options["gridworld"] = {{"map", "maze.txt"}};
//   attachments::PluginWorld world(domain, problem, config);
//   planner::SearchOptions opt; opt.world = &world; ...
//
// Every plugin the domain names (:attached-predicates NAME ..., :attached-effects NAME ...) is
// bound when the model is built: found among `plugin_files` by its info name, else by name in the
// search path, opened, checked to provide every predicate and effect the domain declares for it
// with the same arity, and started with its options and the problem's object names. Each plugin
// has its own world; the model's world is the tuple of them, interned (equal tuples, equal
// WorldId). Answers of deterministic plugins are cached by (predicate or effect, arguments,
// plugin world); others are asked every time. All failures are PluginErrors naming plugin,
// predicate and arguments.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "attachments/loader.h"
#include "pddl/ast.h"
#include "planner/tuple_set.h"
#include "planner/world.h"

namespace betty::attachments {

class PluginWorld : public planner::WorldModel {
 public:
  struct Config {
    std::vector<std::string> plugin_files;  // opened first; matched to the domain by their name
    std::vector<std::string> search_path;   // directories for the plugins not given as files
    // Options per plugin name, and options every plugin receives (e.g. world=FILE).
    std::map<std::string, std::vector<std::pair<std::string, std::string>>> options;
    std::vector<std::pair<std::string, std::string>> common_options;
    bool cache = true;  // false: ask even deterministic plugins every time (for tests)
  };
  PluginWorld(const pddl::Domain& domain, const pddl::Problem& problem, const Config& config);
  ~PluginWorld() override;

  planner::WorldId initial_world() override;
  bool holds(int predicate, const std::vector<int>& args, planner::WorldId w) override;
  void apply(int effect, const std::vector<int>& args, planner::WorldId w,
             std::vector<planner::WorldOutcome>& out) override;
  bool accepts(int action, const std::vector<int>& args, planner::WorldId from, planner::WorldId to,
               std::string& why) override;
  // Whether some plugin with a transition check knows it would reject the step (ABI version 6,
  // known_rejection).
  bool knows_rejections() const override;
  // The sum of the plugins' transition_cost (ABI version 6) for the step.
  bool has_extra_costs() const override;
  int64_t extra_cost(int action, const std::vector<int>& args, planner::WorldId from,
                     planner::WorldId to) override;
  bool known_rejected(int action, const std::vector<int>& args, planner::WorldId from,
                      planner::WorldId to) override;

  // Relaxed forms (ABI version 3) of the plugins that offer them, in the domain's indices.
  bool has_relaxation(int predicate) const override;
  bool relaxed_holds(int predicate, const std::vector<int>& args, planner::WorldId w) override;
  std::vector<Influence> influences() const override;

  double plugin_seconds() const override;
  // The world as a JSON object {"<plugin>": <its description>, ...} of the plugins that describe
  // their worlds (ABI version 2, describe_world); "{}" when none does.
  std::string describe(planner::WorldId w);
  // What the plugins' worlds share, as {"<plugin>": <its scene description>, ...} of the plugins
  // that describe one (ABI version 3, describe_scene); "{}" when none does.
  std::string describe_scene();
  // A plan's step, `action` with `args` from world `from` to `to`, as the plugins explain it
  // (ABI version 5, explain_transition). `trajectory`: a JSON array of the worlds between the
  // two, each {"<plugin>": <its description>, ...} (a plugin that gives none is described where
  // the step starts), "" when no plugin gives one; `reasons`: what the plugins say against the
  // step (e.g. no motion found), each "<plugin>: <reason>", for a step they accepted all the same.
  struct Explanation {
    std::string trajectory;
    std::vector<std::string> reasons;
    std::vector<std::string> notes;  // about a step that has its trajectory ("note")
  };
  Explanation explain(int action, const std::vector<int>& args, planner::WorldId from,
                      planner::WorldId to);
  // A whole plan replayed in the plugins' own simulations (ABI version 7, simulate_plan):
  // actions[i] with args[i] from worlds[i] to worlds[i + 1]. A JSON object {"<plugin>": <its
  // replay>, ...} of the plugins that simulate; "{}" when none does.
  std::string simulate(const std::vector<int>& actions, const std::vector<std::vector<int>>& args,
                       const std::vector<planner::WorldId>& worlds);
  bool can_simulate() const;
  size_t num_worlds() const { return worlds_.size(); }
  // The world bytes plugin `name` gave for world w ("" where no plugin has that name): for tools
  // and benchmarks that decode a plugin's worlds themselves.
  std::string world_bytes(planner::WorldId w, const std::string& name) const;
  // Plugins that were given as files but that the domain does not use.
  const std::vector<std::string>& unused_plugins() const { return unused_; }

  struct SymbolStats {
    std::string name;  // "predicate free-path" / "effect walk" / "transition check"
    uint64_t calls = 0, cache_hits = 0;
    double seconds = 0;
  };
  struct PluginStats {
    std::string plugin;  // describe() of the plugin
    std::vector<SymbolStats> symbols;
  };
  std::vector<PluginStats> stats() const;
  // The statistics as a table (per plugin and per predicate/effect: calls, hits, time).
  void print_stats(std::ostream& out) const;

 private:
  struct Bound;  // a plugin with its instance, interned worlds and caches
  planner::WorldId intern(const std::vector<uint32_t>& parts);
  // A predicate's answer (relaxed: its relaxed form), from the cache where the plugin is cached.
  bool truth(int predicate, const std::vector<int>& args, planner::WorldId w, bool relaxed);

  const pddl::Domain& domain_;
  std::vector<std::unique_ptr<Bound>> plugins_;        // one per Domain::plugins entry
  std::vector<std::pair<int, int>> predicate_target_;  // per domain predicate: plugin, index
  std::vector<std::pair<int, int>> effect_target_;     // per attached effect: plugin, index
  planner::TupleSet worlds_;                           // tuples of per-plugin world ids
  std::vector<std::string> unused_;
  std::vector<int32_t> key_;
  std::vector<uint32_t> parts_;
};

}  // namespace betty::attachments
