// The Datalog engine of relaxed reachability (planner/grounding/datalog.h).
#include "planner/grounding/datalog.h"

namespace betty::planner::grounding {

std::vector<int> join_plan(const Rule& r, int first) {
  std::vector<char> bound(r.num_vars, 0);
  auto bind_atom = [&](const DAtom& a) {
    for (DTerm t : a.args) {
      if (t >= 0) bound[t] = 1;
    }
  };
  std::vector<int> rest;
  if (first >= 0) bind_atom(r.body[first]);
  for (int i = 0; i < static_cast<int>(r.body.size()); ++i) {
    if (i != first) rest.push_back(i);
  }
  std::vector<int> plan;
  while (!rest.empty()) {
    int best = -1, best_bound = -1, best_free = 1 << 30;
    for (size_t k = 0; k < rest.size(); ++k) {
      const DAtom& a = r.body[rest[k]];
      int nb = 0, nf = 0;
      for (DTerm t : a.args) {
        if (t < 0 || bound[t]) {
          ++nb;
        } else {
          ++nf;
        }
      }
      bool all = nf == 0;
      int score = all ? 1000 : nb;
      if (score > best_bound || (score == best_bound && nf < best_free)) {
        best = static_cast<int>(k);
        best_bound = score;
        best_free = nf;
      }
    }
    plan.push_back(rest[best]);
    bind_atom(r.body[rest[best]]);
    rest.erase(rest.begin() + best);
  }
  return plan;
}

void Datalog::add_rule(Rule r) {
  int id = static_cast<int>(rules_.size());
  for (int i = 0; i < static_cast<int>(r.body.size()); ++i) {
    r.plans.push_back(join_plan(r, i));
    triggers_[r.body[i].pred].emplace_back(id, i);
  }
  rules_.push_back(std::move(r));
}

void Datalog::add_fact(int pred, const std::vector<int32_t>& args) {
  scratch_.clear();
  scratch_.push_back(pred);
  scratch_.insert(scratch_.end(), args.begin(), args.end());
  facts_.insert(scratch_.data(), static_cast<uint32_t>(scratch_.size()));
}

void Datalog::run() {
  std::vector<int32_t> bind;
  for (size_t r = 0; r < rules_.size(); ++r) {
    if (rules_[r].body.empty()) {
      bind.assign(rules_[r].num_vars, -1);
      emit(rules_[r], bind);
    }
  }
  while (processed_ < facts_.size()) {
    uint32_t f = static_cast<uint32_t>(processed_++);
    const int32_t* t = facts_.get(f);
    uint32_t len = facts_.length(f);
    int pred = t[0];
    by_pred_[pred].push_back(f);
    for (uint32_t pos = 1; pos < len; ++pos) index_[key(pred, pos - 1, t[pos])].push_back(f);
    for (auto [ri, bi] : triggers_[pred]) {
      const Rule& r = rules_[ri];
      bind.assign(r.num_vars, -1);
      if (!unify(r.body[bi], facts_.get(f), bind, nullptr)) continue;
      join(r, r.plans[bi], 0, bind);
    }
  }
}

bool Datalog::unify(const DAtom& a, const int32_t* fact, std::vector<int32_t>& bind,
                    std::vector<int>* trail) {
  for (size_t i = 0; i < a.args.size(); ++i) {
    DTerm t = a.args[i];
    int32_t v = fact[i + 1];
    if (t < 0) {
      if (term_object(t) != v) return false;
    } else if (bind[t] < 0) {
      bind[t] = v;
      if (trail) trail->push_back(t);
    } else if (bind[t] != v) {
      return false;
    }
  }
  return true;
}

void Datalog::emit(const Rule& r, const std::vector<int32_t>& bind) {
  auto value = [&](DTerm t) { return t < 0 ? term_object(t) : bind[t]; };
  for (auto [a, b] : r.neq) {
    if (value(a) == value(b)) return;
  }
  head_.clear();
  head_.push_back(r.head.pred);
  for (DTerm t : r.head.args) head_.push_back(value(t));
  facts_.insert(head_.data(), static_cast<uint32_t>(head_.size()));
}

void Datalog::join(const Rule& r, const std::vector<int>& plan, size_t k,
                   std::vector<int32_t>& bind) {
  if (k == plan.size()) {
    emit(r, bind);
    return;
  }
  const DAtom& a = r.body[plan[k]];
  const std::vector<uint32_t>* best = nullptr;
  bool all_bound = true;
  for (size_t i = 0; i < a.args.size(); ++i) {
    DTerm t = a.args[i];
    int32_t v = t < 0 ? term_object(t) : bind[t];
    if (v < 0) {
      all_bound = false;
      continue;
    }
    auto it = index_.find(key(a.pred, static_cast<uint32_t>(i), v));
    if (it == index_.end()) return;  // no processed fact has that argument
    if (!best || it->second.size() < best->size()) best = &it->second;
  }
  if (all_bound) {
    probe_.clear();
    probe_.push_back(a.pred);
    for (DTerm t : a.args) probe_.push_back(t < 0 ? term_object(t) : bind[t]);
    int64_t id = facts_.find(probe_);
    if (id >= 0 && static_cast<size_t>(id) < processed_) join(r, plan, k + 1, bind);
    return;
  }
  const std::vector<uint32_t>& candidates = best ? *best : by_pred_[a.pred];
  size_t n = candidates.size();
  size_t mark = trail_.size();
  for (size_t c = 0; c < n; ++c) {
    if (unify(a, facts_.get(candidates[c]), bind, &trail_)) join(r, plan, k + 1, bind);
    for (size_t i = mark; i < trail_.size(); ++i) bind[trail_[i]] = -1;
    trail_.resize(mark);
  }
}

}  // namespace betty::planner::grounding
