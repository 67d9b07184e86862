// Header-only C++ wrapper over the C plugin ABI of betty/plugin.h.
//
// Write a class derived from betty::Plugin, declare its predicates and effects as arrays of
// betty_symbol, and register it with one macro:
//
//   static const betty_symbol kPredicates[] = {{"even", 1}};
//   class Parity : public betty::Plugin {
//    public:
//     bool predicate(uint32_t id, const int32_t* args, betty::World world) override {
//       return args[0] % 2 == 0;
//     }
//   };
//   BETTY_PLUGIN(Parity, "parity", "1.0", BETTY_CAP_DETERMINISTIC, kPredicates, BETTY_NO_SYMBOLS)
//
// A plugin whose predicates have relaxed forms for heuristics (betty/plugin.h, "Relaxed forms")
// overrides relaxed() and registers with BETTY_PLUGIN_RELAXED, naming the predicates that have
// one and the influences of its effects (attachments/geometry/geometry_plugin.cc does), e.g. for
// a predicate kNear that only an effect kWalk turns on for its first argument:
//
//  static const uint32_t kRelaxed[] = {kNear};
//  static const int32_t kFirst[] = {0};
//  static const betty_influence kInfluences[] = {{kWalk, kNear, kFirst}};
//  BETTY_PLUGIN_RELAXED(Grid, "grid", "1", BETTY_CAP_DETERMINISTIC, kPreds, kEffs, kRelaxed,
//  .                    kInfluences)
//
// The class is default-constructed, then configure() receives the options and object names.
// Exceptions thrown by any method are caught at the boundary and reported to betty as errors
// with their what() text; they never cross into the planner.
#pragma once

#include <betty/plugin.h>

#include <cstddef>
#include <cstring>
#include <exception>
#include <map>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace betty {

// A world state as the plugin sees it: the bytes it produced itself earlier.
struct World {
  const uint8_t* data = nullptr;
  size_t size = 0;
  std::string_view bytes() const { return {reinterpret_cast<const char*>(data), size}; }
};

// Collects the worlds an effect (or the initial world) produces.
class Outcomes {
 public:
  Outcomes(betty_outcomes* sink, betty_add_outcome_fn add) : sink_(sink), add_(add) {}
  void add(std::string_view world, int64_t cost = 0) {
    add_(sink_, betty_bytes{reinterpret_cast<const uint8_t*>(world.data()), world.size()}, cost);
  }

 private:
  betty_outcomes* sink_;
  betty_add_outcome_fn add_;
};

// Thrown by a plugin whose input (options, the world file) is at fault: betty reports it as an
// input error (exit 31) instead of a plugin error (exit 33). Start the message with
// file:line:column where there is one.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Plugin {
 public:
  virtual ~Plugin() = default;
  virtual void configure(const std::map<std::string, std::string>& /*options*/,
                         const std::vector<std::string>& /*objects*/) {}
  // The initial world; by default the empty byte string.
  virtual std::string initial_world() { return {}; }
  virtual bool predicate(uint32_t /*id*/, const int32_t* /*args*/, World /*world*/) {
    throw std::logic_error("this plugin has no predicates");
  }
  virtual void effect(uint32_t /*id*/, const int32_t* /*args*/, World /*world*/,
                      Outcomes& /*out*/) {
    throw std::logic_error("this plugin has no effects");
  }
  // A step of a found plan: `action` with `args` (object indices) from world `from` to `to`.
  // Only a class that overrides it gets a transition check (betty_plugin_info::check_transition
  // is NULL otherwise, and betty does not ask).
  virtual bool check_transition(std::string_view /*action*/, const int32_t* /*args*/,
                                size_t /*num_args*/, World /*from*/, World /*to*/) {
    return true;
  }
  // Why check_transition decided as it did for the same step, as one JSON object (plugin.h,
  // explain_transition): {"reason": ...} for a rejection, {"trajectory": [...]} for the motion
  // of an accepted step; empty: nothing to say.
  virtual std::string explain_transition(std::string_view /*action*/, const int32_t* /*args*/,
                                         size_t /*num_args*/, World /*from*/, World /*to*/) {
    return {};
  }
  // During a search, after some step was rejected: whether check_transition would reject this
  // step too (plugin.h, known_rejection). Only a class that overrides it is asked; true must
  // mean that check_transition would reject it.
  virtual bool known_rejection(std::string_view /*action*/, const int32_t* /*args*/,
                               size_t /*num_args*/, World /*from*/, World /*to*/) {
    return false;
  }
  // For an accepted step of a found plan: what it costs beyond its outcome's cost (plugin.h,
  // transition_cost), >= 0. Only a class that overrides it is asked.
  virtual int64_t transition_cost(std::string_view /*action*/, const int32_t* /*args*/,
                                  size_t /*num_args*/, World /*from*/, World /*to*/) {
    return 0;
  }
  // One step of a plan given to simulate_plan.
  struct PlanStep {
    std::string_view action;
    const int32_t* args;
    size_t num_args;
    World from, to;
  };
  // The whole plan replayed in the plugin's own simulation, as one JSON object (plugin.h,
  // simulate_plan); empty: nothing to simulate. Only a class that overrides it is asked.
  virtual std::string simulate_plan(const std::vector<PlanStep>& /*steps*/) { return {}; }
  // A JSON description of a world (for geometric plans); empty: none.
  virtual std::string describe(World /*world*/) { return {}; }
  // The relaxed form of a predicate listed in BETTY_PLUGIN_RELAXED: true whenever predicate()
  // is, and false only where no effect but the listed influences can make it true.
  virtual bool relaxed(uint32_t /*id*/, const int32_t* /*args*/, World /*world*/) {
    throw std::logic_error("this plugin has no relaxed forms");
  }
  // A JSON description of what every world shares (written once into a geometric plan, beside
  // the worlds' own descriptions); empty: none.
  virtual std::string describe_scene() { return {}; }
};

namespace detail {

inline void set_error(betty_error* error, const char* message) {
  if (!error) return;
  std::strncpy(error->message, message, BETTY_ERROR_CAPACITY - 1);
  error->message[BETTY_ERROR_CAPACITY - 1] = '\0';
}

// Runs `body`, turning exceptions into BETTY_ERROR.
template <typename Body>
int guarded(betty_error* error, Body body) {
  try {
    body();
    return BETTY_OK;
  } catch (const InputError& e) {
    set_error(error, e.what());
    if (error) error->kind = BETTY_ERROR_INPUT;
  } catch (const std::bad_alloc&) {
    set_error(error, BETTY_OUT_OF_MEMORY_MESSAGE);
  } catch (const std::exception& e) {
    set_error(error, e.what());
  } catch (...) {
    set_error(error, "unknown exception");
  }
  return BETTY_ERROR;
}

template <typename T>
struct Thunks {
  static void* create(const betty_option* options, size_t num_options, const char* const* objects,
                      size_t num_objects, betty_error* error) {
    T* instance = nullptr;
    int rc = guarded(error, [&] {
      std::map<std::string, std::string> opts;
      for (size_t i = 0; i < num_options; ++i) opts[options[i].key] = options[i].value;
      std::vector<std::string> objs(objects, objects + num_objects);
      instance = new T();
      try {
        instance->configure(opts, objs);
      } catch (...) {
        delete instance;
        instance = nullptr;
        throw;
      }
    });
    return rc == BETTY_OK ? instance : nullptr;
  }
  static void destroy(void* instance) { delete static_cast<T*>(instance); }
  static int initial_world(void* instance, betty_outcomes* sink, betty_add_outcome_fn add,
                           betty_error* error) {
    return guarded(error, [&] {
      std::string w = static_cast<T*>(instance)->initial_world();
      Outcomes(sink, add).add(w, 0);
    });
  }
  static int predicate(void* instance, uint32_t id, const int32_t* args, betty_bytes world,
                       int* value, betty_error* error) {
    return guarded(error, [&] {
      *value =
          static_cast<T*>(instance)->predicate(id, args, World{world.data, world.size}) ? 1 : 0;
    });
  }
  static int effect(void* instance, uint32_t id, const int32_t* args, betty_bytes world,
                    betty_outcomes* sink, betty_add_outcome_fn add, betty_error* error) {
    return guarded(error, [&] {
      Outcomes out(sink, add);
      static_cast<T*>(instance)->effect(id, args, World{world.data, world.size}, out);
    });
  }
  static int check_transition(void* instance, const char* action, const int32_t* args,
                              uint32_t num_args, betty_bytes from, betty_bytes to, int* accepted,
                              betty_error* error) {
    return guarded(error, [&] {
      *accepted = static_cast<T*>(instance)->check_transition(
                      action, args, num_args, World{from.data, from.size}, World{to.data, to.size})
                      ? 1
                      : 0;
    });
  }
  static int known_rejection(void* instance, const char* action, const int32_t* args,
                             uint32_t num_args, betty_bytes from, betty_bytes to, int* rejected,
                             betty_error* error) {
    return guarded(error, [&] {
      *rejected = static_cast<T*>(instance)->known_rejection(
                      action, args, num_args, World{from.data, from.size}, World{to.data, to.size})
                      ? 1
                      : 0;
    });
  }
  static int transition_cost(void* instance, const char* action, const int32_t* args,
                             uint32_t num_args, betty_bytes from, betty_bytes to, int64_t* extra,
                             betty_error* error) {
    return guarded(error, [&] {
      *extra = static_cast<T*>(instance)->transition_cost(
          action, args, num_args, World{from.data, from.size}, World{to.data, to.size});
    });
  }
  static int explain_transition(void* instance, const char* action, const int32_t* args,
                                uint32_t num_args, betty_bytes from, betty_bytes to,
                                betty_text* sink, betty_write_fn write, betty_error* error) {
    return guarded(error, [&] {
      std::string text = static_cast<T*>(instance)->explain_transition(
          action, args, num_args, World{from.data, from.size}, World{to.data, to.size});
      if (!text.empty()) write(sink, text.data(), text.size());
    });
  }
  static int simulate_plan(void* instance, uint32_t num_steps, const char* const* actions,
                           const int32_t* const* args, const uint32_t* num_args,
                           const betty_bytes* worlds, betty_text* sink, betty_write_fn write,
                           betty_error* error) {
    return guarded(error, [&] {
      std::vector<Plugin::PlanStep> steps;
      for (uint32_t i = 0; i < num_steps; ++i)
        steps.push_back({actions[i], args[i], num_args[i], World{worlds[i].data, worlds[i].size},
                         World{worlds[i + 1].data, worlds[i + 1].size}});
      std::string text = static_cast<T*>(instance)->simulate_plan(steps);
      if (!text.empty()) write(sink, text.data(), text.size());
    });
  }
  static int relaxed(void* instance, uint32_t id, const int32_t* args, betty_bytes world,
                     int* value, betty_error* error) {
    return guarded(error, [&] {
      *value = static_cast<T*>(instance)->relaxed(id, args, World{world.data, world.size}) ? 1 : 0;
    });
  }
  static int describe_world(void* instance, betty_bytes world, betty_text* sink,
                            betty_write_fn write, betty_error* error) {
    return guarded(error, [&] {
      std::string text = static_cast<T*>(instance)->describe(World{world.data, world.size});
      if (!text.empty()) write(sink, text.data(), text.size());
    });
  }
  static int describe_scene(void* instance, betty_text* sink, betty_write_fn write,
                            betty_error* error) {
    return guarded(error, [&] {
      std::string text = static_cast<T*>(instance)->describe_scene();
      if (!text.empty()) write(sink, text.data(), text.size());
    });
  }
};

// Whether T (or a class between it and Plugin) declares check_transition: then &T::check_transition
// is a member of that class, not of Plugin. (An overload set cannot be named that way; a class that
// declares several counts as checking.) Without one, betty is told there is no transition check.
template <typename T, typename = void>
struct declares_check_transition : std::true_type {};
template <typename T>
struct declares_check_transition<T, std::void_t<decltype(&T::check_transition)>>
    : std::bool_constant<
          !std::is_same_v<decltype(&T::check_transition), decltype(&Plugin::check_transition)>> {};

template <typename T, typename = void>
struct declares_known_rejection : std::true_type {};
template <typename T>
struct declares_known_rejection<T, std::void_t<decltype(&T::known_rejection)>>
    : std::bool_constant<
          !std::is_same_v<decltype(&T::known_rejection), decltype(&Plugin::known_rejection)>> {};

template <typename T, typename = void>
struct declares_transition_cost : std::true_type {};
template <typename T>
struct declares_transition_cost<T, std::void_t<decltype(&T::transition_cost)>>
    : std::bool_constant<
          !std::is_same_v<decltype(&T::transition_cost), decltype(&Plugin::transition_cost)>> {};

template <typename T, typename = void>
struct declares_simulate_plan : std::true_type {};
template <typename T>
struct declares_simulate_plan<T, std::void_t<decltype(&T::simulate_plan)>>
    : std::bool_constant<
          !std::is_same_v<decltype(&T::simulate_plan), decltype(&Plugin::simulate_plan)>> {};

template <size_t N>
constexpr uint32_t symbol_count(const betty_symbol (&)[N]) {
  return static_cast<uint32_t>(N);
}
constexpr uint32_t symbol_count(std::nullptr_t) {
  return 0;
}
template <size_t N>
constexpr const betty_symbol* symbol_data(const betty_symbol (&a)[N]) {
  return a;
}
constexpr const betty_symbol* symbol_data(std::nullptr_t) {
  return nullptr;
}

template <typename T>
betty_plugin_info make_info(const char* name, const char* version, uint32_t caps,
                            const betty_symbol* preds, uint32_t num_preds, const betty_symbol* effs,
                            uint32_t num_effs) {
  betty_plugin_info info{};
  info.abi_version = BETTY_PLUGIN_ABI_VERSION;
  info.struct_size = sizeof(betty_plugin_info);
  info.name = name;
  info.version = version;
  info.capabilities = caps;
  info.num_predicates = num_preds;
  info.predicates = preds;
  info.num_effects = num_effs;
  info.effects = effs;
  info.create = &Thunks<T>::create;
  info.destroy = &Thunks<T>::destroy;
  info.initial_world = &Thunks<T>::initial_world;
  info.predicate = &Thunks<T>::predicate;
  info.effect = &Thunks<T>::effect;
  info.check_transition =
      declares_check_transition<T>::value ? &Thunks<T>::check_transition : nullptr;
  info.describe_world = &Thunks<T>::describe_world;
  info.describe_scene = &Thunks<T>::describe_scene;
  info.explain_transition = &Thunks<T>::explain_transition;
  info.known_rejection = declares_known_rejection<T>::value ? &Thunks<T>::known_rejection : nullptr;
  info.transition_cost = declares_transition_cost<T>::value ? &Thunks<T>::transition_cost : nullptr;
  info.simulate_plan = declares_simulate_plan<T>::value ? &Thunks<T>::simulate_plan : nullptr;
  return info;
}

template <typename T, size_t R, size_t I>
betty_plugin_info make_relaxed_info(betty_plugin_info info, const uint32_t (&relaxed)[R],
                                    const betty_influence (&influences)[I]) {
  info.capabilities |= BETTY_CAP_RELAXED;
  info.num_relaxed_predicates = static_cast<uint32_t>(R);
  info.relaxed_predicates = relaxed;
  info.num_influences = static_cast<uint32_t>(I);
  info.influences = influences;
  info.relaxed = &Thunks<T>::relaxed;
  return info;
}

}  // namespace detail
}  // namespace betty

#define BETTY_NO_SYMBOLS nullptr

// Defines the plugin's entry point. PREDICATES and EFFECTS name arrays of betty_symbol (or are
// BETTY_NO_SYMBOLS); predicate and effect ids passed to the class are indices into them.
#define BETTY_PLUGIN(CLASS, NAME, VERSION, CAPABILITIES, PREDICATES, EFFECTS)             \
  extern "C" __attribute__((visibility("default"))) const betty_plugin_info*              \
  betty_plugin_entry_v1(void) {                                                           \
    static const betty_plugin_info info = ::betty::detail::make_info<CLASS>(              \
        NAME, VERSION, CAPABILITIES, ::betty::detail::symbol_data(PREDICATES),            \
        ::betty::detail::symbol_count(PREDICATES), ::betty::detail::symbol_data(EFFECTS), \
        ::betty::detail::symbol_count(EFFECTS));                                          \
    return &info;                                                                         \
  }

// BETTY_PLUGIN with relaxed forms: RELAXED names an array of uint32_t (predicate ids with a
// relaxed form), INFLUENCES an array of betty_influence.
#define BETTY_PLUGIN_RELAXED(CLASS, NAME, VERSION, CAPABILITIES, PREDICATES, EFFECTS, RELAXED, \
                             INFLUENCES)                                                       \
  extern "C" __attribute__((visibility("default"))) const betty_plugin_info*                   \
  betty_plugin_entry_v1(void) {                                                                \
    static const betty_plugin_info info = ::betty::detail::make_relaxed_info<CLASS>(           \
        ::betty::detail::make_info<CLASS>(                                                     \
            NAME, VERSION, CAPABILITIES, ::betty::detail::symbol_data(PREDICATES),             \
            ::betty::detail::symbol_count(PREDICATES), ::betty::detail::symbol_data(EFFECTS),  \
            ::betty::detail::symbol_count(EFFECTS)),                                           \
        RELAXED, INFLUENCES);                                                                  \
    return &info;                                                                              \
  }
