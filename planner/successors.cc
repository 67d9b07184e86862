#include "planner/successors.h"

#include <algorithm>
#include <cstring>

namespace betty::planner {

SuccessorGenerator::SuccessorGenerator(const Task& task)
    : words_((task.num_state_facts() + 63) / 64) {
  if (words_ == 0) words_ = 1;
  std::vector<uint32_t> occurrences(task.num_facts(), 0);
  for (const Operator& o : task.operators) {
    for (FactId f : o.pre_pos) ++occurrences[f];
  }
  // Symbolic literals go to conds_, attached ones to attached_conds_.
  auto split = [&](const std::vector<FactId>& pos, const std::vector<FactId>& neg, uint32_t& begin,
                   uint32_t& pos_end, uint32_t& end, uint32_t& att_begin, uint32_t& att_end) {
    att_begin = static_cast<uint32_t>(attached_conds_.size());
    begin = static_cast<uint32_t>(conds_.size());
    for (FactId f : pos) {
      if (task.is_attached(f)) {
        attached_conds_.push_back(f);
      } else {
        conds_.push_back(f);
      }
    }
    pos_end = static_cast<uint32_t>(conds_.size());
    for (FactId f : neg) {
      if (task.is_attached(f)) {
        attached_conds_.push_back(f | AttachedFacts::kNegated);
      } else {
        conds_.push_back(f);
      }
    }
    end = static_cast<uint32_t>(conds_.size());
    att_end = static_cast<uint32_t>(attached_conds_.size());
  };
  watchers_.assign(task.num_state_facts(), {});
  for (uint32_t id = 0; id < task.operators.size(); ++id) {
    const Operator& o = task.operators[id];
    Op op;
    split(o.pre_pos, o.pre_neg, op.pre_begin, op.pre_end, op.neg_end, op.att_begin, op.att_end);
    op.neg_begin = op.pre_end;
    op.eff_begin = static_cast<uint32_t>(effects_.size());
    for (const Effect& e : o.effects) {
      Eff x;
      split(e.cond_pos, e.cond_neg, x.cond_begin, x.cond_pos_end, x.cond_end, x.att_begin,
            x.att_end);
      x.fact = e.fact;
      x.add = e.add;
      effects_.push_back(x);
    }
    op.eff_end = static_cast<uint32_t>(effects_.size());
    ops_.push_back(op);
    if (op.pre_begin == op.pre_end) {
      unconditioned_.push_back(id);
    } else {
      FactId best =
          *std::min_element(conds_.begin() + op.pre_begin, conds_.begin() + op.pre_end,
                            [&](FactId a, FactId b) { return occurrences[a] < occurrences[b]; });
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

bool SuccessorGenerator::effect_fires(const Eff& e, const uint64_t* bits,
                                      AttachedFacts* attached) const {
  if (!holds(bits, e.cond_begin, e.cond_pos_end, e.cond_end)) return false;
  for (uint32_t i = e.att_begin; i < e.att_end; ++i) {
    if (!attached || !attached->holds_literal(attached_conds_[i])) return false;
  }
  return true;
}

void SuccessorGenerator::apply(uint32_t id, const uint64_t* bits, uint64_t* out,
                               AttachedFacts* attached) const {
  std::memcpy(out, bits, words_ * 8);
  const Op& op = ops_[id];
  // Conditions read `bits`, which stays unchanged; deletes first, then adds.
  for (uint32_t i = op.eff_begin; i < op.eff_end; ++i) {
    const Eff& e = effects_[i];
    if (!e.add && effect_fires(e, bits, attached)) clear_bit(out, e.fact);
  }
  for (uint32_t i = op.eff_begin; i < op.eff_end; ++i) {
    const Eff& e = effects_[i];
    if (e.add && effect_fires(e, bits, attached)) set_bit(out, e.fact);
  }
}

}  // namespace betty::planner
