#include "planner/search/engine.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <ostream>

#include "planner/pair_reachability.h"
#include "planner/search/dead_end.h"

namespace betty::planner {

namespace {

size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<size_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace

SearchEngine::SearchEngine(const SearchSetup& setup)
    : task_(setup.task),
      opt_(setup.options),
      world_(task_.has_attachments() || opt_.force_world_path ? opt_.world : nullptr),
      heuristic_(make_heuristic(opt_.heuristic, setup.heuristic_task, opt_.heuristic_cost_type)),
      relaxed_facts_(setup.relaxed_facts),
      heuristic_task_(setup.heuristic_task),
      attached_(world_ ? std::make_unique<AttachedFacts>(task_, *world_) : nullptr),
      refinement_(setup.refinement),
      axioms_(task_),
      registry_(task_, world_ ? 1 : 0),
      successors_(task_),
      start_(setup.start) {
  evaluator_ = heuristic_.get();
  if (heuristic_->info().path_dependent) path_dependent_.push_back(heuristic_.get());
  sym_words_ = registry_.symbolic_words();
  for (const auto& op : task_.operators)
    uniform_costs_ = uniform_costs_ && op.cost == task_.operators.front().cost;
  goal_pos_.assign(sym_words_, 0);
  goal_neg_.assign(sym_words_, 0);
  for (FactId f : task_.goal_pos) {
    if (task_.is_attached(f)) {
      goal_attached_.push_back(f);
    } else {
      set_bit(goal_pos_.data(), f);
    }
  }
  for (FactId f : task_.goal_neg) {
    if (task_.is_attached(f)) {
      goal_attached_.push_back(f | AttachedFacts::kNegated);
    } else {
      set_bit(goal_neg_.data(), f);
    }
  }
  buffer_.assign(registry_.words(), 0);
  if (!relaxed_facts_.empty())
    heuristic_buffer_.assign((setup.heuristic_task.num_facts() + 63) / 64, 0);
}

SearchResult SearchEngine::run() {
  SearchResult r;
  try {
    if (task_.goal_unreachable || opt_.cost_bound <= 0) {  // no plan costs less than 0
      r.status = SearchStatus::kUnsolvable;
    } else {
      r.status = search();
      // Without reopening, a state closed on a path the bound later cut short may lie on a
      // cheaper plan: the space under a cost bound is then not known exhausted.
      if (r.status == SearchStatus::kUnsolvable && !reopens_ && opt_.cost_bound != kNoCostBound)
        r.status = SearchStatus::kUnsolvedIncomplete;
    }
  } catch (const LimitReached& limit) {
    r.status = limit.status;
  } catch (const std::bad_alloc&) {
    r.status = SearchStatus::kOutOfMemory;
  }
  stats_.search_seconds = elapsed();
  stats_.states = registry_.size();
  stats_.state_bytes = registry_.stored_words() * 8;
  stats_.unpacked_state_bytes = registry_.words() * 8;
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
  if (r.status == SearchStatus::kUnsolvable && stats_.expanded == 0 && initial_ != kNoState &&
      node(initial_).dead)
    r.dead_end = explain_dead_end(heuristic_task_, heuristic_bits(initial_), relaxed_facts_);
  r.stats = stats_;
  if (opt_.progress) report(true);
  return r;
}

StateId SearchEngine::initial_state() {
  std::vector<uint64_t> b;
  if (world_) {
    WorldId w0 = world_->initial_world();
    attached_->set_world(w0);
    b = registry_.initial_bits(axioms_, attached_.get());
    b[sym_words_] = w0;
  } else {
    b = registry_.initial_bits(axioms_);
  }
  initial_ = registry_.insert(b.data()).first;
  return initial_;
}

void SearchEngine::compute_outcomes(StateId parent, uint32_t op) {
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

std::pair<StateId, bool> SearchEngine::world_successor(StateId parent, uint32_t op,
                                                       const WorldOutcome& o) {
  attached_->set_world(world_of(parent));  // effect conditions read the world before the step
  successors_.apply(op, registry_.bits(parent), buffer_.data(), attached_.get());
  buffer_[sym_words_] = o.world;
  attached_->set_world(o.world);
  axioms_.evaluate(buffer_.data(), attached_.get());
  ++stats_.generated;
  return registry_.insert(buffer_.data());
}

const uint64_t* SearchEngine::relaxed_heuristic_bits(StateId id) {
  const uint64_t* bits = registry_.bits(id);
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

int64_t SearchEngine::step_cost(uint32_t op, WorldId from, WorldId to) {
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

void SearchEngine::notify(StateId parent, StateId child, bool first_time) {
  if (path_dependent_.empty()) return;
  const uint64_t* bits = heuristic_bits(child);
  for (Heuristic* h : path_dependent_) {
    if (parent == kNoState) {
      h->notify_initial(child, bits);
    } else {
      h->notify_transition(parent, child, bits, first_time);
    }
  }
}

std::vector<uint32_t> SearchEngine::extract_plan(StateId goal, std::vector<StateId>& path) {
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

void SearchEngine::check_other_limits(double t) {
  if (!pairs_checked_ && opt_.pair_check_after_seconds >= 0 && t >= opt_.pair_check_after_seconds) {
    pairs_checked_ = true;
    if (goal_pairs(task_) == PairVerdict::kUnreachable) {
      stats_.goal_pairs_unreachable = true;
      if (opt_.progress) {
        char line[160];
        std::snprintf(line, sizeof line,
                      "[t=%.2fs] pairwise reachability: two goal facts can never hold together; "
                      "the task is unsolvable\n",
                      t);
        *opt_.progress << line << std::flush;
      }
      throw LimitReached{SearchStatus::kUnsolvable};
    }
  }
  if (opt_.memory_limit_bytes && ++memory_checks_ % 1024 == 0 &&
      resident_bytes() > opt_.memory_limit_bytes) {
    throw LimitReached{SearchStatus::kOutOfMemory};
  }
  if (opt_.progress && t - last_report_ > 5.0) report(false);
}

void SearchEngine::report(bool final) {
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

void SearchEngine::note_progress(int64_t h, int64_t g, const char* what) {
  double t = elapsed();
  if (!opt_.progress || t - last_report_ < 0.5) return;
  last_report_ = t;
  char line[256];
  std::snprintf(line, sizeof line, "[t=%.2fs] %s %lld (g=%lld), %llu expanded, %llu evaluated\n", t,
                what, static_cast<long long>(h), static_cast<long long>(g),
                static_cast<unsigned long long>(stats_.expanded),
                static_cast<unsigned long long>(stats_.evaluated));
  *opt_.progress << line << std::flush;
}

}  // namespace betty::planner
