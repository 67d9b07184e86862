#include "planner/heuristics/relaxation.h"

#include <algorithm>

#include "planner/state.h"

namespace betty::planner {

namespace {

void build_csr(uint32_t n, const std::vector<std::pair<uint32_t, uint32_t>>& pairs,
               std::vector<uint32_t>& begin, std::vector<uint32_t>& items) {
  begin.assign(n + 1, 0);
  for (auto& [k, v] : pairs) ++begin[k + 1];
  for (uint32_t i = 0; i < n; ++i) begin[i + 1] += begin[i];
  items.assign(pairs.size(), 0);
  std::vector<uint32_t> fill(begin.begin(), begin.end() - 1);
  for (auto& [k, v] : pairs) items[fill[k]++] = v;
}

}  // namespace

int64_t adjusted_cost(int64_t cost, CostType type) {
  switch (type) {
    case CostType::kNormal:
      return cost;
    case CostType::kOne:
      return 1;
    case CostType::kPlusOne:
      return cost + 1;
  }
  return cost;
}

namespace {

// The derived facts that lie on a cycle of positive dependencies (d's axiom has e in its positive
// body, e's has d, ...): "d is false" cannot be told from the negated bodies of such facts (a least
// fixpoint would never reach it), so their complements are left free.
std::vector<char> positively_cyclic(const Task& task) {
  const uint32_t nf = static_cast<uint32_t>(task.num_facts());
  std::vector<std::vector<uint32_t>> edges(nf);
  for (const Axiom& a : task.axioms) {
    for (FactId f : a.body_pos)
      if (task.facts[f].derived) edges[a.head].push_back(f);
  }
  // Tarjan's strongly connected components, iteratively.
  std::vector<int32_t> index(nf, -1), low(nf, 0);
  std::vector<char> on_stack(nf, 0), cyclic(nf, 0);
  std::vector<uint32_t> stack;
  std::vector<std::pair<uint32_t, uint32_t>> calls;  // (fact, next edge)
  int32_t counter = 0;
  for (uint32_t root = 0; root < nf; ++root) {
    if (index[root] >= 0 || edges[root].empty()) continue;
    calls.emplace_back(root, 0);
    while (!calls.empty()) {
      auto& [v, next] = calls.back();
      if (next == 0 && index[v] < 0) {
        index[v] = low[v] = counter++;
        stack.push_back(v);
        on_stack[v] = 1;
      }
      if (next < edges[v].size()) {
        const uint32_t w = edges[v][next++];
        if (w == v) cyclic[v] = 1;
        if (index[w] < 0) {
          calls.emplace_back(w, 0);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const uint32_t done = v;
      calls.pop_back();
      if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[done]);
      if (low[done] != index[done]) continue;
      std::vector<uint32_t> component;
      uint32_t w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = 0;
        component.push_back(w);
      } while (w != done);
      if (component.size() > 1)
        for (uint32_t c : component) cyclic[c] = 1;
    }
  }
  return cyclic;
}

// complement[f]: the proposition "not f" of each fact required false somewhere, numbered from
// rt.num_props on (basic facts first, recorded in rt.complements, then derived ones, in
// rt.derived_complements), or -1 (the negative condition is dropped). Derived facts get one only
// with `derived_negations`; the positive body facts of their axioms then need one too.
// `axioms_of` (the axioms by head) is empty without them.
std::vector<int64_t> make_complements(const Task& task, RelaxedTask& rt, bool derived_negations,
                                      const std::vector<std::vector<uint32_t>>& axioms_of) {
  const uint32_t nf = static_cast<uint32_t>(task.num_facts());
  std::vector<int64_t> complement(nf, -1);
  std::vector<FactId> derived_queue;
  auto need = [&](FactId f) {
    // An attached atom (also one a projection keeps as a fact, with its relaxed truth) has no
    // complement: its negation may hold wherever the world says so.
    if (complement[f] >= 0 || task.facts[f].attached) return;
    if (task.facts[f].derived) {
      if (!derived_negations) return;
      derived_queue.push_back(f);
    }
    complement[f] = 0;
  };
  auto require = [&](const std::vector<FactId>& neg) {
    for (FactId f : neg) need(f);
  };
  for (const Operator& op : task.operators) {
    require(op.pre_neg);
    for (const Effect& e : op.effects) require(e.cond_neg);
  }
  for (const Axiom& a : task.axioms) require(a.body_neg);
  require(task.goal_neg);
  while (!derived_queue.empty()) {  // "d false" needs "f false" for f in d's positive bodies
    const FactId d = derived_queue.back();
    derived_queue.pop_back();
    for (uint32_t i : axioms_of[d]) require(task.axioms[i].body_pos);
  }
  for (uint32_t f = 0; f < nf; ++f) {
    if (complement[f] < 0 || task.facts[f].derived) continue;
    complement[f] = rt.num_props++;
    rt.complements.emplace_back(f, static_cast<uint32_t>(complement[f]));
  }
  for (uint32_t f = 0; f < nf; ++f) {
    if (complement[f] < 0 || !task.facts[f].derived) continue;
    complement[f] = rt.num_props++;
    rt.derived_complements.emplace_back(f, static_cast<uint32_t>(complement[f]));
  }
  return complement;
}

// Appends the positive conditions and the complements of the negative ones to `out`.
void add_condition(const std::vector<int64_t>& complement, const std::vector<FactId>& pos,
                   const std::vector<FactId>& neg, std::vector<uint32_t>& out) {
  out.insert(out.end(), pos.begin(), pos.end());
  for (FactId f : neg) {
    if (complement[f] >= 0) out.push_back(static_cast<uint32_t>(complement[f]));
  }
}

void add_op(RelaxedTask& rt, std::vector<uint32_t> p, const std::vector<uint32_t>& e,
            int32_t source, int64_t cost) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.empty()) p.push_back(rt.true_prop);
  RelaxedTask::Op op;
  op.pre_begin = static_cast<uint32_t>(rt.pre.size());
  rt.pre.insert(rt.pre.end(), p.begin(), p.end());
  op.pre_end = static_cast<uint32_t>(rt.pre.size());
  op.eff_begin = static_cast<uint32_t>(rt.eff.size());
  rt.eff.insert(rt.eff.end(), e.begin(), e.end());
  op.eff_end = static_cast<uint32_t>(rt.eff.size());
  op.source = source;
  op.cost = cost;
  rt.ops.push_back(op);
}

// The relaxed operators of task operator `o`: one for its unconditional effects, one for each
// conditional effect (its condition added to the precondition).
void add_operator(RelaxedTask& rt, const Task& task, uint32_t o, CostType cost_type,
                  const std::vector<int64_t>& complement) {
  const Operator& op = task.operators[o];
  const int64_t c = adjusted_cost(op.cost, cost_type);
  std::vector<uint32_t> precondition;
  add_condition(complement, op.pre_pos, op.pre_neg, precondition);
  std::vector<uint32_t> unconditional;
  for (const Effect& e : op.effects) {
    uint32_t added;  // the proposition this effect makes true in the relaxation
    if (e.add) {
      added = e.fact;
    } else if (complement[e.fact] >= 0) {
      added = static_cast<uint32_t>(complement[e.fact]);
    } else {
      continue;
    }
    if (e.cond_pos.empty() && e.cond_neg.empty()) {
      unconditional.push_back(added);
    } else {
      std::vector<uint32_t> p = precondition;
      add_condition(complement, e.cond_pos, e.cond_neg, p);
      add_op(rt, std::move(p), {added}, static_cast<int32_t>(o), c);
    }
  }
  if (!unconditional.empty()) {
    std::sort(unconditional.begin(), unconditional.end());
    unconditional.erase(std::unique(unconditional.begin(), unconditional.end()),
                        unconditional.end());
    add_op(rt, precondition, unconditional, static_cast<int32_t>(o), c);
  }
}

}  // namespace

RelaxedTask::RelaxedTask(const Task& task, CostType cost_type, bool negative_conditions,
                         bool derived_negations) {
  const uint32_t nf = static_cast<uint32_t>(task.num_facts());
  goal_prop = nf;
  true_prop = nf + 1;
  num_props = nf + 2;
  std::vector<std::vector<uint32_t>> axioms_of;  // by head, for the derived negations
  if (negative_conditions && derived_negations) {
    axioms_of.resize(nf);
    for (uint32_t i = 0; i < task.axioms.size(); ++i) axioms_of[task.axioms[i].head].push_back(i);
  }
  const std::vector<int64_t> complement =
      negative_conditions ? make_complements(task, *this, derived_negations, axioms_of)
                          : std::vector<int64_t>(nf, -1);
  for (uint32_t o = 0; o < task.operators.size(); ++o)
    add_operator(*this, task, o, cost_type, complement);
  for (const Axiom& a : task.axioms) {
    std::vector<uint32_t> body;
    add_condition(complement, a.body_pos, a.body_neg, body);
    add_op(*this, std::move(body), {a.head}, -1, 0);
  }
  if (!derived_complements.empty()) add_derived_negations(task, complement, axioms_of);
  std::vector<uint32_t> goal;
  add_condition(complement, task.goal_pos, task.goal_neg, goal);
  add_op(*this, std::move(goal), {goal_prop}, -1, 0);

  std::vector<std::pair<uint32_t, uint32_t>> pre_pairs, eff_pairs;
  for (uint32_t u = 0; u < ops.size(); ++u) {
    for (uint32_t i = ops[u].pre_begin; i < ops[u].pre_end; ++i) pre_pairs.emplace_back(pre[i], u);
    for (uint32_t i = ops[u].eff_begin; i < ops[u].eff_end; ++i) eff_pairs.emplace_back(eff[i], u);
  }
  build_csr(num_props, pre_pairs, precondition_of_begin, precondition_of);
  build_csr(num_props, eff_pairs, achievers_begin, achievers);
}

void RelaxedTask::state_props(const Task& task, const uint64_t* bits,
                              std::vector<uint32_t>& out) const {
  out.clear();
  for_each_state_prop(task, bits, [&](uint32_t p) { out.push_back(p); });
}

void RelaxedTask::add_derived_negations(const Task& task, const std::vector<int64_t>& complement,
                                        const std::vector<std::vector<uint32_t>>& axioms_of) {
  const std::vector<char> cyclic = positively_cyclic(task);
  for (const auto& [d, not_d] : derived_complements) {
    if (cyclic[d]) {  // left free, as a dropped condition is
      add_op(*this, {true_prop}, {not_d}, -1, 0);
      continue;
    }
    // d is false once every axiom deriving it has a false body literal: a proposition per axiom,
    // reached from the complement of any positive body fact or from any negative one.
    std::vector<uint32_t> all_false;
    for (uint32_t i : axioms_of[d]) {
      const Axiom& a = task.axioms[i];
      const uint32_t body_false = num_props++;
      all_false.push_back(body_false);
      bool free = false;
      for (FactId f : a.body_pos) {
        if (complement[f] >= 0) {
          add_op(*this, {static_cast<uint32_t>(complement[f])}, {body_false}, -1, 0);
        } else {
          free = true;  // an attached atom
        }
      }
      for (FactId f : a.body_neg) {
        if (task.facts[f].attached) {
          free = true;
        } else {
          add_op(*this, {f}, {body_false}, -1, 0);
        }
      }
      if (free) add_op(*this, {true_prop}, {body_false}, -1, 0);
    }
    // Without axioms d never holds, and "not d" is true in every state (state_props).
    if (!all_false.empty()) add_op(*this, std::move(all_false), {not_d}, -1, 0);
  }
}

namespace {

const char* name_of(RelaxationHeuristic::Kind kind) {
  switch (kind) {
    case RelaxationHeuristic::Kind::kMax:
      return "hmax";
    case RelaxationHeuristic::Kind::kAdd:
      return "hadd";
    case RelaxationHeuristic::Kind::kFF:
      break;
  }
  return "ff";
}

}  // namespace

RelaxationHeuristic::RelaxationHeuristic(const Task& task, CostType cost_type, Kind kind)
    : Heuristic(name_of(kind)),
      task_(task),
      rt_(task, cost_type, /*negative_conditions=*/true, /*derived_negations=*/true),
      kind_(kind) {
  cost_.assign(rt_.num_props, 0);
  supporter_.assign(rt_.num_props, -1);
  unsatisfied_.assign(rt_.ops.size(), 0);
  acc_.assign(rt_.ops.size(), 0);
  marked_op_.assign(task.operators.size(), 0);
  marked_prop_.assign(rt_.num_props, 0);
}

// One function of about 80 lines: the generalised Dijkstra exploration every h_max, h_add and h_FF
// evaluation runs, with its bucket and heap queues inline (the hot loop of those heuristics).
void RelaxationHeuristic::explore(const uint64_t* bits) {
  constexpr int64_t kInf = Heuristic::kDeadEnd;
  std::fill(cost_.begin(), cost_.end(), kInf);
  std::fill(supporter_.begin(), supporter_.end(), -1);
  for (uint32_t u = 0; u < rt_.ops.size(); ++u) {
    unsatisfied_[u] = static_cast<int32_t>(rt_.ops[u].pre_end - rt_.ops[u].pre_begin);
    acc_[u] = 0;
  }
  // Costs are non-negative integers and pops never decrease: a bucket queue, with a heap for
  // keys too large for buckets (large general costs under h_add).
  constexpr int64_t kMaxBucket = 1 << 16;
  heap_.clear();
  size_t current = 0, in_buckets = 0, head = 0;  // FIFO within the current bucket
  auto push = [&](int64_t c, uint32_t p) {
    if (c < kMaxBucket) {
      size_t b = static_cast<size_t>(c);
      if (b >= buckets_.size()) buckets_.resize(b + 1);
      buckets_[b].push_back(p);
      ++in_buckets;
    } else {
      heap_.emplace_back(c, p);
      std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
    }
  };
  auto pop = [&](int64_t& c, uint32_t& p) {
    if (in_buckets) {
      while (head == buckets_[current].size()) {
        buckets_[current].clear();
        head = 0;
        ++current;
      }
      p = buckets_[current][head++];
      c = static_cast<int64_t>(current);
      --in_buckets;
      return true;
    }
    if (heap_.empty()) return false;
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    c = heap_.back().first;
    p = heap_.back().second;
    heap_.pop_back();
    return true;
  };
  rt_.for_each_state_prop(task_, bits, [&](uint32_t p) {
    cost_[p] = 0;
    push(0, p);
  });
  bool is_max = kind_ == Kind::kMax;
  int64_t c;
  uint32_t p;
  while (pop(c, p)) {
    if (c > cost_[p]) continue;
    if (p == rt_.goal_prop) break;  // everything the goal depends on is final
    for (uint32_t i = rt_.precondition_of_begin[p]; i < rt_.precondition_of_begin[p + 1]; ++i) {
      uint32_t u = rt_.precondition_of[i];
      acc_[u] = is_max ? std::max(acc_[u], c) : acc_[u] + c;
      if (--unsatisfied_[u] != 0) continue;
      const RelaxedTask::Op& op = rt_.ops[u];
      int64_t nc = acc_[u] + op.cost;
      for (uint32_t j = op.eff_begin; j < op.eff_end; ++j) {
        uint32_t e = rt_.eff[j];
        if (nc < cost_[e]) {
          cost_[e] = nc;
          supporter_[e] = static_cast<int32_t>(u);
          push(nc, e);
        }
      }
    }
  }
  if (current < buckets_.size()) {
    in_buckets -= buckets_[current].size() - head;
    buckets_[current].clear();
  }
  for (size_t b = current + 1; b < buckets_.size() && in_buckets; ++b) {
    in_buckets -= buckets_[b].size();
    buckets_[b].clear();
  }
}

int64_t RelaxationHeuristic::compute(uint32_t, const uint64_t* bits, const EvaluationRequest& ask,
                                     Evaluation& out) {
  std::vector<uint32_t>* preferred = ask.preferred && kind_ == Kind::kFF ? &out.preferred : nullptr;
  explore(bits);
  int64_t goal = cost_[rt_.goal_prop];
  if (goal == Heuristic::kDeadEnd) return Heuristic::kDeadEnd;
  if (kind_ != Kind::kFF) return goal;
  // Relaxed plan from the best supporters, each task operator counted once.
  int64_t h = 0;
  stack_.clear();
  stack_.push_back(rt_.goal_prop);
  marked_list_.clear();
  while (!stack_.empty()) {
    uint32_t p = stack_.back();
    stack_.pop_back();
    if (marked_prop_[p]) continue;
    marked_prop_[p] = 1;
    marked_list_.push_back(p);
    int32_t u = supporter_[p];
    if (u < 0) continue;  // true in the state
    const RelaxedTask::Op& op = rt_.ops[u];
    for (uint32_t i = op.pre_begin; i < op.pre_end; ++i) stack_.push_back(rt_.pre[i]);
    if (op.source >= 0 && !marked_op_[op.source]) {
      marked_op_[op.source] = 1;
      h += op.cost;
      if (preferred && acc_[u] == 0) preferred->push_back(static_cast<uint32_t>(op.source));
    }
  }
  for (uint32_t p : marked_list_) {
    marked_prop_[p] = 0;
    int32_t u = supporter_[p];
    if (u >= 0 && rt_.ops[u].source >= 0) marked_op_[rt_.ops[u].source] = 0;
  }
  return h;
}

}  // namespace betty::planner
