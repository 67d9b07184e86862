// Packed symbolic states, the state registry and axiom evaluation.
//
// A state is, to its users, a bit vector over the symbolic facts of a Task (basic and derived;
// attached facts have no bits), then, for a task with attachments, one word holding the state's
// WorldId. Derived facts are always consistent with the basic ones: `AxiomEvaluator::evaluate`
// recomputes them after every change.
//
// The registry interns states: equal states share one id and lookups hash the words without
// allocating. It stores each state packed (StatePacker): the facts of each finite-domain variable
// of the task (a mutex group, planner/invariants.h) take the bits of one number, the value
// naming the fact that holds (0: none), and every other fact one bit. `bits(id)` gives a state's
// unpacked bits; the registry keeps the last few it unpacked or interned.
//
//   StateRegistry reg(task);
//   StateId s0 = reg.insert(initial_bits).first;    // initial_bits: reg.initial_bits(axioms)
//   const uint64_t* bits = reg.bits(s0);            // valid until the next insert() (see bits())
//
// Search keeps per-state data (g, parent, operator) in arrays indexed by StateId, so a node costs
// the packed bits plus a few words. The registry knows nothing about search.
#pragma once

#include <cstdint>
#include <vector>

#include "planner/task.h"
#include "planner/world.h"

namespace betty::planner {

using StateId = uint32_t;
inline constexpr StateId kNoState = 0xffffffffu;

inline bool test_bit(const uint64_t* bits, FactId f) {
  return (bits[f >> 6] >> (f & 63)) & 1;
}
inline void set_bit(uint64_t* bits, FactId f) {
  bits[f >> 6] |= uint64_t{1} << (f & 63);
}
inline void clear_bit(uint64_t* bits, FactId f) {
  bits[f >> 6] &= ~(uint64_t{1} << (f & 63));
}
// The symbolic goal of `task` holds in `bits` (attached goal literals are not asked).
inline bool goal_holds(const Task& task, const uint64_t* bits) {
  for (FactId f : task.goal_pos) {
    if (!test_bit(bits, f)) return false;
  }
  for (FactId f : task.goal_neg) {
    if (test_bit(bits, f)) return false;
  }
  return true;
}

// Computes derived facts: a least fixpoint per stratum, with counters (linear in the axioms).
class AxiomEvaluator {
 public:
  explicit AxiomEvaluator(const Task& task);
  // Clears every derived fact of `bits` and recomputes them from the basic facts. Axioms with
  // attached literals in their body ask `attached` (set to the state's world) once the rest of
  // the body holds; without `attached` such axioms never fire.
  void evaluate(uint64_t* bits, AttachedFacts* attached = nullptr);
  bool empty() const { return axioms_.empty(); }

 private:
  struct Ax {
    FactId head;
    uint32_t pos_begin, pos_end, neg_begin, neg_end;
    uint32_t att_begin, att_end;  // into attached_ (literals, see AttachedFacts)
  };
  bool fires(const Ax& ax, AttachedFacts* attached) const;
  std::vector<Ax> axioms_;
  std::vector<uint32_t> attached_;
  std::vector<FactId> body_;                     // all body facts, back to back
  std::vector<uint32_t> stratum_begin_;          // axioms of stratum k: [begin[k], begin[k+1])
  std::vector<std::vector<uint32_t>> triggers_;  // fact -> axioms with it in the positive body
  std::vector<uint64_t> derived_mask_;
  std::vector<int32_t> counter_;
  std::vector<FactId> queue_;
};

// The packed layout of a task's states: a field per finite-domain variable of
// choose_variables(task) (the bits its values need, within one word), and a bit per remaining
// fact in the gaps and after them. Where that would not save a word, a state packs into its
// unpacked bits (identity()).
class StatePacker {
 public:
  explicit StatePacker(const Task& task);

  size_t unpacked_words() const { return unpacked_words_; }
  size_t packed_words() const { return packed_words_; }
  size_t packed_bits() const { return packed_bits_; }
  size_t num_variables() const { return fields_.size(); }
  bool identity() const { return fields_.empty(); }
  // `out` (packed_words()) receives `bits` (unpacked_words()) packed. Throws std::logic_error if
  // two facts of one variable are true: a state no plan reaches.
  void pack(const uint64_t* bits, uint64_t* out) const;
  // `bits` (unpacked_words()) receives the state `in` packs.
  void unpack(const uint64_t* in, uint64_t* bits) const;

 private:
  struct Code {  // where a fact's value sits
    uint32_t word;
    uint8_t shift, width;
    uint32_t value;
  };
  struct Field {  // a variable: its values 1..n name facts value_fact_[first + value - 1]
    uint32_t word;
    uint8_t shift, width;
    uint32_t first;
  };
  size_t unpacked_words_ = 0, packed_words_ = 0, packed_bits_ = 0;
  std::vector<Code> code_;  // per fact
  std::vector<Field> fields_;
  std::vector<FactId> value_fact_;
  std::vector<uint64_t> single_mask_;  // per packed word: its one-bit facts
  std::vector<FactId> single_fact_;    // bit b of word w: fact single_fact_[w * 64 + b]
};

class StateRegistry {
 public:
  // `extra_words` words follow the symbolic bits (the world id of a task with attachments).
  explicit StateRegistry(const Task& task, size_t extra_words = 0);

  // The words of a state's bits as callers see them (unpacked, with the extra words).
  size_t words() const { return words_; }
  size_t symbolic_words() const { return words_ - extra_words_; }
  // The words one state takes in the registry (packed, with the extra words).
  size_t stored_words() const { return stride_; }
  const StatePacker& packer() const { return packer_; }
  // Interns `bits` (words() long); returns its id and whether it is new.
  std::pair<StateId, bool> insert(const uint64_t* bits);
  // The unpacked bits of state `id`. Valid until the next insert() of a new state (the stored
  // bits themselves, when packer().identity()), or until bits() or insert() has been called for
  // four other states (a packing registry's cache).
  const uint64_t* bits(StateId id) const;
  // The extra words of state `id` (stored as given).
  const uint64_t* extra(StateId id) const { return stored(id) + (stride_ - extra_words_); }
  size_t size() const { return count_; }
  size_t memory_bytes() const { return data_.capacity() * 8 + table_.capacity() * 4; }

  // The initial state with derived facts evaluated (extra words zero, `attached` as for evaluate).
  std::vector<uint64_t> initial_bits(AxiomEvaluator& axioms,
                                     AttachedFacts* attached = nullptr) const;

 private:
  static constexpr size_t kCacheSlots = 4;
  const uint64_t* stored(StateId id) const {
    return data_.data() + static_cast<size_t>(id) * stride_;
  }
  uint64_t hash(const uint64_t* stored) const;
  void grow();
  // The cache slot for `id` (least recently used one when it is not cached, marked for id).
  uint64_t* cache_slot(StateId id, bool& hit) const;

  const Task& task_;
  StatePacker packer_;
  size_t words_, extra_words_, stride_;
  size_t count_ = 0;
  std::vector<uint64_t> data_;
  std::vector<uint32_t> table_;
  std::vector<uint64_t> scratch_;  // insert(): the packed state
  // Unpacked states, kCacheSlots of words_ each (a packing registry only).
  mutable std::vector<uint64_t> cache_;
  mutable StateId cache_id_[kCacheSlots] = {kNoState, kNoState, kNoState, kNoState};
  mutable uint64_t cache_used_[kCacheSlots] = {};
  mutable uint64_t cache_tick_ = 0;
};

}  // namespace betty::planner
