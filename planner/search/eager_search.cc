// Eager best-first search: A*, weighted A* and greedy best-first search (search.h describes
// them), with the recheck heuristic and deferred evaluation (SearchOptions).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include "planner/search/engine.h"
#include "planner/search/open_lists.h"

namespace betty::planner {

namespace {

class EagerSearch : public SearchEngine {
 public:
  // greedy: ordered by h, no reopening. Otherwise f = g + weight * h, ties by smaller h,
  // reopening. may_defer: deferred evaluation where the options and the heuristic allow it.
  EagerSearch(const SearchSetup& setup, bool greedy, int64_t weight, bool may_defer);

 protected:
  SearchStatus search() override;

 private:
  // What a state's check at the top of the open list decided.
  enum class Check { kExpand, kPushedBack, kDead };
  Check check_before_expansion(StateId id, Node& n);
  // Expands `id`: a successor's h is a bound from `id`'s evaluation (deferred) or an evaluation.
  void expand(StateId id);
  void push(StateId id, int64_t g, int64_t h) {
    if (greedy_) {
      open_.push(h, 0, id, g);
    } else {
      open_.push(g + weight_ * h, h, id, g);
    }
  }

  // ---- evaluations held for successor bounds (deferred evaluation) ----
  // The last evaluation by heuristic_ (slot 0) and by recheck_ (slot 1), and of which state.
  struct Held {
    StateId id = kNoState;
    Evaluation e;
  };
  // Evaluates `id` with evaluator_ (counted) into its slot, asking what the search will use.
  int64_t evaluate_new(StateId id) {
    Held& held = held_[evaluator_ == heuristic_.get() ? 0 : 1];
    held.id = id;
    return evaluate(id, request_of(*evaluator_, id), held.e);
  }
  // The recheck heuristic's value of `id` (not counted as an evaluation).
  int64_t recheck(StateId id) {
    held_[1].id = id;
    recheck_->evaluate(id, heuristic_bits(id), request_of(*recheck_, id), held_[1].e);
    return held_[1].e.value;
  }
  // What the search will use of an evaluation of `id` by `h`: with deferred evaluation, the
  // losses of `id`'s applicable operators; for the first heuristic with a recheck heuristic that
  // never exceeds h+, whether its value is h+.
  EvaluationRequest request_of(const Heuristic& h, StateId id) {
    EvaluationRequest ask;
    if (deferred_ && h.info().successor_bounds) ask.losses_of = &applicable_of(id);
    ask.h_plus = &h == heuristic_.get() && recheck_ && recheck_->info().at_most_h_plus;
    return ask;
  }
  // The applicable operators of `id`, computed once for the state in hand.
  const std::vector<uint32_t>& applicable_of(StateId id) {
    if (applicable_state_ != id) {
      applicable(id, applicable_ops_);
      applicable_state_ = id;
    }
    return applicable_ops_;
  }
  // A value and what it loses per operator ((operator, loss), ascending): successor bounds.
  struct Bounds {
    int64_t value;
    const std::pair<uint32_t, int64_t>*begin, *end;
  };
  // The held evaluation of `id` with the highest value, from a heuristic that offers successor
  // bounds; false if none.
  bool fresh_bounds(StateId id, Bounds& out) const;
  // Bounds kept for a state that goes back to the open list after its deferred evaluation.
  struct StoredBounds {
    int64_t value;
    uint32_t begin, end;  // into stored_losses_
  };
  void store_bounds(Node& n, const Bounds& b);
  // The bounds for `id`'s successors: fresh or stored (the higher value), evaluating `id` once
  // more when neither is there (a reopened state); false without deferred evaluation.
  bool successor_bounds(StateId id, uint32_t stored, Bounds& out);

  // ---- the recheck ----
  bool recheck_needless();
  void decide_recheck();

  const bool greedy_;
  const int64_t weight_;
  bool deferred_ = false;
  TieBreakingOpenList open_;
  std::unique_ptr<Heuristic> recheck_;  // asked again before expansion
  Held held_[2];
  std::vector<StoredBounds> stored_bounds_;  // index 0: none
  std::vector<std::pair<uint32_t, int64_t>> stored_losses_;
  std::vector<uint32_t> ops_;
  std::vector<uint32_t> applicable_ops_;  // applicable_of()
  StateId applicable_state_ = kNoState;
};

EagerSearch::EagerSearch(const SearchSetup& setup, bool greedy, int64_t weight, bool may_defer)
    : SearchEngine(setup), greedy_(greedy), weight_(weight) {
  reopens_ = !greedy;
  if (!opt_.recheck_heuristic.empty()) {
    recheck_ =
        make_heuristic(opt_.recheck_heuristic, setup.heuristic_task, opt_.heuristic_cost_type);
  }
  deferred_ =
      may_defer && opt_.deferred_evaluation && !world_ && heuristic_->info().successor_bounds;
}

SearchStatus EagerSearch::search() {
  const StateId init = initial_state();
  notify(kNoState, init, true);
  Node& n0 = node(init);
  n0.g = 0;
  n0.h = evaluate_new(init);
  n0.rechecked = recheck_needless();
  stats_.initial_h = n0.h;
  if (n0.h == kInf) return SearchStatus::kUnsolvable;
  best_h_ = n0.h;
  push(init, 0, n0.h);
  int64_t current_f = -1;
  while (!open_.empty()) {
    const TieBreakingOpenList::Entry e = open_.pop();
    Node& n = node(e.id);
    if (n.closed || n.dead || e.g != n.g) continue;  // stale entry
    check_limits();
    if (check_before_expansion(e.id, n) != Check::kExpand) continue;
    if (!greedy_ && e.key > current_f) {
      if (current_f >= 0) stats_.expanded_until_last_jump = stats_.expanded;
      current_f = e.key;
      note_progress(current_f, n.g, "f =");
    }
    n.closed = true;
    if (is_goal(e.id)) {
      goal_state_ = e.id;
      return SearchStatus::kSolved;
    }
    ++stats_.expanded;
    if (n.h < best_h_) {
      best_h_ = n.h;
      best_h_g_ = n.g;
      if (greedy_) note_progress(n.h, n.g, "best h =");
    }
    expand(e.id);
  }
  return SearchStatus::kUnsolvable;
}

// A deferred state is evaluated now, and the recheck heuristic asked; a state whose key rose
// (it rises with h in every eager search) goes back to the open list instead of being expanded.
EagerSearch::Check EagerSearch::check_before_expansion(StateId id, Node& n) {
  bool raised = false;
  if (!n.exact) {
    n.exact = true;
    const int64_t h1 = evaluate_new(id);
    if (h1 == kInf) {
      n.dead = true;
      ++stats_.dead_ends;
      return Check::kDead;
    }
    n.rechecked = recheck_needless();
    if (h1 > n.h) {
      n.h = h1;
      raised = true;
      ++stats_.deferred_raised;
    }
  }
  if (recheck_ && !n.rechecked && !raised &&
      stats_.recheck_choice != SearchStatistics::RecheckChoice::kFirstAlone) {
    n.rechecked = true;
    ++stats_.rechecked;
    const int64_t h2 = recheck(id);
    if (h2 < n.h) ++stats_.recheck_lower;
    decide_recheck();
    if (h2 == kInf) {
      n.dead = true;
      ++stats_.dead_ends;
      return Check::kDead;
    }
    if (h2 > n.h) {
      n.h = h2;
      raised = true;
      ++stats_.raised;
    }
  }
  if (!raised) return Check::kExpand;
  Bounds fresh;
  if (deferred_ && fresh_bounds(id, fresh)) store_bounds(n, fresh);
  push(id, n.g, n.h);
  return Check::kPushedBack;
}

void EagerSearch::expand(StateId id) {
  const Node& n = node(id);
  const int64_t g = n.g;
  Bounds b;
  const bool bounded = successor_bounds(id, n.bounds, b);  // n is not used after this
  const std::pair<uint32_t, int64_t>* next_loss = bounded ? b.begin : nullptr;
  const bool reopen = !greedy_;
  if (deferred_) {
    ops_ = applicable_of(id);  // the losses were asked for these
  } else {
    applicable(id, ops_);
  }
  if (greedy_ && !bounded) cheapest_first(ops_);  // equal h: the cheaper step first
  for (uint32_t op : ops_) {
    int64_t bound = 0;
    if (bounded) {
      bound = b.value;
      while (next_loss < b.end && next_loss->first < op) ++next_loss;
      if (next_loss < b.end && next_loss->first == op) bound -= next_loss->second;
      bound = std::max<int64_t>(bound, 0);
    }
    for_each_successor(id, op, opt_.cost_bound - g, [&](StateId s, bool is_new, int64_t cost) {
      const int64_t ng = g + cost;
      Node& m = node(s);
      if (m.dead) return;
      if (!m.closed) notify(id, s, is_new);
      if (!is_new) {
        if (ng >= m.g) return;
        if (m.closed) {
          if (!reopen) return;
          m.closed = false;
          ++stats_.reopened;
        }
      }
      m.g = ng;
      m.parent = id;
      m.op = op;
      if (bounded && (m.h < 0 || !m.exact)) {
        if (m.h < 0) ++stats_.deferred;
        m.h = std::max(m.h, bound);
        m.exact = false;
      } else if (m.h < 0) {
        m.h = evaluate_new(s);
        if (m.h == kInf) {
          m.dead = true;
          ++stats_.dead_ends;
          return;
        }
        m.rechecked = recheck_needless();
      }
      push(s, ng, m.h);
    });
  }
}

bool EagerSearch::fresh_bounds(StateId id, Bounds& out) const {
  const Held* best = nullptr;
  for (int k = 0; k < 2; ++k) {
    const Heuristic* h = k == 0 ? heuristic_.get() : recheck_.get();
    const Held& held = held_[k];
    if (h && held.id == id && held.e.value != kInf && h->info().successor_bounds &&
        (!best || held.e.value > best->e.value)) {
      best = &held;
    }
  }
  if (!best) return false;
  const auto& losses = best->e.successor_losses;
  out = {best->e.value, losses.data(), losses.data() + losses.size()};
  return true;
}

void EagerSearch::store_bounds(Node& n, const Bounds& b) {
  if (stored_bounds_.empty()) stored_bounds_.push_back({0, 0, 0});  // index 0: none
  const auto begin = static_cast<uint32_t>(stored_losses_.size());
  stored_losses_.insert(stored_losses_.end(), b.begin, b.end);
  n.bounds = static_cast<uint32_t>(stored_bounds_.size());
  stored_bounds_.push_back({b.value, begin, static_cast<uint32_t>(stored_losses_.size())});
}

bool EagerSearch::successor_bounds(StateId id, uint32_t stored_index, Bounds& out) {
  if (!deferred_) return false;
  Bounds fresh;
  const bool have_fresh = fresh_bounds(id, fresh);
  if (stored_index) {
    const StoredBounds& s = stored_bounds_[stored_index];
    if (!have_fresh || s.value > fresh.value) {  // the higher value gives the higher bounds
      out = {s.value, stored_losses_.data() + s.begin, stored_losses_.data() + s.end};
      return true;
    }
  }
  if (have_fresh) {
    out = fresh;
    return true;
  }
  evaluate_new(id);  // reopened: one evaluation instead of one per successor
  return fresh_bounds(id, out);
}

// Whether the state just evaluated needs no recheck: none is asked for new states, or the
// recheck heuristic never exceeds h+ and the value just computed is h+.
bool EagerSearch::recheck_needless() {
  if (!recheck_ || evaluator_ != heuristic_.get()) return true;
  if (!recheck_->info().at_most_h_plus || !held_[0].e.is_h_plus) return false;
  ++stats_.recheck_skipped;
  return true;
}

// Once opt_.recheck_sample rechecks have answered: keep the pair only when each heuristic was
// the larger somewhere. A recheck heuristic that never answered lower evaluates the new states
// alone (the states already generated are still rechecked); one that never raised a value is
// asked no more.
void EagerSearch::decide_recheck() {
  if (opt_.recheck_sample == 0 || stats_.rechecked != opt_.recheck_sample) return;
  using Choice = SearchStatistics::RecheckChoice;
  if (stats_.raised == 0) {
    stats_.recheck_choice = Choice::kFirstAlone;
  } else if (stats_.recheck_lower == 0 && !heuristic_->info().path_dependent) {
    stats_.recheck_choice = Choice::kRecheckAlone;
    evaluator_ = recheck_.get();
  } else {
    return;
  }
  stats_.recheck_choice_expanded = stats_.expanded;
  if (!opt_.progress) return;
  char t[32];
  std::snprintf(t, sizeof t, "[t=%.2fs] ", elapsed());
  const std::string first = heuristic_->name(), second = recheck_->name();
  const std::string n = std::to_string(stats_.rechecked);
  if (stats_.recheck_choice == Choice::kFirstAlone) {
    *opt_.progress << t << "recheck: " << second << " raised none of " << n << " values of "
                   << first << "; no longer asked" << std::endl;
  } else {
    *opt_.progress << t << "recheck: " << second << " was never below " << first << " in " << n
                   << " rechecks (raised " << stats_.raised
                   << "); it alone evaluates the new states" << std::endl;
  }
}

}  // namespace

std::unique_ptr<SearchEngine> make_astar(const SearchSetup& setup) {
  return std::make_unique<EagerSearch>(setup, /*greedy=*/false, /*weight=*/1, /*may_defer=*/true);
}

std::unique_ptr<SearchEngine> make_weighted_astar(const SearchSetup& setup) {
  return std::make_unique<EagerSearch>(setup, false, setup.options.weight, false);
}

std::unique_ptr<SearchEngine> make_eager_greedy(const SearchSetup& setup) {
  return std::make_unique<EagerSearch>(setup, true, 1, false);
}

}  // namespace betty::planner
