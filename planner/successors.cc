#include "planner/successors.h"

#include <algorithm>
#include <cstring>

namespace betty::planner {

SuccessorGenerator::SuccessorGenerator(const Task& task) : words_((task.num_facts() + 63) / 64) {
  if (words_ == 0) words_ = 1;
  std::vector<uint32_t> occurrences(task.num_facts(), 0);
  for (const Operator& o : task.operators) {
    for (FactId f : o.pre_pos) ++occurrences[f];
  }
  watchers_.assign(task.num_facts(), {});
  for (uint32_t id = 0; id < task.operators.size(); ++id) {
    const Operator& o = task.operators[id];
    Op op;
    op.pre_begin = static_cast<uint32_t>(conds_.size());
    conds_.insert(conds_.end(), o.pre_pos.begin(), o.pre_pos.end());
    op.pre_end = op.neg_begin = static_cast<uint32_t>(conds_.size());
    conds_.insert(conds_.end(), o.pre_neg.begin(), o.pre_neg.end());
    op.neg_end = static_cast<uint32_t>(conds_.size());
    op.eff_begin = static_cast<uint32_t>(effects_.size());
    for (const Effect& e : o.effects) {
      Eff x;
      x.cond_begin = static_cast<uint32_t>(conds_.size());
      conds_.insert(conds_.end(), e.cond_pos.begin(), e.cond_pos.end());
      x.cond_pos_end = static_cast<uint32_t>(conds_.size());
      conds_.insert(conds_.end(), e.cond_neg.begin(), e.cond_neg.end());
      x.cond_end = static_cast<uint32_t>(conds_.size());
      x.fact = e.fact;
      x.add = e.add;
      effects_.push_back(x);
    }
    op.eff_end = static_cast<uint32_t>(effects_.size());
    ops_.push_back(op);
    if (o.pre_pos.empty()) {
      unconditioned_.push_back(id);
    } else {
      FactId best = *std::min_element(o.pre_pos.begin(), o.pre_pos.end(), [&](FactId a, FactId b) {
        return occurrences[a] < occurrences[b];
      });
      watchers_[best].push_back(id);
    }
  }
}

bool SuccessorGenerator::is_applicable(uint32_t id, const uint64_t* bits) const {
  const Op& op = ops_[id];
  return holds(bits, op.pre_begin, op.pre_end, op.neg_end);
}

void SuccessorGenerator::applicable(const uint64_t* bits, std::vector<uint32_t>& out) const {
  out.clear();
  for (uint32_t id : unconditioned_) {
    if (is_applicable(id, bits)) out.push_back(id);
  }
  for (size_t w = 0; w < words_; ++w) {
    uint64_t word = bits[w];
    while (word) {
      FactId f = static_cast<FactId>(w * 64 + __builtin_ctzll(word));
      word &= word - 1;
      for (uint32_t id : watchers_[f]) {
        if (is_applicable(id, bits)) out.push_back(id);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

void SuccessorGenerator::apply(uint32_t id, const uint64_t* bits, uint64_t* out) const {
  std::memcpy(out, bits, words_ * 8);
  const Op& op = ops_[id];
  // Conditions read `bits`, which stays unchanged; deletes first, then adds.
  for (uint32_t i = op.eff_begin; i < op.eff_end; ++i) {
    const Eff& e = effects_[i];
    if (!e.add && holds(bits, e.cond_begin, e.cond_pos_end, e.cond_end)) clear_bit(out, e.fact);
  }
  for (uint32_t i = op.eff_begin; i < op.eff_end; ++i) {
    const Eff& e = effects_[i];
    if (e.add && holds(bits, e.cond_begin, e.cond_pos_end, e.cond_end)) set_bit(out, e.fact);
  }
}

}  // namespace betty::planner
