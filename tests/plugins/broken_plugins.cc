// Deliberately broken plugins, one per BROKEN_KIND, written against the raw C ABI.
#include <betty/plugin.h>

#include <csignal>
#include <cstdlib>
#include <cstring>

namespace {

const betty_symbol kPredicates[] = {{"p", 0}};
const betty_symbol kEffects[] = {{"e", 0}};

void* create(const betty_option*, size_t, const char* const*, size_t, betty_error*) {
  static int instance;
  return &instance;
}
void destroy(void*) {}
int no_world(void*, betty_outcomes*, betty_add_outcome_fn, betty_error*) {
  return BETTY_OK;
}
int garbage_predicate(void*, uint32_t, const int32_t*, betty_bytes, int* value, betty_error*) {
  *value = 7;
  return BETTY_OK;
}
int negative_cost(void*, uint32_t, const int32_t*, betty_bytes world, betty_outcomes* sink,
                  betty_add_outcome_fn add, betty_error*) {
  add(sink, world, -1);
  return BETTY_OK;
}
[[maybe_unused]] void* refuse(const betty_option*, size_t, const char* const*, size_t,
                              betty_error* error) {
  std::strcpy(error->message, "no world file given");
  return nullptr;
}

// Kinds 8 and 9: the process ends inside a call, by exit(0) or by a crash.
[[maybe_unused]] int ends_the_process(void*, betty_outcomes*, betty_add_outcome_fn, betty_error*) {
#if BROKEN_KIND == 8
  std::exit(0);
#else
  std::raise(SIGSEGV);
  return BETTY_OK;
#endif
}

[[maybe_unused]] betty_plugin_info make() {
  betty_plugin_info info{};
  info.abi_version = BETTY_PLUGIN_ABI_VERSION;
  info.struct_size = sizeof(betty_plugin_info);
  info.name = "broken";
  info.version = "0";
  info.num_predicates = 1;
  info.predicates = kPredicates;
  info.num_effects = 1;
  info.effects = kEffects;
  info.create = &create;
  info.destroy = &destroy;
  info.initial_world = &no_world;
  info.predicate = &garbage_predicate;
  info.effect = &negative_cost;
  return info;
}

}  // namespace

#if BROKEN_KIND != 0  // kind 0: no entry point at all
extern "C" __attribute__((visibility("default"))) const betty_plugin_info* betty_plugin_entry_v1(
    void) {
  static betty_plugin_info info = make();
#if BROKEN_KIND == 1  // ABI mismatch
  info.abi_version = 99;
#elif BROKEN_KIND == 2  // no info
  return nullptr;
#elif BROKEN_KIND == 3  // garbage answers (predicate 7, negative cost, no initial world)
#elif BROKEN_KIND == 4  // refuses to start
  info.create = &refuse;
#elif BROKEN_KIND == 5  // duplicate predicate names
  static const betty_symbol twice[] = {{"p", 0}, {"p", 1}};
  info.num_predicates = 2;
  info.predicates = twice;
#elif BROKEN_KIND == 6  // relaxed forms declared, no relaxed function
  info.capabilities = BETTY_CAP_RELAXED;
#elif BROKEN_KIND == 8 || BROKEN_KIND == 9  // exit(0) or SIGSEGV in a call
  info.initial_world = &ends_the_process;
#elif BROKEN_KIND == 7  // an influence mapped to an argument effect e does not have
  static const betty_symbol unary[] = {{"p", 1}};
  static const uint32_t relaxed_predicates[] = {0};
  static const int32_t second[] = {1};
  static const betty_influence influences[] = {{0, 0, second}};
  info.capabilities = BETTY_CAP_RELAXED;
  info.predicates = unary;
  info.num_relaxed_predicates = 1;
  info.relaxed_predicates = relaxed_predicates;
  info.num_influences = 1;
  info.influences = influences;
  info.relaxed = &garbage_predicate;
#endif
  return &info;
}
#else
extern "C" __attribute__((visibility("default"))) int not_a_plugin(void) {
  return 0;
}
#endif
