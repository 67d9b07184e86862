#include "planner/search/plan_neighbourhood.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "planner/search/plan_reduction.h"
#include "planner/state.h"
#include "planner/successors.h"

namespace betty::planner {

namespace {

constexpr uint32_t kNotExpanded = std::numeric_limits<uint32_t>::max();

int64_t plan_cost(const Task& task, const std::vector<uint32_t>& plan) {
  int64_t c = 0;
  for (uint32_t op : plan) c += task.operators[op].cost;
  return c;
}

// The neighbourhood graph, grown round by round: the states reached, and for each expanded one
// the transitions out of it (contiguous in edges_). Goal states are not expanded: with costs never
// negative, no cheapest plan goes through one. A round's plan is a path in the graph (the first
// one is added to it), so the states expanded for the plans before stay useful and are not
// expanded again.
class Graph {
 public:
  Graph(const Task& task, const SuccessorGenerator& gen, AxiomEvaluator& axioms,
        const NeighbourhoodOptions& options)
      : task_(task),
        gen_(gen),
        axioms_(axioms),
        options_(options),
        reg_(task),
        cur_(reg_.words()),
        next_(reg_.words()) {}

  // Breadth-first search from each state of `plan`, each expanding up to `limit` states not
  // expanded before (passing through the ones that were), until options_.max_generated states
  // have been generated in all. False when that budget, the memory bound or the deadline cut the
  // round short.
  bool grow(const std::vector<uint32_t>& plan, size_t limit) {
    std::vector<uint64_t> bits = reg_.initial_bits(axioms_);
    std::vector<StateId> on_plan{add(bits.data())};
    for (uint32_t op : plan) {
      gen_.apply(op, bits.data(), next_.data());
      axioms_.evaluate(next_.data());
      bits.swap(next_);
      on_plan.push_back(add(bits.data()));
    }
    for (size_t i = 0; i < on_plan.size(); ++i) {
      const uint32_t mark = ++marks_;
      queue_.assign(1, on_plan[i]);
      stamp_[on_plan[i]] = mark;
      size_t fresh = 0, head = 0;
      for (; head < queue_.size() && fresh < limit; ++head) {
        const StateId s = queue_[head];
        if (past_deadline()) return false;
        if (begin_[s] == kNotExpanded && !goal_[s]) {
          if (!expand(s)) return false;
          ++fresh;
        }
        for (uint32_t e = begin_[s]; e != kNotExpanded && e < end_[s]; ++e) {
          const StateId t = edges_[e].to;
          if (stamp_[t] == mark) continue;
          stamp_[t] = mark;
          queue_.push_back(t);
        }
      }
      if (i == 0 && head == queue_.size()) complete_ = true;  // everything reachable is here
    }
    return true;
  }

  // The cheapest path in the graph from the initial state (state 0) to a goal state that costs
  // less than `bound`, into `plan` with its cost. False when the graph holds none.
  // Cut short (false) at the deadline.
  bool cheapest(int64_t bound, std::vector<uint32_t>& plan, int64_t& cost) {
    if (bound <= 0) return false;
    constexpr int64_t kInf = std::numeric_limits<int64_t>::max();
    dist_.assign(reg_.size(), kInf);
    via_.assign(reg_.size(), 0);
    open_.clear();
    auto later = std::greater<>();
    dist_[0] = 0;
    open_.push_back({0, 0});
    while (!open_.empty()) {
      std::pop_heap(open_.begin(), open_.end(), later);
      const auto [g, s] = open_.back();
      open_.pop_back();
      if (g > dist_[s]) continue;
      if (past_deadline()) return false;
      if (goal_[s]) {
        plan.clear();
        for (StateId t = s; t != 0; t = edges_[via_[t]].from) plan.push_back(edges_[via_[t]].op);
        std::reverse(plan.begin(), plan.end());
        cost = g;
        return true;
      }
      if (begin_[s] == kNotExpanded) continue;
      for (uint32_t e = begin_[s]; e < end_[s]; ++e) {
        const Edge& edge = edges_[e];
        const int64_t d = g + task_.operators[edge.op].cost;
        if (d >= bound || d >= dist_[edge.to]) continue;
        dist_[edge.to] = d;
        via_[edge.to] = e;
        open_.push_back({d, edge.to});
        std::push_heap(open_.begin(), open_.end(), later);
      }
    }
    return false;
  }

  bool complete() const { return complete_; }
  uint64_t expanded() const { return expanded_; }
  uint64_t generated() const { return generated_; }
  size_t states() const { return reg_.size(); }
  bool at_deadline() const { return at_deadline_; }

 private:
  struct Edge {
    StateId from, to;
    uint32_t op;
  };

  StateId add(const uint64_t* bits) {
    const auto [id, is_new] = reg_.insert(bits);
    if (is_new) {
      begin_.push_back(kNotExpanded);
      end_.push_back(0);
      stamp_.push_back(0);
      goal_.push_back(goal_holds(task_, bits));
    }
    return id;
  }

  // The graph's memory and its searches': per state its edges' range, mark and goal flag, and
  // Dijkstra's distance and edge (the queues are left out).
  size_t bytes() const {
    return reg_.memory_bytes() + edges_.capacity() * sizeof(Edge) +
           begin_.capacity() * (3 * sizeof(uint32_t) + sizeof(int64_t) + sizeof(uint32_t) + 1);
  }

  // Every 1024th call reads the clock: true once the deadline has passed.
  bool past_deadline() {
    if (!at_deadline_ && (++ticks_ & 1023) == 0 &&
        std::chrono::steady_clock::now() >= options_.deadline) {
      at_deadline_ = true;
    }
    return at_deadline_;
  }

  bool expand(StateId s) {
    if (generated_ >= options_.max_generated || bytes() >= options_.max_bytes) return false;
    if ((expanded_ & 63) == 0 && std::chrono::steady_clock::now() >= options_.deadline) {
      at_deadline_ = true;
    }
    if (at_deadline_) return false;
    ++expanded_;
    const uint64_t* stored = reg_.bits(s);
    cur_.assign(stored, stored + reg_.words());
    gen_.applicable(cur_.data(), ops_);
    const uint32_t first = static_cast<uint32_t>(edges_.size());
    for (uint32_t op : ops_) {
      gen_.apply(op, cur_.data(), next_.data());
      axioms_.evaluate(next_.data());
      ++generated_;
      const StateId t = add(next_.data());
      if (t != s) edges_.push_back({s, t, op});
    }
    begin_[s] = first;
    end_[s] = static_cast<uint32_t>(edges_.size());
    return true;
  }

  const Task& task_;
  const SuccessorGenerator& gen_;
  AxiomEvaluator& axioms_;
  const NeighbourhoodOptions& options_;
  StateRegistry reg_;
  std::vector<uint64_t> cur_, next_;
  std::vector<uint32_t> ops_;
  std::vector<StateId> queue_;
  std::vector<Edge> edges_;
  std::vector<uint32_t> begin_, end_, stamp_;  // per state
  std::vector<bool> goal_;
  std::vector<int64_t> dist_;  // cheapest(), per state: the cost from the initial state
  std::vector<uint32_t> via_;  // and the edge it was reached by
  std::vector<std::pair<int64_t, StateId>> open_;
  uint64_t expanded_ = 0, generated_ = 0, ticks_ = 0;
  uint32_t marks_ = 0;
  bool complete_ = false, at_deadline_ = false;
};

}  // namespace

PlanNeighbourhood improve_plan(const Task& task, std::vector<uint32_t>& plan,
                               const NeighbourhoodOptions& options) {
  PlanNeighbourhood out;
  if (task.has_attachments() || options.max_generated == 0) return out;
  const SuccessorGenerator gen(task);
  AxiomEvaluator axioms(task);
  Graph graph(task, gen, axioms, options);
  int64_t cost = plan_cost(task, plan);
  std::vector<uint32_t> better;
  for (size_t limit = std::max<size_t>(1, options.first_limit);;) {
    if (cost == 0) {  // nothing is cheaper
      out.optimal = true;
      break;
    }
    const bool grown = graph.grow(plan, limit);
    ++out.rounds;
    out.last_limit = limit;
    int64_t c = 0;
    if (graph.cheapest(cost, better, c)) {  // false once the deadline has passed
      // The same limit around the new plan: its states are in the graph (those its reduction
      // leads to are added), their neighbours mostly not yet.
      plan.swap(better);
      const int64_t now = c - reduce_plan(task, plan, options.deadline).removed_cost;
      out.saved_cost += cost - now;
      cost = now;
      ++out.improvements;
    } else {
      limit *= 2;
    }
    // The cheapest plan is in the graph (and the search for it was not cut short).
    if (graph.complete() && !graph.at_deadline()) {
      out.optimal = true;
      break;
    }
    if (!grown || graph.at_deadline()) {
      out.stopped_at_deadline = graph.at_deadline();
      break;
    }
  }
  out.expanded = graph.expanded();
  out.generated = graph.generated();
  out.graph_states = graph.states();
  return out;
}

}  // namespace betty::planner
