// Why a state is a dead end for the delete relaxation: the goal facts no relaxed plan reaches from
// it and, behind them, the facts the steps that would give them need and nothing gives. With
// semantic attachments the heuristics' task holds the plugins' relaxed atoms as facts (planner/
// world.h: heuristic_projection): those that no step can make true name what the plugins' bounds
// rule out, e.g. "(grabbable food)" and "(connectable food stick-3)" where the food lies beyond
// every tool's reach.
//
//   std::string why = explain_dead_end(task, bits, relaxed_facts);   // "" if not a dead end
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "planner/task.h"

namespace betty::planner {

// `bits`: the state's facts in `task` (its heuristic bits). The text names the unreached goal facts
// and, at most a few levels behind them, the unreached facts their achievers need, the attached
// (relaxed) ones first; "" when the relaxation reaches the goal.
std::string explain_dead_end(const Task& task, const uint64_t* bits,
                             const std::vector<FactId>& relaxed_facts);

}  // namespace betty::planner
