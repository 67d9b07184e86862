// Pairwise reachability (planner/pair_reachability.h): sound on the shared set, and the proof of
// mystery's unsolvable instance.
#include "planner/pair_reachability.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/search_util.h"

namespace betty::planner {
namespace {

const std::string kBench = BETTY_BENCHMARKS_DIR;

// No instance that Fast Downward solved is called unreachable; mystery prob05, which neither
// planner solves in 60 s (nor blind A*), is.
TEST(PairReachability, SoundOnTheSharedSetAndProvesMysteryProb05Unsolvable) {
  int analysed = 0, unreachable = 0;
  for (const auto& row : reference_rows(kBench)) {
    const std::string problem = row.at("problem_file");
    auto l = testing::load_files(kBench + "/" + row.at("domain_file"), kBench + "/" + problem);
    const PairVerdict v = goal_pairs(l->t);
    if (v == PairVerdict::kUnknown) continue;
    ++analysed;
    const bool solved = row.at("fd_lama_solved") == "y" || row.at("fd_opt_status") == "solved";
    if (v == PairVerdict::kUnreachable) {
      ++unreachable;
      EXPECT_FALSE(solved) << problem << " has a plan";
    }
    if (problem == "mystery/prob05.pddl") {
      EXPECT_EQ(v, PairVerdict::kUnreachable);
    }
  }
  EXPECT_GE(analysed, 60);
  EXPECT_GE(unreachable, 1);
}

constexpr const char* kSwitch = R"(
(define (domain switch) (:requirements :strips :negative-preconditions)
  (:predicates (on) (off) (lit) (dark))
  (:action turn-on :precondition (off) :effect (and (on) (not (off)) (lit) (not (dark))))
  (:action turn-off :precondition (on) :effect (and (off) (not (on)) (dark) (not (lit)))))
)";

// lit and dark are each reachable, never together; on and lit are.
TEST(PairReachability, APairThatNeverHoldsTogether) {
  auto both = testing::load_strings(kSwitch,
                                    "(define (problem p) (:domain switch) (:init (off) (dark)) "
                                    "(:goal (and (lit) (dark))))");
  EXPECT_EQ(goal_pairs(both->t), PairVerdict::kUnreachable);
  auto fine = testing::load_strings(kSwitch,
                                    "(define (problem p) (:domain switch) (:init (off) (dark)) "
                                    "(:goal (and (on) (lit))))");
  EXPECT_EQ(goal_pairs(fine->t), PairVerdict::kPossible);
  // The search proves it too, once the check runs (at once here).
  SearchOptions o = astar("blind");
  o.pair_check_after_seconds = 0;
  SearchResult r = search(both->t, o);
  EXPECT_EQ(r.status, SearchStatus::kUnsolvable);
  EXPECT_TRUE(r.stats.goal_pairs_unreachable);
  // A work limit it would pass leaves the question open.
  EXPECT_EQ(goal_pairs(both->t, /*work_limit=*/1), PairVerdict::kUnknown);
}

}  // namespace
}  // namespace betty::planner
