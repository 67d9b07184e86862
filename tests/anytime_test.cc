// Anytime plan improvement (planner/search/anytime.h) and the cost bound it searches under.
#include "planner/search/anytime.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/search_util.h"

namespace betty::planner {
namespace {

const std::string kBench = BETTY_BENCHMARKS_DIR;

std::unique_ptr<testing::Loaded> load_benchmark(const std::string& instance) {
  const std::string dir = instance.substr(0, instance.find('/'));
  return testing::load_files(kBench + "/" + dir + "/domain.pddl", kBench + "/" + instance);
}

// Every plan is cheaper than the one before and valid; the last search exhausts the space under
// the best cost, which is then A*'s optimal cost. The first search is betty's default (lazy
// greedy search, h_FF and landmarks, costs counted as 1), which finds a dearer plan first here,
// without the plan neighbourhood search (which finds the optimum itself on these: the next test).
TEST(Anytime, CostsFallToTheOptimumWhichIsProved) {
  for (const char* p : {"blocks/probBLOCKS-8-0.pddl", "gripper/prob03.pddl", "depot/p02.pddl"}) {
    auto l = load_benchmark(p);
    const int64_t optimum = solve(*l, astar("lmcut")).cost;
    SearchOptions first;
    first.heuristic = "ff";
    first.secondary_heuristics = {"lmcount"};
    first.heuristic_cost_type = CostType::kOne;
    first.neighbourhood_states = 0;
    std::vector<int64_t> costs;
    AnytimeResult a =
        anytime_search(l->t, first, AnytimeOptions{}, [&](const SearchResult& r, size_t k) {
          EXPECT_EQ(k, costs.size() + 1);
          expect_valid(*l, r);
          costs.push_back(r.cost);
          return true;
        });
    ASSERT_EQ(a.best.status, SearchStatus::kSolved) << p;
    ASSERT_FALSE(costs.empty()) << p;
    for (size_t k = 1; k < costs.size(); ++k) EXPECT_LT(costs[k], costs[k - 1]) << p;
    EXPECT_EQ(a.plans, costs.size()) << p;
    EXPECT_EQ(a.best.cost, costs.back()) << p;
    EXPECT_TRUE(a.proved_optimal) << p;
    EXPECT_EQ(a.best.cost, optimum) << p;
    // The last search found nothing cheaper; the ones between may have found plans that, once
    // reduced, were no cheaper than the best (the bounds follow the plans as found).
    EXPECT_GE(a.searches, a.plans + 1) << p;
  }
}

// A first plan whose neighbourhood graph held every state is optimal: no improvement search runs.
TEST(Anytime, StopsWhenTheNeighbourhoodHeldEveryState) {
  auto l = load_benchmark("blocks/probBLOCKS-6-0.pddl");
  const int64_t optimum = solve(*l, astar("lmcut")).cost;
  SearchOptions first;
  first.heuristic = "ff";
  first.secondary_heuristics = {"lmcount"};
  first.heuristic_cost_type = CostType::kOne;
  AnytimeResult a =
      anytime_search(l->t, first, AnytimeOptions{}, [&](const SearchResult& r, size_t) {
        expect_valid(*l, r);
        return true;
      });
  ASSERT_EQ(a.best.status, SearchStatus::kSolved);
  EXPECT_TRUE(a.best.stats.neighbourhood_optimal);
  EXPECT_TRUE(a.proved_optimal);
  EXPECT_EQ(a.searches, 1u);
  EXPECT_EQ(a.plans, 1u);
  EXPECT_EQ(a.best.cost, optimum);
}

// Returning false from on_plan stops the improvement after that plan.
TEST(Anytime, TheCallerCanStopAfterAPlan) {
  auto l = load_benchmark("blocks/probBLOCKS-8-0.pddl");
  SearchOptions first;
  first.heuristic_cost_type = CostType::kOne;
  AnytimeResult a = anytime_search(l->t, first, AnytimeOptions{},
                                   [](const SearchResult&, size_t) { return false; });
  EXPECT_EQ(a.best.status, SearchStatus::kSolved);
  EXPECT_EQ(a.plans, 1u);
  EXPECT_EQ(a.searches, 1u);
  EXPECT_FALSE(a.proved_optimal);
}

// A goal true initially: the empty plan, proved optimal by the next search (nothing costs less than
// 0), and no more plans.
TEST(Anytime, AnInitialGoalEndsAtTheEmptyPlan) {
  auto l = testing::load_strings(
      "(define (domain d) (:predicates (a) (b)) (:action ab :precondition (a) :effect (b)))",
      "(define (problem p) (:domain d) (:init (a)) (:goal (a)))");
  size_t plans = 0;
  AnytimeResult a =
      anytime_search(l->t, SearchOptions{}, AnytimeOptions{}, [&](const SearchResult& r, size_t) {
        EXPECT_TRUE(r.plan.empty());
        return ++plans < 10;
      });
  EXPECT_EQ(plans, 1u);
  EXPECT_EQ(a.best.cost, 0);
  EXPECT_TRUE(a.proved_optimal);
  for (SearchAlgorithm alg : {SearchAlgorithm::kAStar, SearchAlgorithm::kLazyGreedy}) {
    SearchOptions o;
    o.algorithm = alg;
    o.heuristic = "blind";
    o.cost_bound = 0;
    EXPECT_EQ(search(l->t, o).status, SearchStatus::kUnsolvable);
  }
}

// A search under a cost bound finds only cheaper plans: at the optimal cost none, one above it
// an optimal plan. A* and weighted A* prove there is none and find the optimal one; the greedy
// searches, which do not reopen states, may miss it and then say their search was incomplete.
TEST(Search, ACostBoundPrunesEveryPathThatReachesIt) {
  for (const char* p : {"blocks/probBLOCKS-6-0.pddl", "gripper/prob03.pddl"}) {
    auto l = load_benchmark(p);
    const int64_t optimum = solve(*l, astar("lmcut")).cost;
    for (SearchAlgorithm alg :
         {SearchAlgorithm::kAStar, SearchAlgorithm::kWeightedAStar, SearchAlgorithm::kEagerGreedy,
          SearchAlgorithm::kLazyGreedy, SearchAlgorithm::kLazyWeightedAStar}) {
      SearchOptions o;
      o.algorithm = alg;
      o.heuristic = alg == SearchAlgorithm::kAStar ? "lmcut" : "ff";
      o.weight = 2;
      o.cost_bound = optimum;
      const bool reopens = alg == SearchAlgorithm::kAStar ||
                           alg == SearchAlgorithm::kWeightedAStar ||
                           alg == SearchAlgorithm::kLazyWeightedAStar;
      EXPECT_EQ(solve(*l, o).status,
                reopens ? SearchStatus::kUnsolvable : SearchStatus::kUnsolvedIncomplete)
          << p;
      o.cost_bound = optimum + 1;
      SearchResult r = solve(*l, o);
      if (!reopens && r.status == SearchStatus::kUnsolvedIncomplete) continue;
      ASSERT_EQ(r.status, SearchStatus::kSolved) << p;
      EXPECT_EQ(r.cost, optimum) << p;
    }
  }
}

}  // namespace
}  // namespace betty::planner
