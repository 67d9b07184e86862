#include "planner/state.h"

#include <algorithm>
#include <cstring>
#include <iterator>

namespace betty::planner {

AxiomEvaluator::AxiomEvaluator(const Task& task) {
  size_t words = (task.num_state_facts() + 63) / 64;
  derived_mask_.assign(words, 0);
  for (size_t f = 0; f < task.num_state_facts(); ++f) {
    if (task.facts[f].derived) set_bit(derived_mask_.data(), static_cast<FactId>(f));
  }
  triggers_.assign(task.num_facts(), {});
  stratum_begin_.assign(task.num_strata + 1, 0);
  for (const Axiom& a : task.axioms) {
    Ax ax;
    ax.head = a.head;
    ax.att_begin = static_cast<uint32_t>(attached_.size());
    for (FactId f : a.body_pos) {
      if (task.is_attached(f)) attached_.push_back(f);
    }
    for (FactId f : a.body_neg) {
      if (task.is_attached(f)) attached_.push_back(f | AttachedFacts::kNegated);
    }
    ax.att_end = static_cast<uint32_t>(attached_.size());
    auto symbolic = [&](FactId f) { return !task.is_attached(f); };
    ax.pos_begin = static_cast<uint32_t>(body_.size());
    std::copy_if(a.body_pos.begin(), a.body_pos.end(), std::back_inserter(body_), symbolic);
    ax.pos_end = ax.neg_begin = static_cast<uint32_t>(body_.size());
    std::copy_if(a.body_neg.begin(), a.body_neg.end(), std::back_inserter(body_), symbolic);
    ax.neg_end = static_cast<uint32_t>(body_.size());
    uint32_t id = static_cast<uint32_t>(axioms_.size());
    for (uint32_t j = ax.pos_begin; j < ax.pos_end; ++j) triggers_[body_[j]].push_back(id);
    axioms_.push_back(ax);
    ++stratum_begin_[a.stratum + 1];
  }
  for (size_t k = 1; k < stratum_begin_.size(); ++k) stratum_begin_[k] += stratum_begin_[k - 1];
  counter_.assign(axioms_.size(), 0);
}

bool AxiomEvaluator::fires(const Ax& ax, AttachedFacts* attached) const {
  if (ax.att_begin == ax.att_end) return true;
  if (!attached) return false;
  for (uint32_t j = ax.att_begin; j < ax.att_end; ++j) {
    if (!attached->holds_literal(attached_[j])) return false;
  }
  return true;
}

void AxiomEvaluator::evaluate(uint64_t* bits, AttachedFacts* attached) {
  if (axioms_.empty()) return;
  for (size_t w = 0; w < derived_mask_.size(); ++w) bits[w] &= ~derived_mask_[w];
  size_t strata = stratum_begin_.size() - 1;
  for (size_t k = 0; k < strata; ++k) {
    uint32_t begin = stratum_begin_[k], end = stratum_begin_[k + 1];
    queue_.clear();
    for (uint32_t i = begin; i < end; ++i) {
      const Ax& ax = axioms_[i];
      bool blocked = false;
      for (uint32_t j = ax.neg_begin; j < ax.neg_end; ++j) {
        if (test_bit(bits, body_[j])) {
          blocked = true;
          break;
        }
      }
      if (blocked) {
        counter_[i] = -1;  // never fires in this state
        continue;
      }
      int32_t missing = 0;
      for (uint32_t j = ax.pos_begin; j < ax.pos_end; ++j)
        missing += test_bit(bits, body_[j]) ? 0 : 1;
      counter_[i] = missing;
      if (missing == 0 && fires(ax, attached)) queue_.push_back(ax.head);
    }
    while (!queue_.empty()) {
      FactId f = queue_.back();
      queue_.pop_back();
      if (test_bit(bits, f)) continue;
      set_bit(bits, f);
      for (uint32_t a : triggers_[f]) {
        if (a < begin || a >= end || counter_[a] <= 0) continue;
        if (--counter_[a] == 0 && fires(axioms_[a], attached)) queue_.push_back(axioms_[a].head);
      }
    }
  }
}

StateRegistry::StateRegistry(const Task& task, size_t extra_words)
    : task_(task), words_((task.num_state_facts() + 63) / 64), extra_words_(extra_words) {
  if (words_ == 0) words_ = 1;
  words_ += extra_words_;
  table_.assign(1 << 12, kNoState);
}

uint64_t StateRegistry::hash(const uint64_t* bits) const {
  uint64_t h = 0x243f6a8885a308d3ull;
  for (size_t i = 0; i < words_; ++i) {
    h ^= bits[i] + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return h;
}

void StateRegistry::grow() {
  std::vector<uint32_t> t(table_.size() * 2, kNoState);
  size_t mask = t.size() - 1;
  for (StateId id = 0; id < count_; ++id) {
    size_t i = hash(bits(id)) & mask;
    while (t[i] != kNoState) i = (i + 1) & mask;
    t[i] = id;
  }
  table_.swap(t);
}

std::pair<StateId, bool> StateRegistry::insert(const uint64_t* b) {
  if ((count_ + 1) * 2 > table_.size()) grow();
  size_t mask = table_.size() - 1;
  for (size_t i = hash(b) & mask;; i = (i + 1) & mask) {
    StateId id = table_[i];
    if (id == kNoState) {
      id = static_cast<StateId>(count_++);
      data_.insert(data_.end(), b, b + words_);
      table_[i] = id;
      return {id, true};
    }
    if (std::memcmp(bits(id), b, words_ * 8) == 0) return {id, false};
  }
}

std::vector<uint64_t> StateRegistry::initial_bits(AxiomEvaluator& axioms,
                                                  AttachedFacts* attached) const {
  std::vector<uint64_t> b(words_, 0);
  for (FactId f : task_.init) set_bit(b.data(), f);
  axioms.evaluate(b.data(), attached);
  return b;
}

}  // namespace betty::planner
