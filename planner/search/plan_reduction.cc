#include "planner/search/plan_reduction.h"

#include <algorithm>

#include "planner/state.h"
#include "planner/successors.h"

namespace betty::planner {

namespace {

class Reducer {
 public:
  explicit Reducer(const Task& task)
      : task_(task), gen_(task), axioms_(task), words_(gen_.words()), next_(words_) {}

  // The states before each step of `plan` (plan.size() + 1 of them, words_ each), from step
  // `from` on (the ones before it are kept).
  void replay(const std::vector<uint32_t>& plan, size_t from = 0) {
    states_.resize((plan.size() + 1) * words_);
    if (from == 0) {
      std::fill(states_.begin(), states_.begin() + words_, 0);
      for (FactId f : task_.init) set_bit(states_.data(), f);
      axioms_.evaluate(states_.data());
    }
    for (size_t i = from; i < plan.size(); ++i) {
      gen_.apply(plan[i], state(i), state(i + 1));
      axioms_.evaluate(state(i + 1));
    }
  }

  // Leaves out step `i` and every later step no longer applicable. True (and `kept` the steps
  // after i that remain) when the goal still holds at the end.
  bool try_without(const std::vector<uint32_t>& plan, size_t i, std::vector<uint32_t>& kept) {
    kept.clear();
    cur_.assign(state(i), state(i) + words_);
    for (size_t j = i + 1; j < plan.size(); ++j) {
      if (!gen_.is_applicable(plan[j], cur_.data())) continue;
      gen_.apply(plan[j], cur_.data(), next_.data());
      axioms_.evaluate(next_.data());
      cur_.swap(next_);
      kept.push_back(plan[j]);
    }
    return goal_holds(task_, cur_.data());
  }

  uint64_t* state(size_t i) { return states_.data() + i * words_; }

 private:
  const Task& task_;
  SuccessorGenerator gen_;
  AxiomEvaluator axioms_;
  size_t words_;
  std::vector<uint64_t> states_, cur_, next_;
};

int64_t cost_of(const Task& task, const std::vector<uint32_t>& ops, size_t begin, size_t end) {
  int64_t c = 0;
  for (size_t i = begin; i < end; ++i) c += task.operators[ops[i]].cost;
  return c;
}

}  // namespace

PlanReduction reduce_plan(const Task& task, std::vector<uint32_t>& plan,
                          std::chrono::steady_clock::time_point deadline) {
  PlanReduction out;
  if (task.has_attachments() || plan.empty()) return out;
  Reducer r(task);
  std::vector<uint32_t> kept;
  for (bool changed = true; changed;) {
    changed = false;
    ++out.passes;
    r.replay(plan);
    for (size_t i = 0; i < plan.size();) {
      if (std::chrono::steady_clock::now() >= deadline) {
        out.stopped_at_deadline = true;
        return out;
      }
      if (!r.try_without(plan, i, kept)) {
        ++i;
        continue;
      }
      // `kept` is a subsequence of the steps after i: the plan is shorter and no dearer.
      out.removed_cost += cost_of(task, plan, i, plan.size()) - cost_of(task, kept, 0, kept.size());
      out.removed_steps += plan.size() - i - kept.size();
      plan.resize(i);
      plan.insert(plan.end(), kept.begin(), kept.end());
      changed = true;
      // The states up to step i are the same; the ones after it are replayed. Step i is now the
      // next one of the old plan, and is tried in turn.
      r.replay(plan, i);
    }
  }
  return out;
}

}  // namespace betty::planner
