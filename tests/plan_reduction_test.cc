// Plan reduction (planner/search/plan_reduction.h): the steps a plan does not need are left out,
// the ones it needs (for a later step, through a conditional effect, a derived fact or a delete)
// stay, and the reduced plan is valid.
#include "planner/search/plan_reduction.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "planner/search/defaults.h"
#include "tests/search_util.h"
#include "tests/test_util.h"

namespace betty::planner {
namespace {

using testing::load_strings;
using testing::Loaded;

uint32_t op_named(const Loaded& l, const std::string& name) {
  for (size_t i = 0; i < l.t.operators.size(); ++i) {
    if (l.t.operator_name(i) == name) return static_cast<uint32_t>(i);
  }
  ADD_FAILURE() << "no operator " << name;
  return 0;
}

std::vector<uint32_t> ops(const Loaded& l, const std::vector<std::string>& names) {
  std::vector<uint32_t> out;
  for (const std::string& n : names) out.push_back(op_named(l, n));
  return out;
}

std::vector<std::string> names(const Loaded& l, const std::vector<uint32_t>& plan) {
  std::vector<std::string> out;
  for (uint32_t op : plan) out.push_back(l.t.operator_name(op));
  return out;
}

// The plan `r` as the lifted validator judges it (valid, and of the cost r says).
void expect_valid_plan(const Loaded& l, const std::vector<uint32_t>& plan) {
  SearchResult r;
  r.plan = plan;
  for (uint32_t op : plan) r.cost += l.t.operators[op].cost;
  expect_valid(l, r);
}

const char* kRooms = R"(
(define (domain rooms) (:requirements :strips :typing :negative-preconditions
                                      :conditional-effects :derived-predicates :action-costs)
  (:types room)
  (:constants r1 r2 r3 - room)
  (:predicates (at ?r - room) (link ?a ?b - room) (lit ?r - room) (switch ?r - room)
               (open) (seen) (bright))
  (:functions (total-cost))
  (:derived (bright) (and (lit r2) (lit r3)))
  (:action move :parameters (?a ?b - room) :precondition (and (at ?a) (link ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) 2)))
  (:action flip :parameters (?r - room) :precondition (and (at ?r) (switch ?r))
    :effect (and (lit ?r) (when (open) (seen)) (increase (total-cost) 1)))
  (:action unlock :parameters () :precondition (not (open))
    :effect (and (open) (increase (total-cost) 1)))
  (:action lock :parameters () :precondition (open)
    :effect (and (not (open)) (increase (total-cost) 1))))
)";

std::unique_ptr<Loaded> rooms(const std::string& goal) {
  return load_strings(kRooms,
                      "(define (problem p) (:domain rooms) "
                      "(:init (at r1) (link r1 r2) (link r2 r1) (link r2 r3) (link r3 r2) "
                      "(switch r2) (switch r3) (= (total-cost) 0)) "
                      "(:goal " +
                          goal + ") (:metric minimize (total-cost)))");
}

TEST(PlanReduction, LeavesOutADetour) {
  auto l = rooms("(and (at r3) (lit r2))");
  // r1 -> r2, flip, back to r1, in again, flip again, on to r3: the first visit is a detour (the
  // second flip does its work), and the reduction starts with its first step.
  std::vector<uint32_t> plan = ops(*l, {"(move r1 r2)", "(flip r2)", "(move r2 r1)", "(move r1 r2)",
                                        "(flip r2)", "(move r2 r3)"});
  expect_valid_plan(*l, plan);
  PlanReduction red = reduce_plan(l->t, plan);
  EXPECT_EQ(names(*l, plan),
            (std::vector<std::string>{"(move r1 r2)", "(flip r2)", "(move r2 r3)"}));
  EXPECT_EQ(red.removed_steps, 3u);
  EXPECT_EQ(red.removed_cost, 2 + 1 + 2);
  expect_valid_plan(*l, plan);
}

TEST(PlanReduction, KeepsWhatConditionalEffectsDerivedFactsAndDeletesNeed) {
  // (seen) comes only from flipping while the door is open: unlock stays.
  auto l = rooms("(and (seen) (at r2))");
  std::vector<uint32_t> plan = ops(*l, {"(unlock)", "(move r1 r2)", "(flip r2)"});
  EXPECT_EQ(reduce_plan(l->t, plan).removed_steps, 0u);
  EXPECT_EQ(plan.size(), 3u);

  // (bright) is derived from both lights: both flips stay, and the way between them.
  l = rooms("(bright)");
  plan = ops(*l, {"(move r1 r2)", "(flip r2)", "(move r2 r3)", "(flip r3)"});
  EXPECT_EQ(reduce_plan(l->t, plan).removed_steps, 0u);

  // The goal wants the door shut again: lock stays for its delete, unlock for the (seen) its
  // opening lets flip add.
  l = rooms("(and (not (open)) (seen))");
  plan = ops(*l, {"(unlock)", "(move r1 r2)", "(flip r2)", "(lock)"});
  EXPECT_EQ(reduce_plan(l->t, plan).removed_steps, 0u);

  // Without (seen) in the goal, leaving out unlock makes lock inapplicable, and the goal holds
  // without either.
  l = rooms("(and (not (open)) (lit r2))");
  plan = ops(*l, {"(unlock)", "(move r1 r2)", "(lock)", "(flip r2)"});
  PlanReduction red = reduce_plan(l->t, plan);
  EXPECT_EQ(names(*l, plan), (std::vector<std::string>{"(move r1 r2)", "(flip r2)"}));
  EXPECT_EQ(red.removed_steps, 2u);
  expect_valid_plan(*l, plan);
}

TEST(PlanReduction, AStopAtTheDeadlineKeepsAValidPlan) {
  auto l = rooms("(lit r2)");
  std::vector<uint32_t> plan =
      ops(*l, {"(move r1 r2)", "(move r2 r1)", "(move r1 r2)", "(flip r2)"});
  const std::vector<uint32_t> before = plan;
  PlanReduction red = reduce_plan(l->t, plan, std::chrono::steady_clock::now());
  EXPECT_TRUE(red.stopped_at_deadline);
  EXPECT_EQ(plan, before);
}

// The default search's plan on a shared-set task, with and without the reduction: the reduced plan
// is valid, no dearer, and says what it left out.
TEST(PlanReduction, SearchReportsTheReducedPlan) {
  const std::string bench = BETTY_BENCHMARKS_DIR;
  auto l =
      testing::load_files(bench + "/blocks/domain.pddl", bench + "/blocks/probBLOCKS-6-0.pddl");
  SearchOptions o;  // as `betty plan` has it by default
  set_heuristics(o, default_heuristics(o.algorithm, false));
  o.heuristic_cost_type = default_heuristic_costs(o.algorithm);
  o.reduce_plan = false;
  SearchResult full = solve(*l, o);
  ASSERT_EQ(full.status, SearchStatus::kSolved);
  o.reduce_plan = true;
  SearchResult reduced = solve(*l, o);
  ASSERT_EQ(reduced.status, SearchStatus::kSolved);
  EXPECT_GT(reduced.stats.reduced_steps, 0u);
  EXPECT_EQ(reduced.cost + reduced.stats.reduced_cost, full.cost);
  EXPECT_EQ(reduced.plan.size() + reduced.stats.reduced_steps, full.plan.size());
  std::vector<uint32_t> again = full.plan;
  reduce_plan(l->t, again);
  EXPECT_EQ(again, reduced.plan);
}

}  // namespace
}  // namespace betty::planner
