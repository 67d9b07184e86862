#include "planner/task.h"

#include <algorithm>

#include "pddl/ast.h"

namespace betty::planner {

bool Task::has_conditional_effects() const {
  for (const Operator& op : operators) {
    for (const Effect& e : op.effects) {
      if (!e.cond_pos.empty() || !e.cond_neg.empty()) return true;
    }
  }
  return false;
}

bool Task::has_attachments() const {
  return domain && domain->has_attachments();
}

Task optimistic_projection(const Task& task) {
  Task t = task;
  auto strip = [&](std::vector<FactId>& v) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](FactId f) { return task.is_attached(f); }),
            v.end());
  };
  t.for_each_condition(strip);
  t.facts.resize(task.num_state_facts());
  t.num_attached_facts = 0;
  return t;
}

std::string Task::fact_name(FactId f) const {
  const FactInfo& info = facts[f];
  if (info.predicate < 0) return "(" + info.aux_name + ")";
  std::string s = "(" + domain->predicates[info.predicate].name;
  for (int o : info.args) s += " " + problem->objects[o].name;
  return s + ")";
}

std::string Task::operator_name(size_t op) const {
  const Operator& o = operators[op];
  std::string s = "(" + domain->actions[o.action].name;
  for (int a : o.args) s += " " + problem->objects[a].name;
  return s + ")";
}

}  // namespace betty::planner
