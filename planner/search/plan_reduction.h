// Plan reduction: greedy action elimination (Nakhost and Müller 2010, after Fink and Yang's
// "justified plans"). A greedy search's plan often carries steps the rest of the plan does not
// need: a block picked up and put down again, a truck driven out and back. For each step in
// turn, the step is left out and the rest of the plan is replayed from the state before it,
// leaving out every later step that is no longer applicable; when the goal still holds at the end,
// the shorter plan (never a dearer one: its steps are some of the old ones) replaces it. The
// passes repeat until one removes nothing.
//
//   planner::PlanReduction red = planner::reduce_plan(task, plan, deadline);
//   red.removed_steps, red.removed_cost  // plan is now red.removed_steps shorter
//
// The replay follows PDDL as the search does (conditional effects read the state before the step,
// derived facts recomputed after each step), so a reduced plan is valid whenever the plan was.
// A pass costs one replay of the plan's tail per step, quadratic in the plan's length; the
// reduction stops, keeping what it has, at `deadline`. Tasks with semantic attachments are left
// alone: their steps carry world transitions that a replay would have to ask the world again.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "planner/task.h"

namespace betty::planner {

struct PlanReduction {
  size_t removed_steps = 0;
  int64_t removed_cost = 0;
  size_t passes = 0;
  bool stopped_at_deadline = false;
};

// Reduces `plan` (operator ids of `task`, a valid plan) in place. Does nothing for a task with
// attachments.
PlanReduction reduce_plan(
    const Task& task, std::vector<uint32_t>& plan,
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

}  // namespace betty::planner
