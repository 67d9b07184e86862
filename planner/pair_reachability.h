// Pairwise reachability (h^2, Haslum and Geffner 2000) from the initial state: which pairs of
// facts may hold together in some reachable state. A pair it finds unreachable holds together in
// no reachable state, so a goal that needs such a pair proves the task unsolvable before any
// search (mystery's unsolvable instances are of this kind: their states are too many to exhaust).
//
//   PairVerdict v = goal_pairs(task, /*work_limit=*/kDefaultPairWork);
//   if (v == PairVerdict::kUnreachable) ... unsolvable
//
// Over-approximation: negative preconditions are ignored. Tasks with conditional effects, axioms
// or semantic attachments are not analysed (kUnknown); neither are tasks whose analysis would pass
// `work_limit` (64-bit word operations; the default keeps it within about a tenth of a second).
#pragma once

#include <cstdint>

#include "planner/task.h"

namespace betty::planner {

enum class PairVerdict {
  kPossible,     // every pair of goal facts may hold together
  kUnreachable,  // some pair of goal facts (or a goal fact) holds in no reachable state
  kUnknown,      // not analysed (see above)
};

inline constexpr uint64_t kDefaultPairWork = uint64_t{200} << 20;

PairVerdict goal_pairs(const Task& task, uint64_t work_limit = kDefaultPairWork);

}  // namespace betty::planner
