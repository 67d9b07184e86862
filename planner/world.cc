#include "planner/world.h"

#include <algorithm>

namespace betty::planner {

HeuristicProjection heuristic_projection(const Task& task, const WorldModel& model) {
  HeuristicProjection out;
  std::vector<char> relaxed(task.num_facts(), 0);
  for (FactId f = static_cast<FactId>(task.num_state_facts()); f < task.num_facts(); ++f) {
    if (model.has_relaxation(task.facts[f].predicate)) {
      relaxed[f] = 1;
      out.relaxed_facts.push_back(f);
    }
  }
  if (out.relaxed_facts.empty()) {
    out.task = optimistic_projection(task);
    return out;
  }
  Task& t = out.task;
  t = task;
  t.for_each_condition([&](std::vector<FactId>& v) {
    v.erase(std::remove_if(v.begin(), v.end(),
                           [&](FactId f) { return task.is_attached(f) && !relaxed[f]; }),
            v.end());
  });
  t.num_attached_facts = 0;
  // The relaxed atoms of each predicate, for matching influences.
  std::vector<std::vector<FactId>> atoms_of;
  for (FactId f : out.relaxed_facts) {
    size_t p = static_cast<size_t>(task.facts[f].predicate);
    if (atoms_of.size() <= p) atoms_of.resize(p + 1);
    atoms_of[p].push_back(f);
  }
  const std::vector<WorldModel::Influence> influences = model.influences();
  for (Operator& op : t.operators) {
    std::vector<FactId> added;
    for (const AttachedEffect& ae : op.attached_effects) {
      for (const WorldModel::Influence& in : influences) {
        if (in.effect != ae.effect || in.predicate < 0 ||
            static_cast<size_t>(in.predicate) >= atoms_of.size())
          continue;
        for (FactId f : atoms_of[in.predicate]) {
          const std::vector<int>& args = task.facts[f].args;
          bool match = args.size() == in.args.size();
          for (size_t i = 0; match && i < args.size(); ++i) {
            int k = in.args[i];
            match = k < 0 || (static_cast<size_t>(k) < ae.args.size() && ae.args[k] == args[i]);
          }
          if (match) added.push_back(f);
        }
      }
    }
    std::sort(added.begin(), added.end());
    added.erase(std::unique(added.begin(), added.end()), added.end());
    for (FactId f : added) op.effects.push_back(Effect{{}, {}, f, true});
  }
  return out;
}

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
