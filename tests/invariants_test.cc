// Invariant synthesis (planner/invariants.h) and packed states (planner/state.h): the groups a
// domain is known for, sound along random walks of every shared domain, and states that come
// back from the registry as they went in.
#include "planner/invariants.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>

#include "planner/state.h"
#include "planner/successors.h"
#include "tests/search_util.h"

namespace betty::planner {
namespace {

const std::string kBench = BETTY_BENCHMARKS_DIR;

constexpr const char* kGripperProblem = R"(
(define (problem two) (:domain g)
  (:objects ra rb - room b1 b2 - ball left right - gripper)
  (:init (at-robby ra) (at b1 ra) (at b2 ra) (free left) (free right) (adjacent ra rb)
         (adjacent rb ra))
  (:goal (and (at b1 rb) (at b2 rb))))
)";

std::set<std::string> names(const Task& t, const std::vector<FactId>& group) {
  std::set<std::string> out;
  for (FactId f : group) out.insert(t.fact_name(f));
  return out;
}

bool has_group(const Task& t, const std::set<std::string>& wanted) {
  return std::any_of(t.mutex_groups.begin(), t.mutex_groups.end(),
                     [&](const std::vector<FactId>& g) { return names(t, g) == wanted; });
}

// The robot is in one room; a ball is in one room or one gripper (the refinement joins carry to
// at); a gripper is free or holds one ball (free joins carry, with the ball counted).
TEST(Invariants, GripperHasItsThreeKindsOfGroup) {
  auto l = testing::load_strings(testing::kGripper, kGripperProblem);
  const Task& t = l->t;
  EXPECT_TRUE(has_group(t, {"(at-robby ra)", "(at-robby rb)"}));
  EXPECT_TRUE(has_group(t, {"(at b1 ra)", "(at b1 rb)", "(carry b1 left)", "(carry b1 right)"}));
  EXPECT_TRUE(has_group(t, {"(free left)", "(carry b1 left)", "(carry b2 left)"}));
  // Each ball's group and the robot's cover 2 + 4 + 4 facts: three variables; the grippers' groups
  // overlap the balls' and have one fact left each.
  std::vector<std::vector<FactId>> vars = choose_variables(t);
  EXPECT_EQ(vars.size(), 3u);
}

// An action that adds a second fact without deleting the first breaks the group; one that adds
// two facts of a group at once does too.
TEST(Invariants, AGroupThatAnActionCanOverfillIsNotOne) {
  auto l =
      testing::load_strings(R"(
(define (domain d) (:requirements :strips)
  (:predicates (p) (q) (r) (s))
  (:action pq :precondition (p) :effect (and (q) (not (p))))
  (:action qp :precondition (q) :effect (and (p) (not (q))))
  (:action addr :precondition (p) :effect (r))
  (:action rs :precondition (r) :effect (and (s) (not (r))))
  (:action sr :precondition (s) :effect (and (r) (s) (not (p)))))
)",
                            "(define (problem x) (:domain d) (:init (p)) (:goal (and (q) (s))))");
  const Task& t = l->t;
  EXPECT_TRUE(has_group(t, {"(p)", "(q)"}));
  for (const auto& g : t.mutex_groups) {
    std::set<std::string> n = names(t, g);
    EXPECT_FALSE(n.count("(r)") && n.count("(p)")) << "addr makes r true beside p";
    EXPECT_FALSE(n.count("(r)") && n.count("(s)")) << "sr makes both true";
  }
}

// Along random walks from the initial state of one instance of every shared domain, no group has
// two true facts, and every state packs and unpacks to itself.
TEST(Invariants, SoundAlongRandomWalksOfEverySharedDomain) {
  std::set<std::string> domains;
  std::mt19937 rng(7);
  int with_groups = 0;
  for (const auto& row : reference_rows(kBench)) {
    if (!domains.insert(row.at("domain")).second) continue;
    auto l = testing::load_files(kBench + "/" + row.at("domain_file"),
                                 kBench + "/" + row.at("problem_file"));
    const Task& t = l->t;
    with_groups += !t.mutex_groups.empty();
    AxiomEvaluator axioms(t);
    StateRegistry reg(t);
    SuccessorGenerator gen(t);
    const StatePacker& packer = reg.packer();
    std::vector<uint64_t> packed(packer.packed_words()), back(reg.words());
    for (int walk = 0; walk < 5; ++walk) {
      std::vector<uint64_t> s = reg.initial_bits(axioms), next(reg.words());
      std::vector<uint32_t> ops;
      for (int step = 0; step < 200; ++step) {
        for (const auto& g : t.mutex_groups) {
          int on = 0;
          for (FactId f : g) on += test_bit(s.data(), f);
          ASSERT_LE(on, 1) << row.at("problem_file") << " step " << step;
        }
        packer.pack(s.data(), packed.data());
        packer.unpack(packed.data(), back.data());
        ASSERT_TRUE(std::equal(s.begin(), s.end(), back.begin())) << row.at("problem_file");
        gen.applicable(s.data(), ops);
        if (ops.empty()) break;
        const uint32_t op = ops[std::uniform_int_distribution<size_t>(0, ops.size() - 1)(rng)];
        gen.apply(op, s.data(), next.data());
        axioms.evaluate(next.data());
        s.swap(next);
      }
    }
  }
  EXPECT_EQ(domains.size(), 20u);
  EXPECT_GE(with_groups, 16);
}

// Gripper with three rooms and 30 balls: 155 facts in three words unpacked; a ball's five places
// take three bits, so a state packs into two.
std::string gripper_30() {
  std::string objects, init, goal;
  for (int b = 0; b < 30; ++b) {
    const std::string ball = "b" + std::to_string(b);
    objects += " " + ball;
    init += " (at " + ball + " ra)";
    goal += " (at " + ball + " rc)";
  }
  return "(define (problem thirty) (:domain g) (:objects ra rb rc - room" + objects +
         " - ball left right - gripper) (:init (at-robby ra) (free left) (free right)"
         " (adjacent ra rb) (adjacent rb rc) (adjacent rc ra)" +
         init + ") (:goal (and" + goal + ")))";
}

// A packing registry gives back each state's bits and extra words, whichever order they are
// asked in and however many were asked between.
TEST(Invariants, ThePackingRegistryGivesStatesBack) {
  auto l = testing::load_strings(testing::kGripper, gripper_30());
  const Task& t = l->t;
  AxiomEvaluator axioms(t);
  StateRegistry reg(t, /*extra_words=*/1);
  ASSERT_FALSE(reg.packer().identity());
  EXPECT_EQ(reg.packer().unpacked_words(), 3u);
  EXPECT_EQ(reg.packer().packed_words(), 2u);
  EXPECT_EQ(reg.stored_words(), 3u);  // with the extra word
  SuccessorGenerator gen(t);
  std::vector<std::vector<uint64_t>> states;
  std::vector<uint64_t> s = reg.initial_bits(axioms), next(reg.words());
  std::mt19937 rng(3);
  std::vector<uint32_t> ops;
  for (int step = 0; step < 60; ++step) {
    s.back() = static_cast<uint64_t>(step % 5);  // an extra word, as a world id would be
    auto [id, is_new] = reg.insert(s.data());
    if (is_new) states.push_back(s);
    ASSERT_TRUE(std::equal(s.begin(), s.end(), reg.bits(id)));
    EXPECT_EQ(reg.extra(id)[0], s.back());
    gen.applicable(s.data(), ops);
    gen.apply(ops[std::uniform_int_distribution<size_t>(0, ops.size() - 1)(rng)], s.data(),
              next.data());
    std::copy(next.begin(), next.end() - 1, s.begin());
  }
  ASSERT_EQ(states.size(), reg.size());
  for (int round = 0; round < 3; ++round) {
    for (size_t k = 0; k < states.size(); ++k) {
      const StateId id = static_cast<StateId>((k * 7 + round) % states.size());
      ASSERT_TRUE(std::equal(states[id].begin(), states[id].end(), reg.bits(id))) << id;
      EXPECT_FALSE(reg.insert(states[id].data()).second);
    }
  }
}

}  // namespace
}  // namespace betty::planner
