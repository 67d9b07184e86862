// The search core every algorithm shares (internal to planner/search/): the state registry,
// successor generation (with semantic attachments: outcomes, forbidden transitions), per-state
// node data, heuristic evaluation, limits and progress reports, and the plan at the end.
//
// An algorithm is a subclass that implements search() (eager_search.cc, lazy_search.cc) and a row
// in algorithms.cc's table that makes it; nothing else changes to add one:
//
//   class MySearch : public SearchEngine {
//    public:
//     using SearchEngine::SearchEngine;
//     SearchStatus search() override {
//       StateId s = initial_state();
//       ... evaluate(s, {}, eval_); applicable(s, ops); for_each_successor(s, op, budget, f); ...
//       if (is_goal(s)) { goal_state_ = s; return SearchStatus::kSolved; }
//     }
//   };
//
// search() calls check_limits() before every expansion (evaluate() does before every evaluation),
// which throws LimitReached; run() turns that into the result's status.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "planner/search/search.h"
#include "planner/state.h"
#include "planner/successors.h"

namespace betty::planner {

using SearchClock = std::chrono::steady_clock;

// A transition rejected by the world's transition check: operator, world before, world after.
using Transition = std::tuple<uint32_t, WorldId, WorldId>;

struct TransitionHash {
  size_t operator()(const Transition& t) const {
    uint64_t h = (uint64_t{std::get<1>(t)} << 32 | std::get<2>(t)) * 0x9E3779B97F4A7C15ull;
    return static_cast<size_t>(h ^ (h >> 29) ^ std::get<0>(t) * 0xC2B2AE3D27D4EB4Full);
  }
};

// What the refinement rounds (search.cc) share: the transitions forbidden so far (rejected by
// the check, or known by the world to be rejected), and, within a round, the transitions the
// world was asked about and did not know (asked again next round: it learns from each rejection).
struct Refinement {
  std::set<Transition> forbidden;
  bool ask_world = false;  // learn_rejections, the world knows rejections, some step rejected
  std::unordered_set<Transition, TransitionHash> asked;
  uint64_t known = 0, asked_count = 0;
  // What the world said accepted steps cost beyond their outcomes' costs (WorldModel::
  // extra_cost), added wherever a search takes the transition again.
  std::unordered_map<Transition, int64_t, TransitionHash> extra;
  uint64_t raised = 0;  // of those, the ones with an extra cost > 0
};

// What one search round is given. `heuristic_task` is what heuristics see: `task` itself, or with
// attachments its projection (planner/world.h; made once per search, shared by the refinement
// rounds), whose `relaxed_facts` take their truth from the relaxed answers in each state's world.
struct SearchSetup {
  const Task& task;
  const Task& heuristic_task;
  const std::vector<FactId>& relaxed_facts;
  const SearchOptions& options;
  Refinement& refinement;
  SearchClock::time_point start;
};

class SearchEngine {
 public:
  explicit SearchEngine(const SearchSetup& setup);
  virtual ~SearchEngine() = default;
  SearchEngine(const SearchEngine&) = delete;
  SearchEngine& operator=(const SearchEngine&) = delete;

  // Searches (unless the goal is known unreachable) and returns the plan, its worlds and step
  // costs, or why there is none, with the statistics.
  SearchResult run();

 protected:
  static constexpr int64_t kInf = Heuristic::kDeadEnd;

  // The algorithm: kSolved with goal_state_ set, or kUnsolvable once the space is exhausted.
  virtual SearchStatus search() = 0;

  // ---- nodes ----
  struct Node {
    int64_t g = kInf;
    int64_t h = -1;  // -1: not evaluated
    StateId parent = kNoState;
    uint32_t op = 0;
    bool closed = false;
    bool dead = false;
    // Eager searches only:
    bool rechecked = false;  // the recheck heuristic has been asked
    bool exact = true;       // h is an evaluation, not (yet only) a bound from the parent
    uint32_t bounds = 0;     // deferred evaluation: index into the stored bounds (0: none)
  };
  Node& node(StateId id) {
    if (id >= nodes_.size()) nodes_.resize(std::max<size_t>(id + 1, nodes_.size() * 2));
    return nodes_[id];
  }

  // ---- states and successors ----
  WorldId world_of(StateId id) const { return static_cast<WorldId>(registry_.extra(id)[0]); }
  bool is_goal(StateId id);
  StateId initial_state();
  // Operators applicable in state `id` (ascending): symbolic tests first, then attached ones.
  void applicable(StateId id, std::vector<uint32_t>& ops);
  // The symbolic tests alone (every operator, with attachments: the attached conditions are
  // asked later, by attached_hold), and those attached conditions of `op` in `id`'s world.
  void symbolically_applicable(StateId id, std::vector<uint32_t>& ops) {
    successors_.applicable(registry_.bits(id), ops);
  }
  bool attached_hold(StateId id, uint32_t op) {
    if (!world_) return true;
    attached_->set_world(world_of(id));
    return successors_.attached_hold(op, *attached_);
  }
  // Reorders `ops` (ascending) cheapest first by the task's costs, by index on equal cost: the
  // order in which the greedy searches queue successors, so that ties between equal heuristic
  // values go to the cheaper step. Nothing to do when every operator costs the same.
  void cheapest_first(std::vector<uint32_t>& ops) const {
    if (uniform_costs_) return;
    std::sort(ops.begin(), ops.end(), [&](uint32_t a, uint32_t b) {
      const int64_t ca = task_.operators[a].cost, cb = task_.operators[b].cost;
      return ca != cb ? ca < cb : a < b;
    });
  }
  // Successor of `parent` by `op`, interned (a task without attachments).
  std::pair<StateId, bool> successor(StateId parent, uint32_t op);
  // With attachments: the outcomes of `op` from `parent`'s world that are not forbidden, into
  // outcomes_. After a rejection, the world is asked once per round about each transition it did
  // not know in an earlier one; what it knows it would reject is forbidden from then on.
  void compute_outcomes(StateId parent, uint32_t op);
  // With attachments: the successor of `parent` by `op` with outcome `o`, interned.
  std::pair<StateId, bool> world_successor(StateId parent, uint32_t op, const WorldOutcome& o);
  // Calls f(successor, is_new, cost) for every successor of `parent` by `op` whose cost is below
  // `budget` (the others are not generated).
  template <typename F>
  void for_each_successor(StateId parent, uint32_t op, int64_t budget, F&& f) {
    const int64_t op_cost = task_.operators[op].cost;
    if (!world_) {
      if (op_cost >= budget) return;
      auto [s, is_new] = successor(parent, op);
      f(s, is_new, op_cost);
      return;
    }
    compute_outcomes(parent, op);
    std::vector<WorldOutcome> outcomes;
    outcomes.swap(outcomes_);  // f may not reenter, but keep the buffer ours while it runs
    for (const WorldOutcome& o : outcomes) {
      if (op_cost + o.cost >= budget) continue;
      auto [s, is_new] = world_successor(parent, op, o);
      f(s, is_new, op_cost + o.cost);
    }
    outcomes_.swap(outcomes);
  }

  // ---- heuristics ----
  // The bits heuristics see for state `id`: its symbolic facts, and with relaxed forms the
  // relaxed atoms that hold in its world.
  const uint64_t* heuristic_bits(StateId id);
  // Evaluates `id` with evaluator_ into `out`: counted, limits checked first.
  int64_t evaluate(StateId id, const EvaluationRequest& ask, Evaluation& out);
  // Reports the initial state (parent kNoState) or a transition to the path-dependent heuristics
  // in path_dependent_.
  void notify(StateId parent, StateId child, bool first_time);

  // ---- limits and progress ----
  double elapsed() const {
    return std::chrono::duration<double>(SearchClock::now() - start_).count();
  }
  // Thrown out of search() when a limit is reached; run() turns it into the status.
  struct LimitReached {
    SearchStatus status;
  };
  // Called before every expansion and evaluation. Reading the clock costs far less than either.
  void check_limits();
  // A progress line "[t=..] WHAT H (g=G), ..." (at most two a second).
  void note_progress(int64_t h, int64_t g, const char* what);

  const Task& task_;
  const SearchOptions& opt_;
  WorldModel* world_;  // null for a task without attachments
  std::unique_ptr<Heuristic> heuristic_;
  Heuristic* evaluator_ = nullptr;          // evaluates new states: heuristic_ unless replaced
  std::vector<Heuristic*> path_dependent_;  // told of transitions (notify)
  std::vector<WorldOutcome> outcomes_;      // compute_outcomes()
  StateId goal_state_ = kNoState;
  SearchStatistics stats_;
  int64_t best_h_ = kInf, best_h_g_ = 0;  // the progress reports' best h, and its g
  // Whether the algorithm expands a closed state again when it is reached more cheaply; without,
  // an exhausted space under SearchOptions::cost_bound is no proof (run() says incomplete).
  bool reopens_ = true;

 private:
  std::vector<uint32_t> extract_plan(StateId goal, std::vector<StateId>& path);
  // heuristic_bits() with relaxed facts.
  const uint64_t* relaxed_heuristic_bits(StateId id);
  // The rest of check_limits(), when one of them may be due: the pair check, the memory limit,
  // the progress report.
  void check_other_limits(double t);
  // The cheapest cost of a step of the plan from world `from` to world `to` (with what the world
  // said it costs beyond that, where it did).
  int64_t step_cost(uint32_t op, WorldId from, WorldId to);
  void report(bool final);

  const std::vector<FactId>& relaxed_facts_;  // of the heuristics' task (planner/world.h)
  const Task& heuristic_task_;
  StateId initial_ = kNoState;  // initial_state()'s
  std::unique_ptr<AttachedFacts> attached_;
  Refinement& refinement_;
  AxiomEvaluator axioms_;
  StateRegistry registry_;
  SuccessorGenerator successors_;
  std::vector<Node> nodes_;
  size_t sym_words_ = 0;
  bool uniform_costs_ = true;  // every operator costs the same
  std::vector<uint64_t> goal_pos_, goal_neg_, buffer_;
  std::vector<uint64_t> heuristic_buffer_;                         // heuristic_bits()
  std::unordered_map<WorldId, std::vector<FactId>> relaxed_true_;  // per world: relaxed atoms on
  std::vector<uint32_t> goal_attached_;                            // attached goal literals
  std::vector<WorldOutcome> scratch_;
  SearchClock::time_point start_;
  double last_report_ = 0;
  uint64_t memory_checks_ = 0;
  bool pairs_checked_ = false;  // check_limits(): the pair check ran
};

// ---- the hot path, inline ----

inline bool SearchEngine::is_goal(StateId id) {
  const uint64_t* bits = registry_.bits(id);
  for (size_t i = 0; i < goal_pos_.size(); ++i) {
    if ((bits[i] & goal_pos_[i]) != goal_pos_[i] || (bits[i] & goal_neg_[i]) != 0) return false;
  }
  if (goal_attached_.empty()) return true;
  attached_->set_world(world_of(id));
  for (uint32_t lit : goal_attached_) {
    if (!attached_->holds_literal(lit)) return false;
  }
  return true;
}

inline void SearchEngine::applicable(StateId id, std::vector<uint32_t>& ops) {
  successors_.applicable(registry_.bits(id), ops);
  if (!world_) return;
  attached_->set_world(world_of(id));
  size_t k = 0;
  for (uint32_t op : ops) {
    if (successors_.attached_hold(op, *attached_)) ops[k++] = op;
  }
  ops.resize(k);
}

inline std::pair<StateId, bool> SearchEngine::successor(StateId parent, uint32_t op) {
  successors_.apply(op, registry_.bits(parent), buffer_.data());
  axioms_.evaluate(buffer_.data());
  ++stats_.generated;
  return registry_.insert(buffer_.data());
}

inline int64_t SearchEngine::evaluate(StateId id, const EvaluationRequest& ask, Evaluation& out) {
  check_limits();
  ++stats_.evaluated;
  evaluator_->evaluate(id, heuristic_bits(id), ask, out);
  return out.value;
}

inline const uint64_t* SearchEngine::heuristic_bits(StateId id) {
  const uint64_t* bits = registry_.bits(id);
  return relaxed_facts_.empty() ? bits : relaxed_heuristic_bits(id);
}

inline void SearchEngine::check_limits() {
  const double t = elapsed();
  if (t > opt_.time_limit_seconds) throw LimitReached{SearchStatus::kOutOfTime};
  if ((!pairs_checked_ && opt_.pair_check_after_seconds >= 0 &&
       t >= opt_.pair_check_after_seconds) ||
      opt_.memory_limit_bytes || (opt_.progress && t - last_report_ > 5.0))
    check_other_limits(t);
}

}  // namespace betty::planner
