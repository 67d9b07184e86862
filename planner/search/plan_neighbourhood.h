// Plan neighbourhood graph search (Nakhost and Müller 2010): a plan is improved by searching the
// states around it. Breadth-first search from every state the plan passes through expands up to
// `limit` new states each; the states reached and the transitions seen form the plan's
// neighbourhood graph, which holds the plan itself. The cheapest path from the initial state to a
// goal state in that graph (Dijkstra, with the task's costs) replaces the plan when it is cheaper,
// and loses the steps it does not need (planner/search/plan_reduction.h). A round that finds
// nothing cheaper doubles the limit. A greedy search's detours (a truck sent the long way round, a
// block put on the wrong tower first) lie within a few steps of the plan, so small graphs find
// most of what there is to find.
//
//   planner::NeighbourhoodOptions o;  // o.max_generated: the states generated over all rounds
//   planner::PlanNeighbourhood n = planner::improve_plan(task, plan, o);
//   n.saved_cost  // plan is now this much cheaper
//
// The rounds stop when the states they generated reach `max_generated`, or the graph's memory
// `max_bytes`, at `deadline`, or when a graph held every state reachable from the initial one
// (the plan is then optimal). The budget is counted in states, not seconds: the same task and plan
// give the same result, unless the deadline cuts the rounds short. Tasks with semantic attachments are left alone, as by the plan reduction.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "planner/task.h"

namespace betty::planner {

struct NeighbourhoodOptions {
  uint64_t max_generated = 1'000'000;
  size_t max_bytes = size_t{256} << 20;
  size_t first_limit = 8;  // new states expanded around each plan state in the first round
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct PlanNeighbourhood {
  int64_t saved_cost = 0;
  size_t rounds = 0;        // times the graph grew
  size_t improvements = 0;  // rounds whose graph held a cheaper plan
  uint64_t expanded = 0, generated = 0;
  size_t last_limit = 0;    // the last round's new states per plan state
  size_t graph_states = 0;  // the graph's states at the end
  bool optimal = false;     // the graph held every state reachable (short of the goal)
  bool stopped_at_deadline = false;
};

// Improves `plan` (operator ids of `task`, a valid plan) in place; it stays valid and is never
// dearer. Does nothing for a task with attachments.
PlanNeighbourhood improve_plan(const Task& task, std::vector<uint32_t>& plan,
                               const NeighbourhoodOptions& options = {});

}  // namespace betty::planner
