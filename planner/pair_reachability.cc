#include "planner/pair_reachability.h"

#include <algorithm>
#include <vector>

namespace betty::planner {

namespace {

// The reachable pairs as a symmetric bit matrix: row f holds the facts g such that {f, g} may
// hold together; the diagonal says which facts are reachable at all.
class PairMatrix {
 public:
  explicit PairMatrix(size_t n) : n_(n), words_((n + 63) / 64), bits_(n * words_, 0) {}
  bool test(FactId a, FactId b) const { return row(a)[b / 64] >> (b % 64) & 1; }
  // Sets {a, b}; true if it was not set.
  bool set(FactId a, FactId b) {
    if (test(a, b)) return false;
    row(a)[b / 64] |= uint64_t{1} << (b % 64);
    row(b)[a / 64] |= uint64_t{1} << (a % 64);
    return true;
  }
  const uint64_t* row(FactId f) const { return &bits_[static_cast<size_t>(f) * words_]; }
  uint64_t* row(FactId f) { return &bits_[static_cast<size_t>(f) * words_]; }
  size_t words() const { return words_; }
  size_t size() const { return n_; }

 private:
  size_t n_, words_;
  std::vector<uint64_t> bits_;
};

bool all_pairs(const PairMatrix& m, const std::vector<FactId>& facts) {
  for (size_t i = 0; i < facts.size(); ++i) {
    for (size_t j = i; j < facts.size(); ++j) {
      if (!m.test(facts[i], facts[j])) return false;
    }
  }
  return true;
}

struct PairOp {
  std::vector<FactId> pre, add, del;
};

// One operator applied in the relaxation of pairs: its adds pair with each other, and with
// every fact f that it does not delete and that may hold together with all its preconditions
// (then {add, f} holds after it). False when nothing changed.
bool apply(PairMatrix& m, const PairOp& op, std::vector<uint64_t>& keep, uint64_t& work) {
  bool changed = false;
  for (size_t i = 0; i < op.add.size(); ++i) {
    for (size_t j = i; j < op.add.size(); ++j) changed |= m.set(op.add[i], op.add[j]);
  }
  const size_t w = m.words();
  std::fill(keep.begin(), keep.end(), ~uint64_t{0});
  for (FactId p : op.pre) {
    const uint64_t* r = m.row(p);
    for (size_t k = 0; k < w; ++k) keep[k] &= r[k];
  }
  if (op.pre.empty()) {  // every reachable fact survives a step without preconditions
    std::fill(keep.begin(), keep.end(), 0);
    for (FactId f = 0; f < m.size(); ++f)
      if (m.test(f, f)) keep[f / 64] |= uint64_t{1} << (f % 64);
  }
  for (FactId d : op.del) keep[d / 64] &= ~(uint64_t{1} << (d % 64));
  if (m.size() % 64) keep[w - 1] &= (uint64_t{1} << (m.size() % 64)) - 1;
  work += (op.pre.size() + op.add.size() + 1) * w;
  for (FactId a : op.add) {
    const uint64_t* r = m.row(a);
    for (size_t k = 0; k < w; ++k) {
      uint64_t fresh = keep[k] & ~r[k];
      while (fresh) {
        const FactId f = static_cast<FactId>(k * 64 + __builtin_ctzll(fresh));
        fresh &= fresh - 1;
        m.set(a, f);
        changed = true;
      }
    }
  }
  return changed;
}

}  // namespace

PairVerdict goal_pairs(const Task& task, uint64_t work_limit) {
  if (task.has_attachments() || task.has_axioms() || task.has_conditional_effects())
    return PairVerdict::kUnknown;
  const size_t n = task.num_facts();
  if (n == 0 || uint64_t{n} * ((n + 63) / 64) > work_limit) return PairVerdict::kUnknown;
  std::vector<PairOp> ops;
  ops.reserve(task.operators.size());
  for (const Operator& o : task.operators) {
    PairOp op;
    op.pre = o.pre_pos;
    for (const Effect& e : o.effects) (e.add ? op.add : op.del).push_back(e.fact);
    // A fact both added and deleted ends added (add after delete).
    op.del.erase(std::remove_if(op.del.begin(), op.del.end(),
                                [&](FactId d) {
                                  return std::find(op.add.begin(), op.add.end(), d) != op.add.end();
                                }),
                 op.del.end());
    ops.push_back(std::move(op));
  }
  PairMatrix m(n);
  for (FactId a : task.init)
    for (FactId b : task.init) m.set(a, b);
  std::vector<uint64_t> keep(m.words());
  std::vector<char> done(ops.size(), 0);  // applicable once: its preconditions' pairs hold
  uint64_t work = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < ops.size(); ++i) {
      if (!done[i] && !all_pairs(m, ops[i].pre)) continue;
      done[i] = 1;  // pairs only grow: applicable from now on
      changed |= apply(m, ops[i], keep, work);
      if (work > work_limit) return PairVerdict::kUnknown;
    }
  }
  return all_pairs(m, task.goal_pos) ? PairVerdict::kPossible : PairVerdict::kUnreachable;
}

}  // namespace betty::planner
