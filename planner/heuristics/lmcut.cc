#include "planner/heuristics/lmcut.h"

#include <algorithm>

#include "planner/state.h"

namespace betty::planner {

LmCutHeuristic::LmCutHeuristic(const Task& task, CostType cost_type)
    : task_(task), rt_(task, cost_type) {
  base_cost_.resize(task.operators.size());
  for (size_t o = 0; o < task.operators.size(); ++o)
    base_cost_[o] = adjusted_cost(task.operators[o].cost, cost_type);
  remaining_ = base_cost_;
  reduced_stamp_.assign(task.operators.size(), 0);
  hmax_.assign(rt_.num_props, 0);
  status_.assign(rt_.num_props, kUnreached);
  unsatisfied_.assign(rt_.ops.size(), 0);
  supporter_.assign(rt_.ops.size(), -1);
  supporter_cost_.assign(rt_.ops.size(), 0);
  chosen_head_.assign(rt_.num_props, -1);
  chosen_next_.assign(rt_.ops.size(), -1);
  chosen_prev_.assign(rt_.ops.size(), -1);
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

void LmCutHeuristic::push(int64_t c, uint32_t p) {
  size_t b = static_cast<size_t>(c);
  if (b >= buckets_.size()) buckets_.resize(b + 1);
  buckets_[b].push_back(p);
  ++queued_;
}

bool LmCutHeuristic::pop(int64_t& c, uint32_t& p) {
  if (queued_ == 0) return false;
  while (buckets_[current_bucket_].empty()) ++current_bucket_;
  p = buckets_[current_bucket_].back();
  buckets_[current_bucket_].pop_back();
  c = static_cast<int64_t>(current_bucket_);
  --queued_;
  return true;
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

void LmCutHeuristic::improve_effects(uint32_t u, int64_t cost) {
  const RelaxedTask::Op& op = rt_.ops[u];
  for (uint32_t j = op.eff_begin; j < op.eff_end; ++j) {
    uint32_t e = rt_.eff[j];
    if (cost < hmax_[e]) {
      hmax_[e] = cost;
      push(cost, e);
    }
  }
}

void LmCutHeuristic::first_exploration() {
  std::fill(hmax_.begin(), hmax_.end(), kDeadEnd);
  std::fill(status_.begin(), status_.end(), kUnreached);
  for (uint32_t u = 0; u < rt_.ops.size(); ++u) {
    unsatisfied_[u] = static_cast<int32_t>(rt_.ops[u].pre_end - rt_.ops[u].pre_begin);
    supporter_[u] = -1;
  }
  std::fill(chosen_head_.begin(), chosen_head_.end(), -1);
  current_bucket_ = 0;
  for (uint32_t p : state_props_) {
    hmax_[p] = 0;
    push(0, p);
  }
  int64_t c;
  uint32_t p;
  while (pop(c, p)) {
    if (c > hmax_[p] || status_[p] == kReached) continue;
    status_[p] = kReached;
    for (uint32_t i = rt_.precondition_of_begin[p]; i < rt_.precondition_of_begin[p + 1]; ++i) {
      uint32_t u = rt_.precondition_of[i];
      if (--unsatisfied_[u] != 0) continue;
      supporter_[u] = static_cast<int32_t>(p);
      link(u, p);
      supporter_cost_[u] = c;
      improve_effects(u, c + op_cost(u));
    }
  }
  // Leave the queue empty for the next run.
  for (auto& b : buckets_) b.clear();
  queued_ = 0;
}

// After a cut lowered some costs, only h_max values downstream of the cheaper operators can drop.
// Seeds the queue with the effects of every relaxed operator whose (shared) cost was reduced and
// propagates the decreases, re-choosing the precondition of operators whose chosen one got cheaper.
void LmCutHeuristic::incremental_exploration() {
  current_bucket_ = 0;
  for (uint32_t s : reduced_sources_) {
    for (uint32_t i = ops_of_source_begin_[s]; i < ops_of_source_begin_[s + 1]; ++i) {
      uint32_t u = ops_of_source_[i];
      if (unsatisfied_[u] == 0) improve_effects(u, supporter_cost_[u] + op_cost(u));
    }
  }
  int64_t c;
  uint32_t p;
  while (pop(c, p)) {
    if (c > hmax_[p]) continue;
    for (uint32_t i = rt_.precondition_of_begin[p]; i < rt_.precondition_of_begin[p + 1]; ++i) {
      uint32_t u = rt_.precondition_of[i];
      if (supporter_[u] != static_cast<int32_t>(p) || supporter_cost_[u] <= c) continue;
      const RelaxedTask::Op& op = rt_.ops[u];
      int64_t old_cost = supporter_cost_[u];
      uint32_t best = p;  // the old choice stays while it is still maximal
      for (uint32_t j = op.pre_begin; j < op.pre_end; ++j) {
        if (hmax_[rt_.pre[j]] > hmax_[best]) best = rt_.pre[j];
      }
      if (best != p) {
        unlink(u, p);
        link(u, best);
      }
      supporter_[u] = static_cast<int32_t>(best);
      supporter_cost_[u] = hmax_[best];
      if (supporter_cost_[u] != old_cost) improve_effects(u, supporter_cost_[u] + op_cost(u));
    }
  }
  for (auto& b : buckets_) b.clear();
  queued_ = 0;
  for (uint8_t& st : status_) {
    if (st != kUnreached) st = kReached;
  }
}

void LmCutHeuristic::mark_goal_zone() {
  stack_.clear();
  stack_.push_back(rt_.goal_prop);
  while (!stack_.empty()) {
    uint32_t p = stack_.back();
    stack_.pop_back();
    if (status_[p] == kGoalZone) continue;
    status_[p] = kGoalZone;
    for (uint32_t i = rt_.achievers_begin[p]; i < rt_.achievers_begin[p + 1]; ++i) {
      uint32_t u = rt_.achievers[i];
      if (op_cost(u) == 0 && supporter_[u] >= 0)
        stack_.push_back(static_cast<uint32_t>(supporter_[u]));
    }
  }
}

void LmCutHeuristic::find_cut() {
  cut_.clear();
  stack_.clear();
  for (uint32_t p : state_props_) {
    status_[p] = kBeforeGoalZone;
    stack_.push_back(p);
  }
  while (!stack_.empty()) {
    uint32_t p = stack_.back();
    stack_.pop_back();
    for (int32_t next = chosen_head_[p]; next >= 0; next = chosen_next_[next]) {
      uint32_t u = static_cast<uint32_t>(next);
      const RelaxedTask::Op& op = rt_.ops[u];
      bool into_goal_zone = false;
      for (uint32_t j = op.eff_begin; j < op.eff_end; ++j) {
        if (status_[rt_.eff[j]] == kGoalZone) {
          into_goal_zone = true;
          break;
        }
      }
      if (into_goal_zone) {
        cut_.push_back(u);
        continue;
      }
      for (uint32_t j = op.eff_begin; j < op.eff_end; ++j) {
        uint32_t e = rt_.eff[j];
        if (status_[e] != kBeforeGoalZone) {
          status_[e] = kBeforeGoalZone;
          stack_.push_back(e);
        }
      }
    }
  }
}

int64_t LmCutHeuristic::evaluate(const uint64_t* bits, std::vector<uint32_t>*) {
  state_props_.clear();
  size_t words = (task_.num_facts() + 63) / 64;
  for (size_t w = 0; w < words; ++w) {
    for (uint64_t word = bits[w]; word; word &= word - 1) {
      state_props_.push_back(static_cast<uint32_t>(w * 64 + __builtin_ctzll(word)));
    }
  }
  state_props_.push_back(rt_.true_prop);
  std::copy(base_cost_.begin(), base_cost_.end(), remaining_.begin());
  first_exploration();
  if (hmax_[rt_.goal_prop] == kDeadEnd) return kDeadEnd;
  int64_t h = 0;
  while (hmax_[rt_.goal_prop] != 0) {
    mark_goal_zone();
    find_cut();
    int64_t m = kDeadEnd;
    for (uint32_t u : cut_) m = std::min(m, op_cost(u));
    if (cut_.empty() || m <= 0) break;  // cannot happen for a correct cut; guards termination
    h += m;
    ++stamp_;
    reduced_sources_.clear();
    for (uint32_t u : cut_) {
      int32_t s = rt_.ops[u].source;
      if (s >= 0 && reduced_stamp_[s] != stamp_) {
        reduced_stamp_[s] = stamp_;
        remaining_[s] -= m;
        reduced_sources_.push_back(static_cast<uint32_t>(s));
      }
    }
    incremental_exploration();
  }
  return h;
}

}  // namespace betty::planner
