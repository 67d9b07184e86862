// Packed symbolic states, the state registry and axiom evaluation.
//
// A state is a bit vector over the symbolic facts of a Task (basic and derived; attached facts
// have no bits), then, for a task with attachments, one word holding the state's WorldId. Derived
// facts are always consistent with the basic ones: `AxiomEvaluator::evaluate` recomputes them after
// every change. The registry interns states: equal states share one id, the bits live in one
// contiguous array, and lookups hash the words without allocating.
//
//   StateRegistry reg(task);
//   StateId s0 = reg.insert(initial_bits);          // or reg.initial_state()
//   const uint64_t* bits = reg.bits(s0);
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

class StateRegistry {
 public:
  // `extra_words` words follow the symbolic bits (the world id of a task with attachments).
  explicit StateRegistry(const Task& task, size_t extra_words = 0);

  size_t words() const { return words_; }
  size_t symbolic_words() const { return words_ - extra_words_; }
  // Interns `bits` (words() long); returns its id and whether it is new.
  std::pair<StateId, bool> insert(const uint64_t* bits);
  const uint64_t* bits(StateId id) const { return data_.data() + static_cast<size_t>(id) * words_; }
  size_t size() const { return count_; }
  size_t memory_bytes() const { return data_.capacity() * 8 + table_.capacity() * 4; }

  // The initial state with derived facts evaluated (extra words zero, `attached` as for evaluate).
  std::vector<uint64_t> initial_bits(AxiomEvaluator& axioms,
                                     AttachedFacts* attached = nullptr) const;

 private:
  uint64_t hash(const uint64_t* bits) const;
  void grow();

  const Task& task_;
  size_t words_, extra_words_;
  size_t count_ = 0;
  std::vector<uint64_t> data_;
  std::vector<uint32_t> table_;
};

}  // namespace betty::planner
