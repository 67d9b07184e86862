#include "planner/state.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <iterator>
#include <stdexcept>

#include "planner/invariants.h"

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

StatePacker::StatePacker(const Task& task) {
  const size_t n = task.num_state_facts();
  unpacked_words_ = (n + 63) / 64;
  code_.resize(n);
  auto make_identity = [&] {
    fields_.clear();
    value_fact_.clear();
    for (FactId f = 0; f < n; ++f) code_[f] = Code{f / 64, static_cast<uint8_t>(f % 64), 1, 1};
    single_mask_.assign(unpacked_words_, ~uint64_t{0});
    single_fact_.resize(unpacked_words_ * 64, 0);
    for (FactId f = 0; f < n; ++f) single_fact_[f] = f;
    packed_words_ = unpacked_words_;
    packed_bits_ = n;
  };
  std::vector<std::vector<FactId>> vars = choose_variables(task);
  if (vars.empty()) {
    make_identity();
    return;
  }
  // Widest first, each into the first word with room (first-fit decreasing); the one-bit facts
  // last, into the gaps and then new words.
  std::vector<uint8_t> width(vars.size());
  for (size_t v = 0; v < vars.size(); ++v)
    width[v] = static_cast<uint8_t>(std::bit_width(vars[v].size()));
  std::vector<size_t> order(vars.size());
  for (size_t v = 0; v < order.size(); ++v) order[v] = v;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return width[a] > width[b]; });
  std::vector<uint32_t> used;  // bits used per word
  auto place = [&](uint8_t w) {
    size_t word = 0;
    while (word < used.size() && used[word] + w > 64) ++word;
    if (word == used.size()) used.push_back(0);
    const uint32_t shift = used[word];
    used[word] += w;
    packed_bits_ += w;
    return std::pair<uint32_t, uint8_t>(static_cast<uint32_t>(word), static_cast<uint8_t>(shift));
  };
  std::vector<char> in_var(n, 0);
  for (size_t v : order) {
    auto [word, shift] = place(width[v]);
    fields_.push_back(Field{word, shift, width[v], static_cast<uint32_t>(value_fact_.size())});
    for (size_t i = 0; i < vars[v].size(); ++i) {
      const FactId f = vars[v][i];
      code_[f] = Code{word, shift, width[v], static_cast<uint32_t>(i + 1)};
      value_fact_.push_back(f);
      in_var[f] = 1;
    }
  }
  std::vector<std::pair<FactId, std::pair<uint32_t, uint8_t>>> singles;
  for (FactId f = 0; f < n; ++f) {
    if (in_var[f]) continue;
    auto [word, shift] = place(1);
    code_[f] = Code{word, shift, 1, 1};
    singles.push_back({f, {word, shift}});
  }
  packed_words_ = std::max<size_t>(1, used.size());
  if (packed_words_ >= unpacked_words_) {  // packing would save nothing
    make_identity();
    return;
  }
  single_mask_.assign(packed_words_, 0);
  single_fact_.assign(packed_words_ * 64, 0);
  for (auto& [f, at] : singles) {
    single_mask_[at.first] |= uint64_t{1} << at.second;
    single_fact_[at.first * 64 + at.second] = f;
  }
}

void StatePacker::pack(const uint64_t* bits, uint64_t* out) const {
  std::fill(out, out + packed_words_, 0);
  const size_t n = code_.size();
  for (size_t w = 0; w < unpacked_words_; ++w) {
    for (uint64_t x = bits[w]; x; x &= x - 1) {
      const size_t f = w * 64 + std::countr_zero(x);
      if (f >= n) break;
      const Code& c = code_[f];
      if (c.width > 1 && (out[c.word] >> c.shift) & ((uint64_t{1} << c.width) - 1))
        throw std::logic_error("state packing: two facts of one mutex group hold together");
      out[c.word] |= uint64_t{c.value} << c.shift;
    }
  }
}

void StatePacker::unpack(const uint64_t* in, uint64_t* bits) const {
  if (fields_.empty()) {
    std::copy(in, in + unpacked_words_, bits);
    return;
  }
  std::fill(bits, bits + unpacked_words_, 0);
  for (const Field& f : fields_) {
    const uint64_t v = (in[f.word] >> f.shift) & ((uint64_t{1} << f.width) - 1);
    if (v) set_bit(bits, value_fact_[f.first + v - 1]);
  }
  for (size_t w = 0; w < packed_words_; ++w) {
    for (uint64_t x = in[w] & single_mask_[w]; x; x &= x - 1)
      set_bit(bits, single_fact_[w * 64 + std::countr_zero(x)]);
  }
}

StateRegistry::StateRegistry(const Task& task, size_t extra_words)
    : task_(task),
      packer_(task),
      words_(std::max<size_t>(1, packer_.unpacked_words()) + extra_words),
      extra_words_(extra_words),
      stride_(packer_.packed_words() + extra_words) {
  if (packer_.identity()) stride_ = words_;
  table_.assign(1 << 12, kNoState);
  scratch_.assign(stride_, 0);
  if (!packer_.identity()) cache_.assign(kCacheSlots * words_, 0);
}

uint64_t StateRegistry::hash(const uint64_t* stored) const {
  uint64_t h = 0x243f6a8885a308d3ull;
  for (size_t i = 0; i < stride_; ++i) {
    h ^= stored[i] + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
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
    size_t i = hash(stored(id)) & mask;
    while (t[i] != kNoState) i = (i + 1) & mask;
    t[i] = id;
  }
  table_.swap(t);
}

uint64_t* StateRegistry::cache_slot(StateId id, bool& hit) const {
  size_t victim = 0;
  for (size_t k = 0; k < kCacheSlots; ++k) {
    if (cache_id_[k] == id) {
      cache_used_[k] = ++cache_tick_;
      hit = true;
      return &cache_[k * words_];
    }
    if (cache_used_[k] < cache_used_[victim]) victim = k;
  }
  cache_id_[victim] = id;
  cache_used_[victim] = ++cache_tick_;
  hit = false;
  return &cache_[victim * words_];
}

const uint64_t* StateRegistry::bits(StateId id) const {
  if (packer_.identity()) return stored(id);
  bool hit = false;
  uint64_t* out = cache_slot(id, hit);
  if (!hit) {
    const uint64_t* in = stored(id);
    packer_.unpack(in, out);
    std::copy(in + packer_.packed_words(), in + stride_, out + (words_ - extra_words_));
  }
  return out;
}

std::pair<StateId, bool> StateRegistry::insert(const uint64_t* b) {
  if ((count_ + 1) * 2 > table_.size()) grow();
  const uint64_t* key = b;
  if (!packer_.identity()) {
    packer_.pack(b, scratch_.data());
    std::copy(b + (words_ - extra_words_), b + words_, scratch_.data() + packer_.packed_words());
    key = scratch_.data();
  }
  size_t mask = table_.size() - 1;
  for (size_t i = hash(key) & mask;; i = (i + 1) & mask) {
    StateId id = table_[i];
    bool is_new = false;
    if (id == kNoState) {
      id = static_cast<StateId>(count_++);
      data_.insert(data_.end(), key, key + stride_);
      table_[i] = id;
      is_new = true;
    } else if (std::memcmp(stored(id), key, stride_ * 8) != 0) {
      continue;
    }
    if (!packer_.identity()) {
      bool hit = false;
      uint64_t* slot = cache_slot(id, hit);
      if (!hit) std::copy(b, b + words_, slot);
    }
    return {id, is_new};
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
