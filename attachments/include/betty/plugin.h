/* betty plugin API, ABI version 7: the whole contract between betty and a plugin.
 *
 * A plugin is a shared library that computes *attached predicates* and *attached effects* of a
 * PDDL domain against a *world state*. betty finds it by file (`--plugin path.so`) or by name in
 * the plugin path, opens it, and calls one `extern "C"` entry point:
 *
 *     const betty_plugin_info* betty_plugin_entry_v1(void);
 *
 * The returned struct (static storage, valid while the library is loaded) starts with the ABI
 * version and the struct size; betty reads versions 1 to 7 and refuses any other, and a struct
 * smaller than its version's. Only C types cross the boundary. Version 2 added `describe_world`
 * at the end of the info struct and `kind` at the end of betty_error; a version-1 plugin has
 * neither (betty then has no world descriptions and reads every error as BETTY_ERROR_PLUGIN).
 * Version 3 added the relaxed forms (below) at the end of the info struct, version 4
 * `describe_scene` after them (what all worlds share, described once), version 5
 * `explain_transition` after that (why a step was rejected, and the motion of one accepted),
 * version 6 `known_rejection` (the steps a plugin already knows it would reject, so that the
 * search leaves them out before it finds a plan with them) and `transition_cost` (what an
 * accepted step costs beyond its outcome's cost: a motion longer than its estimate), version 7
 * `simulate_plan` (a whole plan replayed in the plugin's own simulation: `betty simulate`). An
 * older betty refuses a newer plugin by its version.
 *
 * World states. A world state is a byte string whose meaning only the plugin knows (poses, a grid,
 * who holds what). betty interns it: equal bytes are the same world, so a plugin must encode a
 * world canonically (the same world always as the same bytes). Byte strings handed to a plugin
 * stay valid during the call only; a plugin copies what it keeps.
 *
 * Objects. `create` receives the task's object names once (constants first, in lower case, since
 * betty reads PDDL case-insensitively); predicates and effects then receive arguments as indices
 * into that array. Options: `--plugin-option NAME:KEY=VALUE` pairs, and `world`, the `--world`
 * path as given on the command line (relative to betty's working directory unless absolute).
 *
 * Predicates answer true or false for arguments and a world. Effects map a world to zero or more
 * successor worlds, each with a non-negative integer cost, reported through `add`; zero outcomes
 * mean the step is impossible in that world, several outcomes are alternatives (geometric
 * backtracking). `check_transition` (optional) may reject a transition of a found plan, e.g. when
 * no motion realises it; betty then forbids it and searches on; `known_rejection` (optional)
 * lets the next searches leave out, before they are found in a plan, the transitions the plugin
 * can tell it would reject for the same reason.
 *
 * Errors. Every call returns BETTY_OK or BETTY_ERROR; on error it writes a message into `error`,
 * and may set its `kind` to BETTY_ERROR_INPUT when the fault lies in the user's input (a malformed
 * world file: betty exits 31, as for bad PDDL) rather than in the plugin (the default,
 * BETTY_ERROR_PLUGIN: exit 33).
 * A plugin must not let C++ exceptions or longjmp cross this boundary (the C++ wrapper in
 * betty/plugin.hpp catches them for you).
 *
 * Capabilities. BETTY_CAP_DETERMINISTIC: answers depend only on the arguments and the world, so
 * betty caches them. BETTY_CAP_THREAD_SAFE: calls may come from several threads at once.
 * BETTY_CAP_RELAXED (version 3): some predicates have a relaxed form for heuristics, below.
 *
 * Relaxed forms (version 3, optional). Without them betty's heuristics know nothing of attached
 * predicates: they take every attached condition as true, so on a domain whose every step hinges
 * on geometry each state looks one step from the goal. A plugin that sets BETTY_CAP_RELAXED lists
 * in `relaxed_predicates` the predicates that have a relaxed form, answers them through `relaxed`,
 * and lists in `influences` which effects may make which of them true. Heuristics then start
 * from the relaxed answers in a state's world and let an operator make true, in the delete
 * relaxation, the atoms its effects influence. The contract, for every listed predicate p,
 * arguments a and world w:
 *   1. over-approximation: predicate(p, a, w) = 1 implies relaxed(p, a, w) = 1;
 *   2. only influences turn it on: if relaxed(p, a, w) = 0 and w' is an outcome of effect e with
 *      arguments b from w, then relaxed(p, a, w') = 1 only if `influences` has an entry for e and
 *      p whose argument map matches a and b.
 * Then every plan is a plan of the relaxation: admissible heuristics stay admissible and a state
 * the relaxation proves hopeless is a dead end (betty prunes it and may report the task
 * unsolvable). Relaxed answers should be cheap (a reach bound, not a solve); betty caches them
 * like predicates when the plugin is deterministic.
 *
 * Example in C++, through the wrapper (tests/header_examples_test.sh builds and loads it; see
 * examples/ for a complete plugin):
 *
 *     #include <betty/plugin.hpp>
 *     static const betty_symbol kPredicates[] = {{"even", 1}};
 *     class Parity : public betty::Plugin {
 *      public:
 *       bool predicate(uint32_t, const int32_t* args, betty::World) override {
 *         return args[0] % 2 == 0;
 *       }
 *     };
 *     BETTY_PLUGIN(Parity, "parity", "1.0", BETTY_CAP_DETERMINISTIC, kPredicates,
 *                  BETTY_NO_SYMBOLS)
 */
#ifndef BETTY_PLUGIN_H
#define BETTY_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BETTY_PLUGIN_ABI_VERSION 7u
#define BETTY_PLUGIN_ENTRY_NAME "betty_plugin_entry_v1"

enum { BETTY_CAP_DETERMINISTIC = 1u, BETTY_CAP_THREAD_SAFE = 2u, BETTY_CAP_RELAXED = 4u };
enum { BETTY_OK = 0, BETTY_ERROR = 1 };

typedef struct betty_symbol {
  const char* name; /* as in the domain, lower case */
  uint32_t arity;
} betty_symbol;

typedef struct betty_bytes {
  const uint8_t* data;
  size_t size;
} betty_bytes;

#define BETTY_ERROR_CAPACITY 512
enum { BETTY_ERROR_PLUGIN = 0, BETTY_ERROR_INPUT = 1 };
/* The error message of a call that ran out of memory: betty then stops as out of memory (exit
 * 22), not with a plugin error. */
#define BETTY_OUT_OF_MEMORY_MESSAGE "out of memory"
typedef struct betty_error {
  char message[BETTY_ERROR_CAPACITY]; /* NUL-terminated */
  uint32_t kind;                      /* BETTY_ERROR_*, since version 2; betty sets it to 0 */
} betty_error;

typedef struct betty_option {
  const char* key;
  const char* value;
} betty_option;

/* Where a plugin reports world states (initial worlds, effect outcomes). Costs are integers in
 * the unit of the domain's action costs (a geometric plugin scales, e.g. to millimetres),
 * between 0 and BETTY_MAX_COST. */
#define BETTY_MAX_COST (((int64_t)1) << 40)
typedef struct betty_outcomes betty_outcomes;
typedef void (*betty_add_outcome_fn)(betty_outcomes* sink, betty_bytes world, int64_t cost);

/* Where a plugin writes text (world descriptions): `size` bytes at `data`, in pieces. */
typedef struct betty_text betty_text;
typedef void (*betty_write_fn)(betty_text* sink, const char* data, size_t size);

/* An influence (version 3): effect `effect` may make predicate `predicate` true for the atoms
 * whose arguments match `args`, one entry per predicate argument: the index of the effect's
 * argument it must equal, or -1 for any object. E.g. {bring, reachable, {0}}: (bring ?x) may
 * make (reachable ?x) true; {hook, connectable, {-1, 0}}: (hook ?x ?y) may make
 * (connectable ?z ?x) true for every ?z. */
typedef struct betty_influence {
  uint32_t effect;     /* index into effects */
  uint32_t predicate;  /* index into predicates */
  const int32_t* args; /* the predicate's arity entries */
} betty_influence;

typedef struct betty_plugin_info {
  uint32_t abi_version; /* BETTY_PLUGIN_ABI_VERSION */
  uint32_t struct_size; /* sizeof(betty_plugin_info) */
  const char* name;
  const char* version;
  uint32_t capabilities; /* BETTY_CAP_* */
  uint32_t num_predicates;
  const betty_symbol* predicates;
  uint32_t num_effects;
  const betty_symbol* effects;

  /* Returns a new instance, or NULL with `error` set. */
  void* (*create)(const betty_option* options, size_t num_options, const char* const* objects,
                  size_t num_objects, betty_error* error);
  void (*destroy)(void* instance);
  /* Reports exactly one initial world through `add` (its cost is ignored). */
  int (*initial_world)(void* instance, betty_outcomes* sink, betty_add_outcome_fn add,
                       betty_error* error);
  /* Sets *value to 0 or 1. `args` has the predicate's arity. */
  int (*predicate)(void* instance, uint32_t predicate, const int32_t* args, betty_bytes world,
                   int* value, betty_error* error);
  /* Reports the successor worlds through `add`. */
  int (*effect)(void* instance, uint32_t effect, const int32_t* args, betty_bytes world,
                betty_outcomes* sink, betty_add_outcome_fn add, betty_error* error);
  /* Optional (may be NULL): sets *accepted to 1 to accept, 0 to reject, the step of a found plan
   * that applies `action` (its name, lower case, and object indices) from world `from` to world
   * `to`. Called for every step of the plan, also steps that leave the world unchanged. */
  int (*check_transition)(void* instance, const char* action, const int32_t* args,
                          uint32_t num_args, betty_bytes from, betty_bytes to, int* accepted,
                          betty_error* error);
  /* Since version 2, optional (may be NULL): writes a description of `world` as one JSON value
   * through `write` (betty puts it in the geometric plan, one per step; `betty plan
   * --world-plan`). Writing nothing means no description. */
  int (*describe_world)(void* instance, betty_bytes world, betty_text* sink, betty_write_fn write,
                        betty_error* error);
  /* Since version 3, read only with BETTY_CAP_RELAXED (see "Relaxed forms" above): the
   * predicates (indices) with a relaxed form, the influences, and the relaxed answer, which sets
   * *value to 0 or 1 for a listed predicate. */
  uint32_t num_relaxed_predicates;
  const uint32_t* relaxed_predicates;
  uint32_t num_influences;
  const betty_influence* influences;
  int (*relaxed)(void* instance, uint32_t predicate, const int32_t* args, betty_bytes world,
                 int* value, betty_error* error);
  /* Since version 4, optional (may be NULL): writes a description of what every world of this
   * instance shares (a static environment, the actor's sizes) as one JSON value through `write`;
   * betty puts it in the geometric plan once, as "scene", so that the worlds need not repeat it.
   * Writing nothing means no description. */
  int (*describe_scene)(void* instance, betty_text* sink, betty_write_fn write, betty_error* error);
  /* Since version 5, optional (may be NULL): explains what check_transition decided for the same
   * step (betty asks right after a check). Writes one JSON object through `write`, or nothing:
   * {"reason": TEXT} for a rejected step (what blocks it and where; betty shows it and lists it
   * among the refinement's rejections), {"trajectory": [WORLD, ...]} for an accepted one (the
   * worlds between `from` and `to`, both excluded, each described as describe_world describes
   * a world; betty puts them in the geometric plan). */
  int (*explain_transition)(void* instance, const char* action, const int32_t* args,
                            uint32_t num_args, betty_bytes from, betty_bytes to, betty_text* sink,
                            betty_write_fn write, betty_error* error);
  /* Since version 6, optional (may be NULL): what the plugin has learned from the steps it
   * rejected. Once check_transition has rejected some step, betty asks this of every
   * transition the search is about to take (each (action, args, from, to) at most once per
   * search round), and leaves out those for which it sets *rejected to 1. Set 1 only where
   * check_transition would reject the same step: betty forbids it without asking
   * check_transition (a wrong 1 loses plans; a 0 only costs a later rejection). Where that needs
   * the same work as the check (a motion planned), the plugin should do it only for steps that
   * resemble one it rejected (the same blocked place, the same bodies in the way), and keep
   * the answer for check_transition. */
  int (*known_rejection)(void* instance, const char* action, const int32_t* args, uint32_t num_args,
                         betty_bytes from, betty_bytes to, int* rejected, betty_error* error);
  /* Since version 6, optional (may be NULL): for a step of a found plan that check_transition
   * accepted, how much more the step costs than its outcome's cost said, now that the plugin has
   * looked at it closely (the motion found is longer than the step's estimate): *extra >= 0.
   * betty adds it to the step wherever a search takes that transition again, searches again
   * where the search is optimal (A*) and a plan's step grew dearer, and its validator adds it
   * too. For costs that stay admissible, the outcome's cost should be a lower bound of the
   * step's real cost, and the extra the difference. */
  int (*transition_cost)(void* instance, const char* action, const int32_t* args, uint32_t num_args,
                         betty_bytes from, betty_bytes to, int64_t* extra, betty_error* error);
  /* Since version 7, optional (may be NULL): replays a whole plan in the plugin's own simulation
   * (the geometry plugin drives its actor along the plan's motions in a physics engine), for
   * `betty simulate`. `num_steps` steps: step i is actions[i] with the num_args[i] arguments
   * args[i], from worlds[i] to worlds[i + 1] (num_steps + 1 worlds). Writes one JSON object
   * through `write`, or nothing where it has nothing to simulate; betty passes its "steps"
   * array (one object per step, each with "world": the simulated world after the step, as
   * describe_world describes a world, and "events": texts of what went otherwise than planned)
   * into the geometric plan and prints its "summary" text. docs/plugins.md has the whole
   * object. */
  int (*simulate_plan)(void* instance, uint32_t num_steps, const char* const* actions,
                       const int32_t* const* args, const uint32_t* num_args,
                       const betty_bytes* worlds, betty_text* sink, betty_write_fn write,
                       betty_error* error);
} betty_plugin_info;

typedef const betty_plugin_info* (*betty_plugin_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* BETTY_PLUGIN_H */
