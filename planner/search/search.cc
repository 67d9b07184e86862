#include "planner/search/search.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <queue>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "planner/state.h"
#include "planner/successors.h"

namespace betty::planner {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int64_t kInf = Heuristic::kDeadEnd;
// Transitions rejected by the world's transition check: operator, world before, world after.
using Transition = std::tuple<uint32_t, WorldId, WorldId>;
using Forbidden = std::set<Transition>;

struct TransitionHash {
  size_t operator()(const Transition& t) const {
    uint64_t h = (uint64_t{std::get<1>(t)} << 32 | std::get<2>(t)) * 0x9E3779B97F4A7C15ull;
    return static_cast<size_t>(h ^ (h >> 29) ^ std::get<0>(t) * 0xC2B2AE3D27D4EB4Full);
  }
};

// What the refinement rounds share: the transitions forbidden so far (rejected by the check, or
// known by the world to be rejected), and, within a round, the transitions the world was asked
// about and did not know (asked again next round: it learns from each rejection).
struct Refinement {
  Forbidden forbidden;
  bool ask_world = false;  // learn_rejections, the world knows rejections, some step rejected
  std::unordered_set<Transition, TransitionHash> asked;
  uint64_t known = 0, asked_count = 0;
  // What the world said accepted steps cost beyond their outcomes' costs (WorldModel::
  // extra_cost), added wherever a search takes the transition again.
  std::unordered_map<Transition, int64_t, TransitionHash> extra;
  uint64_t raised = 0;  // of those, the ones with an extra cost > 0
};

size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<size_t>(sysconf(_SC_PAGESIZE));
}

// What every algorithm shares: the registry, successor generation, per-state node data, limits
// and progress reports.
class Engine {
 public:
  // `heuristic_task` is what heuristics see: `task` itself, or with attachments its projection
  // (planner/world.h; made once per search, shared by the refinement rounds), whose
  // `relaxed_facts` take their truth from the relaxed answers in each state's world.
  Engine(const Task& task, const Task& heuristic_task, const std::vector<FactId>& relaxed_facts,
         const SearchOptions& opt, Refinement& refinement, Clock::time_point start)
      : task_(task),
        relaxed_facts_(relaxed_facts),
        opt_(opt),
        world_(task.has_attachments() || opt.force_world_path ? opt.world : nullptr),
        attached_(world_ ? std::make_unique<AttachedFacts>(task, *world_) : nullptr),
        refinement_(refinement),
        axioms_(task),
        registry_(task, world_ ? 1 : 0),
        successors_(task),
        heuristic_(make_heuristic(opt.heuristic, heuristic_task, opt.heuristic_cost_type)),
        start_(start) {
    evaluator_ = heuristic_.get();
    if (!opt.recheck_heuristic.empty()) {
      recheck_ = make_heuristic(opt.recheck_heuristic, heuristic_task, opt.heuristic_cost_type);
    }
    for (const std::string& name : opt.secondary_heuristics) {
      secondary_.push_back(make_heuristic(name, heuristic_task, opt.heuristic_cost_type));
    }
    sym_words_ = registry_.symbolic_words();
    goal_pos_.assign(sym_words_, 0);
    goal_neg_.assign(sym_words_, 0);
    for (FactId f : task.goal_pos) {
      if (task.is_attached(f)) {
        goal_attached_.push_back(f);
      } else {
        set_bit(goal_pos_.data(), f);
      }
    }
    for (FactId f : task.goal_neg) {
      if (task.is_attached(f)) {
        goal_attached_.push_back(f | AttachedFacts::kNegated);
      } else {
        set_bit(goal_neg_.data(), f);
      }
    }
    buffer_.assign(registry_.words(), 0);
    if (!relaxed_facts_.empty())
      heuristic_buffer_.assign((heuristic_task.num_facts() + 63) / 64, 0);
  }

  SearchResult run() {
    SearchResult r;
    try {
      if (task_.goal_unreachable) {
        r.status = SearchStatus::kUnsolvable;
      } else if (opt_.algorithm == SearchAlgorithm::kLazyGreedy) {
        r.status = lazy();
      } else {
        r.status = eager();
      }
    } catch (const LimitReached& limit) {
      r.status = limit.status;
    } catch (const std::bad_alloc&) {
      r.status = SearchStatus::kOutOfMemory;
    }
    stats_.search_seconds = elapsed();
    stats_.states = registry_.size();
    if (r.status == SearchStatus::kSolved) {
      std::vector<StateId> path;
      r.plan = extract_plan(goal_state_, path);
      if (world_) {
        for (StateId s : path) r.worlds.push_back(world_of(s));
        for (size_t i = 0; i < r.plan.size(); ++i) {
          r.step_costs.push_back(step_cost(r.plan[i], r.worlds[i], r.worlds[i + 1]));
        }
      } else {
        for (uint32_t op : r.plan) r.step_costs.push_back(task_.operators[op].cost);
      }
      for (int64_t c : r.step_costs) r.cost += c;
    }
    r.stats = stats_;
    if (opt_.progress) report(true);
    return r;
  }

 private:
  // ---- node data ----
  struct Node {
    int64_t g = kInf;
    int64_t h = -1;  // -1: not evaluated
    StateId parent = kNoState;
    uint32_t op = 0;
    bool closed = false;
    bool dead = false;
    bool rechecked = false;  // recheck_ has been asked
    bool exact = true;       // h is an evaluation, not (yet only) a bound from the parent
    uint32_t bounds = 0;     // deferred evaluation: index into stored_bounds_ (0: none)
  };
  Node& node(StateId id) {
    if (id >= nodes_.size()) nodes_.resize(std::max<size_t>(id + 1, nodes_.size() * 2));
    return nodes_[id];
  }

  WorldId world_of(StateId id) const {
    return static_cast<WorldId>(registry_.bits(id)[sym_words_]);
  }

  bool is_goal(StateId id) {
    const uint64_t* bits = registry_.bits(id);
    for (size_t i = 0; i < goal_pos_.size(); ++i) {
      if ((bits[i] & goal_pos_[i]) != goal_pos_[i] || (bits[i] & goal_neg_[i]) != 0) return false;
    }
    if (goal_attached_.empty()) return true;
    attached_->set_world(world_of(id));
    for (uint32_t lit : goal_attached_) {
      if (!attached_->holds_literal(lit)) return false;
    }
    return true;
  }

  StateId initial_state() {
    std::vector<uint64_t> b;
    if (world_) {
      WorldId w0 = world_->initial_world();
      attached_->set_world(w0);
      b = registry_.initial_bits(axioms_, attached_.get());
      b[sym_words_] = w0;
    } else {
      b = registry_.initial_bits(axioms_);
    }
    return registry_.insert(b.data()).first;
  }

  // Operators applicable in state `id`: symbolic tests first, then attached preconditions.
  void applicable(StateId id, std::vector<uint32_t>& ops) {
    successors_.applicable(registry_.bits(id), ops);
    if (!world_) return;
    attached_->set_world(world_of(id));
    size_t k = 0;
    for (uint32_t op : ops) {
      if (successors_.attached_hold(op, *attached_)) ops[k++] = op;
    }
    ops.resize(k);
  }

  // Successor of `parent` by `op`, interned (a task without attachments).
  std::pair<StateId, bool> successor(StateId parent, uint32_t op) {
    successors_.apply(op, registry_.bits(parent), buffer_.data());
    axioms_.evaluate(buffer_.data());
    ++stats_.generated;
    return registry_.insert(buffer_.data());
  }

  // With attachments: the outcomes of `op` from `parent`'s world that are not forbidden, into
  // outcomes_. After a rejection, the world is asked once per round about each transition it did
  // not know in an earlier one; what it knows it would reject is forbidden from then on.
  void compute_outcomes(StateId parent, uint32_t op) {
    WorldId w = world_of(parent);
    operator_outcomes(task_, *world_, op, w, outcomes_, scratch_);
    Refinement& r = refinement_;
    if (r.forbidden.empty() && r.extra.empty()) return;
    size_t k = 0;
    for (WorldOutcome o : outcomes_) {
      const Transition t{op, w, o.world};
      if (r.forbidden.count(t)) continue;
      if (!r.extra.empty())
        if (auto it = r.extra.find(t); it != r.extra.end()) o.cost += it->second;
      if (r.ask_world && r.asked.insert(t).second) {
        ++r.asked_count;
        const Operator& info = task_.operators[op];
        if (world_->known_rejected(info.action, info.args, w, o.world)) {
          r.forbidden.insert(t);
          ++r.known;
          continue;
        }
      }
      outcomes_[k++] = o;
    }
    outcomes_.resize(k);
  }

  // With attachments: the successor of `parent` by `op` with outcome `o`, interned.
  std::pair<StateId, bool> world_successor(StateId parent, uint32_t op, const WorldOutcome& o) {
    attached_->set_world(world_of(parent));  // effect conditions read the world before the step
    successors_.apply(op, registry_.bits(parent), buffer_.data(), attached_.get());
    buffer_[sym_words_] = o.world;
    attached_->set_world(o.world);
    axioms_.evaluate(buffer_.data(), attached_.get());
    ++stats_.generated;
    return registry_.insert(buffer_.data());
  }

  // Calls f(successor, is_new, cost) for every successor of `parent` by `op`.
  template <typename F>
  void for_each_successor(StateId parent, uint32_t op, F&& f) {
    int64_t op_cost = task_.operators[op].cost;
    if (!world_) {
      auto [s, is_new] = successor(parent, op);
      f(s, is_new, op_cost);
      return;
    }
    compute_outcomes(parent, op);
    std::vector<WorldOutcome> outcomes;
    outcomes.swap(outcomes_);  // f may not reenter, but keep the buffer ours while it runs
    for (const WorldOutcome& o : outcomes) {
      auto [s, is_new] = world_successor(parent, op, o);
      f(s, is_new, op_cost + o.cost);
    }
    outcomes_.swap(outcomes);
  }

  // The cheapest cost of a step of the plan from world `from` to world `to` (with what the world
  // said it costs beyond that, where it did).
  int64_t step_cost(uint32_t op, WorldId from, WorldId to) {
    operator_outcomes(task_, *world_, op, from, outcomes_, scratch_);
    int64_t best = kInf;
    for (const WorldOutcome& o : outcomes_) {
      if (o.world == to) best = std::min(best, o.cost);
    }
    if (!refinement_.extra.empty())
      if (auto it = refinement_.extra.find({op, from, to}); it != refinement_.extra.end())
        best += it->second;
    return task_.operators[op].cost + best;
  }

  // The bits heuristics see for state `id`: its symbolic facts, and with relaxed forms the relaxed
  // atoms that hold in its world.
  const uint64_t* heuristic_bits(StateId id) {
    const uint64_t* bits = registry_.bits(id);
    if (relaxed_facts_.empty()) return bits;
    uint64_t* out = heuristic_buffer_.data();
    std::copy(bits, bits + sym_words_, out);
    std::fill(out + sym_words_, out + heuristic_buffer_.size(), 0);
    const size_t n = task_.num_state_facts();
    if (n % 64) out[n / 64] &= (uint64_t{1} << (n % 64)) - 1;
    WorldId w = world_of(id);
    auto it = relaxed_true_.find(w);
    if (it == relaxed_true_.end()) {
      std::vector<FactId> on;
      for (FactId f : relaxed_facts_) {
        const FactInfo& info = task_.facts[f];
        if (world_->relaxed_holds(info.predicate, info.args, w)) on.push_back(f);
      }
      it = relaxed_true_.emplace(w, std::move(on)).first;
    }
    for (FactId f : it->second) set_bit(out, f);
    return out;
  }

  int64_t evaluate(StateId id, std::vector<uint32_t>* preferred) {
    check_limits();
    ++stats_.evaluated;
    if (preferred) preferred->clear();
    int64_t h = evaluator_->evaluate_state(id, heuristic_bits(id), preferred);
    note_evaluation(evaluator_, id, h);
    return h;
  }

  int64_t recheck(StateId id) {
    int64_t h = recheck_->evaluate(heuristic_bits(id), nullptr);
    note_evaluation(recheck_.get(), id, h);
    return h;
  }

  // ---- successor bounds (deferred evaluation) ----
  // The last state each heuristic evaluated, and the value: what successor_loss() refers to.
  struct LastEvaluation {
    Heuristic* heuristic = nullptr;
    StateId id = kNoState;
    int64_t value = kInf;
  };
  void note_evaluation(Heuristic* h, StateId id, int64_t value) {
    LastEvaluation& slot =
        last_[0].heuristic == h || last_[0].heuristic == nullptr ? last_[0] : last_[1];
    slot = {h, id, value};
  }
  // The evaluation of `id` with the highest value among those still held by a heuristic that
  // offers successor bounds, or null.
  const LastEvaluation* fresh_bounds(StateId id) const {
    const LastEvaluation* best = nullptr;
    for (const LastEvaluation& l : last_) {
      if (l.heuristic && l.id == id && l.value != kInf && l.heuristic->offers_successor_bounds() &&
          (!best || l.value > best->value)) {
        best = &l;
      }
    }
    return best;
  }
  // Bounds kept for a state that goes back to the open list after its deferred evaluation: the
  // value and, for its applicable operators with a positive loss, the loss (ascending operators).
  struct StoredBounds {
    int64_t value;
    uint32_t begin, end;  // into stored_losses_
  };
  void store_bounds(Node& n, StateId id, const LastEvaluation& fresh, std::vector<uint32_t>& ops) {
    applicable(id, ops);
    StoredBounds b{fresh.value, static_cast<uint32_t>(stored_losses_.size()), 0};
    for (uint32_t op : ops) {
      int64_t loss = fresh.heuristic->successor_loss(op);
      if (loss > 0) stored_losses_.push_back({op, loss});
    }
    b.end = static_cast<uint32_t>(stored_losses_.size());
    if (stored_bounds_.empty()) stored_bounds_.push_back({0, 0, 0});  // index 0: none
    n.bounds = static_cast<uint32_t>(stored_bounds_.size());
    stored_bounds_.push_back(b);
  }

  // Whether the state just evaluated needs no recheck: none is asked for new states, or the
  // recheck heuristic never exceeds h+ and the value just computed is h+.
  bool recheck_needless() {
    if (!recheck_ || evaluator_ != heuristic_.get()) return true;
    if (!recheck_->at_most_h_plus() || !heuristic_->last_value_is_h_plus()) return false;
    ++stats_.recheck_skipped;
    return true;
  }

  // Once opt_.recheck_sample rechecks have answered: keep the pair only when each heuristic was
  // the larger somewhere. A recheck heuristic that never answered lower evaluates the new states
  // alone (the states already generated are still rechecked); one that never raised a value is
  // asked no more.
  void decide_recheck() {
    if (opt_.recheck_sample == 0 || stats_.rechecked != opt_.recheck_sample) return;
    using Choice = SearchStatistics::RecheckChoice;
    if (stats_.raised == 0) {
      stats_.recheck_choice = Choice::kFirstAlone;
    } else if (stats_.recheck_lower == 0 && !heuristic_->path_dependent()) {
      stats_.recheck_choice = Choice::kRecheckAlone;
      evaluator_ = recheck_.get();
    } else {
      return;
    }
    stats_.recheck_choice_expanded = stats_.expanded;
    if (!opt_.progress) return;
    char t[32];
    std::snprintf(t, sizeof t, "[t=%.2fs] ", elapsed());
    std::string first = heuristic_->name(), second = recheck_->name();
    std::string n = std::to_string(stats_.rechecked);
    if (stats_.recheck_choice == Choice::kFirstAlone) {
      *opt_.progress << t << "recheck: " << second << " raised none of " << n << " values of "
                     << first << "; no longer asked" << std::endl;
    } else {
      *opt_.progress << t << "recheck: " << second << " was never below " << first << " in " << n
                     << " rechecks (raised " << stats_.raised
                     << "); it alone evaluates the new states" << std::endl;
    }
  }

  // Reports the initial state or a transition to the path-dependent heuristics.
  void notify(StateId parent, StateId child, bool first_time) {
    const uint64_t* bits = heuristic_bits(child);
    auto one = [&](Heuristic& h) {
      if (!h.path_dependent()) return;
      if (parent == kNoState) {
        h.notify_initial(child, bits);
      } else {
        h.notify_transition(parent, child, bits, first_time);
      }
    };
    one(*heuristic_);
    for (auto& h : secondary_) one(*h);
  }

  // The operators from the initial state to `goal`, and the states along the way.
  std::vector<uint32_t> extract_plan(StateId goal, std::vector<StateId>& path) {
    std::vector<uint32_t> plan;
    path.assign(1, goal);
    for (StateId s = goal; nodes_[s].parent != kNoState; s = nodes_[s].parent) {
      plan.push_back(nodes_[s].op);
      path.push_back(nodes_[s].parent);
    }
    std::reverse(plan.begin(), plan.end());
    std::reverse(path.begin(), path.end());
    return plan;
  }

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  // Thrown out of the search loops when a limit is reached; run() turns it into the status.
  struct LimitReached {
    SearchStatus status;
  };

  // Called before every expansion and evaluation. Reading the clock costs far less than either.
  void check_limits() {
    double t = elapsed();
    if (t > opt_.time_limit_seconds) throw LimitReached{SearchStatus::kOutOfTime};
    if (opt_.memory_limit_bytes && ++memory_checks_ % 1024 == 0 &&
        resident_bytes() > opt_.memory_limit_bytes) {
      throw LimitReached{SearchStatus::kOutOfMemory};
    }
    if (opt_.progress && t - last_report_ > 5.0) report(false);
  }

  void report(bool final) {
    last_report_ = elapsed();
    if (!opt_.progress) return;
    char line[256];
    std::snprintf(line, sizeof line,
                  "[t=%.2fs] %s%llu expanded, %llu evaluated, %llu generated, %zu states, best "
                  "h=%lld, g=%lld\n",
                  last_report_, final ? "search done: " : "",
                  static_cast<unsigned long long>(stats_.expanded),
                  static_cast<unsigned long long>(stats_.evaluated),
                  static_cast<unsigned long long>(stats_.generated), registry_.size(),
                  static_cast<long long>(best_h_), static_cast<long long>(best_h_g_));
    *opt_.progress << line;
    if (world_) {
      std::snprintf(line, sizeof line, "[t=%.2fs] plugins: %.2fs\n", last_report_,
                    world_->plugin_seconds());
      *opt_.progress << line;
    }
    *opt_.progress << std::flush;
  }

  void note_progress(int64_t h, int64_t g, const char* what) {
    double t = elapsed();
    if (!opt_.progress || t - last_report_ < 0.5) return;
    last_report_ = t;
    char line[256];
    std::snprintf(line, sizeof line, "[t=%.2fs] %s %lld (g=%lld), %llu expanded, %llu evaluated\n",
                  t, what, static_cast<long long>(h), static_cast<long long>(g),
                  static_cast<unsigned long long>(stats_.expanded),
                  static_cast<unsigned long long>(stats_.evaluated));
    *opt_.progress << line << std::flush;
  }

  // ---- eager best-first search ----
  struct Entry {
    int64_t key, tie;
    uint64_t seq;
    StateId id;
    int64_t g;
    bool operator>(const Entry& o) const {
      if (key != o.key) return key > o.key;
      if (tie != o.tie) return tie > o.tie;
      return seq > o.seq;
    }
  };

  SearchStatus eager() {
    bool greedy = opt_.algorithm == SearchAlgorithm::kEagerGreedy;
    int64_t w = opt_.algorithm == SearchAlgorithm::kWeightedAStar ? opt_.weight : 1;
    bool reopen = !greedy;
    auto key_of = [&](int64_t g, int64_t h) -> std::pair<int64_t, int64_t> {
      if (greedy) return {h, 0};
      return {g + w * h, h};
    };
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    uint64_t seq = 0;
    StateId init = initial_state();
    notify(kNoState, init, true);
    Node& n0 = node(init);
    n0.g = 0;
    n0.h = evaluate(init, nullptr);
    bool deferred = opt_.deferred_evaluation && opt_.algorithm == SearchAlgorithm::kAStar &&
                    !world_ && evaluator_->offers_successor_bounds();
    n0.rechecked = recheck_needless();
    stats_.initial_h = n0.h;
    if (n0.h == kInf) return SearchStatus::kUnsolvable;
    best_h_ = n0.h;
    auto k0 = key_of(0, n0.h);
    open.push({k0.first, k0.second, seq++, init, 0});
    int64_t current_f = -1;
    std::vector<uint32_t> ops;
    while (!open.empty()) {
      Entry e = open.top();
      open.pop();
      Node& n = node(e.id);
      if (n.closed || n.dead || e.g != n.g) continue;  // stale entry
      check_limits();
      bool raised = false;  // the key rises with h in every eager search: back to the open list
      if (!n.exact) {       // deferred: evaluated now
        n.exact = true;
        int64_t h1 = evaluate(e.id, nullptr);
        if (h1 == kInf) {
          n.dead = true;
          ++stats_.dead_ends;
          continue;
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
        int64_t h2 = recheck(e.id);
        if (h2 < n.h) ++stats_.recheck_lower;
        decide_recheck();
        if (h2 == kInf) {
          n.dead = true;
          ++stats_.dead_ends;
          continue;
        }
        if (h2 > n.h) {
          n.h = h2;
          raised = true;
          ++stats_.raised;
        }
      }
      if (raised) {
        if (deferred) {
          if (const LastEvaluation* fresh = fresh_bounds(e.id)) store_bounds(n, e.id, *fresh, ops);
        }
        auto k = key_of(n.g, n.h);
        open.push({k.first, k.second, seq++, e.id, n.g});
        continue;
      }
      if (!greedy && e.key > current_f) {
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
        if (greedy) note_progress(n.h, n.g, "best h =");
      }
      int64_t g = n.g;
      // Successor bounds: from an evaluation of this state that a heuristic still holds, or kept
      // when the state went back to the open list. Without them successors are evaluated.
      const LastEvaluation* fresh = deferred ? fresh_bounds(e.id) : nullptr;
      const StoredBounds* stored = deferred && n.bounds ? &stored_bounds_[n.bounds] : nullptr;
      if (fresh && stored) {  // the higher value gives the higher bounds
        if (stored->value > fresh->value) {
          fresh = nullptr;
        } else {
          stored = nullptr;
        }
      }
      if (deferred && !fresh && !stored) {  // reopened: one evaluation instead of one per child
        evaluate(e.id, nullptr);
        fresh = fresh_bounds(e.id);
      }
      bool bounded = fresh || stored;
      uint32_t next_loss = stored ? stored->begin : 0;
      applicable(e.id, ops);
      for (uint32_t op : ops) {
        int64_t bound = 0;
        if (fresh) {
          bound = fresh->value - fresh->heuristic->successor_loss(op);
        } else if (stored) {
          bound = stored->value;
          while (next_loss < stored->end && stored_losses_[next_loss].first < op) ++next_loss;
          if (next_loss < stored->end && stored_losses_[next_loss].first == op)
            bound -= stored_losses_[next_loss].second;
        }
        bound = std::max<int64_t>(bound, 0);
        for_each_successor(e.id, op, [&](StateId s, bool is_new, int64_t cost) {
          int64_t ng = g + cost;
          Node& m = node(s);
          if (m.dead) return;
          if (!m.closed) notify(e.id, s, is_new);
          if (!is_new) {
            if (ng >= m.g) return;
            if (m.closed) {
              if (!reopen) return;
              m.closed = false;
              ++stats_.reopened;
            }
          }
          m.g = ng;
          m.parent = e.id;
          m.op = op;
          if (bounded && (m.h < 0 || !m.exact)) {
            if (m.h < 0) ++stats_.deferred;
            m.h = std::max(m.h, bound);
            m.exact = false;
          } else if (m.h < 0) {
            m.h = evaluate(s, nullptr);
            if (m.h == kInf) {
              m.dead = true;
              ++stats_.dead_ends;
              return;
            }
            m.rechecked = recheck_needless();
          }
          auto k = key_of(ng, m.h);
          open.push({k.first, k.second, seq++, s, ng});
        });
      }
    }
    return SearchStatus::kUnsolvable;
  }

  // ---- lazy greedy best-first search ----
  struct LazyEntry {
    StateId parent;
    uint32_t op;
    uint32_t outcome = 0;  // with attachments: which of the operator's outcomes
  };

  // Open list for integer keys: one FIFO bucket per key, O(1) insertion and removal.
  class BucketList {
   public:
    bool empty() const { return size_ == 0; }
    void push(int64_t key, LazyEntry e) {
      size_t k = static_cast<size_t>(key);
      if (k >= buckets_.size()) buckets_.resize(k + 1);
      buckets_[k].items.push_back(e);
      if (k < min_) min_ = k;
      ++size_;
    }
    // Removes the first entry of the lowest key; `key` receives that key.
    LazyEntry pop(int64_t& key) {
      while (buckets_[min_].head == buckets_[min_].items.size()) ++min_;
      key = static_cast<int64_t>(min_);
      Bucket& b = buckets_[min_];
      LazyEntry e = b.items[b.head++];
      if (b.head == b.items.size()) {
        b.items.clear();
        b.head = 0;
      }
      --size_;
      return e;
    }

   private:
    struct Bucket {
      std::vector<LazyEntry> items;
      size_t head = 0;
    };
    std::vector<Bucket> buckets_;
    size_t min_ = 0, size_ = 0;
  };

  // Lists: for each heuristic k (0 = the primary) a list of all successors keyed by h_k, then,
  // with preferred operators, a list of preferred successors keyed by each h_k.
  SearchStatus lazy() {
    bool use_preferred = opt_.preferred_operators && heuristic_->provides_preferred();
    size_t nh = 1 + secondary_.size();
    std::vector<BucketList> lists(use_preferred ? 2 * nh : nh);
    std::vector<int64_t> priority(lists.size(), 0);
    std::vector<int64_t> hs(nh), best(nh, kInf);
    StateId init = initial_state();
    node(init).g = 0;
    notify(kNoState, init, true);
    StateId current = init;
    std::vector<uint32_t> ops, preferred, pref_applicable;
    bool first = true;
    while (true) {
      Node& n = node(current);
      if (!n.closed) {
        hs[0] = evaluate(current, use_preferred ? &preferred : nullptr);
        bool dead = hs[0] == kInf;
        for (size_t k = 1; k < nh && !dead; ++k) {
          hs[k] = secondary_[k - 1]->evaluate_state(current, heuristic_bits(current), nullptr);
          dead = hs[k] == kInf;
        }
        n.h = hs[0];
        if (first) {
          stats_.initial_h = hs[0];
          best_h_ = hs[0];
          first = false;
        }
        n.closed = true;
        if (dead) {
          n.dead = true;
          ++stats_.dead_ends;
        } else {
          if (is_goal(current)) {
            goal_state_ = current;
            return SearchStatus::kSolved;
          }
          ++stats_.expanded;
          bool progress = false;
          for (size_t k = 0; k < nh; ++k) {
            if (hs[k] < best[k]) {
              best[k] = hs[k];
              progress = true;
            }
          }
          if (hs[0] < best_h_) {
            best_h_ = hs[0];
            best_h_g_ = n.g;
            note_progress(hs[0], n.g, "best h =");
          }
          if (progress && use_preferred) {
            for (size_t k = nh; k < lists.size(); ++k) priority[k] -= opt_.boost;
          }
          applicable(current, ops);
          if (use_preferred) {
            std::sort(preferred.begin(), preferred.end());
            pref_applicable.clear();
            std::set_intersection(ops.begin(), ops.end(), preferred.begin(), preferred.end(),
                                  std::back_inserter(pref_applicable));
          }
          for (size_t k = 0; k < nh; ++k) {
            for (uint32_t op : ops) lists[k].push(hs[k], {current, op});
            if (use_preferred) {
              for (uint32_t op : pref_applicable) lists[nh + k].push(hs[k], {current, op});
            }
          }
        }
      }
      // Next (parent, operator) pair: the non-empty list with the lowest priority, first on ties.
      bool found = false;
      while (!found) {
        int pick = -1;
        for (size_t k = 0; k < lists.size(); ++k) {
          if (!lists[k].empty() && (pick < 0 || priority[k] < priority[pick]))
            pick = static_cast<int>(k);
        }
        if (pick < 0) return SearchStatus::kUnsolvable;
        int64_t key = 0;
        LazyEntry e = lists[pick].pop(key);
        ++priority[pick];
        int64_t parent_g = nodes_[e.parent].g;
        int64_t cost = task_.operators[e.op].cost;
        StateId s;
        bool is_new;
        if (world_) {
          // Outcomes are computed when the pair is taken; the first entry brings the others.
          compute_outcomes(e.parent, e.op);
          if (e.outcome == 0) {
            for (uint32_t k = 1; k < outcomes_.size(); ++k)
              lists[pick].push(key, {e.parent, e.op, k});
          }
          if (e.outcome >= outcomes_.size()) continue;
          WorldOutcome o = outcomes_[e.outcome];
          cost += o.cost;
          std::tie(s, is_new) = world_successor(e.parent, e.op, o);
        } else {
          std::tie(s, is_new) = successor(e.parent, e.op);
        }
        Node& m = node(s);
        if (!is_new && m.closed) continue;
        notify(e.parent, s, is_new);
        if (is_new) {
          m.g = parent_g + cost;
          m.parent = e.parent;
          m.op = e.op;
        }
        current = s;
        found = true;
      }
    }
  }

  const Task& task_;
  const std::vector<FactId>& relaxed_facts_;  // of the heuristics' task (planner/world.h)
  const SearchOptions& opt_;
  WorldModel* world_;  // null for a task without attachments
  std::unique_ptr<AttachedFacts> attached_;
  Refinement& refinement_;
  AxiomEvaluator axioms_;
  StateRegistry registry_;
  SuccessorGenerator successors_;
  std::unique_ptr<Heuristic> heuristic_;
  Heuristic* evaluator_ = nullptr;  // evaluates new states: heuristic_, or recheck_ alone
  LastEvaluation last_[2];
  std::vector<StoredBounds> stored_bounds_;
  std::vector<std::pair<uint32_t, int64_t>> stored_losses_;
  std::unique_ptr<Heuristic> recheck_;  // eager searches: asked again before expansion
  std::vector<std::unique_ptr<Heuristic>>
      secondary_;  // lazy greedy search: one more open list each
  std::vector<Node> nodes_;
  size_t sym_words_ = 0;
  std::vector<uint64_t> goal_pos_, goal_neg_, buffer_;
  std::vector<uint64_t> heuristic_buffer_;                         // heuristic_bits()
  std::unordered_map<WorldId, std::vector<FactId>> relaxed_true_;  // per world: relaxed atoms on
  std::vector<uint32_t> goal_attached_;                            // attached goal literals
  std::vector<WorldOutcome> outcomes_, scratch_;
  StateId goal_state_ = kNoState;
  SearchStatistics stats_;
  Clock::time_point start_;
  double last_report_ = 0;
  uint64_t memory_checks_ = 0;
  int64_t best_h_ = kInf, best_h_g_ = 0;
};

}  // namespace

std::string check_options(const SearchOptions& o) {
  std::vector<std::string> all{o.heuristic};
  all.insert(all.end(), o.secondary_heuristics.begin(), o.secondary_heuristics.end());
  if (!o.recheck_heuristic.empty()) all.push_back(o.recheck_heuristic);
  for (const std::string& h : all) {
    if (!heuristic_info(h))
      return "unknown heuristic '" + h + "' (known: " + heuristic_names() + ")";
  }
  if (!o.secondary_heuristics.empty() && o.algorithm != SearchAlgorithm::kLazyGreedy) {
    return "several heuristics (alternating open lists) are supported by lazy_gbfs only";
  }
  if (!o.recheck_heuristic.empty()) {
    if (o.algorithm == SearchAlgorithm::kLazyGreedy)
      return "a recheck heuristic is supported by the eager searches (astar, wastar, gbfs) only";
    if (heuristic_info(o.recheck_heuristic)->path_dependent)
      return o.recheck_heuristic + " depends on the path and cannot serve as a recheck heuristic";
  }
  if (o.algorithm == SearchAlgorithm::kWeightedAStar && o.weight < 1)
    return "the weight must be at least 1";
  if (o.algorithm == SearchAlgorithm::kAStar) {
    for (const std::string& h : {o.heuristic, o.recheck_heuristic}) {
      if (h.empty() || heuristic_info(h)->admissible) continue;
      return "A* guarantees optimal plans only with admissible heuristics (" +
             heuristic_names(true) + "); '" + h +
             "' is not admissible: use wastar or gbfs/lazy_gbfs for satisficing search";
    }
    if (o.heuristic_cost_type != CostType::kNormal)
      return "A* needs the heuristic to use the task's own costs";
  }
  if (!(o.time_limit_seconds > 0)) return "the time limit must be positive";
  return {};
}

void SearchStatistics::add_round(const SearchStatistics& r) {
  expanded += r.expanded;
  evaluated += r.evaluated;
  generated += r.generated;
  reopened += r.reopened;
  dead_ends += r.dead_ends;
  rechecked += r.rechecked;
  raised += r.raised;
  recheck_lower += r.recheck_lower;
  recheck_skipped += r.recheck_skipped;
  deferred += r.deferred;
  deferred_raised += r.deferred_raised;
  rejected_transitions += r.rejected_transitions;
  expanded_until_last_jump = r.expanded_until_last_jump;
  recheck_choice = r.recheck_choice;
  recheck_choice_expanded = r.recheck_choice_expanded;
  search_seconds = r.search_seconds;
  states = std::max(states, r.states);
}

SearchResult search(const Task& task, const SearchOptions& options) {
  Clock::time_point start = Clock::now();
  Refinement refinement;
  if (!task.has_attachments() && !options.force_world_path) {
    static const std::vector<FactId> kNone;
    return Engine(task, task, kNone, options, refinement, start).run();
  }
  if (!options.world) {
    throw std::invalid_argument("the task has semantic attachments but no world model was given");
  }
  const HeuristicProjection projection = heuristic_projection(task, *options.world);
  SearchStatistics total;
  std::vector<std::string> rejections;
  for (uint64_t round = 1;; ++round) {
    refinement.asked.clear();
    SearchResult r =
        Engine(task, projection.task, projection.relaxed_facts, options, refinement, start).run();
    if (round == 1) {
      total = r.stats;
    } else {
      total.add_round(r.stats);
    }
    total.searches = round;
    total.known_rejections = refinement.known;
    total.asked_rejections = refinement.asked_count;
    bool accepted = true;
    const size_t rejected_before = rejections.size();
    if (r.status == SearchStatus::kSolved) {
      for (size_t i = 0; i < r.plan.size(); ++i) {
        const Operator& op = task.operators[r.plan[i]];
        std::string why;
        if (!options.world->accepts(op.action, op.args, r.worlds[i], r.worlds[i + 1], why)) {
          refinement.forbidden.insert({r.plan[i], r.worlds[i], r.worlds[i + 1]});
          rejections.push_back("step " + std::to_string(i + 1) + " " +
                               task.operator_name(r.plan[i]) + ", the outcome of step cost " +
                               std::to_string(r.step_costs[i]) + " into world #" +
                               std::to_string(r.worlds[i + 1]) + ": " + why);
          ++total.rejected_transitions;
          accepted = false;
        }
      }
      if (!accepted)
        refinement.ask_world = options.learn_rejections && options.world->knows_rejections();
      if (!accepted && options.progress) {
        char t[32];
        std::snprintf(t, sizeof t, "[t=%.2fs] ",
                      std::chrono::duration<double>(Clock::now() - start).count());
        *options.progress << t << "transition check rejected " << rejections.size()
                          << " step(s) so far";
        if (refinement.known > 0)
          *options.progress << ", " << refinement.known << " more left out as known rejections";
        *options.progress << "; searching again (round " << round + 1 << ")\n";
        // What this round's plan ran into (the first few), so that a user sees why.
        for (size_t i = rejected_before; i < rejections.size() && i < rejected_before + 2; ++i)
          *options.progress << "  rejected: " << rejections[i] << "\n";
        *options.progress << std::flush;
      }
    }
    // Accepted: what its steps cost beyond their outcomes' costs (motions longer than the
    // steps' estimates), asked once per transition. An optimal search looks again when a step
    // grew dearer (costs only rise, and the heuristics do not see them, so they stay
    // admissible); the others report the plan at its full cost.
    if (accepted && r.status == SearchStatus::kSolved && options.world->has_extra_costs()) {
      uint64_t raised_now = 0;
      // Asked now (a transition the plan takes twice counts twice); those known before are in
      // the plan's costs already.
      std::unordered_map<Transition, int64_t, TransitionHash> fresh;
      for (size_t i = 0; i < r.plan.size(); ++i) {
        const Transition t{r.plan[i], r.worlds[i], r.worlds[i + 1]};
        if (refinement.extra.count(t)) continue;
        auto [it, is_new] = fresh.emplace(t, 0);
        if (is_new) {
          const Operator& op = task.operators[r.plan[i]];
          it->second = options.world->extra_cost(op.action, op.args, r.worlds[i], r.worlds[i + 1]);
          if (it->second > 0) ++raised_now;
        }
        r.step_costs[i] += it->second;
        r.cost += it->second;
      }
      refinement.extra.insert(fresh.begin(), fresh.end());
      refinement.raised += raised_now;
      total.costed_transitions = refinement.extra.size();
      total.raised_transitions = refinement.raised;
      if (raised_now > 0 && options.algorithm == SearchAlgorithm::kAStar) {
        accepted = false;
        if (options.progress) {
          char t[32];
          std::snprintf(t, sizeof t, "[t=%.2fs] ",
                        std::chrono::duration<double>(Clock::now() - start).count());
          *options.progress << t << raised_now
                            << " step(s) of the plan cost more than their outcomes said; "
                               "searching again with those costs (round "
                            << round + 1 << ")\n"
                            << std::flush;
        }
      }
    }
    if (accepted) {
      r.stats = total;
      r.rejections = std::move(rejections);
      return r;
    }
  }
}

}  // namespace betty::planner
