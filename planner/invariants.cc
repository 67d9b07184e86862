#include "planner/invariants.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <utility>

namespace betty::planner {

namespace {

// Candidates beyond this many are not checked, and the refinement stops once the operator visits
// exceed kMaxWork; what was found until then stays sound.
constexpr size_t kMaxCandidates = 20000;
constexpr uint64_t kMaxWork = uint64_t{50} << 20;

// One atom of a candidate: predicate `pred` with the candidate's parameter i at argument
// position pos[i]; at most one position is left (counted).
struct Atom {
  int pred;
  std::vector<int> pos;
  bool operator<(const Atom& o) const { return pred != o.pred ? pred < o.pred : pos < o.pos; }
  bool operator==(const Atom& o) const { return pred == o.pred && pos == o.pos; }
};
using Candidate = std::vector<Atom>;  // distinct predicates, all atoms with the same k

// Atoms sorted by predicate and the parameters renamed so that the first atom's positions
// ascend: two candidates that differ only in the names of their parameters become equal.
Candidate canonical(Candidate c) {
  std::sort(c.begin(), c.end());
  const size_t k = c.front().pos.size();
  std::vector<size_t> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return c.front().pos[a] < c.front().pos[b]; });
  for (Atom& a : c) {
    std::vector<int> p(k);
    for (size_t i = 0; i < k; ++i) p[i] = a.pos[order[i]];
    a.pos = std::move(p);
  }
  return c;
}

class Synthesis {
 public:
  explicit Synthesis(const Task& task) : task_(task) { index(); }

  std::vector<std::vector<FactId>> run(InvariantStats& st) {
    for (size_t p = 0; p < facts_of_pred_.size(); ++p) {
      if (facts_of_pred_[p].empty()) continue;
      const int arity = static_cast<int>(task_.facts[facts_of_pred_[p].front()].args.size());
      std::vector<int> all(arity);
      std::iota(all.begin(), all.end(), 0);
      propose({Atom{static_cast<int>(p), all}});
      for (int counted = 0; counted < arity; ++counted) {
        std::vector<int> rest;
        for (int i = 0; i < arity; ++i)
          if (i != counted) rest.push_back(i);
        propose({Atom{static_cast<int>(p), rest}});
      }
    }
    while (!queue_.empty()) {
      if (st.candidates >= kMaxCandidates || work_ > kMaxWork) {
        st.truncated = true;
        break;
      }
      Candidate c = std::move(queue_.front());
      queue_.pop_front();
      ++st.candidates;
      check(c);
    }
    std::vector<std::vector<FactId>> out(groups_.begin(), groups_.end());
    st.groups = out.size();
    return out;
  }

 private:
  struct Op {
    std::vector<FactId> adds;        // distinct basic facts added (under any condition)
    std::vector<FactId> del_in_pre;  // required, deleted unconditionally and not added
    std::vector<FactId> pre;         // the basic facts of pre_pos, sorted
  };

  bool basic(FactId f) const {
    const FactInfo& info = task_.facts[f];
    return !info.derived && !info.attached && info.predicate >= 0;
  }

  void index() {
    const size_t n = task_.num_state_facts();
    int max_pred = -1;
    for (FactId f = 0; f < n; ++f)
      if (basic(f)) max_pred = std::max(max_pred, task_.facts[f].predicate);
    facts_of_pred_.resize(max_pred + 1);
    arity_.assign(max_pred + 1, -1);
    for (FactId f = 0; f < n; ++f) {
      if (!basic(f)) continue;
      facts_of_pred_[task_.facts[f].predicate].push_back(f);
      arity_[task_.facts[f].predicate] = static_cast<int>(task_.facts[f].args.size());
    }
    in_init_.assign(n, 0);
    for (FactId f : task_.init)
      if (f < n) in_init_[f] = 1;
    ops_.resize(task_.operators.size());
    std::vector<std::vector<uint32_t>> adders(n);
    for (size_t o = 0; o < task_.operators.size(); ++o) {
      const Operator& op = task_.operators[o];
      Op& x = ops_[o];
      for (FactId f : op.pre_pos)  // not attached ones: numbered from n on, beyond the arrays
        if (basic(f)) x.pre.push_back(f);
      std::sort(x.pre.begin(), x.pre.end());
      for (const Effect& e : op.effects)
        if (e.add && basic(e.fact)) x.adds.push_back(e.fact);
      std::sort(x.adds.begin(), x.adds.end());
      x.adds.erase(std::unique(x.adds.begin(), x.adds.end()), x.adds.end());
      for (const Effect& e : op.effects) {
        if (e.add || !e.cond_pos.empty() || !e.cond_neg.empty() || !basic(e.fact)) continue;
        if (!std::binary_search(x.pre.begin(), x.pre.end(), e.fact)) continue;
        if (std::binary_search(x.adds.begin(), x.adds.end(), e.fact)) continue;
        x.del_in_pre.push_back(e.fact);
      }
      std::sort(x.del_in_pre.begin(), x.del_in_pre.end());
      x.del_in_pre.erase(std::unique(x.del_in_pre.begin(), x.del_in_pre.end()), x.del_in_pre.end());
      for (FactId a : x.adds) adders[a].push_back(static_cast<uint32_t>(o));
    }
    adders_begin_.assign(n + 1, 0);
    for (size_t f = 0; f < n; ++f) adders_begin_[f + 1] = adders_begin_[f] + adders[f].size();
    adders_.reserve(adders_begin_[n]);
    for (auto& a : adders) adders_.insert(adders_.end(), a.begin(), a.end());
    group_stamp_.assign(n, 0);
    op_stamp_.assign(task_.operators.size(), 0);
  }

  void propose(Candidate c) {
    c = canonical(std::move(c));
    if (seen_.insert(c).second) queue_.push_back(std::move(c));
  }

  std::vector<int> key_of(FactId f, const Atom& a) const {
    std::vector<int> key(a.pos.size());
    for (size_t i = 0; i < a.pos.size(); ++i) key[i] = task_.facts[f].args[a.pos[i]];
    return key;
  }

  // Checks every instance of `c`; keeps the groups that pass and proposes refinements for the
  // ones that fail.
  void check(const Candidate& c) {
    std::map<std::vector<int>, std::vector<FactId>> instances;
    for (const Atom& a : c) {
      for (FactId f : facts_of_pred_[a.pred]) instances[key_of(f, a)].push_back(f);
    }
    refined_ = false;
    for (auto& [key, group] : instances) {
      if (work_ > kMaxWork) return;
      check_instance(c, key, group);
    }
  }

  void check_instance(const Candidate& c, const std::vector<int>& key, std::vector<FactId>& group) {
    const uint32_t stamp = ++stamp_;
    int initially = 0;
    for (FactId f : group) {
      group_stamp_[f] = stamp;
      initially += in_init_[f];
    }
    if (initially > 1) return;
    for (FactId a : group) {
      for (size_t i = adders_begin_[a]; i < adders_begin_[a + 1]; ++i) {
        const uint32_t o = adders_[i];
        if (op_stamp_[o] == stamp) continue;
        op_stamp_[o] = stamp;
        const Op& op = ops_[o];
        work_ += op.adds.size() + op.del_in_pre.size() + 1;
        work_ += op.pre.size();
        int required = 0;
        for (FactId x : op.pre) required += group_stamp_[x] == stamp;
        if (required > 1) continue;  // requires two facts of the group: never applicable
        int added = 0;
        for (FactId x : op.adds) added += group_stamp_[x] == stamp;
        if (added > 1) return;  // two facts of the group at once: no refinement helps
        if (std::binary_search(op.pre.begin(), op.pre.end(), a)) continue;  // already true
        bool balanced = false;
        for (FactId d : op.del_in_pre) balanced |= group_stamp_[d] == stamp;
        if (balanced) continue;
        if (!refined_) refine(c, key, op);
        refined_ = true;
        return;
      }
    }
    if (group.size() < 2) return;
    std::sort(group.begin(), group.end());
    groups_.insert(group);
  }

  // The candidates that `c` with one more atom would be, for each fact that `op` requires and
  // deletes: its predicate with the instance's parameter values at the positions where the fact
  // has them.
  void refine(const Candidate& c, const std::vector<int>& key, const Op& op) {
    const size_t k = key.size();
    for (FactId d : op.del_in_pre) {
      const FactInfo& info = task_.facts[d];
      const int q = info.predicate;
      const int arity = arity_[q];
      if (arity != static_cast<int>(k) && arity != static_cast<int>(k) + 1) continue;
      if (std::any_of(c.begin(), c.end(), [&](const Atom& a) { return a.pred == q; })) continue;
      std::vector<int> pos(k, -1);
      std::vector<char> used(arity, 0);
      // every assignment of the parameters to distinct positions holding their values
      auto place = [&](auto&& self, size_t i) -> void {
        if (i == k) {
          Candidate next = c;
          next.push_back(Atom{q, pos});
          propose(std::move(next));
          return;
        }
        for (int p = 0; p < arity; ++p) {
          if (used[p] || info.args[p] != key[i]) continue;
          used[p] = 1;
          pos[i] = p;
          self(self, i + 1);
          used[p] = 0;
        }
      };
      place(place, 0);
    }
  }

  const Task& task_;
  std::vector<std::vector<FactId>> facts_of_pred_;
  std::vector<int> arity_;
  std::vector<char> in_init_;
  std::vector<Op> ops_;
  std::vector<size_t> adders_begin_;
  std::vector<uint32_t> adders_;
  std::vector<uint32_t> group_stamp_, op_stamp_;
  uint32_t stamp_ = 0;
  uint64_t work_ = 0;
  bool refined_ = false;  // a failed instance of the candidate in check() proposed refinements
  std::set<Candidate> seen_;
  std::deque<Candidate> queue_;
  std::set<std::vector<FactId>> groups_;
};

}  // namespace

std::vector<std::vector<FactId>> find_mutex_groups(const Task& task, InvariantStats* stats) {
  auto start = std::chrono::steady_clock::now();
  InvariantStats st;
  std::vector<std::vector<FactId>> groups = Synthesis(task).run(st);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats) *stats = st;
  return groups;
}

std::vector<std::vector<FactId>> choose_variables(const Task& task) {
  const auto& groups = task.mutex_groups;
  std::vector<char> covered(task.num_state_facts(), 0);
  auto uncovered = [&](size_t g) {
    size_t n = 0;
    for (FactId f : groups[g]) n += !covered[f];
    return n;
  };
  // Lazy greedy: a group's count only falls, so a popped group whose fresh count still beats the
  // next stored one is the best.
  std::priority_queue<std::pair<size_t, size_t>> heap;  // (count, -index order via index)
  for (size_t g = 0; g < groups.size(); ++g) heap.push({groups[g].size(), groups.size() - g});
  std::vector<std::vector<FactId>> vars;
  while (!heap.empty()) {
    auto [stored, rev] = heap.top();
    heap.pop();
    const size_t g = groups.size() - rev;
    const size_t now = uncovered(g);
    if (now < 2) continue;
    if (now < stored && !heap.empty() && now < heap.top().first) {
      heap.push({now, rev});
      continue;
    }
    std::vector<FactId> var;
    for (FactId f : groups[g]) {
      if (!covered[f]) {
        covered[f] = 1;
        var.push_back(f);
      }
    }
    vars.push_back(std::move(var));
  }
  return vars;
}

}  // namespace betty::planner
