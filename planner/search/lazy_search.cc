// Lazy best-first search with alternating open lists and preferred operators: greedy (search.h
// describes it), or weighted A* (keys g + w * h, with reopening), as LAMA's iterations.
#include <algorithm>
#include <iterator>
#include <memory>
#include <string>
#include <tuple>

#include "planner/search/engine.h"
#include "planner/search/open_lists.h"

namespace betty::planner {

namespace {

class LazySearch : public SearchEngine {
 public:
  // weight 0: greedy (keys h, no reopening); else keys g + weight * h, with the parent's h and
  // the successor's g (the operator's cost; with attachments not yet its outcome's), and a state
  // reached more cheaply is expanded again.
  LazySearch(const SearchSetup& setup, int64_t weight);

 protected:
  SearchStatus search() override;

 private:
  // A (parent, operator) pair: the successor is generated when the pair is taken.
  struct Pair {
    StateId parent;
    uint32_t op;
    uint32_t outcome = 0;  // with attachments: which of the operator's outcomes
  };
  // Evaluates `s` with every heuristic and, unless it is a dead end, puts its pairs on the lists.
  // True when `s` is a goal.
  bool evaluate_and_queue(StateId s);
  // The successor of the next pair that does not lead to a closed state; false when the lists
  // are exhausted.
  bool take_next(StateId& s);

  // The key of a pair from a parent with value h and path cost g.
  int64_t key(int64_t h, int64_t g, uint32_t op) const {
    return weight_ == 0 ? h : g + task_.operators[op].cost + weight_ * h;
  }

  const int64_t weight_;
  bool use_preferred_ = false;
  size_t nh_ = 1;  // heuristics: the primary and the secondary ones
  std::vector<std::unique_ptr<Heuristic>> secondary_;
  // For each heuristic k (0 = the primary) a list of all pairs keyed by h_k, then, with
  // preferred operators, a list of preferred pairs keyed by each h_k. The non-empty list with the
  // lowest priority is taken from next (the first on ties).
  std::vector<BucketOpenList<Pair>> lists_;
  std::vector<int64_t> priority_;
  std::vector<int64_t> hs_, best_;  // per heuristic: the current state's value, the best one
  bool first_ = true;
  Evaluation evaluation_, secondary_evaluation_;
  std::vector<uint32_t> ops_, pref_applicable_;
};

LazySearch::LazySearch(const SearchSetup& setup, int64_t weight)
    : SearchEngine(setup), weight_(weight) {
  reopens_ = weight != 0;
  for (const std::string& name : opt_.secondary_heuristics) {
    secondary_.push_back(make_heuristic(name, setup.heuristic_task, opt_.heuristic_cost_type));
    if (secondary_.back()->info().path_dependent)
      path_dependent_.push_back(secondary_.back().get());
  }
  use_preferred_ = opt_.preferred_operators && heuristic_->info().preferred;
  for (const auto& h : secondary_)
    use_preferred_ |= opt_.preferred_operators && h->info().preferred;
  nh_ = 1 + secondary_.size();
  lists_.resize(use_preferred_ ? 2 * nh_ : nh_);
  priority_.assign(lists_.size(), 0);
  hs_.assign(nh_, 0);
  best_.assign(nh_, kInf);
}

SearchStatus LazySearch::search() {
  const StateId init = initial_state();
  node(init).g = 0;
  notify(kNoState, init, true);
  StateId current = init;
  while (true) {
    if (!node(current).closed && evaluate_and_queue(current)) {
      goal_state_ = current;
      return SearchStatus::kSolved;
    }
    if (!take_next(current)) return SearchStatus::kUnsolvable;
  }
}

bool LazySearch::evaluate_and_queue(StateId s) {
  EvaluationRequest ask;
  ask.preferred = use_preferred_;
  hs_[0] = evaluate(s, ask, evaluation_);
  bool dead = hs_[0] == kInf;
  for (size_t k = 1; k < nh_ && !dead; ++k) {
    // The preferred operators are those of every heuristic that provides them.
    Heuristic& h = *secondary_[k - 1];
    EvaluationRequest more;
    more.preferred = use_preferred_ && h.info().preferred;
    h.evaluate(s, heuristic_bits(s), more, secondary_evaluation_);
    hs_[k] = secondary_evaluation_.value;
    dead = hs_[k] == kInf;
    evaluation_.preferred.insert(evaluation_.preferred.end(),
                                 secondary_evaluation_.preferred.begin(),
                                 secondary_evaluation_.preferred.end());
  }
  Node& n = node(s);
  n.h = hs_[0];
  if (first_) {
    stats_.initial_h = hs_[0];
    best_h_ = hs_[0];
    first_ = false;
  }
  n.closed = true;
  if (dead) {
    n.dead = true;
    ++stats_.dead_ends;
    return false;
  }
  if (is_goal(s)) return true;
  ++stats_.expanded;
  bool progress = false;
  for (size_t k = 0; k < nh_; ++k) {
    if (hs_[k] < best_[k]) {
      best_[k] = hs_[k];
      progress = true;
    }
  }
  if (hs_[0] < best_h_) {
    best_h_ = hs_[0];
    best_h_g_ = n.g;
    note_progress(hs_[0], n.g, "best h =");
  }
  if (progress && use_preferred_) {
    for (size_t k = nh_; k < lists_.size(); ++k) priority_[k] -= opt_.boost;
  }
  // With attachments, the attached preconditions (a plugin's solve each) are asked when a pair is
  // taken, not for every pair queued: most pairs of a greedy search are never taken.
  if (world_) {
    symbolically_applicable(s, ops_);
  } else {
    applicable(s, ops_);
  }
  if (use_preferred_) {
    std::vector<uint32_t>& preferred = evaluation_.preferred;
    std::sort(preferred.begin(), preferred.end());
    preferred.erase(std::unique(preferred.begin(), preferred.end()), preferred.end());
    pref_applicable_.clear();
    std::set_intersection(ops_.begin(), ops_.end(), preferred.begin(), preferred.end(),
                          std::back_inserter(pref_applicable_));
  }
  cheapest_first(ops_);
  cheapest_first(pref_applicable_);
  const int64_t g = n.g;
  for (size_t k = 0; k < nh_; ++k) {
    for (uint32_t op : ops_) lists_[k].push(key(hs_[k], g, op), {s, op});
    if (use_preferred_) {
      for (uint32_t op : pref_applicable_) lists_[nh_ + k].push(key(hs_[k], g, op), {s, op});
    }
  }
  return false;
}

bool LazySearch::take_next(StateId& current) {
  while (true) {
    int pick = -1;
    for (size_t k = 0; k < lists_.size(); ++k) {
      if (!lists_[k].empty() && (pick < 0 || priority_[k] < priority_[pick]))
        pick = static_cast<int>(k);
    }
    if (pick < 0) return false;
    int64_t key = 0;
    const Pair e = lists_[pick].pop(key);
    // The operator's attached preconditions are asked when its pair is first taken. A pair whose
    // do not hold was never there: it does not count for the lists' alternation, so that the
    // search takes the pairs it took when they were asked before queueing.
    if (world_ && e.outcome == 0 && !attached_hold(e.parent, e.op)) continue;
    ++priority_[pick];
    const int64_t parent_g = node(e.parent).g;  // weighted: perhaps lower than when queued
    int64_t cost = task_.operators[e.op].cost;
    StateId s;
    bool is_new;
    if (world_) {
      // Outcomes are computed when the pair is taken; the first entry brings the others.
      compute_outcomes(e.parent, e.op);
      if (e.outcome == 0) {
        for (uint32_t k = 1; k < outcomes_.size(); ++k) lists_[pick].push(key, {e.parent, e.op, k});
      }
      if (e.outcome >= outcomes_.size()) continue;
      const WorldOutcome o = outcomes_[e.outcome];
      cost += o.cost;
      if (parent_g + cost >= opt_.cost_bound) continue;  // pruned by the bound: not generated
      std::tie(s, is_new) = world_successor(e.parent, e.op, o);
    } else {
      if (parent_g + cost >= opt_.cost_bound) continue;
      std::tie(s, is_new) = successor(e.parent, e.op);
    }
    Node& m = node(s);
    // A state met again was evaluated and closed then. Weighted: reached more cheaply, it is
    // evaluated and expanded again.
    if (!is_new) {
      if (weight_ == 0 || m.dead || parent_g + cost >= m.g) continue;
      m.closed = false;
      ++stats_.reopened;
    }
    notify(e.parent, s, is_new);
    m.g = parent_g + cost;
    m.parent = e.parent;
    m.op = e.op;
    current = s;
    return true;
  }
}

}  // namespace

std::unique_ptr<SearchEngine> make_lazy_greedy(const SearchSetup& setup) {
  return std::make_unique<LazySearch>(setup, 0);
}

std::unique_ptr<SearchEngine> make_lazy_weighted_astar(const SearchSetup& setup) {
  return std::make_unique<LazySearch>(setup, setup.options.weight);
}

}  // namespace betty::planner
