// What happens to a plan after its search. Plan reduction (planner/search/plan_reduction.h): the
// steps a plan does not need are left out, the ones it needs (for a later step, through a
// conditional effect, a derived fact or a delete) stay, and the reduced plan is valid. The plan
// neighbourhood search (planner/search/plan_neighbourhood.h): a cheaper plan near the plan is
// found, within the budget and the deadline, and is valid.
#include "planner/search/plan_reduction.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "planner/search/defaults.h"
#include "planner/search/plan_neighbourhood.h"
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

// blocks-6 of the shared set, and the options `betty plan` searches it with by default.
std::unique_ptr<Loaded> blocks6() {
  const std::string bench = BETTY_BENCHMARKS_DIR;
  return testing::load_files(bench + "/blocks/domain.pddl", bench + "/blocks/probBLOCKS-6-0.pddl");
}

SearchOptions default_options() {
  SearchOptions o;
  set_heuristics(o, default_heuristics(o.algorithm, false));
  o.heuristic_cost_type = default_heuristic_costs(o.algorithm);
  return o;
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
  auto l = blocks6();
  SearchOptions o = default_options();
  o.reduce_plan = false;
  SearchResult full = solve(*l, o);
  ASSERT_EQ(full.status, SearchStatus::kSolved);
  o.reduce_plan = true;
  o.neighbourhood_states = 0;
  SearchResult reduced = solve(*l, o);
  ASSERT_EQ(reduced.status, SearchStatus::kSolved);
  EXPECT_GT(reduced.stats.reduced_steps, 0u);
  EXPECT_EQ(reduced.cost + reduced.stats.reduced_cost, full.cost);
  EXPECT_EQ(reduced.plan.size() + reduced.stats.reduced_steps, full.plan.size());
  std::vector<uint32_t> again = full.plan;
  reduce_plan(l->t, again);
  EXPECT_EQ(again, reduced.plan);
}

// A ring of six rooms: the plan goes the long way round, every step of it needed.
std::unique_ptr<Loaded> ring() {
  return load_strings(
      "(define (domain ring) (:requirements :strips) (:predicates (at ?r) (link ?a ?b))"
      "  (:action move :parameters (?a ?b) :precondition (and (at ?a) (link ?a ?b))"
      "    :effect (and (not (at ?a)) (at ?b))))",
      "(define (problem p) (:domain ring) (:objects r1 r2 r3 r4 r5 r6)"
      " (:init (at r1) (link r1 r2) (link r2 r3) (link r3 r4) (link r4 r5) (link r5 r6)"
      "  (link r6 r1) (link r2 r1) (link r3 r2) (link r4 r3) (link r5 r4) (link r6 r5)"
      "  (link r1 r6))"
      " (:goal (at r5)))");
}

TEST(PlanNeighbourhood, FindsTheShortWayRoundThatNoStepLeftOutGives) {
  auto l = ring();
  std::vector<uint32_t> plan =
      ops(*l, {"(move r1 r2)", "(move r2 r3)", "(move r3 r4)", "(move r4 r5)"});
  std::vector<uint32_t> kept = plan;
  EXPECT_EQ(reduce_plan(l->t, kept).removed_steps, 0u);
  NeighbourhoodOptions o;
  o.first_limit = 1;  // round 1 expands only the plan's own states; round 2 all six
  PlanNeighbourhood n = improve_plan(l->t, plan, o);
  EXPECT_EQ(names(*l, plan), (std::vector<std::string>{"(move r1 r6)", "(move r6 r5)"}));
  EXPECT_EQ(n.saved_cost, 2);
  EXPECT_EQ(n.rounds, 2u);
  EXPECT_EQ(n.improvements, 1u);
  EXPECT_TRUE(n.optimal);
  EXPECT_EQ(n.graph_states, 6u);
  expect_valid_plan(*l, plan);
}

// The rooms, with conditional effects, derived facts and negative conditions: the graph holds the
// whole space, and the plan comes out optimal and valid.
TEST(PlanNeighbourhood, FollowsConditionalEffectsAndDerivedFacts) {
  auto l = rooms("(and (seen) (bright) (not (open)))");
  std::vector<uint32_t> plan = ops(*l, {"(move r1 r2)", "(flip r2)", "(move r2 r3)", "(flip r3)",
                                        "(move r3 r2)", "(unlock)", "(flip r2)", "(lock)"});
  expect_valid_plan(*l, plan);
  PlanNeighbourhood n = improve_plan(l->t, plan);
  EXPECT_TRUE(n.optimal);
  // 11 down to 8: unlock, to r2, flip, lock, to r3, flip (1 + 2 + 1 + 1 + 2 + 1), or the lock
  // later. The way back to r2 and the first flip there are saved.
  EXPECT_EQ(n.saved_cost, 2 + 1);
  EXPECT_EQ(plan.size(), 6u);
  expect_valid_plan(*l, plan);
}

// A task whose space is larger than the budget: the graph stops near it, the plan stays valid and
// no dearer; with the space in the budget, the plan is the optimal one.
TEST(PlanNeighbourhood, HonoursTheBudgetAndFindsTheOptimumWithinIt) {
  auto l = blocks6();
  SearchOptions o = default_options();
  o.reduce_plan = false;
  const SearchResult found = solve(*l, o);
  ASSERT_EQ(found.status, SearchStatus::kSolved);

  std::vector<uint32_t> plan = found.plan;
  NeighbourhoodOptions small;
  small.max_generated = 50;
  PlanNeighbourhood n = improve_plan(l->t, plan, small);
  EXPECT_FALSE(n.optimal);
  EXPECT_GE(n.generated, 50u);
  EXPECT_LT(n.generated, 50u + l->t.operators.size());  // one expansion past the budget at most
  EXPECT_GE(n.saved_cost, 0);
  expect_valid_plan(*l, plan);

  plan = found.plan;
  n = improve_plan(l->t, plan);
  EXPECT_TRUE(n.optimal);
  const SearchResult best = solve(*l, astar("lmcut"));
  ASSERT_EQ(best.status, SearchStatus::kSolved);
  EXPECT_EQ(static_cast<int64_t>(found.cost) - n.saved_cost, best.cost);
  expect_valid_plan(*l, plan);
}

TEST(PlanNeighbourhood, AStopAtTheDeadlineKeepsThePlan) {
  auto l = ring();
  std::vector<uint32_t> plan =
      ops(*l, {"(move r1 r2)", "(move r2 r3)", "(move r3 r4)", "(move r4 r5)"});
  const std::vector<uint32_t> before = plan;
  NeighbourhoodOptions o;
  o.deadline = std::chrono::steady_clock::now();
  PlanNeighbourhood n = improve_plan(l->t, plan, o);
  EXPECT_TRUE(n.stopped_at_deadline);
  EXPECT_EQ(n.expanded, 0u);
  EXPECT_EQ(plan, before);
}

// Free steps: the walk costs nothing, the flight 1. Dijkstra takes the three free steps, and a plan
// of cost 0 ends the search (nothing is cheaper).
TEST(PlanNeighbourhood, TakesFreeStepsAndStopsAtCostZero) {
  auto l = load_strings(
      "(define (domain trip) (:requirements :strips :action-costs)"
      "  (:predicates (at ?r) (road ?a ?b) (air ?a ?b)) (:functions (total-cost))"
      "  (:action walk :parameters (?a ?b) :precondition (and (at ?a) (road ?a ?b))"
      "    :effect (and (not (at ?a)) (at ?b)))"
      "  (:action fly :parameters (?a ?b) :precondition (and (at ?a) (air ?a ?b))"
      "    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) 1))))",
      "(define (problem p) (:domain trip) (:objects r1 r2 r3 r4)"
      " (:init (at r1) (road r1 r2) (road r2 r3) (road r3 r4) (air r1 r4) (= (total-cost) 0))"
      " (:goal (at r4)) (:metric minimize (total-cost)))");
  std::vector<uint32_t> plan = ops(*l, {"(fly r1 r4)"});
  PlanNeighbourhood n = improve_plan(l->t, plan);
  EXPECT_EQ(names(*l, plan),
            (std::vector<std::string>{"(walk r1 r2)", "(walk r2 r3)", "(walk r3 r4)"}));
  EXPECT_EQ(n.saved_cost, 1);
  EXPECT_TRUE(n.optimal);
  expect_valid_plan(*l, plan);

  // A plan that is already free is left alone.
  n = improve_plan(l->t, plan);
  EXPECT_TRUE(n.optimal);
  EXPECT_EQ(n.rounds, 0u);
  EXPECT_EQ(plan.size(), 3u);
}

// The default budget follows the search's effort, within its bounds; a count given stands.
TEST(PlanNeighbourhood, TheBudgetFollowsTheSearchsEffort) {
  EXPECT_EQ(neighbourhood_budget(kNeighbourhoodAuto, 0), 100'000u);
  EXPECT_EQ(neighbourhood_budget(kNeighbourhoodAuto, 499), 100'000u);
  EXPECT_EQ(neighbourhood_budget(kNeighbourhoodAuto, 2'000), 400'000u);
  EXPECT_EQ(neighbourhood_budget(kNeighbourhoodAuto, 5'000), 1'000'000u);
  EXPECT_EQ(neighbourhood_budget(kNeighbourhoodAuto, uint64_t{1} << 62), 1'000'000u);
  EXPECT_EQ(neighbourhood_budget(0, 2'000), 0u);
  EXPECT_EQ(neighbourhood_budget(7, 2'000), 7u);
}

// A graph that may not grow (its memory bound is below what an empty one takes) leaves the plan as
// it was.
TEST(PlanNeighbourhood, AMemoryBoundTooSmallKeepsThePlan) {
  auto l = ring();
  std::vector<uint32_t> plan =
      ops(*l, {"(move r1 r2)", "(move r2 r3)", "(move r3 r4)", "(move r4 r5)"});
  const std::vector<uint32_t> before = plan;
  NeighbourhoodOptions o;
  o.max_bytes = 1;
  PlanNeighbourhood n = improve_plan(l->t, plan, o);
  EXPECT_EQ(n.expanded, 0u);
  EXPECT_FALSE(n.optimal);
  EXPECT_EQ(plan, before);
}

// The search's report: the reduction's and the neighbourhood's savings add up to the plan the
// search found; A* plans are left to the reduction alone.
TEST(PlanNeighbourhood, SearchReportsWhatItSaved) {
  auto l = blocks6();
  SearchOptions o = default_options();
  o.reduce_plan = false;
  const SearchResult full = solve(*l, o);
  o.reduce_plan = true;
  const SearchResult improved = solve(*l, o);
  ASSERT_EQ(improved.status, SearchStatus::kSolved);
  EXPECT_GT(improved.stats.neighbourhood_rounds, 0u);
  EXPECT_GT(improved.stats.neighbourhood_cost, 0);
  EXPECT_EQ(improved.cost + improved.stats.reduced_cost + improved.stats.neighbourhood_cost,
            full.cost);

  const SearchResult optimal = solve(*l, astar("lmcut"));
  EXPECT_EQ(optimal.stats.neighbourhood_rounds, 0u);
  EXPECT_EQ(optimal.cost, improved.cost);  // the space is within the default budget
}

}  // namespace
}  // namespace betty::planner
