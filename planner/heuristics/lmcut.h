// LM-cut (Helmert & Domshlak 2009), over the delete relaxation of planner/heuristics/relaxation.h.
//
// Per state: compute h_max with precondition choice (each relaxed operator remembers the
// precondition reached last, which has maximal h_max); while the goal's h_max is positive, find
// the goal zone (propositions that reach the goal through zero-cost operators' chosen
// preconditions), collect the cut (operators from the part reachable from the state without
// entering the goal zone into the goal zone), add the cut's minimum cost to h and subtract it from
// every operator in the cut, then update h_max.
//
// The cut is found backwards: its candidates are the positive-cost achievers of goal-zone
// propositions, and a candidate is in the cut when its chosen precondition is reached from the
// state in the justification graph without entering the goal zone, which a memoised backward
// search over achievers usually settles in a few steps (the same cut as the forward search over the
// whole graph, at a fraction of its cost). Zero-cost operators break precondition ties in favour
// of the goal zone while it is marked. Each proposition lists the operators that chose it, so that
// the h_max update after a cut visits only operators whose chosen precondition got cheaper.
//
// Extension to conditional effects and axioms: relaxed operators that stem from one task operator
// share one remaining cost; a cut reduces each task operator at most once (see heuristic.h for
// why that stays admissible). Axioms are free relaxed operators. Negative conditions on basic
// facts are kept as complement propositions (RelaxedTask with negative_conditions); those on
// derived facts are dropped.
#pragma once

#include <vector>

#include "planner/heuristics/relaxation.h"

namespace betty::planner {

// How ties between preconditions of equal h_max are broken. kLastReached: the precondition taken
// last from a LIFO queue, and the first maximal one in precondition order when the choice is
// renewed (Fast Downward's rule). kFirstQueued, the mirror image: a FIFO queue and the last
// maximal one. Both give admissible estimates; per state either may be the larger.
enum class LmCutTies { kLastReached, kFirstQueued };

class LmCutHeuristic : public Heuristic {
 public:
  LmCutHeuristic(const Task& task, CostType cost_type, LmCutTies ties = LmCutTies::kLastReached);

 protected:
  // The value; asked for, whether it is h+ (it equals the cost of the relaxed plan read off the
  // first h_max exploration's achievers: LM-cut never exceeds the cost of a relaxed plan), and the
  // successor losses (what the cuts took from each operator asked about).
  int64_t compute(uint32_t state, const uint64_t* bits, const EvaluationRequest& ask,
                  Evaluation& out) override;

 private:
  template <LmCutTies kTies>
  int64_t evaluate_with(const uint64_t* bits);
  template <LmCutTies kTies>
  void first_exploration();     // from state_props_
  int64_t relaxed_plan_cost();  // of the plan along achiever_
  template <LmCutTies kTies>
  void incremental_exploration(int64_t m);
  // Intrusive lists of the relaxed operators that choose each proposition: h_max updates visit
  // only the operators whose chosen precondition got cheaper.
  void link(uint32_t op, uint32_t prop);
  void unlink(uint32_t op, uint32_t prop);
  template <bool kRecordAchievers>
  void improve_effects(uint32_t op, int64_t cost);  // lowers the h_max of op's effects to cost
  void mark_goal_zone();
  void break_supporter_ties(uint32_t op);
  void find_cut();
  bool reached_before_zone(uint32_t prop);
  bool next_achiever(uint32_t& op);
  void push(int64_t c, uint32_t p);
  void clear_queue();
  template <LmCutTies kTies>
  bool pop(int64_t& c, uint32_t& p);

  const Task& task_;
  RelaxedTask rt_;
  LmCutTies ties_;
  // Per relaxed op: its task operator's base and remaining cost (0 for axioms). The relaxed ops of
  // one task operator share it: a cut lowers all of them together.
  std::vector<int64_t> op_base_cost_, op_cost_;
  std::vector<int32_t> pre_count_;  // per relaxed op: number of preconditions
  std::vector<uint32_t> reduced_stamp_;
  uint32_t stamp_ = 0;
  std::vector<int64_t> hmax_;
  std::vector<int32_t> achiever_;     // per prop: the relaxed op that set its first h_max, or -1
  std::vector<uint32_t> plan_stamp_;  // per relaxed op: plan_round_ when in the relaxed plan
  uint32_t plan_round_ = 0;
  std::vector<int32_t> unsatisfied_, supporter_;  // per relaxed op; supporter: chosen precondition
  std::vector<int64_t> supporter_cost_;  // per relaxed op: h_max of the chosen precondition
  std::vector<uint32_t> ops_of_source_begin_, ops_of_source_;  // CSR: task op -> its relaxed ops
  std::vector<uint32_t> reduced_sources_;           // the task operators the current cut reduced
  std::vector<int32_t> chosen_head_;                // per proposition: first op choosing it, or -1
  std::vector<int32_t> chosen_next_, chosen_prev_;  // per relaxed op
  // Per relaxed op: zone_stamp_ when it has a positive cost and an effect in the current goal
  // zone, so that the cut search recognises cut operators without scanning their effects.
  std::vector<uint32_t> into_zone_;
  uint32_t zone_stamp_ = 0;
  std::vector<uint32_t> zone_;         // per prop: zone_stamp_ when in the goal zone
  std::vector<uint32_t> candidates_;   // operators marked in into_zone_
  std::vector<uint32_t> reach_stamp_;  // per prop: zone_stamp_ when reach_value_ is known
  std::vector<uint8_t> reach_value_;
  std::vector<uint32_t> visit_;  // per prop: query_ when seen by the current backward search
  uint32_t query_ = 0;
  std::vector<std::pair<uint32_t, uint32_t>> dfs_;  // prop, next achiever index
  std::vector<uint32_t> visited_;
  // Bucket queue: LIFO within a bucket, or FIFO (from head_[b]) with kFirstQueued.
  std::vector<std::vector<uint32_t>> buckets_;
  std::vector<size_t> head_;
  size_t current_bucket_ = 0, queued_ = 0;
  std::vector<uint32_t> stack_, cut_, state_props_;
};

}  // namespace betty::planner
