// Search tests against the shared benchmarks' reference results (heuristics: heuristics_test.cc).
#include "planner/search/search.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>

#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/heuristics/heuristic.h"
#include "planner/heuristics/landmarks.h"
#include "planner/state.h"
#include "planner/successors.h"
#include "tests/search_util.h"
#include "tests/test_util.h"
#include "validator/validator.h"

namespace betty::planner {
namespace {

const std::string kBench = BETTY_BENCHMARKS_DIR;

using testing::load_files;
using testing::load_strings;
using testing::Loaded;

// A shared benchmark instance, "DOMAIN_DIR/PROBLEM.pddl", with its folder's domain.pddl.
std::unique_ptr<Loaded> load_benchmark(const std::string& instance) {
  std::string dir = instance.substr(0, instance.find('/'));
  return load_files(kBench + "/" + dir + "/domain.pddl", kBench + "/" + instance);
}

std::vector<std::map<std::string, std::string>> reference() {
  return reference_rows(kBench);
}

// Optimal costs of Fast Downward's astar(lmcut()) for the instances it solved quickly.
TEST(Search, OptimalConfigurationsMatchReferenceCosts) {
  int checked = 0;
  for (const auto& row : reference()) {
    if (row.at("fd_opt_status") != "solved" || std::stod(row.at("fd_opt_search_s")) > 0.3) continue;
    auto l =
        load_files(kBench + "/" + row.at("domain_file"), kBench + "/" + row.at("problem_file"));
    int64_t expected = std::stoll(row.at("fd_opt_cost"));
    SearchResult r = solve(*l, astar("lmcut"));
    ASSERT_EQ(r.status, SearchStatus::kSolved) << row.at("problem_file");
    EXPECT_EQ(r.cost, expected) << row.at("problem_file");
    // `betty plan --search astar`'s default: both tie-breakings.
    SearchResult rb = solve(*l, astar("lmcut", "lmcut-alt"));
    ASSERT_EQ(rb.status, SearchStatus::kSolved) << row.at("problem_file");
    EXPECT_EQ(rb.cost, expected) << row.at("problem_file");
    EXPECT_LE(rb.stats.expanded_until_last_jump, r.stats.expanded_until_last_jump)
        << row.at("problem_file");
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Search, HmaxAndBlindFindTheSameOptimalCosts) {
  for (const char* p : {"blocks/probBLOCKS-6-0.pddl", "depot/p02.pddl", "gripper/prob03.pddl",
                        "miconic/s5-0.pddl"}) {
    auto l = load_benchmark(p);
    int64_t lmcut = solve(*l, astar("lmcut")).cost;
    SearchResult hmax = solve(*l, astar("hmax"));
    SearchResult blind = solve(*l, astar("blind"));
    ASSERT_EQ(hmax.status, SearchStatus::kSolved) << p;
    ASSERT_EQ(blind.status, SearchStatus::kSolved) << p;
    EXPECT_EQ(hmax.cost, lmcut) << p;
    EXPECT_EQ(blind.cost, lmcut) << p;
    EXPECT_LE(solve(*l, astar("lmcut")).stats.expanded, blind.stats.expanded) << p;
  }
}

TEST(Search, OptimalWithConditionalEffectsAndDerivedPredicates) {
  // miconic-fulladl: conditional effects, quantified preconditions compiled into axioms.
  auto l =
      load_files(kBench + "/miconic-fulladl/domain.pddl", kBench + "/miconic-fulladl/f10-0.pddl");
  SearchResult blind = solve(*l, astar("blind"));
  SearchResult lmcut = solve(*l, astar("lmcut"));
  ASSERT_EQ(blind.status, SearchStatus::kSolved);
  ASSERT_EQ(lmcut.status, SearchStatus::kSolved);
  EXPECT_EQ(lmcut.cost, blind.cost);
  EXPECT_GT(lmcut.stats.initial_h, 0);
}

TEST(Search, LmCutInitialValuesAgreeWithFastDownward) {
  // Where betty's LM-cut is known to stay more than 1 below Fast Downward's in the initial state,
  // with the values measured when the set grew to 124 instances. Both relaxed tasks are the same
  // there (STRIPS with action costs, no negative conditions, no zero-cost operators); the gap is
  // the precondition choice among h_max ties, to which woodworking is very sensitive: betty's
  // other tie-breaking (lmcut-alt) gives 515 on p05 and 940 on p09, and on p02 betty's 255 (the
  // optimal cost) is above Fast Downward's 245. Checked here: no lower than measured.
  const std::map<std::string, int64_t> known_below = {
      {"woodworking-sat08-strips/p05.pddl", 445},  // Fast Downward: 455
      {"woodworking-sat08-strips/p09.pddl", 830},  // Fast Downward: 970
  };
  int recorded = 0, equal = 0, known_seen = 0;
  for (const auto& row : reference()) {
    if (row.at("fd_lmcut_init_h").empty()) continue;
    const std::string& name = row.at("problem_file");
    auto l = load_files(kBench + "/" + row.at("domain_file"), kBench + "/" + name);
    AxiomEvaluator axioms(l->t);
    StateRegistry reg(l->t);
    auto init = reg.initial_bits(axioms);
    auto h = make_heuristic("lmcut", l->t, CostType::kNormal);
    int64_t ours = h->value(init.data());
    int64_t fd = std::stoll(row.at("fd_lmcut_init_h"));
    ++recorded;
    equal += ours == fd ? 1 : 0;
    // Admissible: never above the optimal cost.
    if (!row.at("fd_opt_cost").empty()) {
      EXPECT_LE(ours, std::stoll(row.at("fd_opt_cost"))) << name;
    }
    auto known = known_below.find(name);
    if (known != known_below.end()) {
      ++known_seen;
      EXPECT_GE(ours, known->second) << name << " (Fast Downward: " << fd << ")";
      continue;
    }
    // Elsewhere LM-cut's value still depends on how ties in the precondition choice are broken,
    // which follows the order of facts (Fast Downward's finite-domain encoding orders them
    // differently) and, for zero-cost operators, on the goal-zone tie-breaking: never more than 1
    // below Fast Downward's, sometimes above it (depot: 14 against 11 on p02, 19 against 14 on p10;
    // scanalyzer p09: 38 against 31). Negative preconditions count (tidybot: 24, 17, 21 against
    // 23, 15, 21; 19, 15, 19 when they were relaxed away).
    EXPECT_GE(ours, fd - 1) << name;
  }
  EXPECT_EQ(known_seen, static_cast<int>(known_below.size())) << "an exception names no instance";
  // 24 values at first, 54 since the set grew to 124 instances; 36 of them equal.
  EXPECT_GE(recorded, 54);
  EXPECT_GE(equal, recorded * 3 / 5);
}

TEST(Search, EverySatisficingConfigurationFindsValidPlans) {
  struct Config {
    SearchAlgorithm algorithm;
    std::string heuristic;
    std::vector<std::string> secondary;
    std::string recheck;
  };
  std::vector<Config> configs = {{SearchAlgorithm::kLazyGreedy, "ff", {"lmcount"}, ""},
                                 {SearchAlgorithm::kLazyGreedy, "ff", {"goalcount"}, ""},
                                 {SearchAlgorithm::kLazyGreedy, "lmcount", {}, ""},
                                 {SearchAlgorithm::kLazyGreedy, "ff", {}, ""},
                                 {SearchAlgorithm::kEagerGreedy, "ff", {}, ""},
                                 {SearchAlgorithm::kEagerGreedy, "goalcount", {}, ""},
                                 {SearchAlgorithm::kWeightedAStar, "hadd", {}, ""},
                                 {SearchAlgorithm::kEagerGreedy, "goalcount", {}, "ff"},
                                 {SearchAlgorithm::kWeightedAStar, "ff", {}, "hadd"},
                                 {SearchAlgorithm::kLazyWeightedAStar, "ff", {"lmcount"}, ""},
                                 {SearchAlgorithm::kLazyWeightedAStar, "ff", {}, ""}};
  for (const char* p :
       {"blocks/probBLOCKS-8-0.pddl", "logistics00/probLOGISTICS-8-0.pddl",
        "elevators-sat08-strips/p03.pddl", "miconic-fulladl/f10-0.pddl",
        "psr-middle/p10-s45-n3-l5-f30.pddl", "visitall-sat11-strips/problem12.pddl"}) {
    auto l = load_benchmark(p);
    for (const Config& c : configs) {
      SearchOptions o;
      o.algorithm = c.algorithm;
      o.heuristic = c.heuristic;
      o.secondary_heuristics = c.secondary;
      o.recheck_heuristic = c.recheck;
      o.weight = 3;
      o.heuristic_cost_type = CostType::kOne;
      o.time_limit_seconds = 20;
      SearchResult r = solve(*l, o);
      EXPECT_EQ(r.status, SearchStatus::kSolved) << p << " " << c.heuristic << " " << c.recheck;
      if (!c.recheck.empty()) {
        EXPECT_GT(r.stats.rechecked, 0u) << p;
      }
      EXPECT_GT(r.plan.size(), 0u);
    }
  }
}

TEST(Search, DeterministicPlans) {
  auto l = load_files(kBench + "/logistics00/domain.pddl",
                      kBench + "/logistics00/probLOGISTICS-10-0.pddl");
  SearchOptions o;
  o.secondary_heuristics = {"lmcount"};
  SearchResult a = solve(*l, o), b = solve(*l, o);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_EQ(a.stats.expanded, b.stats.expanded);
}

const char* kTiny = R"(
(define (domain tiny) (:requirements :strips :negative-preconditions)
  (:predicates (a) (b) (c) (locked))
  (:action ab :precondition (a) :effect (and (b) (not (a))))
  (:action bc :precondition (and (b) (not (locked))) :effect (c))
  (:action lock :precondition (b) :effect (locked)))
)";

TEST(Search, UnsolvableTasksAreProvedUnsolvable) {
  // (c) needs bc, which needs "not locked"; here locked holds initially and nothing unlocks.
  auto l =
      load_strings(kTiny, "(define (problem p) (:domain tiny) (:init (a) (locked)) (:goal (c)))");
  for (SearchAlgorithm a :
       {SearchAlgorithm::kAStar, SearchAlgorithm::kEagerGreedy, SearchAlgorithm::kLazyGreedy}) {
    SearchOptions o;
    o.algorithm = a;
    o.heuristic = a == SearchAlgorithm::kAStar ? "lmcut" : "ff";
    EXPECT_EQ(search(l->t, o).status, SearchStatus::kUnsolvable);
  }
  // Relaxed-unreachable goal: the heuristic proves it at once.
  auto m = load_strings(kTiny, "(define (problem p) (:domain tiny) (:init (b)) (:goal (a)))");
  SearchResult r = search(m->t, astar("lmcut"));
  EXPECT_EQ(r.status, SearchStatus::kUnsolvable);
  EXPECT_LE(r.stats.expanded, 1u);
}

TEST(Search, NegativePreconditionsAreRespected) {
  auto l = load_strings(
      kTiny, "(define (problem p) (:domain tiny) (:init (a)) (:goal (and (c) (locked))))");
  SearchResult r = solve(*l, astar("blind"));
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(r.cost, 3);  // ab, bc, then lock (locking before bc would block it)
  EXPECT_EQ(l->t.operator_name(r.plan.back()), "(lock)");
}

// Greedy searches see unit costs by default, so both ways to the goal look alike to the heuristic;
// the successors are queued cheapest first, and the cheap way wins the tie although its operator
// is declared (and grounded) second. (Preferred operators are left out: FF's relaxed plan would
// prefer the first achiever, whatever it costs.)
TEST(Search, GreedyTiesGoToTheCheaperOperator) {
  auto l = load_strings(R"(
(define (domain ties) (:requirements :strips :action-costs)
  (:predicates (start) (done))
  (:functions (total-cost))
  (:action dear :precondition (start) :effect (and (done) (increase (total-cost) 10)))
  (:action cheap :precondition (start) :effect (and (done) (increase (total-cost) 1))))
)",
                        "(define (problem p) (:domain ties) (:init (start) (= (total-cost) 0)) "
                        "(:goal (done)) (:metric minimize (total-cost)))");
  ASSERT_EQ(l->t.operators.size(), 2u);
  ASSERT_EQ(l->t.operator_name(0), "(dear)");
  for (SearchAlgorithm a : {SearchAlgorithm::kEagerGreedy, SearchAlgorithm::kLazyGreedy}) {
    for (const char* h : {"ff", "goalcount"}) {
      SearchOptions o;
      o.algorithm = a;
      o.heuristic = h;
      o.heuristic_cost_type = CostType::kOne;
      o.preferred_operators = false;
      SearchResult r = solve(*l, o);
      ASSERT_EQ(r.status, SearchStatus::kSolved) << h;
      EXPECT_EQ(r.cost, 1) << h << " " << static_cast<int>(a);
    }
  }
}

TEST(Search, TimeLimitIsHonoured) {
  auto l = load_files(kBench + "/gripper/domain.pddl", kBench + "/gripper/prob12.pddl");
  SearchOptions o = astar("blind");
  o.time_limit_seconds = 0.2;
  SearchResult r = search(l->t, o);
  EXPECT_EQ(r.status, SearchStatus::kOutOfTime);
}

// The recheck heuristic (asked before expansion, the larger value counting) keeps A* optimal, and
// with LM-cut's two tie-breakings it raises some states' values and never costs expansions before
// the last f-layer on these tasks. (Across the shared set, see docs/measurements.md.)
TEST(Search, RecheckKeepsAStarOptimal) {
  for (const char* p : {"blocks/probBLOCKS-8-0.pddl", "gripper/prob03.pddl", "depot/p02.pddl",
                        "satellite/p05-pfile5.pddl"}) {
    auto l = load_benchmark(p);
    SearchResult plain = solve(*l, astar("lmcut"));
    SearchOptions o = astar("lmcut", "lmcut-alt");
    o.recheck_sample = 0;  // both heuristics throughout
    SearchResult rechecked = solve(*l, o);
    ASSERT_EQ(plain.status, SearchStatus::kSolved) << p;
    ASSERT_EQ(rechecked.status, SearchStatus::kSolved) << p;
    EXPECT_EQ(rechecked.cost, plain.cost) << p;
    EXPECT_EQ(plain.stats.rechecked, 0u) << p;
    EXPECT_GT(rechecked.stats.rechecked, 0u) << p;
    // Each state is asked once: expanded ones, raised ones that stayed in the open list, and the
    // goal state.
    EXPECT_LE(rechecked.stats.rechecked, rechecked.stats.expanded + rechecked.stats.raised + 1)
        << p;
    EXPECT_GT(rechecked.stats.raised, 0u) << p;
    EXPECT_LE(rechecked.stats.expanded_until_last_jump, plain.stats.expanded_until_last_jump) << p;
    // A cheap first heuristic with an expensive recheck: lazy A* in the original sense.
    SearchResult lz = solve(*l, astar("hmax", "lmcut"));
    ASSERT_EQ(lz.status, SearchStatus::kSolved) << p;
    EXPECT_EQ(lz.cost, plain.cost) << p;
  }
}

// Deferred evaluation (A* with LM-cut, the default): generated states carry the bound of their
// parent's cuts and are evaluated when about to be expanded; the optimal cost stays.
TEST(Search, DeferredEvaluationKeepsAStarOptimal) {
  for (const char* p : {"blocks/probBLOCKS-8-0.pddl", "depot/p02.pddl", "gripper/prob03.pddl",
                        "miconic-fulladl/f10-0.pddl", "psr-middle/p10-s45-n3-l5-f30.pddl"}) {
    auto l = load_benchmark(p);
    SearchOptions eager = astar("lmcut");
    eager.deferred_evaluation = false;
    SearchResult a = solve(*l, eager);
    SearchResult b = solve(*l, astar("lmcut"));
    ASSERT_EQ(a.status, SearchStatus::kSolved) << p;
    ASSERT_EQ(b.status, SearchStatus::kSolved) << p;
    EXPECT_EQ(a.cost, b.cost) << p;
    EXPECT_EQ(a.stats.deferred, 0u) << p;
    EXPECT_GT(b.stats.deferred, 0u) << p;
    // Deferred states are evaluated only when popped: fewer evaluations here.
    EXPECT_LE(b.stats.evaluated, a.stats.evaluated) << p;
    EXPECT_LE(b.stats.deferred_raised, b.stats.evaluated) << p;
    // With a recheck heuristic too.
    SearchResult c = solve(*l, astar("lmcut", "lmcut-alt"));
    ASSERT_EQ(c.status, SearchStatus::kSolved) << p;
    EXPECT_EQ(c.cost, a.cost) << p;
  }
  // Other heuristics offer no bounds: their states are evaluated when generated.
  auto l = load_files(kBench + "/blocks/domain.pddl", kBench + "/blocks/probBLOCKS-8-0.pddl");
  EXPECT_EQ(solve(*l, astar("hmax")).stats.deferred, 0u);
}

// After recheck_sample answers, a heuristic that was never the smaller one goes on alone.
TEST(Search, RecheckSampleKeepsTheDominantHeuristic) {
  using Choice = SearchStatistics::RecheckChoice;
  auto gripper = load_files(kBench + "/gripper/domain.pddl", kBench + "/gripper/prob03.pddl");
  SearchResult plain = solve(*gripper, astar("lmcut"));
  ASSERT_EQ(plain.status, SearchStatus::kSolved);
  // On gripper the mirrored tie-breaking is never below the first: it takes over.
  SearchOptions o = astar("lmcut", "lmcut-alt");
  o.recheck_sample = 200;
  SearchResult r = solve(*gripper, o);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(r.cost, plain.cost);
  EXPECT_EQ(r.stats.recheck_choice, Choice::kRecheckAlone);
  EXPECT_EQ(r.stats.recheck_lower, 0u);
  EXPECT_GT(r.stats.raised, 0u);
  EXPECT_GT(r.stats.recheck_choice_expanded, 0u);
  EXPECT_LT(r.stats.recheck_choice_expanded, r.stats.expanded);
  // The states generated before the choice are still rechecked, the later ones not.
  EXPECT_GE(r.stats.rechecked, 200u);
  EXPECT_LT(r.stats.rechecked, r.stats.expanded / 2);
  EXPECT_LE(r.stats.expanded_until_last_jump, plain.stats.expanded_until_last_jump);
  // h_max never exceeds LM-cut: it raises nothing and is asked no more after the sample.
  auto blocks = load_files(kBench + "/blocks/domain.pddl", kBench + "/blocks/probBLOCKS-8-0.pddl");
  SearchResult bplain = solve(*blocks, astar("lmcut"));
  o.recheck_heuristic = "hmax";
  o.recheck_sample = 20;
  r = solve(*blocks, o);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(r.cost, bplain.cost);
  EXPECT_EQ(r.stats.recheck_choice, Choice::kFirstAlone);
  EXPECT_EQ(r.stats.rechecked, 20u);
  EXPECT_EQ(r.stats.raised, 0u);
  EXPECT_EQ(r.stats.expanded, bplain.stats.expanded);
  // Without a sample both stay, however one-sided the answers.
  o.recheck_sample = 0;
  r = solve(*blocks, o);
  EXPECT_EQ(r.stats.recheck_choice, Choice::kPair);
  EXPECT_GT(r.stats.rechecked, 20u);
}

TEST(Search, InadmissibleHeuristicsAreRefusedForAStar) {
  EXPECT_NE(check_options(astar("ff")).find("not admissible"), std::string::npos);
  EXPECT_NE(check_options(astar("goalcount")).find("not admissible"), std::string::npos);
  EXPECT_EQ(check_options(astar("lmcut")), "");
  EXPECT_EQ(check_options(astar("lmcut-alt")), "");
  SearchOptions o = astar("lmcut");
  o.recheck_heuristic = "ff";
  EXPECT_NE(check_options(o).find("'ff' is not admissible"), std::string::npos);
  o.recheck_heuristic = "lmcount";
  EXPECT_NE(check_options(o).find("depends on the path"), std::string::npos);
  o.recheck_heuristic = "nonsense";
  EXPECT_NE(check_options(o).find("unknown heuristic 'nonsense'"), std::string::npos);
  o.recheck_heuristic = "hmax";
  o.algorithm = SearchAlgorithm::kLazyGreedy;
  o.heuristic = "ff";
  EXPECT_NE(check_options(o).find("eager searches"), std::string::npos);
  EXPECT_NE(check_options(astar("nonsense")).find("unknown heuristic"), std::string::npos);
  SearchOptions several;
  several.algorithm = SearchAlgorithm::kEagerGreedy;
  several.secondary_heuristics = {"goalcount"};
  EXPECT_NE(check_options(several).find("lazy_gbfs and lazy_wastar only"), std::string::npos);
}

}  // namespace
}  // namespace betty::planner

namespace betty::planner {
namespace {

TEST(Search, LandmarkAlternationSolvesTheSharedExamples) {
  auto l = load_files(kBench + "/depot/domain.pddl", kBench + "/depot/p04.pddl");
  SearchOptions o;
  o.secondary_heuristics = {"lmcount"};
  o.heuristic_cost_type = CostType::kOne;
  SearchResult r = solve(*l, o);
  EXPECT_EQ(r.status, SearchStatus::kSolved);
}

}  // namespace
}  // namespace betty::planner
