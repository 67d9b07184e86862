#include "planner/search/dead_end.h"

#include <algorithm>
#include <deque>

namespace betty::planner {

namespace {

// The facts the delete relaxation reaches from `bits`: a fixpoint over the operators' positive
// preconditions and add effects (conditional ones where their positive conditions are reached)
// and the axioms' positive bodies.
std::vector<char> relaxed_reach(const Task& task, const uint64_t* bits) {
  std::vector<char> reached(task.num_facts(), 0);
  for (FactId f = 0; f < task.num_facts(); ++f) reached[f] = (bits[f >> 6] >> (f & 63)) & 1;
  auto all = [&](const std::vector<FactId>& fs) {
    return std::all_of(fs.begin(), fs.end(), [&](FactId f) { return reached[f] != 0; });
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (const Operator& op : task.operators) {
      if (!all(op.pre_pos)) continue;
      for (const Effect& e : op.effects) {
        if (!e.add || reached[e.fact] || !all(e.cond_pos)) continue;
        reached[e.fact] = 1;
        changed = true;
      }
    }
    for (const Axiom& a : task.axioms) {
      if (reached[a.head] || !all(a.body_pos)) continue;
      reached[a.head] = 1;
      changed = true;
    }
  }
  return reached;
}

std::string names(const Task& task, const std::vector<FactId>& fs, size_t most) {
  std::string out;
  for (size_t i = 0; i < fs.size() && i < most; ++i) out += (i ? ", " : "") + task.fact_name(fs[i]);
  if (fs.size() > most) out += " and " + std::to_string(fs.size() - most) + " more";
  return out;
}

// Facts that differ only in their last argument, as one: "(connectable meat ?) for stick-1,
// stick-2"; in the order of first mention.
std::string grouped(const Task& task, const std::vector<FactId>& fs, size_t most) {
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;  // head, last arguments
  for (FactId f : fs) {
    const std::string name = task.fact_name(f);  // "(pred a b)"
    const size_t cut = name.rfind(' ');
    const bool unary_or_more = cut != std::string::npos && name.find(' ') != cut;
    const std::string head = unary_or_more ? name.substr(0, cut) : name;
    const std::string last = unary_or_more ? name.substr(cut + 1, name.size() - cut - 2) : "";
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.first == head && !last.empty(); });
    if (it == groups.end() || last.empty()) {
      groups.push_back({head, {}});
      it = groups.end() - 1;
    }
    if (!last.empty()) it->second.push_back(last);
  }
  std::string out;
  for (size_t i = 0; i < groups.size() && i < most; ++i) {
    const auto& [head, lasts] = groups[i];
    out += i ? ", " : "";
    if (lasts.size() <= 1) {
      out += lasts.empty() ? head : head + " " + lasts[0] + ")";
    } else {
      out += head + " ?) for ";
      for (size_t k = 0; k < lasts.size(); ++k) out += (k ? ", " : "") + lasts[k];
    }
  }
  if (groups.size() > most) out += " and " + std::to_string(groups.size() - most) + " more";
  return out;
}

}  // namespace

std::string explain_dead_end(const Task& task, const uint64_t* bits,
                             const std::vector<FactId>& relaxed_facts) {
  const std::vector<char> reached = relaxed_reach(task, bits);
  std::vector<FactId> goals;
  for (FactId g : task.goal_pos)
    if (!reached[g]) goals.push_back(g);
  if (goals.empty()) return "";
  // Behind the goal facts: the unreached facts that the steps (and axioms) giving them need, a few
  // levels deep, through the attached atoms too (a step that turns one on needs others: the ball
  // can be taken once a tool has hooked it, which needs the tool to reach it).
  auto attached = [&](FactId f) {
    return std::binary_search(relaxed_facts.begin(), relaxed_facts.end(), f);
  };
  std::vector<char> seen(task.num_facts(), 0);
  std::vector<FactId> frontier = goals, leaves_attached, leaves_other;
  for (FactId g : goals) seen[g] = 1;
  for (int depth = 0; depth < 8 && !frontier.empty(); ++depth) {
    std::vector<FactId> next;
    auto need = [&](const std::vector<FactId>& pre) {
      for (FactId p : pre) {
        if (reached[p] || seen[p]) continue;
        seen[p] = 1;
        if (attached(p)) leaves_attached.push_back(p);
        next.push_back(p);
      }
    };
    for (FactId f : frontier) {
      bool achieved = false;
      for (const Operator& op : task.operators) {
        for (const Effect& e : op.effects) {
          if (!e.add || e.fact != f) continue;
          achieved = true;
          need(op.pre_pos);
          need(e.cond_pos);
        }
      }
      for (const Axiom& a : task.axioms) {
        if (a.head != f) continue;
        achieved = true;
        need(a.body_pos);
      }
      if (!achieved && depth > 0) leaves_other.push_back(f);
    }
    frontier = std::move(next);
  }
  std::string out = "no relaxed plan reaches " + names(task, goals, 4);
  if (!leaves_attached.empty()) {
    out += "; behind it, no step can make true " + grouped(task, leaves_attached, 6) +
           " (the plugins' relaxed forms rule them out)";
  } else if (!leaves_other.empty()) {
    out += "; the steps to it need " + names(task, leaves_other, 8) + ", which no step gives";
  }
  return out;
}

}  // namespace betty::planner
