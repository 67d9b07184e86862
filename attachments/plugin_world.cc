#include "attachments/plugin_world.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

namespace betty::attachments {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A plugin world for a message: its bytes quoted when they are short printable text, else their
// size and first bytes in hex.
std::string describe_bytes(const std::string& w) {
  bool text = w.size() <= 64;
  for (unsigned char c : w) text = text && c >= 0x20 && c < 0x7f;
  if (text) return "\"" + w + "\"";
  std::string s = std::to_string(w.size()) + " bytes";
  char hex[4];
  for (size_t i = 0; i < w.size() && i < 8; ++i) {
    std::snprintf(hex, sizeof hex, "%02x", static_cast<unsigned char>(w[i]));
    s += (i ? "" : " ") + std::string(hex);
  }
  return s + (w.size() > 8 ? "..." : "");
}

}  // namespace

struct PluginWorld::Bound {
  std::unique_ptr<LoadedPlugin> library;
  std::unique_ptr<PluginInstance> instance;
  bool cached = false;  // deterministic, and caching not switched off
  // Interned plugin worlds.
  std::vector<std::string> worlds;
  std::unordered_map<std::string, uint32_t> world_index;
  // Caches, keyed by [symbol, plugin world, args...]: truth values of predicates and of their
  // relaxed forms, outcomes of effects.
  struct Truths {
    planner::TupleSet keys;
    std::vector<char> values;
  };
  Truths predicate_truths, relaxed_truths;
  planner::TupleSet effect_keys;
  std::vector<std::pair<uint32_t, uint32_t>> effect_ranges;   // into effect_outcomes
  std::vector<std::pair<uint32_t, int64_t>> effect_outcomes;  // plugin world, cost
  std::vector<char> has_relaxed;  // per plugin predicate: listed as having a relaxed form
  // Statistics per predicate, per effect, per relaxed form, and for the transition check.
  std::vector<SymbolStats> predicate_stats, effect_stats, relaxed_stats;
  SymbolStats check_stats, known_stats, cost_stats;

  uint32_t intern(std::string bytes) {
    auto [it, fresh] = world_index.emplace(bytes, static_cast<uint32_t>(worlds.size()));
    if (fresh) worlds.push_back(std::move(bytes));
    return it->second;
  }
};

PluginWorld::PluginWorld(const pddl::Domain& domain, const pddl::Problem& problem,
                         const Config& config)
    : domain_(domain) {
  // Open the given files first; the domain's plugins are matched to them by name.
  // The same file given twice is one plugin; two files that report the same name are ambiguous.
  std::vector<std::unique_ptr<LoadedPlugin>> given;
  std::vector<std::string> given_names;  // "FILE reports the name 'x'", for messages
  for (const std::string& file : config.plugin_files) {
    std::unique_ptr<LoadedPlugin> lib = LoadedPlugin::open(file);
    bool duplicate = false;
    for (const auto& g : given) {
      if (g->name() != lib->name()) continue;
      std::error_code ec1;
      if (std::filesystem::equivalent(g->path(), lib->path(), ec1) && !ec1) {
        duplicate = true;
        break;
      }
      throw PluginError("two plugin files report the name '" + lib->name() + "': " + g->path() +
                        " and " + lib->path() + "; give one of them");
    }
    if (duplicate) continue;
    given_names.push_back(file + " reports the name '" + lib->name() + "'");
    given.push_back(std::move(lib));
  }
  std::vector<std::string> objects;
  for (const auto& o : problem.objects) objects.push_back(o.name);

  for (const pddl::PluginRef& ref : domain.plugins) {
    auto b = std::make_unique<Bound>();
    for (auto& g : given) {
      if (g && g->name() == ref.name) {
        b->library = std::move(g);
        break;
      }
    }
    if (!b->library) {
      try {
        b->library = LoadedPlugin::open(find_plugin(ref.name, config.search_path));
      } catch (const PluginError& e) {
        std::string files;
        for (const std::string& g : given_names) files += (files.empty() ? "" : "; ") + g;
        throw PluginError(pddl::format_position(domain.file, ref.loc) +
                          "the domain needs plugin '" + ref.name + "': " + e.what() +
                          (files.empty() ? " (give it with --plugin FILE)"
                                         : " (no plugin file given has that name: " + files + ")"));
      }
      if (b->library->name() != ref.name) {
        throw PluginError(pddl::format_position(domain.file, ref.loc) +
                          "the domain needs plugin '" + ref.name + "', but " + b->library->path() +
                          " is " + b->library->describe());
      }
    }
    b->cached = b->library->deterministic() && config.cache;
    plugins_.push_back(std::move(b));
  }
  for (auto& g : given) {
    if (g) unused_.push_back(g->describe());
  }

  // Every attached predicate and effect must be provided, with its arity.
  auto bind = [&](const std::string& kind, const std::string& name, size_t arity, int plugin,
                  const pddl::SourceLocation& loc, bool effect) -> std::pair<int, int> {
    const LoadedPlugin& lib = *plugins_[plugin]->library;
    int index = effect ? lib.effect_index(name) : lib.predicate_index(name);
    if (index < 0) {
      throw PluginError(pddl::format_position(domain.file, loc) + lib.describe() + " provides no " +
                        kind + " '" + name + "'");
    }
    const betty_symbol& s = effect ? lib.info().effects[index] : lib.info().predicates[index];
    if (s.arity != arity) {
      throw PluginError(pddl::format_position(domain.file, loc) + kind + " '" + name + "' takes " +
                        std::to_string(arity) + " argument(s) in the domain but " +
                        std::to_string(s.arity) + " in " + lib.describe());
    }
    return {plugin, index};
  };
  predicate_target_.assign(domain.predicates.size(), {-1, -1});
  for (size_t p = 0; p < domain.predicates.size(); ++p) {
    const pddl::PredicateDecl& decl = domain.predicates[p];
    if (!decl.attached()) continue;
    predicate_target_[p] =
        bind("predicate", decl.name, decl.params.size(), decl.plugin, decl.loc, false);
  }
  for (const pddl::AttachedEffectDecl& decl : domain.attached_effects) {
    effect_target_.push_back(
        bind("effect", decl.name, decl.params.size(), decl.plugin, decl.loc, true));
  }

  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    std::vector<std::pair<std::string, std::string>> opts = config.common_options;
    auto it = config.options.find(domain.plugins[i].name);
    if (it != config.options.end()) opts.insert(opts.end(), it->second.begin(), it->second.end());
    b.instance = std::make_unique<PluginInstance>(*b.library, opts, objects);
    const betty_plugin_info& info = b.library->info();
    for (uint32_t k = 0; k < info.num_predicates; ++k)
      b.predicate_stats.push_back({std::string("predicate ") + info.predicates[k].name});
    for (uint32_t k = 0; k < info.num_effects; ++k)
      b.effect_stats.push_back({std::string("effect ") + info.effects[k].name});
    b.has_relaxed.assign(info.num_predicates, 0);
    if (b.library->relaxed()) {
      for (uint32_t k = 0; k < info.num_relaxed_predicates; ++k)
        b.has_relaxed[info.relaxed_predicates[k]] = 1;
    }
    for (uint32_t k = 0; k < info.num_predicates; ++k)
      b.relaxed_stats.push_back({std::string("relaxed ") + info.predicates[k].name});
    b.check_stats.name = "transition check";
    b.known_stats.name = "known rejection";
    b.cost_stats.name = "transition cost";
  }
}

PluginWorld::~PluginWorld() = default;

planner::WorldId PluginWorld::intern(const std::vector<uint32_t>& parts) {
  auto [id, fresh] = worlds_.insert(reinterpret_cast<const int32_t*>(parts.data()),
                                    static_cast<uint32_t>(parts.size()));
  (void)fresh;
  return id;
}

planner::WorldId PluginWorld::initial_world() {
  std::vector<uint32_t> parts;
  for (auto& b : plugins_) parts.push_back(b->intern(b->instance->initial_world()));
  return intern(parts);
}

bool PluginWorld::holds(int predicate, const std::vector<int>& args, planner::WorldId w) {
  return truth(predicate, args, w, false);
}

bool PluginWorld::has_relaxation(int predicate) const {
  auto [pi, index] = predicate_target_[predicate];
  return pi >= 0 && plugins_[pi]->has_relaxed[index];
}

bool PluginWorld::relaxed_holds(int predicate, const std::vector<int>& args, planner::WorldId w) {
  return !has_relaxation(predicate) || truth(predicate, args, w, true);
}

bool PluginWorld::truth(int predicate, const std::vector<int>& args, planner::WorldId w,
                        bool relaxed) {
  const int pi = predicate_target_[predicate].first, index = predicate_target_[predicate].second;
  Bound& b = *plugins_[pi];
  Bound::Truths& cache = relaxed ? b.relaxed_truths : b.predicate_truths;
  SymbolStats& st = (relaxed ? b.relaxed_stats : b.predicate_stats)[index];
  uint32_t pw = static_cast<uint32_t>(worlds_.get(w)[pi]);
  if (b.cached) {
    key_.assign({index, static_cast<int32_t>(pw)});
    key_.insert(key_.end(), args.begin(), args.end());
    int64_t cached = cache.keys.find(key_.data(), static_cast<uint32_t>(key_.size()));
    if (cached >= 0) {
      ++st.cache_hits;
      return cache.values[cached] != 0;
    }
  }
  ++st.calls;
  Clock::time_point t0 = Clock::now();
  std::vector<int32_t> a(args.begin(), args.end());
  bool value = relaxed ? b.instance->relaxed(static_cast<uint32_t>(index), a, b.worlds[pw])
                       : b.instance->predicate(static_cast<uint32_t>(index), a, b.worlds[pw]);
  st.seconds += seconds_since(t0);
  if (b.cached) {
    cache.keys.insert(key_.data(), static_cast<uint32_t>(key_.size()));
    cache.values.push_back(value ? 1 : 0);
  }
  return value;
}

std::vector<planner::WorldModel::Influence> PluginWorld::influences() const {
  std::vector<Influence> out;
  for (size_t e = 0; e < effect_target_.size(); ++e) {
    auto [pi, index] = effect_target_[e];
    const LoadedPlugin& lib = *plugins_[pi]->library;
    if (!lib.relaxed()) continue;
    const betty_plugin_info& info = lib.info();
    for (uint32_t k = 0; k < info.num_influences; ++k) {
      const betty_influence& in = info.influences[k];
      if (static_cast<int>(in.effect) != index) continue;
      // Every domain predicate bound to the influenced plugin predicate (there may be several
      // names for one, or none).
      for (size_t p = 0; p < predicate_target_.size(); ++p) {
        if (predicate_target_[p] != std::pair<int, int>(pi, static_cast<int>(in.predicate)))
          continue;
        Influence i;
        i.effect = static_cast<int>(e);
        i.predicate = static_cast<int>(p);
        i.args.assign(in.args, in.args + info.predicates[in.predicate].arity);
        out.push_back(std::move(i));
      }
    }
  }
  return out;
}

void PluginWorld::apply(int effect, const std::vector<int>& args, planner::WorldId w,
                        std::vector<planner::WorldOutcome>& out) {
  const int pi = effect_target_[effect].first, index = effect_target_[effect].second;
  Bound& b = *plugins_[pi];
  const int32_t* tuple = worlds_.get(w);
  parts_.assign(tuple, tuple + worlds_.length(w));
  uint32_t pw = parts_[pi];
  SymbolStats& st = b.effect_stats[index];
  auto emit = [&](uint32_t first, uint32_t last) {
    for (uint32_t i = first; i < last; ++i) {
      parts_[pi] = b.effect_outcomes[i].first;
      out.push_back({intern(parts_), b.effect_outcomes[i].second});
    }
  };
  if (b.cached) {
    key_.assign({index, static_cast<int32_t>(pw)});
    key_.insert(key_.end(), args.begin(), args.end());
    int64_t cached = b.effect_keys.find(key_.data(), static_cast<uint32_t>(key_.size()));
    if (cached >= 0) {
      ++st.cache_hits;
      auto [first, last] = b.effect_ranges[cached];
      emit(first, last);
      return;
    }
  }
  ++st.calls;
  Clock::time_point t0 = Clock::now();
  std::vector<PluginOutcome> next = b.instance->effect(
      static_cast<uint32_t>(index), std::vector<int32_t>(args.begin(), args.end()), b.worlds[pw]);
  st.seconds += seconds_since(t0);
  uint32_t first = static_cast<uint32_t>(b.effect_outcomes.size());
  for (PluginOutcome& o : next)
    b.effect_outcomes.emplace_back(b.intern(std::move(o.world)), o.cost);
  uint32_t last = static_cast<uint32_t>(b.effect_outcomes.size());
  if (b.cached) {
    b.effect_keys.insert(key_.data(), static_cast<uint32_t>(key_.size()));
    b.effect_ranges.emplace_back(first, last);
  }
  emit(first, last);
  if (!b.cached) b.effect_outcomes.resize(first);  // not kept
}

bool PluginWorld::accepts(int action, const std::vector<int>& args, planner::WorldId from,
                          planner::WorldId to, std::string& why) {
  const std::string& name = domain_.actions[action].name;
  std::vector<int32_t> a(args.begin(), args.end());
  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    if (!b.instance->has_transition_check()) continue;
    ++b.check_stats.calls;
    Clock::time_point t0 = Clock::now();
    const std::string& before = b.worlds[worlds_.get(from)[i]];
    const std::string& after = b.worlds[worlds_.get(to)[i]];
    bool ok = b.instance->check_transition(name, a, before, after);
    if (!ok) {
      // The plugin's reason where it gives one (ABI version 5), else the worlds' bytes.
      std::string reason;
      std::string text = b.instance->explain_transition(name, a, before, after);
      if (!text.empty()) {
        nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
        if (j.is_object() && j.contains("reason") && j["reason"].is_string())
          reason = j["reason"].get<std::string>();
      }
      b.check_stats.seconds += seconds_since(t0);
      why = "rejected by " + b.library->describe() +
            (reason.empty()
                 ? ", from its world " + describe_bytes(before) + " to " + describe_bytes(after)
                 : ": " + reason);
      return false;
    }
    b.check_stats.seconds += seconds_since(t0);
  }
  return true;
}

double PluginWorld::plugin_seconds() const {
  double t = 0;
  for (const auto& b : plugins_) {
    for (const SymbolStats& s : b->predicate_stats) t += s.seconds;
    for (const SymbolStats& s : b->effect_stats) t += s.seconds;
    for (const SymbolStats& s : b->relaxed_stats) t += s.seconds;
    t += b->check_stats.seconds + b->known_stats.seconds + b->cost_stats.seconds;
  }
  return t;
}

std::vector<PluginWorld::PluginStats> PluginWorld::stats() const {
  std::vector<PluginStats> out;
  for (const auto& b : plugins_) {
    PluginStats ps;
    ps.plugin = b->library->describe();
    ps.symbols = b->predicate_stats;
    ps.symbols.insert(ps.symbols.end(), b->effect_stats.begin(), b->effect_stats.end());
    for (size_t k = 0; k < b->relaxed_stats.size(); ++k) {
      if (b->has_relaxed[k] && b->relaxed_stats[k].calls + b->relaxed_stats[k].cache_hits > 0)
        ps.symbols.push_back(b->relaxed_stats[k]);
    }
    if (b->instance->has_transition_check()) ps.symbols.push_back(b->check_stats);
    if (b->known_stats.calls > 0) ps.symbols.push_back(b->known_stats);
    if (b->cost_stats.calls > 0) ps.symbols.push_back(b->cost_stats);
    out.push_back(std::move(ps));
  }
  return out;
}

void PluginWorld::print_stats(std::ostream& out) const {
  char line[512];
  for (const PluginStats& ps : stats()) {
    out << ps.plugin << ":\n";
    std::snprintf(line, sizeof line, "  %-32s %12s %12s %12s\n", "", "calls", "cache hits",
                  "time [s]");
    out << line;
    for (const SymbolStats& s : ps.symbols) {
      std::snprintf(line, sizeof line, "  %-32s %12llu %12llu %12.6f\n", s.name.c_str(),
                    static_cast<unsigned long long>(s.calls),
                    static_cast<unsigned long long>(s.cache_hits), s.seconds);
      out << line;
    }
  }
  std::snprintf(line, sizeof line, "worlds interned: %zu\n", worlds_.size());
  out << line;
}

std::string PluginWorld::describe(planner::WorldId w) {
  std::string out = "{";
  const int32_t* tuple = worlds_.get(w);
  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    if (!b.instance->has_describe()) continue;
    std::string text = b.instance->describe_world(b.worlds[tuple[i]]);
    if (text.empty()) continue;
    if (out.size() > 1) out += ",";
    out += "\"" + b.library->name() + "\":" + text;
  }
  return out + "}";
}

std::string PluginWorld::world_bytes(planner::WorldId w, const std::string& name) const {
  const int32_t* tuple = worlds_.get(w);
  for (size_t i = 0; i < plugins_.size(); ++i)
    if (plugins_[i]->library->name() == name) return plugins_[i]->worlds[tuple[i]];
  return "";
}

bool PluginWorld::has_extra_costs() const {
  for (const auto& b : plugins_)
    if (b->instance->has_transition_cost()) return true;
  return false;
}

int64_t PluginWorld::extra_cost(int action, const std::vector<int>& args, planner::WorldId from,
                                planner::WorldId to) {
  const std::string& name = domain_.actions[action].name;
  std::vector<int32_t> a(args.begin(), args.end());
  int64_t extra = 0;
  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    if (!b.instance->has_transition_cost()) continue;
    ++b.cost_stats.calls;
    Clock::time_point t0 = Clock::now();
    extra += b.instance->transition_cost(name, a, b.worlds[worlds_.get(from)[i]],
                                         b.worlds[worlds_.get(to)[i]]);
    b.cost_stats.seconds += seconds_since(t0);
  }
  return extra;
}

bool PluginWorld::knows_rejections() const {
  for (const auto& b : plugins_)
    if (b->instance->has_known_rejection()) return true;
  return false;
}

bool PluginWorld::known_rejected(int action, const std::vector<int>& args, planner::WorldId from,
                                 planner::WorldId to) {
  const std::string& name = domain_.actions[action].name;
  std::vector<int32_t> a(args.begin(), args.end());
  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    if (!b.instance->has_known_rejection()) continue;
    ++b.known_stats.calls;
    Clock::time_point t0 = Clock::now();
    const bool known = b.instance->known_rejection(name, a, b.worlds[worlds_.get(from)[i]],
                                                   b.worlds[worlds_.get(to)[i]]);
    b.known_stats.seconds += seconds_since(t0);
    if (known) return true;
  }
  return false;
}

bool PluginWorld::can_simulate() const {
  for (const auto& b : plugins_)
    if (b->instance->has_simulate_plan()) return true;
  return false;
}

std::string PluginWorld::simulate(const std::vector<int>& actions,
                                  const std::vector<std::vector<int>>& args,
                                  const std::vector<planner::WorldId>& worlds) {
  nlohmann::json out = nlohmann::json::object();
  std::vector<std::string> names;
  std::vector<std::vector<int32_t>> a;
  for (size_t i = 0; i < actions.size(); ++i) {
    names.push_back(domain_.actions[actions[i]].name);
    a.emplace_back(args[i].begin(), args[i].end());
  }
  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    if (!b.instance->has_simulate_plan()) continue;
    std::vector<std::string_view> w;
    for (planner::WorldId id : worlds) w.push_back(b.worlds[worlds_.get(id)[i]]);
    const std::string text = b.instance->simulate_plan(names, a, w);
    if (text.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object())
      throw PluginError(b.library->describe() +
                        " simulated the plan with no JSON object: " + text.substr(0, 80));
    out[b.library->name()] = std::move(j);
  }
  return out.dump();
}

PluginWorld::Explanation PluginWorld::explain(int action, const std::vector<int>& args,
                                              planner::WorldId from, planner::WorldId to) {
  Explanation out;
  const std::string& name = domain_.actions[action].name;
  std::vector<int32_t> a(args.begin(), args.end());
  const int32_t* before = worlds_.get(from);
  const int32_t* after = worlds_.get(to);
  std::vector<nlohmann::json> paths(plugins_.size());
  size_t length = 0;
  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    std::string text =
        b.instance->explain_transition(name, a, b.worlds[before[i]], b.worlds[after[i]]);
    if (text.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object())
      throw PluginError(b.library->describe() + " explained the step (" + name +
                        " ...) with no JSON object: " + text.substr(0, 80));
    if (j.contains("reason") && j["reason"].is_string())
      out.reasons.push_back(b.library->name() + ": " + j["reason"].get<std::string>());
    if (j.contains("note") && j["note"].is_string())
      out.notes.push_back(b.library->name() + ": " + j["note"].get<std::string>());
    if (!j.contains("trajectory")) continue;
    if (!j["trajectory"].is_array())
      throw PluginError(b.library->describe() + " gave a trajectory that is no JSON array");
    paths[i] = std::move(j["trajectory"]);
    length = std::max(length, paths[i].size());
  }
  if (length == 0) return out;
  // A plugin without a trajectory stays where the step starts: described once.
  for (size_t i = 0; i < plugins_.size(); ++i) {
    Bound& b = *plugins_[i];
    if (!paths[i].empty() || !b.instance->has_describe()) continue;
    std::string text = b.instance->describe_world(b.worlds[before[i]]);
    if (text.empty()) continue;
    paths[i] = nlohmann::json::array();
    paths[i].push_back(nlohmann::json::parse(text, nullptr, false));
  }
  nlohmann::json path = nlohmann::json::array();
  for (size_t k = 0; k < length; ++k) {
    nlohmann::json world = nlohmann::json::object();
    for (size_t i = 0; i < plugins_.size(); ++i)
      if (!paths[i].empty())
        world[plugins_[i]->library->name()] = paths[i][std::min(k, paths[i].size() - 1)];
    path.push_back(std::move(world));
  }
  out.trajectory = path.dump();
  return out;
}

std::string PluginWorld::describe_scene() {
  std::string out = "{";
  for (const auto& bound : plugins_) {
    std::string text = bound->instance->describe_scene();
    if (text.empty()) continue;
    if (out.size() > 1) out += ",";
    out += "\"" + bound->library->name() + "\":" + text;
  }
  return out + "}";
}

}  // namespace betty::attachments
