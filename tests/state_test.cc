// The planner's small units on their own: the tuple set that interns ground atoms, the state
// registry that interns packed states, and successor generation with axiom evaluation.
#include "planner/state.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "planner/successors.h"
#include "planner/tuple_set.h"
#include "tests/test_util.h"

namespace betty::planner {
namespace {

TEST(TupleSet, InternsTuplesWithDenseIdsInInsertionOrder) {
  TupleSet set;
  const std::vector<int32_t> a{1, 2, 3}, b{1, 2}, c{1, 2, 3, 0};
  EXPECT_EQ(set.insert(a.data(), 3), std::make_pair(0u, true));
  EXPECT_EQ(set.insert(b.data(), 2), std::make_pair(1u, true));  // a prefix is another tuple
  EXPECT_EQ(set.insert(c.data(), 4), std::make_pair(2u, true));
  EXPECT_EQ(set.insert(a.data(), 3), std::make_pair(0u, false));
  EXPECT_EQ(set.insert(nullptr, 0), std::make_pair(3u, true));  // the empty tuple
  EXPECT_EQ(set.find(b), 1);
  EXPECT_EQ(set.find(std::vector<int32_t>{2, 1}), -1);
  ASSERT_EQ(set.length(2), 4u);
  EXPECT_EQ(std::vector<int32_t>(set.get(2), set.get(2) + 4), c);
  EXPECT_EQ(set.size(), 4u);
}

TEST(TupleSet, KeepsEveryTupleAcrossGrowth) {
  TupleSet set;
  for (int32_t i = 0; i < 20000; ++i) {
    const int32_t t[2] = {i % 7, i};
    ASSERT_EQ(set.insert(t, 2).first, static_cast<uint32_t>(i));
  }
  for (int32_t i = 0; i < 20000; i += 97) {
    const int32_t t[2] = {i % 7, i};
    EXPECT_EQ(set.find(t, 2), i);
    EXPECT_FALSE(set.insert(t, 2).second);
  }
  const int32_t absent[2] = {1, 20001};
  EXPECT_EQ(set.find(absent, 2), -1);
}

// A task of five facts: d is derived from a and b; set-b adds e when c holds.
const char* kDomain = R"((define (domain units)
  (:requirements :strips :negative-preconditions :derived-predicates :conditional-effects)
  (:predicates (a) (b) (c) (d) (e) (f))
  (:derived (d) (and (a) (b)))
  (:action set-a :precondition (not (a)) :effect (a))
  (:action set-b :precondition (a) :effect (and (b) (when (c) (e))))
  (:action set-c :precondition (not (c)) :effect (c))
  (:action swap :precondition (b) :effect (and (not (b)) (b) (f)))))";
const char* kProblem = R"((define (problem units-1) (:domain units)
  (:init) (:goal (and (d) (e) (f)))))";

FactId fact(const Task& t, const std::string& name) {
  for (FactId f = 0; f < t.num_facts(); ++f)
    if (t.fact_name(f) == name) return f;
  ADD_FAILURE() << "no fact " << name;
  return 0;
}
int op(const Task& t, const std::string& name) {
  for (size_t o = 0; o < t.operators.size(); ++o)
    if (t.operator_name(o) == name) return static_cast<int>(o);
  ADD_FAILURE() << "no operator " << name;
  return 0;
}

TEST(Successors, ApplyFollowsPddlAndAxiomsDeriveFromTheResult) {
  auto l = testing::load_strings(kDomain, kProblem);
  const Task& t = l->t;
  SuccessorGenerator gen(t);
  AxiomEvaluator axioms(t);
  StateRegistry registry(t);
  std::vector<uint64_t> s = registry.initial_bits(axioms);
  std::vector<uint32_t> ops;
  auto names = [&](const std::vector<uint64_t>& bits) {
    gen.applicable(bits.data(), ops);
    std::set<std::string> out;
    for (uint32_t o : ops) out.insert(t.operator_name(o));
    return out;
  };
  EXPECT_EQ(names(s), (std::set<std::string>{"(set-a)", "(set-c)"}));
  auto step = [&](const std::vector<uint64_t>& bits, const std::string& name) {
    std::vector<uint64_t> out(gen.words());
    EXPECT_TRUE(gen.is_applicable(op(t, name), bits.data())) << name;
    gen.apply(op(t, name), bits.data(), out.data());
    axioms.evaluate(out.data());
    return out;
  };
  std::vector<uint64_t> s1 = step(s, "(set-a)");
  EXPECT_TRUE(test_bit(s1.data(), fact(t, "(a)")));
  EXPECT_FALSE(test_bit(s1.data(), fact(t, "(d)")));
  // The effect condition reads the state before the step: c is false, so no e.
  std::vector<uint64_t> s2 = step(s1, "(set-b)");
  EXPECT_FALSE(test_bit(s2.data(), fact(t, "(e)")));
  EXPECT_TRUE(test_bit(s2.data(), fact(t, "(d)")));  // derived: a and b
  std::vector<uint64_t> s3 = step(step(s1, "(set-c)"), "(set-b)");
  EXPECT_TRUE(test_bit(s3.data(), fact(t, "(e)")));
  // Deletes before adds: swap deletes and adds b, which stays true.
  std::vector<uint64_t> s4 = step(s3, "(swap)");
  EXPECT_TRUE(test_bit(s4.data(), fact(t, "(b)")));
  EXPECT_TRUE(test_bit(s4.data(), fact(t, "(f)")));
  EXPECT_FALSE(gen.is_applicable(op(t, "(set-a)"), s4.data()));  // a holds: (not (a)) fails
}

TEST(StateRegistry, InternsStatesByTheirBits) {
  auto l = testing::load_strings(kDomain, kProblem);
  const Task& t = l->t;
  AxiomEvaluator axioms(t);
  StateRegistry registry(t, 1);  // one extra word, as a world id would take
  ASSERT_EQ(registry.words(), registry.symbolic_words() + 1);
  std::vector<uint64_t> bits = registry.initial_bits(axioms);
  ASSERT_EQ(bits.size(), registry.words());
  EXPECT_EQ(bits.back(), 0u);
  std::vector<StateId> ids;
  for (uint64_t world = 0; world < 5000; ++world) {
    bits.back() = world;
    auto [id, fresh] = registry.insert(bits.data());
    EXPECT_TRUE(fresh);
    ids.push_back(id);
  }
  EXPECT_EQ(registry.size(), 5000u);
  for (uint64_t world = 0; world < 5000; world += 101) {
    bits.back() = world;
    auto [id, fresh] = registry.insert(bits.data());
    EXPECT_FALSE(fresh);
    EXPECT_EQ(id, ids[world]);
    EXPECT_EQ(registry.bits(id)[registry.words() - 1], world);
  }
}

}  // namespace
}  // namespace betty::planner
