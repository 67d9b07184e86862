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
//   lmcount     landmark counting (planner/heuristics/landmarks.h): fact, complement and
//               disjunctive landmarks of the delete relaxation with natural and reasonable
//               orderings, accepted along the path. Not admissible; path-dependent.
//   lmcount-gn  the same, with landmarks also required again by greedy-necessary orderings.
//   lmcount-natural  fact landmarks with natural orderings only (betty's lmcount until
//               2026-12-20).
//
// Delete relaxation here: negative conditions on basic facts become complement propositions
// (planner/heuristics/relaxation.h; lmcount-natural drops them), those on derived facts and
// attached atoms are dropped, each conditional effect becomes its own relaxed operator whose
// precondition adds the effect condition, and axioms are relaxed operators of cost 0. This
// over-approximates what is reachable, so hmax and lmcut stay admissible on tasks with conditional
// effects and derived predicates. In lmcut the relaxed operators that stem from one operator share
// that operator's cost: a cut reduces the shared cost once, which keeps the cost partitioning
// admissible (a plain split would count one operator's cost several times).
//
// Cost types: heuristics estimate with the operators' costs as the task defines them (`kNormal`),
// every cost 1 (`kOne`) or cost + 1 (`kPlusOne`), chosen by the search configuration.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "planner/task.h"

namespace betty::planner {

enum class CostType { kNormal, kOne, kPlusOne };

// Every heuristic by name, with what a search must know of it before it makes one: the one list
// of names and properties (make_heuristic makes each of them, check_options, the searches and the
// CLI's messages read them here).
struct HeuristicInfo {
  const char* name;
  bool admissible;        // never above the cost of a cheapest plan (the task's costs)
  bool path_dependent;    // its value depends on the path to the state (lmcount): no recheck
  bool preferred;         // provides preferred operators (ff)
  bool successor_bounds;  // offers successor bounds (lmcut, lmcut-alt; see Evaluation)
  bool at_most_h_plus;    // every value is at most h+ (hmax, lmcut, lmcut-alt)
};
const std::vector<HeuristicInfo>& heuristics();
const HeuristicInfo* heuristic_info(const std::string& name);  // nullptr for an unknown name
// The names, comma-separated, in heuristics() order (only the admissible ones, or all).
std::string heuristic_names(bool admissible_only = false);

// What a caller asks of an evaluation beyond its value. What a heuristic does not provide (see
// its HeuristicInfo) stays empty or false.
struct EvaluationRequest {
  bool preferred = false;  // preferred operators
  bool h_plus = false;     // whether the value is known to be h+
  // Successor bounds for these operators (ascending ids; the state's applicable ones, say), or
  // none.
  const std::vector<uint32_t>* losses_of = nullptr;
};

// What one evaluation found. The caller owns it and may reuse it across evaluations (its vectors
// keep their capacity), so that evaluating allocates nothing once warm.
struct Evaluation {
  int64_t value = 0;  // the estimate, or Heuristic::kDeadEnd
  // Asked for: the value is known to be h+, the optimal cost of the delete relaxation described
  // above (each relaxed operator with its task operator's full cost); then no heuristic that
  // never exceeds h+ can give more.
  bool is_h_plus = false;
  // Asked for: candidate operator ids (the search keeps the applicable ones). h_FF: the relaxed
  // plan's operators that are applicable in the state (helpful actions).
  std::vector<uint32_t> preferred;
  // Asked for, with a finite value v: (task operator, loss) for the operators asked about, in
  // their order, losses positive (an operator not listed has loss 0), such that v - loss(op) is at
  // most h* of the successor by `op` of the evaluated state. LM-cut: the cost its cuts took from
  // `op`; the cuts without `op` are landmarks of that successor too (a plan from it, after `op`, is
  // a plan from the state), and their costs stay an admissible cost partitioning.
  std::vector<std::pair<uint32_t, int64_t>> successor_losses;

  // The loss of `op` in successor_losses (0 when not listed).
  int64_t successor_loss(uint32_t op) const {
    auto it = std::lower_bound(successor_losses.begin(), successor_losses.end(),
                               std::pair<uint32_t, int64_t>{op, 0},
                               [](const auto& a, const auto& b) { return a.first < b.first; });
    return it != successor_losses.end() && it->first == op ? it->second : 0;
  }
};

class Heuristic {
 public:
  static constexpr int64_t kDeadEnd = std::numeric_limits<int64_t>::max();
  // The `state` of an evaluation outside a search's registry (benches, tests).
  static constexpr uint32_t kNoState = 0xffffffffu;

  virtual ~Heuristic() = default;
  Heuristic(const Heuristic&) = delete;
  Heuristic& operator=(const Heuristic&) = delete;

  const HeuristicInfo& info() const { return info_; }
  std::string name() const { return info_.name; }

  // Estimates the cost from `bits` and fills `out` with what `ask` asks for. `state` is the
  // state's id in the search's registry (path-dependent heuristics read what they noted for it;
  // others ignore it), or kNoState.
  void evaluate(uint32_t state, const uint64_t* bits, const EvaluationRequest& ask,
                Evaluation& out) {
    out.is_h_plus = false;
    out.preferred.clear();
    out.successor_losses.clear();
    out.value = compute(state, bits, ask, out);
  }
  // The value alone (nothing else is asked, so nothing is allocated).
  int64_t value(const uint64_t* bits, uint32_t state = kNoState) {
    Evaluation e;
    evaluate(state, bits, {}, e);
    return e.value;
  }

  // Path-dependent heuristics (landmark counting) keep data per state (a StateId of the search's
  // registry). The search reports the initial state and every transition to a state that is not
  // yet closed, before evaluating it; `first_time` says the child was just reached for the first
  // time. Others ignore these calls and evaluate the bits alone.
  virtual void notify_initial(uint32_t /*id*/, const uint64_t* /*bits*/) {}
  virtual void notify_transition(uint32_t /*parent*/, uint32_t /*child*/,
                                 const uint64_t* /*child_bits*/, bool /*first_time*/) {}

 protected:
  // `name`: the heuristic's entry in heuristics().
  explicit Heuristic(const char* name) : info_(*heuristic_info(name)) {}
  // The value; fills the other fields of `out` (cleared) that `ask` asks for and info() offers.
  virtual int64_t compute(uint32_t state, const uint64_t* bits, const EvaluationRequest& ask,
                          Evaluation& out) = 0;

 private:
  const HeuristicInfo& info_;
};

// Creates a heuristic by name (one of heuristics()); returns nullptr for an unknown name.
std::unique_ptr<Heuristic> make_heuristic(const std::string& name, const Task& task,
                                          CostType cost_type);

int64_t adjusted_cost(int64_t cost, CostType type);

}  // namespace betty::planner
