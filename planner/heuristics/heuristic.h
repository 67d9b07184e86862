// The heuristic interface and the available heuristics.
//
// A heuristic maps a packed state (planner/state.h) to an estimate of the remaining cost, or to
// `kDeadEnd` when it proves no plan exists from there. Heuristics see the Task read-only and keep
// their own scratch memory, reused across calls: evaluation allocates nothing.
//
// How each one treats the richer parts of PDDL (docs/search.md repeats this for users):
//
//   blind       0 in goal states, else the cheapest operator cost. Admissible.
//   goalcount   number of unsatisfied goal literals. Not admissible (an operator may achieve
//               several).
//   hmax        delete relaxation, max over preconditions. Admissible.
//   hadd        delete relaxation, sum over preconditions. Not admissible.
//   ff          relaxed plan extracted from h_add's best supporters; cost of its operators, each
//               counted once. Not admissible. Provides preferred operators (helpful actions): the
//               relaxed plan's operators that are applicable in the state.
//   lmcut       landmark-cut over the delete relaxation. Admissible.
//   lmcut-alt   the same with the mirrored tie-breaking between equally expensive preconditions
//               (planner/heuristics/lmcut.h). Admissible.
//   lmcount     landmark counting (planner/heuristics/landmarks.h): fact landmarks of the delete
//               relaxation, accepted along the path. Not admissible; path-dependent.
//
// Delete relaxation here: negative conditions are ignored, each conditional effect becomes its own
// relaxed operator whose precondition adds the effect condition, and axioms are relaxed operators
// of cost 0. This over-approximates what is reachable, so hmax and lmcut stay admissible on tasks
// with conditional effects and derived predicates. In lmcut the relaxed operators that stem from
// one operator share that operator's cost: a cut reduces the shared cost once, which keeps the
// cost partitioning admissible (a plain split would count one operator's cost several times).
//
// Cost types: heuristics estimate with the operators' costs as the task defines them (`kNormal`),
// every cost 1 (`kOne`) or cost + 1 (`kPlusOne`), chosen by the search configuration.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "planner/task.h"

namespace betty::planner {

enum class CostType { kNormal, kOne, kPlusOne };

class Heuristic {
 public:
  static constexpr int64_t kDeadEnd = std::numeric_limits<int64_t>::max();

  virtual ~Heuristic() = default;
  // Estimates the cost from `bits`. When `preferred` is given and the heuristic provides preferred
  // operators, it is filled with candidate operator ids (the search keeps the applicable ones).
  virtual int64_t evaluate(const uint64_t* bits, std::vector<uint32_t>* preferred) = 0;
  virtual bool provides_preferred() const { return false; }
  // Whether the value of the last evaluate() call is known to be h+, the optimal cost of the
  // delete relaxation described below (each relaxed operator with its task operator's full
  // cost): then no heuristic that never exceeds h+ can give more.
  virtual bool last_value_is_h_plus() { return false; }
  // Whether every value is at most h+ (hmax, lmcut): such a heuristic cannot raise a value for
  // which last_value_is_h_plus() held.
  virtual bool at_most_h_plus() const { return false; }
  // Successor bounds (lmcut, lmcut-alt): after an evaluation with a finite value v, v -
  // successor_loss(op) is at most h* of the successor by task operator `op` of the evaluated
  // state. LM-cut: the cost its cuts took from `op`; the cuts without `op` are landmarks of that
  // successor too (a plan from it, after `op`, is a plan from the state), and their costs stay an
  // admissible cost partitioning.
  virtual bool offers_successor_bounds() const { return false; }
  virtual int64_t successor_loss(uint32_t /*op*/) const { return 0; }
  virtual std::string name() const = 0;

  // Path-dependent heuristics (landmark counting) keep data per state (a StateId of the search's
  // registry). The search reports the initial state and every transition to a state that is not
  // yet closed, before evaluating it; `first_time` says the child was just reached for the first
  // time. Others ignore these calls and evaluate the bits alone.
  virtual bool path_dependent() const { return false; }
  virtual void notify_initial(uint32_t /*id*/, const uint64_t* /*bits*/) {}
  virtual void notify_transition(uint32_t /*parent*/, uint32_t /*child*/,
                                 const uint64_t* /*child_bits*/, bool /*first_time*/) {}
  virtual int64_t evaluate_state(uint32_t /*id*/, const uint64_t* bits,
                                 std::vector<uint32_t>* preferred) {
    return evaluate(bits, preferred);
  }
};

// Every heuristic by name, with what a search must know of it before it makes one: the one list
// of names (make_heuristic makes each of them, check_options and the CLI's messages list them).
struct HeuristicInfo {
  const char* name;
  bool admissible;      // never above the cost of a cheapest plan (the task's costs)
  bool path_dependent;  // its value depends on the path to the state (lmcount): no recheck
};
const std::vector<HeuristicInfo>& heuristics();
const HeuristicInfo* heuristic_info(const std::string& name);  // nullptr for an unknown name
// The names, comma-separated, in heuristics() order (only the admissible ones, or all).
std::string heuristic_names(bool admissible_only = false);

// Creates a heuristic by name (one of heuristics()); returns nullptr for an unknown name.
std::unique_ptr<Heuristic> make_heuristic(const std::string& name, const Task& task,
                                          CostType cost_type);

int64_t adjusted_cost(int64_t cost, CostType type);

}  // namespace betty::planner
