#include "planner/heuristics/landmarks.h"

#include <algorithm>
#include <cstring>
#include <deque>
#include <iterator>
#include <map>
#include <set>

#include "planner/heuristics/relaxation.h"
#include "planner/state.h"

namespace betty::planner {

namespace {

// Label sets of more than this many bytes are not computed; the goal facts are the landmarks then.
constexpr size_t kMaxLabelBytes = size_t{256} << 20;
// Disjunctive landmarks of more facts than this are not made (as LAMA's), nor more than
// kMaxDisjunctive of them.
constexpr size_t kMaxDisjunctionSize = 4;
constexpr size_t kMaxDisjunctive = 2000;
// Reasonable orderings beyond this many are not weighed (each costs a search of the orderings).
constexpr size_t kMaxReasonable = 20000;

// Label propagation to the fixpoint (the equation above): label[p * w ...] receives LM(p), w
// words each; `init` holds the propositions true initially. Returns whether the goal proposition
// was reached.
bool propagate_labels(const RelaxedTask& rt, const std::vector<uint64_t>& init, size_t w,
                      std::vector<uint64_t>& label) {
  const size_t np = rt.num_props;
  std::vector<uint64_t> scratch(w);
  label.assign(np * w, 0);
  std::vector<char> assigned(np, 0), queued(np, 0);
  std::vector<int32_t> unsatisfied(rt.ops.size());
  for (size_t u = 0; u < rt.ops.size(); ++u)
    unsatisfied[u] = static_cast<int32_t>(rt.ops[u].pre_end - rt.ops[u].pre_begin);
  std::deque<uint32_t> queue;
  auto assign = [&](uint32_t p) {
    assigned[p] = 1;
    for (uint32_t i = rt.precondition_of_begin[p]; i < rt.precondition_of_begin[p + 1]; ++i)
      --unsatisfied[rt.precondition_of[i]];
  };
  auto enqueue = [&](uint32_t p) {
    if (!queued[p]) {
      queued[p] = 1;
      queue.push_back(p);
    }
  };
  for (uint32_t p = 0; p < np; ++p) {  // `init` holds true_prop and the true complements too
    if (test_bit(init.data(), p)) {
      set_bit(&label[static_cast<size_t>(p) * w], p);
      assign(p);
      enqueue(p);
    }
  }
  while (!queue.empty()) {
    uint32_t p = queue.front();
    queue.pop_front();
    queued[p] = 0;
    for (uint32_t i = rt.precondition_of_begin[p]; i < rt.precondition_of_begin[p + 1]; ++i) {
      uint32_t u = rt.precondition_of[i];
      if (unsatisfied[u] != 0) continue;
      const RelaxedTask::Op& op = rt.ops[u];
      std::fill(scratch.begin(), scratch.end(), 0);
      for (uint32_t j = op.pre_begin; j < op.pre_end; ++j) {
        const uint64_t* l = &label[static_cast<size_t>(rt.pre[j]) * w];
        for (size_t k = 0; k < w; ++k) scratch[k] |= l[k];
      }
      for (uint32_t j = op.eff_begin; j < op.eff_end; ++j) {
        uint32_t e = rt.eff[j];
        uint64_t* l = &label[static_cast<size_t>(e) * w];
        if (!assigned[e]) {
          std::copy(scratch.begin(), scratch.end(), l);
          set_bit(l, e);
          assign(e);
          enqueue(e);
          continue;
        }
        bool changed = false;
        for (size_t k = 0; k < w; ++k) {
          uint64_t keep = scratch[k] | (k == e / 64 ? uint64_t{1} << (e % 64) : 0);
          uint64_t next = l[k] & keep;
          changed |= next != l[k];
          l[k] = next;
        }
        if (changed) enqueue(e);
      }
    }
  }
  return assigned[rt.goal_prop] != 0;
}

// What every given achiever (the possible first ones) of each landmark requires, and what every
// one makes false (unconditionally), as propositions of the relaxation (facts and complements,
// `complement` by fact); empty for the landmarks that hold initially or have no achiever.
struct SharedByAchievers {
  std::vector<std::vector<FactId>> pre, del;
};

// The propositions that every operator of `ops` requires (deletes = false) or makes false
// (deletes = true: deleting f makes f false, adding f makes "not f" false), sorted.
std::vector<FactId> shared_by(const Task& task, const std::vector<int64_t>& complement,
                              const std::vector<uint32_t>& ops, bool deletes) {
  std::vector<FactId> out;
  for (size_t k = 0; k < ops.size(); ++k) {
    const Operator& op = task.operators[ops[k]];
    std::vector<FactId> mine;
    if (deletes) {
      for (const Effect& e : op.effects) {
        if (!e.cond_pos.empty() || !e.cond_neg.empty()) continue;
        if (!e.add) {
          mine.push_back(e.fact);
        } else if (complement[e.fact] >= 0) {
          mine.push_back(static_cast<FactId>(complement[e.fact]));
        }
      }
    } else {
      mine = op.pre_pos;
      for (FactId f : op.pre_neg)
        if (complement[f] >= 0) mine.push_back(static_cast<FactId>(complement[f]));
    }
    std::sort(mine.begin(), mine.end());
    mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
    if (k == 0) {
      out = std::move(mine);
    } else {
      std::vector<FactId> both;
      std::set_intersection(out.begin(), out.end(), mine.begin(), mine.end(),
                            std::back_inserter(both));
      out.swap(both);
    }
    if (out.empty()) break;
  }
  return out;
}

SharedByAchievers shared_by_achievers(const Task& task, const std::vector<int64_t>& complement,
                                      const std::vector<FactId>& landmarks,
                                      const std::vector<std::vector<uint32_t>>& achievers,
                                      const std::vector<uint64_t>& init) {
  SharedByAchievers s;
  s.pre.resize(landmarks.size());
  s.del.resize(landmarks.size());
  for (size_t j = 0; j < landmarks.size(); ++j) {
    if (achievers[j].empty() || test_bit(init.data(), landmarks[j])) continue;
    s.pre[j] = shared_by(task, complement, achievers[j], false);
    s.del[j] = shared_by(task, complement, achievers[j], true);
  }
  return s;
}

// The possible first achievers of a landmark (as in Richter, Helmert and Westphal's landmark
// generation): its achievers whose preconditions are relaxed-reachable from the initial state
// without the landmark, that is without the relaxed operators that make one of its propositions
// true. Every plan reaches the landmark first by one of them, so what they all require holds just
// before (greedy-necessary orderings). Past a budget of work, all achievers are the answer.
class FirstAchievers {
 public:
  FirstAchievers(const RelaxedTask& rt, const std::vector<uint64_t>& init)
      : rt_(rt), init_(init), reached_(rt.num_props), unsatisfied_(rt.ops.size()) {}

  std::vector<uint32_t> of(const std::vector<FactId>& props, const std::vector<uint32_t>& all) {
    if (work_ > kBudget || all.size() < 2) return all;
    std::fill(reached_.begin(), reached_.end(), 0);
    for (size_t u = 0; u < rt_.ops.size(); ++u)
      unsatisfied_[u] = static_cast<int32_t>(rt_.ops[u].pre_end - rt_.ops[u].pre_begin);
    auto makes_true = [&](uint32_t u) {
      for (uint32_t j = rt_.ops[u].eff_begin; j < rt_.ops[u].eff_end; ++j)
        if (std::find(props.begin(), props.end(), rt_.eff[j]) != props.end()) return true;
      return false;
    };
    queue_.clear();
    for (uint32_t p = 0; p < rt_.num_props; ++p) {
      if (test_bit(init_.data(), p)) {
        reached_[p] = 1;
        queue_.push_back(p);
      }
    }
    while (!queue_.empty()) {
      const uint32_t p = queue_.back();
      queue_.pop_back();
      for (uint32_t i = rt_.precondition_of_begin[p]; i < rt_.precondition_of_begin[p + 1]; ++i) {
        const uint32_t u = rt_.precondition_of[i];
        ++work_;
        if (--unsatisfied_[u] != 0 || makes_true(u)) continue;
        for (uint32_t j = rt_.ops[u].eff_begin; j < rt_.ops[u].eff_end; ++j) {
          if (!reached_[rt_.eff[j]]) {
            reached_[rt_.eff[j]] = 1;
            queue_.push_back(rt_.eff[j]);
          }
        }
      }
    }
    work_ += rt_.ops.size();
    std::vector<uint32_t> first;
    for (FactId p : props) {
      for (uint32_t k = rt_.achievers_begin[p]; k < rt_.achievers_begin[p + 1]; ++k) {
        const uint32_t u = rt_.achievers[k];
        if (unsatisfied_[u] == 0 && rt_.ops[u].source >= 0)
          first.push_back(static_cast<uint32_t>(rt_.ops[u].source));
      }
    }
    std::sort(first.begin(), first.end());
    first.erase(std::unique(first.begin(), first.end()), first.end());
    return first.empty() ? all : first;
  }

 private:
  static constexpr uint64_t kBudget = uint64_t{25} << 20;
  const RelaxedTask& rt_;
  const std::vector<uint64_t>& init_;
  std::vector<char> reached_;
  std::vector<int32_t> unsatisfied_;
  std::vector<uint32_t> queue_;
  uint64_t work_ = 0;
};

// The landmarks' orderings as a graph (predecessor to successor), for adding orderings without
// closing a cycle: a landmark in a cycle would wait for itself and never be accepted. The natural
// orderings of the labels are acyclic (a label holds only propositions assigned before).
class OrderingGraph {
 public:
  explicit OrderingGraph(const std::vector<std::vector<uint32_t>>& preds) : succ_(preds.size()) {
    for (uint32_t i = 0; i < preds.size(); ++i)
      for (uint32_t j : preds[i]) succ_[j].push_back(i);
  }
  // Orders `before` before `after` (in `preds` and here) unless `after` already leads to
  // `before`; says whether it did. A landmark new to `preds` gets a node.
  bool add(uint32_t before, uint32_t after, std::vector<std::vector<uint32_t>>& preds) {
    if (std::max(before, after) >= succ_.size()) succ_.resize(std::max(before, after) + 1);
    if (before == after || leads(after, before)) return false;
    succ_[before].push_back(after);
    preds[after].push_back(before);
    return true;
  }

 private:
  bool leads(uint32_t from, uint32_t to) {
    seen_.assign(succ_.size(), 0);
    stack_.assign(1, from);
    seen_[from] = 1;
    while (!stack_.empty()) {
      const uint32_t v = stack_.back();
      stack_.pop_back();
      if (v == to) return true;
      for (uint32_t w : succ_[v]) {
        if (!seen_[w]) {
          seen_[w] = 1;
          stack_.push_back(w);
        }
      }
    }
    return false;
  }
  std::vector<std::vector<uint32_t>> succ_;
  std::vector<char> seen_;
  std::vector<uint32_t> stack_;
};

// Reasonable orderings (Hoffmann, Porteous and Sebastia 2004, as LAMA approximates them). A
// landmark L' that does not hold initially *interferes* with a landmark L when achieving L' would
// make L false: L' and L are mutex (a mutex group of the task holds both), or every possible first
// achiever of L' deletes L or requires a fact that is mutex with L. L' is then ordered
// before L when L must stay true once reached: L is a goal, or L and L' are both required by
// every possible first achiever of a third landmark. Reaching L first would mean reaching it again.
// Orderings that would close a cycle (with the natural ones or each other) are left out. Adds the
// orderings to `preds`; returns how many.
size_t add_reasonable_orderings(const Task& task, const RelaxedTask& rt,
                                const std::vector<FactId>& landmarks,
                                const std::vector<char>& is_goal,
                                const std::vector<std::vector<uint32_t>>& achievers,
                                const std::vector<uint64_t>& init, const SharedByAchievers& shared,
                                std::vector<std::vector<uint32_t>>& preds) {
  const auto& shared_pre = shared.pre;
  const auto& shared_del = shared.del;
  const size_t n = landmarks.size();
  if ((task.mutex_groups.empty() && rt.complements.empty()) || n == 0) return 0;
  size_t goals = 0;
  for (char g : is_goal) goals += g;
  if (goals * n > (size_t{1} << 26)) return 0;  // too many pairs to weigh
  // The mutex groups of each proposition, for mutex(a, b): the task's, and a fact with its
  // complement.
  std::vector<std::vector<uint32_t>> groups_of(rt.num_props);
  uint32_t g = 0;
  for (; g < task.mutex_groups.size(); ++g)
    for (FactId f : task.mutex_groups[g]) groups_of[f].push_back(g);
  for (const auto& [f, c] : rt.complements) {
    groups_of[f].push_back(g);
    groups_of[c].push_back(g++);
  }
  auto mutex = [&](FactId a, FactId b) {
    if (a == b) return false;
    const auto &x = groups_of[a], &y = groups_of[b];
    for (size_t i = 0, j = 0; i < x.size() && j < y.size();) {
      if (x[i] == y[j]) return true;
      x[i] < y[j] ? ++i : ++j;
    }
    return false;
  };
  std::vector<std::vector<uint32_t>> natural = preds;
  for (auto& p : natural) std::sort(p.begin(), p.end());
  std::vector<std::vector<uint32_t>> reasonable(n);
  // Whether achieving landmark j would make landmark i false; and the ordering j before i when
  // it would and the two are not ordered yet.
  auto interferes = [&](size_t j, size_t i) {
    const FactId l = landmarks[i];
    if (mutex(landmarks[j], l)) return true;
    if (std::binary_search(shared_del[j].begin(), shared_del[j].end(), l)) return true;
    for (FactId q : shared_pre[j])
      if (mutex(q, l)) return true;
    return false;
  };
  auto consider = [&](size_t j, size_t i) {
    if (j == i || achievers[j].empty() || test_bit(init.data(), landmarks[j])) return;
    if (std::binary_search(natural[i].begin(), natural[i].end(), j)) return;
    if (std::binary_search(natural[j].begin(), natural[j].end(), i)) return;
    if (interferes(j, i)) reasonable[i].push_back(static_cast<uint32_t>(j));
  };
  for (size_t i = 0; i < n; ++i) {
    if (!is_goal[i]) continue;
    for (size_t j = 0; j < n; ++j) consider(j, i);
  }
  // Two landmarks that every possible first achiever of a third requires hold together: the one
  // whose achieving would make the other false comes first.
  std::vector<int32_t> index(rt.num_props, -1);
  for (size_t i = 0; i < n; ++i) index[landmarks[i]] = static_cast<int32_t>(i);
  for (size_t k = 0; k < n; ++k) {
    std::vector<size_t> needed;
    for (FactId q : shared_pre[k])
      if (index[q] >= 0) needed.push_back(static_cast<size_t>(index[q]));
    for (size_t i : needed) {
      if (is_goal[i]) continue;  // done above
      for (size_t j : needed) consider(j, i);
    }
  }
  for (auto& r : reasonable) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  // One at a time, each kept unless the landmarks' orderings already lead from its successor to
  // its predecessor (it would close a cycle).
  OrderingGraph graph(preds);
  size_t added = 0, tried = 0;
  for (size_t i = 0; i < n && tried < kMaxReasonable; ++i) {
    for (uint32_t j : reasonable[i]) {
      if (++tried > kMaxReasonable) break;
      if (graph.add(j, static_cast<uint32_t>(i), preds)) ++added;
    }
  }
  return added;
}

}  // namespace

LandmarkOptions LandmarkOptions::named(const std::string& name) {
  LandmarkOptions o;
  if (name == "lmcount-gn") o.greedy_necessary_again = true;
  if (name == "lmcount-natural") o.complements = o.disjunctive = o.reasonable = false;
  return o;
}

LandmarkCountHeuristic::LandmarkCountHeuristic(const Task& task, CostType cost_type,
                                               const std::string& name)
    : Heuristic(name.c_str()), options_(LandmarkOptions::named(name)) {
  // Landmarks are propositions of the relaxation with complements ("not f" for the facts that
  // conditions require false), as Fast Downward's finite-domain variables give its landmarks the
  // values "f is false".
  RelaxedTask rt(task, CostType::kOne, /*negative_conditions=*/options_.complements);
  const size_t np = rt.num_props, w = (np + 63) / 64;
  num_facts_ = task.num_facts();
  std::vector<int64_t> complement(task.num_facts(), -1);
  for (const auto& [f, c] : rt.complements) {
    complement[f] = c;
    complement_of_.push_back(f);
  }
  first_complement_ = rt.true_prop + 1;
  std::vector<uint64_t> init(w + 1, 0);  // the propositions true initially
  {
    std::vector<uint64_t> bits((task.num_facts() + 63) / 64 + 1, 0);
    AxiomEvaluator axioms(task);
    for (FactId f : task.init) set_bit(bits.data(), f);
    axioms.evaluate(bits.data());
    std::vector<uint32_t> props;
    rt.state_props(task, bits.data(), props);
    for (uint32_t p : props) set_bit(init.data(), p);
  }
  std::vector<uint64_t> label;
  if (np * w * 8 <= kMaxLabelBytes) {
    if (propagate_labels(rt, init, w, label)) {
      const uint64_t* goal = &label[static_cast<size_t>(rt.goal_prop) * w];
      for (uint32_t p = 0; p < np; ++p) {
        if (p != rt.goal_prop && p != rt.true_prop && test_bit(goal, p)) landmarks_.push_back(p);
      }
      preds_.assign(landmarks_.size(), {});
      for (size_t i = 0; i < landmarks_.size(); ++i) {
        const uint64_t* l = &label[static_cast<size_t>(landmarks_[i]) * w];
        for (size_t j = 0; j < landmarks_.size(); ++j) {
          if (j != i && test_bit(l, landmarks_[j])) preds_[i].push_back(static_cast<uint32_t>(j));
        }
      }
    }
  }
  std::vector<FactId> goals(task.goal_pos.begin(), task.goal_pos.end());
  for (FactId f : task.goal_neg)
    if (complement[f] >= 0) goals.push_back(static_cast<FactId>(complement[f]));
  if (landmarks_.empty()) {  // labels too large, or the goal is relaxed-unreachable
    landmarks_ = goals;
    preds_.assign(landmarks_.size(), {});
  }
  is_goal_.assign(landmarks_.size(), 0);
  for (size_t i = 0; i < landmarks_.size(); ++i)
    is_goal_[i] = std::find(goals.begin(), goals.end(), landmarks_[i]) != goals.end();
  // The achievers of each landmark: the operators that make it true (also conditionally).
  std::vector<int32_t> index(np, -1);
  for (size_t i = 0; i < landmarks_.size(); ++i) index[landmarks_[i]] = static_cast<int32_t>(i);
  achievers_.assign(landmarks_.size(), {});
  for (size_t i = 0; i < landmarks_.size(); ++i) {
    const uint32_t p = landmarks_[i];
    for (uint32_t k = rt.achievers_begin[p]; k < rt.achievers_begin[p + 1]; ++k) {
      const int32_t source = rt.ops[rt.achievers[k]].source;
      if (source >= 0) achievers_[i].push_back(static_cast<uint32_t>(source));
    }
    std::sort(achievers_[i].begin(), achievers_[i].end());
    achievers_[i].erase(std::unique(achievers_[i].begin(), achievers_[i].end()),
                        achievers_[i].end());
  }
  members_.resize(landmarks_.size());
  for (size_t i = 0; i < landmarks_.size(); ++i) members_[i] = {landmarks_[i]};
  gn_successors_.assign(landmarks_.size(), {});
  // The possible first achievers and what they share, for the options that order by them.
  if (options_.reasonable || options_.disjunctive || options_.greedy_necessary_again) {
    FirstAchievers first(rt, init);
    std::vector<std::vector<uint32_t>> first_achievers(landmarks_.size());
    for (size_t i = 0; i < landmarks_.size(); ++i) {
      if (!test_bit(init.data(), landmarks_[i]))
        first_achievers[i] = first.of({landmarks_[i]}, achievers_[i]);
    }
    const SharedByAchievers shared =
        shared_by_achievers(task, complement, landmarks_, first_achievers, init);
    if (options_.reasonable) {
      reasonable_orderings_ = add_reasonable_orderings(task, rt, landmarks_, is_goal_, achievers_,
                                                       init, shared, preds_);
    }
    // Greedy-necessary orderings: a landmark that every possible first achiever of another
    // requires holds just before that one is first reached.
    for (size_t k = 0; k < landmarks_.size(); ++k) {
      for (FactId q : shared.pre[k])
        if (index[q] >= 0) gn_successors_[index[q]].push_back(static_cast<uint32_t>(k));
    }
    if (!label.empty() && options_.disjunctive)
      add_disjunctive_landmarks(task, complement, init, index, label, w, first_achievers,
                                [&](size_t d) { return first.of(members_[d], achievers_[d]); });
  }
  words_ = std::max<size_t>(1, (landmarks_.size() + 63) / 64);
  scratch_.assign(words_, 0);
  // Each landmark's cost: its cheapest achiever's (1 with unit costs or none).
  cost_.assign(landmarks_.size(), 1);
  for (size_t i = 0; i < landmarks_.size(); ++i) {
    if (achievers_[i].empty()) continue;
    int64_t c = kDeadEnd;
    for (uint32_t o : achievers_[i])
      c = std::min(c, adjusted_cost(task.operators[o].cost, cost_type));
    cost_[i] = c;
    unit_ = unit_ && c == 1;
  }
}

void LandmarkCountHeuristic::add_disjunctive_landmarks(
    const Task& task, const std::vector<int64_t>& complement, const std::vector<uint64_t>& init,
    const std::vector<int32_t>& index, const std::vector<uint64_t>& label, size_t w,
    std::vector<std::vector<uint32_t>>& first, const FirstOf& first_of) {
  // The operators that add each fact.
  std::vector<std::vector<uint32_t>> adders(task.num_facts());
  for (uint32_t o = 0; o < task.operators.size(); ++o) {
    for (const Effect& e : task.operators[o].effects)
      if (e.add) adders[e.fact].push_back(o);
  }
  std::map<std::vector<FactId>, uint32_t> known;
  std::vector<char> in_disjunction(task.num_facts(), 0);
  OrderingGraph graph(preds_);
  std::deque<uint32_t> queue;
  for (uint32_t i = 0; i < landmarks_.size(); ++i)
    if (!test_bit(init.data(), landmarks_[i]) && !first[i].empty()) queue.push_back(i);
  std::map<int, std::vector<FactId>> by_predicate;
  std::map<int, size_t> achievers_with;
  while (!queue.empty() && num_disjunctive_ < kMaxDisjunctive) {
    const uint32_t k = queue.front();
    queue.pop_front();
    if (members_[k].size() > 1) {
      // A disjunctive landmark's greedy-necessary predecessors: the fact landmarks that every
      // possible first achiever requires (for a fact landmark, the caller found them).
      for (FactId q : shared_by(task, complement, first[k], false)) {
        if (index[q] < 0) continue;
        const uint32_t j = static_cast<uint32_t>(index[q]);
        const bool ordered = std::find(preds_[k].begin(), preds_[k].end(), j) != preds_[k].end();
        if (ordered || graph.add(j, k, preds_)) gn_successors_[j].push_back(k);
      }
    }
    // Per predicate, the facts of it that the achievers of k require, and how many achievers
    // require one.
    by_predicate.clear();
    achievers_with.clear();
    for (uint32_t o : first[k]) {
      std::vector<int> mine;
      for (FactId q : task.operators[o].pre_pos) {
        const FactInfo& info = task.facts[q];
        if (info.predicate < 0 || info.derived || info.attached) continue;
        by_predicate[info.predicate].push_back(q);
        mine.push_back(info.predicate);
      }
      std::sort(mine.begin(), mine.end());
      mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
      for (int p : mine) ++achievers_with[p];
    }
    for (auto& [p, facts] : by_predicate) {
      if (achievers_with[p] != first[k].size()) continue;
      std::sort(facts.begin(), facts.end());
      facts.erase(std::unique(facts.begin(), facts.end()), facts.end());
      if (facts.size() < 2 || facts.size() > kMaxDisjunctionSize) continue;
      // A fact that holds initially satisfies it at once; a fact landmark implies it.
      if (std::any_of(facts.begin(), facts.end(),
                      [&](FactId f) { return test_bit(init.data(), f) || index[f] >= 0; }))
        continue;
      auto found = known.find(facts);
      // A set that shares a fact with another disjunctive landmark is left out (as LAMA does).
      if (found == known.end() &&
          std::any_of(facts.begin(), facts.end(), [&](FactId f) { return in_disjunction[f]; }))
        continue;
      auto [it, is_new] = known.insert({facts, static_cast<uint32_t>(members_.size())});
      const uint32_t d = it->second;
      if (is_new) {
        for (FactId f : facts) in_disjunction[f] = 1;
        members_.push_back(facts);
        landmarks_.push_back(facts.front());
        is_goal_.push_back(0);
        std::vector<uint32_t> ach;
        for (FactId f : facts) ach.insert(ach.end(), adders[f].begin(), adders[f].end());
        std::sort(ach.begin(), ach.end());
        ach.erase(std::unique(ach.begin(), ach.end()), ach.end());
        achievers_.push_back(std::move(ach));
        // Natural predecessors: the fact landmarks that come before every one of its facts.
        std::vector<uint32_t> before;
        for (size_t j = 0; j < members_.size() - 1; ++j) {
          if (members_[j].size() != 1) continue;
          bool all = true;
          for (FactId f : facts)
            all = all && test_bit(&label[static_cast<size_t>(f) * w], members_[j][0]);
          if (all) before.push_back(static_cast<uint32_t>(j));
        }
        preds_.push_back({});
        for (uint32_t j : before) graph.add(j, d, preds_);
        gn_successors_.push_back({});
        ++num_disjunctive_;
        first.push_back(first_of(d));
        if (!first.back().empty()) queue.push_back(d);
      }
      // Every possible first achiever of k requires one of its facts.
      if (std::find(preds_[k].begin(), preds_[k].end(), d) == preds_[k].end() &&
          graph.add(d, k, preds_))
        gn_successors_[d].push_back(k);
    }
  }
}

bool LandmarkCountHeuristic::holds(size_t i, const uint64_t* bits) const {
  for (FactId p : members_[i]) {
    if (p < num_facts_ ? test_bit(bits, p) : !test_bit(bits, complement_of_[p - first_complement_]))
      return true;
  }
  return false;
}

std::string LandmarkCountHeuristic::name(const Task& task, size_t i) const {
  auto one = [&](FactId p) {
    return p < num_facts_ ? task.fact_name(p)
                          : "(not " + task.fact_name(complement_of_[p - first_complement_]) + ")";
  };
  if (members_[i].size() == 1) return one(members_[i][0]);
  std::string s = "(or";
  for (FactId p : members_[i]) s += " " + one(p);
  return s + ")";
}

std::vector<uint32_t> LandmarkCountHeuristic::greedy_necessary_predecessors(size_t i) const {
  std::vector<uint32_t> out;
  for (uint32_t j = 0; j < gn_successors_.size(); ++j) {
    if (std::find(gn_successors_[j].begin(), gn_successors_[j].end(), i) != gn_successors_[j].end())
      out.push_back(j);
  }
  return out;
}

uint64_t* LandmarkCountHeuristic::accepted(uint32_t id) {
  if (id >= known_.size()) {
    size_t n = std::max<size_t>(id + 1, known_.size() * 2);
    known_.resize(n, 0);
    accepted_.resize(n * words_, 0);
  }
  return &accepted_[static_cast<size_t>(id) * words_];
}

void LandmarkCountHeuristic::notify_initial(uint32_t id, const uint64_t* bits) {
  uint64_t* acc = accepted(id);
  std::fill(acc, acc + words_, 0);
  for (size_t i = 0; i < landmarks_.size(); ++i) {
    if (holds(i, bits)) set_bit(acc, static_cast<FactId>(i));
  }
  known_[id] = 1;
}

void LandmarkCountHeuristic::notify_transition(uint32_t parent, uint32_t child,
                                               const uint64_t* child_bits, bool first_time) {
  accepted(std::max(parent, child));  // grow once, so the pointers below stay valid
  const uint64_t* from = accepted(parent);
  std::copy(from, from + words_, scratch_.begin());
  for (size_t i = 0; i < landmarks_.size(); ++i) {
    if (test_bit(from, static_cast<FactId>(i)) || !holds(i, child_bits)) continue;
    bool ready = true;
    for (uint32_t j : preds_[i]) {
      if (!test_bit(from, j)) {
        ready = false;
        break;
      }
    }
    if (ready) set_bit(scratch_.data(), static_cast<FactId>(i));
  }
  uint64_t* to = accepted(child);
  if (first_time || !known_[child]) {
    std::copy(scratch_.begin(), scratch_.end(), to);
    known_[child] = 1;
  } else {
    for (size_t k = 0; k < words_; ++k) to[k] &= scratch_[k];
  }
}

int64_t LandmarkCountHeuristic::compute(uint32_t id, const uint64_t* bits,
                                        const EvaluationRequest& ask, Evaluation& out) {
  if (id >= known_.size() || !known_[id]) {
    int64_t h = 0;
    for (size_t i = 0; i < landmarks_.size(); ++i) h += holds(i, bits) ? 0 : cost_[i];
    return h;
  }
  const uint64_t* acc = accepted(id);
  int64_t h = 0;
  if (unit_) {
    h = static_cast<int64_t>(landmarks_.size());
    for (size_t k = 0; k < words_; ++k) h -= __builtin_popcountll(acc[k]);
  } else {
    for (size_t i = 0; i < landmarks_.size(); ++i)
      h += test_bit(acc, static_cast<FactId>(i)) ? 0 : cost_[i];
  }
  // Required again: accepted, false now, and a goal, or (lmcount-gn) needed greedy-necessarily
  // by a landmark not accepted yet.
  const bool gn_again = options_.greedy_necessary_again;
  for (size_t i = 0; i < landmarks_.size(); ++i) {
    if (!test_bit(acc, static_cast<FactId>(i)) || holds(i, bits)) continue;
    bool again = is_goal_[i];
    for (size_t k = 0; gn_again && !again && k < gn_successors_[i].size(); ++k)
      again = !test_bit(acc, gn_successors_[i][k]);
    if (again) {
      h += cost_[i];
      if (ask.preferred) add_achievers(i, out.preferred);
    }
  }
  if (ask.preferred) {
    // The achievers of the landmarks due next: not accepted, all their predecessors accepted.
    for (size_t i = 0; i < landmarks_.size(); ++i) {
      if (test_bit(acc, static_cast<FactId>(i))) continue;
      bool ready = true;
      for (uint32_t j : preds_[i]) ready = ready && test_bit(acc, j);
      if (ready) add_achievers(i, out.preferred);
    }
  }
  return h;
}

}  // namespace betty::planner
