#include "planner/heuristics/lmcut.h"

#include <algorithm>
#include <cassert>

#include "planner/state.h"

namespace betty::planner {

LmCutHeuristic::LmCutHeuristic(const Task& task, CostType cost_type, LmCutTies ties)
    : Heuristic(ties == LmCutTies::kLastReached ? "lmcut" : "lmcut-alt"),
      task_(task),
      rt_(task, cost_type, /*negative_conditions=*/true, /*derived_negations=*/true),
      ties_(ties) {
  for (const auto& op : rt_.ops) {
    op_base_cost_.push_back(
        op.source < 0 ? 0 : adjusted_cost(task.operators[op.source].cost, cost_type));
    pre_count_.push_back(static_cast<int32_t>(op.pre_end - op.pre_begin));
  }
  op_cost_ = op_base_cost_;
  reduced_stamp_.assign(task.operators.size(), 0);
  hmax_.assign(rt_.num_props, 0);
  achiever_.assign(rt_.num_props, -1);
  plan_stamp_.assign(rt_.ops.size(), 0);
  unsatisfied_.assign(rt_.ops.size(), 0);
  supporter_.assign(rt_.ops.size(), -1);
  supporter_cost_.assign(rt_.ops.size(), 0);
  into_zone_.assign(rt_.ops.size(), 0);
  chosen_head_.assign(rt_.num_props, -1);
  chosen_next_.assign(rt_.ops.size(), -1);
  chosen_prev_.assign(rt_.ops.size(), -1);
  zone_.assign(rt_.num_props, 0);
  reach_stamp_.assign(rt_.num_props, 0);
  reach_value_.assign(rt_.num_props, 0);
  visit_.assign(rt_.num_props, 0);
  ops_of_source_begin_.assign(task.operators.size() + 1, 0);
  for (const auto& op : rt_.ops) {
    if (op.source >= 0) ++ops_of_source_begin_[op.source + 1];
  }
  for (size_t s = 0; s < task.operators.size(); ++s)
    ops_of_source_begin_[s + 1] += ops_of_source_begin_[s];
  ops_of_source_.assign(ops_of_source_begin_.back(), 0);
  std::vector<uint32_t> fill(ops_of_source_begin_.begin(), ops_of_source_begin_.end() - 1);
  for (uint32_t u = 0; u < rt_.ops.size(); ++u) {
    if (rt_.ops[u].source >= 0) ops_of_source_[fill[rt_.ops[u].source]++] = u;
  }
}

namespace {

// Advances a round counter. When it wraps around, the arrays stamped with it are cleared, so that
// an entry from 2^32 rounds ago never passes for one of this round (long searches get there).
template <typename... Arrays>
void next_round(uint32_t& stamp, Arrays&... arrays) {
  if (++stamp != 0) return;
  (std::fill(arrays.begin(), arrays.end(), 0), ...);
  stamp = 1;
}

}  // namespace

[[gnu::always_inline]] inline void LmCutHeuristic::push(int64_t c, uint32_t p) {
  size_t b = static_cast<size_t>(c);
  if (b >= buckets_.size()) {
    buckets_.resize(b + 1);
    head_.resize(b + 1, 0);
  }
  buckets_[b].push_back(p);
  ++queued_;
}

template <LmCutTies kTies>
[[gnu::always_inline]] inline bool LmCutHeuristic::pop(int64_t& c, uint32_t& p) {
  if (queued_ == 0) return false;
  if constexpr (kTies == LmCutTies::kLastReached) {
    while (buckets_[current_bucket_].empty()) ++current_bucket_;
    std::vector<uint32_t>& b = buckets_[current_bucket_];
    p = b.back();
    b.pop_back();
  } else {
    while (head_[current_bucket_] == buckets_[current_bucket_].size()) ++current_bucket_;
    std::vector<uint32_t>& b = buckets_[current_bucket_];
    p = b[head_[current_bucket_]++];
    if (head_[current_bucket_] == b.size()) {
      b.clear();
      head_[current_bucket_] = 0;
    }
  }
  c = static_cast<int64_t>(current_bucket_);
  --queued_;
  return true;
}

// Leaves the queue empty for the next run.
void LmCutHeuristic::clear_queue() {
  for (auto& b : buckets_) b.clear();
  std::fill(head_.begin(), head_.end(), 0);
  queued_ = 0;
}

void LmCutHeuristic::link(uint32_t u, uint32_t p) {
  chosen_prev_[u] = -1;
  chosen_next_[u] = chosen_head_[p];
  if (chosen_head_[p] >= 0) chosen_prev_[chosen_head_[p]] = static_cast<int32_t>(u);
  chosen_head_[p] = static_cast<int32_t>(u);
}

void LmCutHeuristic::unlink(uint32_t u, uint32_t p) {
  if (chosen_prev_[u] >= 0) {
    chosen_next_[chosen_prev_[u]] = chosen_next_[u];
  } else {
    chosen_head_[p] = chosen_next_[u];
  }
  if (chosen_next_[u] >= 0) chosen_prev_[chosen_next_[u]] = chosen_prev_[u];
}

template <bool kRecordAchievers>
[[gnu::always_inline]] inline void LmCutHeuristic::improve_effects(uint32_t u, int64_t cost) {
  const RelaxedTask::Op& op = rt_.ops[u];
  for (uint32_t j = op.eff_begin; j < op.eff_end; ++j) {
    uint32_t e = rt_.eff[j];
    if (cost < hmax_[e]) {
      hmax_[e] = cost;
      if constexpr (kRecordAchievers) achiever_[e] = static_cast<int32_t>(u);
      push(cost, e);
    }
  }
}

template <LmCutTies kTies>
void LmCutHeuristic::first_exploration() {
  std::fill(hmax_.begin(), hmax_.end(), kDeadEnd);
  std::copy(pre_count_.begin(), pre_count_.end(), unsatisfied_.begin());
  std::fill(supporter_.begin(), supporter_.end(), -1);
  std::fill(chosen_head_.begin(), chosen_head_.end(), -1);
  current_bucket_ = 0;
  for (uint32_t p : state_props_) {
    hmax_[p] = 0;
    achiever_[p] = -1;
    push(0, p);
  }
  int64_t c;
  uint32_t p;
  while (pop<kTies>(c, p)) {
    // Pushes only ever lower a value, so the entry with the final value is popped first and
    // exactly once; the others are stale.
    if (c > hmax_[p]) continue;
    for (uint32_t i = rt_.precondition_of_begin[p]; i < rt_.precondition_of_begin[p + 1]; ++i) {
      uint32_t u = rt_.precondition_of[i];
      if (--unsatisfied_[u] != 0) continue;
      supporter_[u] = static_cast<int32_t>(p);
      link(u, p);
      supporter_cost_[u] = c;
      improve_effects<true>(u, c + op_cost_[u]);  // sets the achiever of every other reached prop
    }
  }
  clear_queue();
}

// Lowers the shared cost of the task operators in reduced_sources_ by m, on all their relaxed
// operators; then only h_max values downstream of the cheaper operators can drop. Seeds the queue
// with the effects of those relaxed operators and propagates the decreases, re-choosing the
// precondition of operators whose chosen one got cheaper.
template <LmCutTies kTies>
void LmCutHeuristic::incremental_exploration(int64_t m) {
  current_bucket_ = 0;
  for (uint32_t s : reduced_sources_) {
    for (uint32_t i = ops_of_source_begin_[s]; i < ops_of_source_begin_[s + 1]; ++i) {
      uint32_t u = ops_of_source_[i];
      op_cost_[u] -= m;
      if (unsatisfied_[u] == 0) improve_effects<false>(u, supporter_cost_[u] + op_cost_[u]);
    }
  }
  int64_t c;
  uint32_t p;
  while (pop<kTies>(c, p)) {
    if (c > hmax_[p]) continue;
    for (int32_t x = chosen_head_[p], next; x >= 0; x = next) {
      next = chosen_next_[x];
      uint32_t u = static_cast<uint32_t>(x);
      if (supporter_cost_[u] <= c) continue;
      const RelaxedTask::Op& op = rt_.ops[u];
      int64_t old_cost = supporter_cost_[u];
      uint32_t best = p;  // the old choice stays while it is still maximal
      int64_t best_cost = c;
      auto consider = [&](uint32_t j) {
        uint32_t q = rt_.pre[j];
        if (hmax_[q] > best_cost) {
          best = q;
          best_cost = hmax_[q];
        }
      };
      if constexpr (kTies == LmCutTies::kLastReached) {
        for (uint32_t j = op.pre_begin; j < op.pre_end; ++j) consider(j);
      } else {
        for (uint32_t j = op.pre_end; j-- > op.pre_begin;) consider(j);
      }
      if (best != p) {
        unlink(u, p);
        link(u, best);
      }
      supporter_[u] = static_cast<int32_t>(best);
      supporter_cost_[u] = hmax_[best];
      if (supporter_cost_[u] != old_cost) {
        improve_effects<false>(u, supporter_cost_[u] + op_cost_[u]);
      }
    }
  }
  clear_queue();
}

// A zero-cost operator whose chosen precondition ties with one already in the goal zone switches
// to that one while the zone grows: the zone then stays small, and the cut lies nearer the goal,
// which makes the following cuts more informative. (Fast Downward offers this "goal zone
// detection" too; its "border detection", preferring a tied precondition that only
// positive-cost operators achieve, lowered h in elevators here, from 37 to 21 on p06, so betty
// does not use it.)
void LmCutHeuristic::break_supporter_ties(uint32_t u) {
  const RelaxedTask::Op& op = rt_.ops[u];
  for (uint32_t j = op.pre_begin; j < op.pre_end; ++j) {
    uint32_t pre = rt_.pre[j];
    if (hmax_[pre] == supporter_cost_[u] && zone_[pre] == zone_stamp_) {
      if (static_cast<int32_t>(pre) != supporter_[u]) {
        unlink(u, static_cast<uint32_t>(supporter_[u]));
        link(u, pre);
      }
      supporter_[u] = static_cast<int32_t>(pre);
      return;
    }
  }
}

// Depth first over achievers: the next achiever of the proposition on top of dfs_, popping the
// exhausted ones; false when the search is over.
bool LmCutHeuristic::next_achiever(uint32_t& op) {
  while (!dfs_.empty()) {
    auto& top = dfs_.back();
    if (top.second == rt_.achievers_begin[top.first + 1]) {
      dfs_.pop_back();
      continue;
    }
    op = rt_.achievers[top.second++];
    return true;
  }
  return false;
}

// The goal zone: propositions from which the goal is reached through zero-cost operators' chosen
// preconditions, found depth first from the goal. Positive-cost achievers of zone propositions
// are the cut candidates.
void LmCutHeuristic::mark_goal_zone() {
  next_round(zone_stamp_, zone_, into_zone_, reach_stamp_);
  candidates_.clear();
  dfs_.clear();
  zone_[rt_.goal_prop] = zone_stamp_;
  dfs_.push_back({rt_.goal_prop, rt_.achievers_begin[rt_.goal_prop]});
  uint32_t u;
  while (next_achiever(u)) {
    if (supporter_[u] < 0) continue;  // not reached
    if (op_cost_[u] != 0) {
      if (into_zone_[u] != zone_stamp_) {
        into_zone_[u] = zone_stamp_;
        candidates_.push_back(u);
      }
      continue;
    }
    break_supporter_ties(u);
    uint32_t sp = static_cast<uint32_t>(supporter_[u]);
    if (zone_[sp] == zone_stamp_) continue;
    zone_[sp] = zone_stamp_;
    dfs_.push_back({sp, rt_.achievers_begin[sp]});
  }
}

// Whether q is reached from the state in the justification graph (supporter edges) without
// entering the goal zone or passing a cut candidate: a backward search over achievers, which
// usually finds a path in a few steps. Answers are memoised for this cut: a yes for the props on
// the path found, a no for everything a failed search saw (it saw their whole backward closure).
bool LmCutHeuristic::reached_before_zone(uint32_t q) {
  if (zone_[q] == zone_stamp_) return false;
  if (reach_stamp_[q] == zone_stamp_) return reach_value_[q] != 0;
  next_round(query_, visit_);
  dfs_.clear();
  visited_.clear();
  visit_[q] = query_;
  visited_.push_back(q);
  dfs_.push_back({q, rt_.achievers_begin[q]});
  uint32_t v;
  while (next_achiever(v)) {
    if (supporter_[v] < 0 || into_zone_[v] == zone_stamp_) continue;
    uint32_t sp = static_cast<uint32_t>(supporter_[v]);
    if (zone_[sp] == zone_stamp_ || visit_[sp] == query_) continue;
    if (reach_stamp_[sp] == zone_stamp_) {
      if (!reach_value_[sp]) continue;
      for (const auto& [x, unused] : dfs_) {
        reach_stamp_[x] = zone_stamp_;
        reach_value_[x] = 1;
      }
      return true;
    }
    visit_[sp] = query_;
    visited_.push_back(sp);
    dfs_.push_back({sp, rt_.achievers_begin[sp]});
  }
  for (uint32_t x : visited_) {
    reach_stamp_[x] = zone_stamp_;
    reach_value_[x] = 0;
  }
  return false;
}

// The cut: candidates (positive-cost achievers of the goal zone) whose chosen precondition is
// reached from the state without entering the goal zone.
void LmCutHeuristic::find_cut() {
  cut_.clear();
  for (uint32_t p : state_props_) {
    reach_stamp_[p] = zone_stamp_;
    reach_value_[p] = 1;
  }
  for (uint32_t u : candidates_) {
    if (reached_before_zone(static_cast<uint32_t>(supporter_[u]))) cut_.push_back(u);
  }
}

// The relaxed plan of the achievers that set the first h_max values, from the goal back to the
// state's propositions (acyclic: an achiever's preconditions were final before its effect). Each
// relaxed operator counts with its task operator's full cost: LM-cut (whose relaxed operators
// share that cost) and h_max are both at most this.
int64_t LmCutHeuristic::relaxed_plan_cost() {
  next_round(plan_round_, plan_stamp_);
  int64_t cost = 0;
  stack_.clear();
  stack_.push_back(rt_.goal_prop);
  while (!stack_.empty()) {
    uint32_t p = stack_.back();
    stack_.pop_back();
    int32_t a = achiever_[p];
    if (a < 0 || plan_stamp_[a] == plan_round_) continue;  // in the state, or already planned
    const RelaxedTask::Op& op = rt_.ops[a];
    plan_stamp_[a] = plan_round_;
    cost += op_base_cost_[a];
    for (uint32_t j = op.pre_begin; j < op.pre_end; ++j) stack_.push_back(rt_.pre[j]);
  }
  return cost;
}

int64_t LmCutHeuristic::compute(uint32_t, const uint64_t* bits, const EvaluationRequest& ask,
                                Evaluation& out) {
  const int64_t h = ties_ == LmCutTies::kLastReached ? evaluate_with<LmCutTies::kLastReached>(bits)
                                                     : evaluate_with<LmCutTies::kFirstQueued>(bits);
  if (h == kDeadEnd) return h;
  if (ask.h_plus) {
    const int64_t plan_cost = relaxed_plan_cost();
    assert(h <= plan_cost);  // LM-cut never exceeds the cost of a relaxed plan
    out.is_h_plus = h == plan_cost;
  }
  if (ask.losses_of) {
    // The cost the cuts took from each operator asked about: read off its first relaxed operator
    // (they all share it); an operator without relaxed operators is in no cut.
    for (uint32_t op : *ask.losses_of) {
      const uint32_t b = ops_of_source_begin_[op];
      if (b == ops_of_source_begin_[op + 1]) continue;
      const uint32_t u = ops_of_source_[b];
      if (op_base_cost_[u] > op_cost_[u])
        out.successor_losses.emplace_back(op, op_base_cost_[u] - op_cost_[u]);
    }
  }
  return h;
}

template <LmCutTies kTies>
int64_t LmCutHeuristic::evaluate_with(const uint64_t* bits) {
  rt_.state_props(task_, bits, state_props_);
  std::copy(op_base_cost_.begin(), op_base_cost_.end(), op_cost_.begin());
  first_exploration<kTies>();
  if (hmax_[rt_.goal_prop] == kDeadEnd) return kDeadEnd;
  int64_t h = 0;
  while (hmax_[rt_.goal_prop] != 0) {
    mark_goal_zone();
    find_cut();
    int64_t m = kDeadEnd;
    for (uint32_t u : cut_) m = std::min(m, op_cost_[u]);
    if (cut_.empty() || m <= 0) break;  // cannot happen for a correct cut; guards termination
    h += m;
    next_round(stamp_, reduced_stamp_);
    reduced_sources_.clear();
    for (uint32_t u : cut_) {
      int32_t s = rt_.ops[u].source;
      if (s >= 0 && reduced_stamp_[s] != stamp_) {
        reduced_stamp_[s] = stamp_;
        reduced_sources_.push_back(static_cast<uint32_t>(s));
      }
    }
    incremental_exploration<kTies>(m);
  }
  return h;
}

}  // namespace betty::planner
