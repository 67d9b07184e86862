#include "attachments/loader.h"

#include <dlfcn.h>
#include <sys/stat.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <set>
#include <stdexcept>

namespace betty::attachments {

namespace {

bool is_file(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// The message of a failed call. A plugin that ran out of memory says "out of memory" (the C++
// wrapper does for std::bad_alloc): that is betty's out-of-memory (exit 22), not a plugin error.
std::string message_of(betty_error& e) {
  e.message[BETTY_ERROR_CAPACITY - 1] = '\0';
  if (std::strcmp(e.message, BETTY_OUT_OF_MEMORY_MESSAGE) == 0) throw std::bad_alloc();
  return e.message[0] ? e.message : "(no message)";
}

void check_symbols(const std::string& where, const char* kind, const betty_symbol* symbols,
                   uint32_t count) {
  if (count == 0) return;
  if (!symbols)
    throw PluginError(where + ": declares " + std::to_string(count) + " " + kind + " but no table");
  std::set<std::string> seen;
  for (uint32_t i = 0; i < count; ++i) {
    if (!symbols[i].name || !symbols[i].name[0]) {
      throw PluginError(where + ": " + kind + " #" + std::to_string(i) + " has no name");
    }
    if (symbols[i].arity > 64) {
      throw PluginError(where + ": " + kind + " '" + symbols[i].name + "' has arity " +
                        std::to_string(symbols[i].arity));
    }
    if (!seen.insert(symbols[i].name).second) {
      throw PluginError(where + ": " + kind + " '" + symbols[i].name + "' is declared twice");
    }
  }
}

// The relaxed forms of a version-3 plugin with BETTY_CAP_RELAXED: a relaxed function, listed
// predicates that exist, influences naming existing effects and predicates with argument maps
// into the effect's arguments.
void check_relaxed(const std::string& where, const betty_plugin_info& info) {
  if (!info.relaxed)
    throw PluginError(where + ": declares BETTY_CAP_RELAXED but no relaxed function");
  if (info.num_relaxed_predicates && !info.relaxed_predicates)
    throw PluginError(where + ": declares relaxed predicates but no table");
  for (uint32_t i = 0; i < info.num_relaxed_predicates; ++i) {
    if (info.relaxed_predicates[i] >= info.num_predicates)
      throw PluginError(where + ": relaxed predicate #" + std::to_string(i) + " is index " +
                        std::to_string(info.relaxed_predicates[i]) + ", but there are " +
                        std::to_string(info.num_predicates) + " predicates");
  }
  if (info.num_influences && !info.influences)
    throw PluginError(where + ": declares influences but no table");
  for (uint32_t i = 0; i < info.num_influences; ++i) {
    const betty_influence& in = info.influences[i];
    std::string what = where + ": influence #" + std::to_string(i);
    if (in.effect >= info.num_effects || in.predicate >= info.num_predicates)
      throw PluginError(what + " names effect " + std::to_string(in.effect) + " and predicate " +
                        std::to_string(in.predicate) + ", which do not exist");
    uint32_t arity = info.predicates[in.predicate].arity;
    if (arity && !in.args) throw PluginError(what + " has no argument map");
    for (uint32_t k = 0; k < arity; ++k) {
      if (in.args[k] < -1 || in.args[k] >= static_cast<int32_t>(info.effects[in.effect].arity))
        throw PluginError(what + " maps argument " + std::to_string(k) + " of '" +
                          info.predicates[in.predicate].name + "' to " +
                          std::to_string(in.args[k]) + ", not an argument of effect '" +
                          info.effects[in.effect].name + "' (or -1)");
    }
  }
}

// The sink betty hands to plugins: it copies every reported world.
struct Sink {
  std::vector<PluginOutcome> outcomes;
};
extern "C" void collect_outcome(betty_outcomes* sink, betty_bytes world, int64_t cost) {
  auto* s = reinterpret_cast<Sink*>(sink);
  s->outcomes.push_back(
      {std::string(reinterpret_cast<const char*>(world.data), world.data ? world.size : 0), cost});
}

extern "C" void collect_text(betty_text* sink, const char* data, size_t size) {
  if (data && size) reinterpret_cast<std::string*>(sink)->append(data, size);
}

}  // namespace

std::unique_ptr<LoadedPlugin> LoadedPlugin::open(const std::string& path) {
  if (!is_file(path)) throw PluginError("plugin file " + path + " does not exist");
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = ::dlerror();
    throw PluginError("cannot load plugin " + path + ": " + (err ? err : "unknown error"));
  }
  auto fail = [&](const std::string& msg) {
    ::dlclose(handle);
    throw PluginError("plugin " + path + ": " + msg);
  };
  void* sym = ::dlsym(handle, BETTY_PLUGIN_ENTRY_NAME);
  if (!sym)
    fail("no entry point " BETTY_PLUGIN_ENTRY_NAME
         " (is it a betty plugin built with BETTY_PLUGIN?)");
  auto entry = reinterpret_cast<betty_plugin_entry_fn>(sym);
  const betty_plugin_info* info = entry();
  if (!info) fail("the entry point returned no plugin info");
  if (info->abi_version < 1 || info->abi_version > BETTY_PLUGIN_ABI_VERSION) {
    fail("built for plugin ABI version " + std::to_string(info->abi_version) +
         ", betty reads versions 1 to " + std::to_string(BETTY_PLUGIN_ABI_VERSION) +
         "; rebuild it against this betty");
  }
  // Version 1 ended before describe_world, version 2 before the relaxed forms, version 3
  // before describe_scene, version 4 before explain_transition, version 5 before
  // known_rejection, version 6 before simulate_plan.
  size_t expected = info->abi_version == 1   ? offsetof(betty_plugin_info, describe_world)
                    : info->abi_version == 2 ? offsetof(betty_plugin_info, num_relaxed_predicates)
                    : info->abi_version == 3 ? offsetof(betty_plugin_info, describe_scene)
                    : info->abi_version == 4 ? offsetof(betty_plugin_info, explain_transition)
                    : info->abi_version == 5 ? offsetof(betty_plugin_info, known_rejection)
                    : info->abi_version == 6 ? offsetof(betty_plugin_info, simulate_plan)
                                             : sizeof(betty_plugin_info);
  if (info->struct_size < expected) {
    fail("its info struct has " + std::to_string(info->struct_size) + " bytes, expected " +
         std::to_string(expected));
  }
  if (!info->name || !info->name[0]) fail("has no name");
  if (!info->create || !info->destroy || !info->initial_world)
    fail("lacks create, destroy or initial_world");
  if (info->num_predicates && !info->predicate)
    fail("declares predicates but no predicate function");
  if (info->num_effects && !info->effect) fail("declares effects but no effect function");
  try {
    check_symbols("plugin " + path, "predicate", info->predicates, info->num_predicates);
    check_symbols("plugin " + path, "effect", info->effects, info->num_effects);
    if (info->abi_version >= 3 && (info->capabilities & BETTY_CAP_RELAXED))
      check_relaxed("plugin " + path, *info);
  } catch (...) {
    ::dlclose(handle);
    throw;
  }
  return std::unique_ptr<LoadedPlugin>(new LoadedPlugin(path, handle, info));
}

LoadedPlugin::~LoadedPlugin() {
  if (handle_) ::dlclose(handle_);
}

int LoadedPlugin::predicate_index(std::string_view name) const {
  for (uint32_t i = 0; i < info_->num_predicates; ++i) {
    if (name == info_->predicates[i].name) return static_cast<int>(i);
  }
  return -1;
}

int LoadedPlugin::effect_index(std::string_view name) const {
  for (uint32_t i = 0; i < info_->num_effects; ++i) {
    if (name == info_->effects[i].name) return static_cast<int>(i);
  }
  return -1;
}

std::string LoadedPlugin::describe() const {
  return "plugin '" + std::string(info_->name) + "' (" + path_ + ")";
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> dirs;
  size_t start = 0;
  while (start <= path.size()) {
    size_t colon = path.find(':', start);
    std::string d =
        path.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!d.empty()) dirs.push_back(d);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return dirs;
}

std::vector<std::string> plugin_path_from_environment() {
  const char* env = std::getenv("BETTY_PLUGIN_PATH");
  return env ? split_path(env) : std::vector<std::string>{};
}

std::string find_plugin(const std::string& name, const std::vector<std::string>& search_path) {
  if (name.find('/') != std::string::npos || is_file(name)) {
    if (is_file(name)) return name;
    throw PluginError("plugin file " + name + " does not exist");
  }
  std::string looked;
  for (const std::string& dir : search_path) {
    for (const std::string& file : {"lib" + name + ".so", name + ".so"}) {
      std::string p = dir + "/" + file;
      if (is_file(p)) return p;
      looked += " " + p;
    }
  }
  throw PluginError(
      "no plugin named '" + name + "' in the plugin path" +
      (looked.empty()
           ? std::string(" (empty: set BETTY_PLUGIN_PATH or give the plugin file itself)")
           : " (looked for" + looked + ")"));
}

PluginInstance::PluginInstance(const LoadedPlugin& plugin,
                               const std::vector<std::pair<std::string, std::string>>& options,
                               const std::vector<std::string>& objects)
    : plugin_(plugin), objects_(objects) {
  std::vector<betty_option> opts;
  for (const auto& [k, v] : options) opts.push_back({k.c_str(), v.c_str()});
  std::vector<const char*> names;
  for (const auto& o : objects_) names.push_back(o.c_str());
  betty_error err{};
  instance_ = plugin.info().create(opts.data(), opts.size(), names.data(), names.size(), &err);
  if (!instance_) {
    if (err.kind == BETTY_ERROR_INPUT && plugin.info().abi_version >= 2)
      throw PluginInputError(message_of(err));
    throw PluginError(plugin.describe() + " failed to start: " + message_of(err));
  }
}

PluginInstance::~PluginInstance() {
  if (instance_) plugin_.info().destroy(instance_);
}

std::string PluginInstance::call_text(const betty_symbol& s,
                                      const std::vector<int32_t>& args) const {
  std::string t = "(" + std::string(s.name);
  for (int32_t a : args) {
    t += " ";
    t += a >= 0 && static_cast<size_t>(a) < objects_.size() ? objects_[a] : "#" + std::to_string(a);
  }
  return t + ")";
}

std::string PluginInstance::initial_world() {
  Sink sink;
  betty_error err{};
  int rc = plugin_.info().initial_world(instance_, reinterpret_cast<betty_outcomes*>(&sink),
                                        &collect_outcome, &err);
  if (rc != BETTY_OK)
    throw PluginError(plugin_.describe() + " failed to give an initial world: " + message_of(err));
  if (sink.outcomes.size() != 1) {
    throw PluginError(plugin_.describe() + " gave " + std::to_string(sink.outcomes.size()) +
                      " initial worlds, expected exactly one");
  }
  return std::move(sink.outcomes[0].world);
}

bool PluginInstance::predicate(uint32_t id, const std::vector<int32_t>& args,
                               std::string_view world) {
  const betty_symbol& s = plugin_.info().predicates[id];
  if (args.size() != s.arity) {
    throw PluginError(plugin_.describe() + ": predicate " + call_text(s, args) + " needs " +
                      std::to_string(s.arity) + " arguments");
  }
  int value = -1;
  betty_error err{};
  betty_bytes w{reinterpret_cast<const uint8_t*>(world.data()), world.size()};
  int rc = plugin_.info().predicate(instance_, id, args.data(), w, &value, &err);
  if (rc != BETTY_OK) {
    throw PluginError(plugin_.describe() + " failed on predicate " + call_text(s, args) + ": " +
                      message_of(err));
  }
  if (value != 0 && value != 1) {
    throw PluginError(plugin_.describe() + " answered predicate " + call_text(s, args) + " with " +
                      std::to_string(value) + ", not 0 or 1");
  }
  return value == 1;
}

std::vector<PluginOutcome> PluginInstance::effect(uint32_t id, const std::vector<int32_t>& args,
                                                 std::string_view world) {
  const betty_symbol& s = plugin_.info().effects[id];
  if (args.size() != s.arity) {
    throw PluginError(plugin_.describe() + ": effect " + call_text(s, args) + " needs " +
                      std::to_string(s.arity) + " arguments");
  }
  Sink sink;
  betty_error err{};
  betty_bytes w{reinterpret_cast<const uint8_t*>(world.data()), world.size()};
  int rc = plugin_.info().effect(instance_, id, args.data(), w,
                                 reinterpret_cast<betty_outcomes*>(&sink), &collect_outcome, &err);
  if (rc != BETTY_OK) {
    throw PluginError(plugin_.describe() + " failed on effect " + call_text(s, args) + ": " +
                      message_of(err));
  }
  for (const PluginOutcome& o : sink.outcomes) {
    if (o.cost < 0 || o.cost > BETTY_MAX_COST) {
      throw PluginError(plugin_.describe() + " gave effect " + call_text(s, args) + " the cost " +
                        std::to_string(o.cost) + "; costs must be between 0 and 2^40");
    }
  }
  return std::move(sink.outcomes);
}

bool PluginInstance::check_transition(const std::string& action, const std::vector<int32_t>& args,
                                      std::string_view from, std::string_view to) {
  if (!plugin_.info().check_transition) return true;
  int accepted = -1;
  betty_error err{};
  betty_bytes f{reinterpret_cast<const uint8_t*>(from.data()), from.size()};
  betty_bytes t{reinterpret_cast<const uint8_t*>(to.data()), to.size()};
  int rc =
      plugin_.info().check_transition(instance_, action.c_str(), args.data(),
                                      static_cast<uint32_t>(args.size()), f, t, &accepted, &err);
  betty_symbol step{action.c_str(), static_cast<uint32_t>(args.size())};
  if (rc != BETTY_OK) {
    throw PluginError(plugin_.describe() + " failed to check the step " + call_text(step, args) +
                      ": " + message_of(err));
  }
  if (accepted != 0 && accepted != 1) {
    throw PluginError(plugin_.describe() + " answered the transition check of " +
                      call_text(step, args) + " with " + std::to_string(accepted) + ", not 0 or 1");
  }
  return accepted == 1;
}

bool PluginInstance::known_rejection(const std::string& action, const std::vector<int32_t>& args,
                                     std::string_view from, std::string_view to) {
  if (!has_known_rejection()) return false;
  int rejected = -1;
  betty_error err{};
  betty_bytes f{reinterpret_cast<const uint8_t*>(from.data()), from.size()};
  betty_bytes t{reinterpret_cast<const uint8_t*>(to.data()), to.size()};
  int rc =
      plugin_.info().known_rejection(instance_, action.c_str(), args.data(),
                                     static_cast<uint32_t>(args.size()), f, t, &rejected, &err);
  betty_symbol step{action.c_str(), static_cast<uint32_t>(args.size())};
  if (rc != BETTY_OK) {
    throw PluginError(plugin_.describe() + " failed to say whether it knows the step " +
                      call_text(step, args) + " rejected: " + message_of(err));
  }
  if (rejected != 0 && rejected != 1) {
    throw PluginError(plugin_.describe() + " answered known_rejection of " + call_text(step, args) +
                      " with " + std::to_string(rejected) + ", not 0 or 1");
  }
  return rejected == 1;
}

int64_t PluginInstance::transition_cost(const std::string& action, const std::vector<int32_t>& args,
                                        std::string_view from, std::string_view to) {
  if (!has_transition_cost()) return 0;
  int64_t extra = -1;
  betty_error err{};
  betty_bytes f{reinterpret_cast<const uint8_t*>(from.data()), from.size()};
  betty_bytes t{reinterpret_cast<const uint8_t*>(to.data()), to.size()};
  int rc = plugin_.info().transition_cost(instance_, action.c_str(), args.data(),
                                          static_cast<uint32_t>(args.size()), f, t, &extra, &err);
  betty_symbol step{action.c_str(), static_cast<uint32_t>(args.size())};
  if (rc != BETTY_OK) {
    throw PluginError(plugin_.describe() + " failed to cost the step " + call_text(step, args) +
                      ": " + message_of(err));
  }
  if (extra < 0 || extra > (int64_t{1} << 40)) {
    throw PluginError(plugin_.describe() + " gave the step " + call_text(step, args) +
                      " the extra cost " + std::to_string(extra) + ", not in [0, 2^40]");
  }
  return extra;
}

bool PluginInstance::relaxed(uint32_t id, const std::vector<int32_t>& args,
                             std::string_view world) {
  const betty_symbol& s = plugin_.info().predicates[id];
  int value = -1;
  betty_error err{};
  betty_bytes w{reinterpret_cast<const uint8_t*>(world.data()), world.size()};
  int rc = plugin_.info().relaxed(instance_, id, args.data(), w, &value, &err);
  if (rc != BETTY_OK) {
    throw PluginError(plugin_.describe() + " failed on the relaxed form of " + call_text(s, args) +
                      ": " + message_of(err));
  }
  if (value != 0 && value != 1) {
    throw PluginError(plugin_.describe() + " answered the relaxed form of " + call_text(s, args) +
                      " with " + std::to_string(value) + ", not 0 or 1");
  }
  return value == 1;
}

std::string PluginInstance::explain_transition(const std::string& action,
                                               const std::vector<int32_t>& args,
                                               std::string_view from, std::string_view to) {
  std::string text;
  if (plugin_.info().abi_version < 5 || !plugin_.info().explain_transition) return text;
  betty_error err{};
  betty_bytes f{reinterpret_cast<const uint8_t*>(from.data()), from.size()};
  betty_bytes t{reinterpret_cast<const uint8_t*>(to.data()), to.size()};
  int rc = plugin_.info().explain_transition(
      instance_, action.c_str(), args.data(), static_cast<uint32_t>(args.size()), f, t,
      reinterpret_cast<betty_text*>(&text), &collect_text, &err);
  if (rc != BETTY_OK) {
    betty_symbol step{action.c_str(), static_cast<uint32_t>(args.size())};
    throw PluginError(plugin_.describe() + " failed to explain the step " + call_text(step, args) +
                      ": " + message_of(err));
  }
  return text;
}

std::string PluginInstance::simulate_plan(const std::vector<std::string>& actions,
                                          const std::vector<std::vector<int32_t>>& args,
                                          const std::vector<std::string_view>& worlds) {
  std::string text;
  if (!has_simulate_plan()) return text;
  if (args.size() != actions.size() || worlds.size() != actions.size() + 1)
    throw std::invalid_argument("simulate_plan: a plan of n steps has n + 1 worlds");
  std::vector<const char*> a;
  std::vector<const int32_t*> g;
  std::vector<uint32_t> n;
  std::vector<betty_bytes> w;
  for (size_t i = 0; i < actions.size(); ++i) {
    a.push_back(actions[i].c_str());
    g.push_back(args[i].data());
    n.push_back(static_cast<uint32_t>(args[i].size()));
  }
  for (std::string_view x : worlds) w.push_back({reinterpret_cast<const uint8_t*>(x.data()), x.size()});
  betty_error err{};
  int rc = plugin_.info().simulate_plan(instance_, static_cast<uint32_t>(actions.size()), a.data(),
                                        g.data(), n.data(), w.data(),
                                        reinterpret_cast<betty_text*>(&text), &collect_text, &err);
  if (rc != BETTY_OK)
    throw PluginError(plugin_.describe() + " failed to simulate the plan: " + message_of(err));
  return text;
}

std::string PluginInstance::describe_scene() {
  std::string text;
  if (plugin_.info().abi_version < 4 || !plugin_.info().describe_scene) return text;
  betty_error err{};
  int rc = plugin_.info().describe_scene(instance_, reinterpret_cast<betty_text*>(&text),
                                         &collect_text, &err);
  if (rc != BETTY_OK)
    throw PluginError(plugin_.describe() + " failed to describe its scene: " + message_of(err));
  return text;
}

bool PluginInstance::has_describe() const {
  return plugin_.info().abi_version >= 2 && plugin_.info().describe_world != nullptr;
}

std::string PluginInstance::describe_world(std::string_view world) {
  std::string text;
  if (!has_describe()) return text;
  betty_error err{};
  betty_bytes w{reinterpret_cast<const uint8_t*>(world.data()), world.size()};
  int rc = plugin_.info().describe_world(instance_, w, reinterpret_cast<betty_text*>(&text),
                                         &collect_text, &err);
  if (rc != BETTY_OK)
    throw PluginError(plugin_.describe() + " failed to describe a world: " + message_of(err));
  return text;
}

}  // namespace betty::attachments
