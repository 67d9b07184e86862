// Host side of the plugin ABI (betty/plugin.h): opening plugins and calling them safely.
//
//   auto lib = attachments::LoadedPlugin::open("build/examples/libgrid.so");   // or find_plugin()
//   attachments::PluginInstance grid(*lib, {{"map", "maze.txt"}}, object_names);
//   std::string w0 = grid.initial_world();
//   bool free = grid.predicate(lib->predicate_index("free"), {3}, w0);
//
// Everything a plugin can do wrong is a PluginError whose message names the plugin (file and
// name), the call, and for predicates and effects the arguments: a missing file, a missing entry
// point, an ABI mismatch, a malformed info struct, a failing or throwing call, or garbage answers
// (a truth value other than 0/1, a cost outside [0, BETTY_MAX_COST], not exactly one initial
// world). The planner never crashes on these; it reports them with exit code 33.
#pragma once

#include <betty/plugin.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace betty::attachments {

class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A plugin refused its input (a malformed world file, reported with BETTY_ERROR_INPUT): an input
// error for the user (exit 31), not a fault of the plugin. The message is the plugin's own
// (file:line:column: ...).
class PluginInputError : public PluginError {
 public:
  using PluginError::PluginError;
};

class LoadedPlugin {
 public:
  // Opens the shared library and checks its info struct. Throws PluginError.
  static std::unique_ptr<LoadedPlugin> open(const std::string& path);
  ~LoadedPlugin();
  LoadedPlugin(const LoadedPlugin&) = delete;
  LoadedPlugin& operator=(const LoadedPlugin&) = delete;

  const betty_plugin_info& info() const { return *info_; }
  const std::string& path() const { return path_; }
  std::string name() const { return info_->name; }
  // Index of a predicate or effect by name, or -1.
  int predicate_index(std::string_view name) const;
  int effect_index(std::string_view name) const;
  bool deterministic() const { return (info_->capabilities & BETTY_CAP_DETERMINISTIC) != 0; }
  // Relaxed forms for heuristics (ABI version 3, BETTY_CAP_RELAXED; checked when opened).
  bool relaxed() const {
    return info_->abi_version >= 3 && (info_->capabilities & BETTY_CAP_RELAXED) != 0;
  }
  // "plugin 'grid' (build/libgrid.so)", for messages.
  std::string describe() const;

 private:
  LoadedPlugin(std::string path, void* handle, const betty_plugin_info* info)
      : path_(std::move(path)), handle_(handle), info_(info) {}
  std::string path_;
  void* handle_;
  const betty_plugin_info* info_;
};

// Finds a plugin by name: NAME itself if it is a path to a file, else libNAME.so or NAME.so in the
// directories of `search_path` (in order). Throws PluginError listing where it looked.
std::string find_plugin(const std::string& name, const std::vector<std::string>& search_path);

// The non-empty parts of a colon-separated list of directories.
std::vector<std::string> split_path(const std::string& path);

// The directories of the BETTY_PLUGIN_PATH environment variable (colon-separated).
std::vector<std::string> plugin_path_from_environment();

// An outcome as a plugin gives it: the next world's bytes and the step's cost (PluginWorld interns
// the bytes into a planner::WorldOutcome).
struct PluginOutcome {
  std::string world;
  int64_t cost;
};

class PluginInstance {
 public:
  PluginInstance(const LoadedPlugin& plugin,
                 const std::vector<std::pair<std::string, std::string>>& options,
                 const std::vector<std::string>& objects);
  ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  std::string initial_world();
  bool predicate(uint32_t id, const std::vector<int32_t>& args, std::string_view world);
  std::vector<PluginOutcome> effect(uint32_t id, const std::vector<int32_t>& args,
                                   std::string_view world);
  // True when the plugin has no check or accepts the step `action` `args` from `from` to `to`.
  bool check_transition(const std::string& action, const std::vector<int32_t>& args,
                        std::string_view from, std::string_view to);
  // The relaxed form of predicate `id` (LoadedPlugin::relaxed() plugins only).
  bool relaxed(uint32_t id, const std::vector<int32_t>& args, std::string_view world);
  bool has_transition_check() const { return plugin_.info().check_transition != nullptr; }
  // Whether the plugin already knows it would reject the step (ABI version 6, known_rejection);
  // false for a plugin without that function.
  bool known_rejection(const std::string& action, const std::vector<int32_t>& args,
                       std::string_view from, std::string_view to);
  // What an accepted step costs beyond its outcome's cost (ABI version 6, transition_cost);
  // 0 for a plugin without that function.
  int64_t transition_cost(const std::string& action, const std::vector<int32_t>& args,
                          std::string_view from, std::string_view to);
  bool has_transition_cost() const {
    return plugin_.info().abi_version >= 6 && plugin_.info().transition_cost != nullptr &&
           plugin_.info().check_transition != nullptr;
  }
  bool has_known_rejection() const {
    return plugin_.info().abi_version >= 6 && plugin_.info().known_rejection != nullptr &&
           plugin_.info().check_transition != nullptr;
  }
  // The plan replayed in the plugin's simulation (ABI version 7, simulate_plan): a JSON object,
  // or "" for a plugin that has none or says nothing. worlds: one more than actions.
  std::string simulate_plan(const std::vector<std::string>& actions,
                            const std::vector<std::vector<int32_t>>& args,
                            const std::vector<std::string_view>& worlds);
  bool has_simulate_plan() const {
    return plugin_.info().abi_version >= 7 && plugin_.info().simulate_plan != nullptr;
  }
  // A JSON description of `world` (ABI version 2, describe_world), or "" when there is none.
  std::string describe_world(std::string_view world);
  bool has_describe() const;
  // A JSON description of what all worlds share (ABI version 3, describe_scene), or "" when
  // there is none.
  std::string describe_scene();
  // Why the transition check of the same step decided as it did (ABI version 5,
  // explain_transition): a JSON object, or "" when the plugin says nothing.
  std::string explain_transition(const std::string& action, const std::vector<int32_t>& args,
                                 std::string_view from, std::string_view to);

 private:
  std::string call_text(const betty_symbol& s, const std::vector<int32_t>& args) const;
  const LoadedPlugin& plugin_;
  std::vector<std::string> objects_;
  void* instance_ = nullptr;
};

}  // namespace betty::attachments
