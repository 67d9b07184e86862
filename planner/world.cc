#include "planner/world.h"

namespace betty::planner {

void operator_outcomes(const Task& task, WorldModel& model, uint32_t op, WorldId w,
                       std::vector<WorldOutcome>& out, std::vector<WorldOutcome>& scratch) {
  out.clear();
  out.push_back({w, 0});
  for (const AttachedEffect& ae : task.operators[op].attached_effects) {
    scratch.clear();
    for (const WorldOutcome& from : out) {
      size_t first = scratch.size();
      model.apply(ae.effect, ae.args, from.world, scratch);
      for (size_t i = first; i < scratch.size(); ++i) scratch[i].cost += from.cost;
    }
    out.swap(scratch);
    if (out.empty()) return;
  }
}

}  // namespace betty::planner
