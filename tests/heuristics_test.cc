// Heuristic tests: the registry, values against h* and each other on sampled states (shared
// benchmarks), the richer PDDL (conditional effects, axioms, negative preconditions), landmarks.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "planner/heuristics/heuristic.h"
#include "planner/heuristics/landmarks.h"
#include "planner/state.h"
#include "planner/successors.h"
#include "tests/search_util.h"
#include "tests/test_util.h"

namespace betty::planner {
namespace {

const std::string kBench = BETTY_BENCHMARKS_DIR;

using testing::load_files;
using testing::load_strings;
using testing::Loaded;

// h* by blind A* from `bits` (a copy of the task with that initial state).
int64_t optimal_cost_from(const Task& task, const uint64_t* bits) {
  Task copy = task;
  copy.init.clear();
  for (FactId f = 0; f < task.num_facts(); ++f) {
    if (!task.facts[f].derived && test_bit(bits, f)) copy.init.push_back(f);
  }
  SearchResult r = search(copy, astar("blind"));
  return r.status == SearchStatus::kSolved ? r.cost : Heuristic::kDeadEnd;
}

// On states sampled by random walks: hmax <= lmcut <= h* (with either tie-breaking), and
// blind <= h*.
// `some_exact`: some sampled LM-cut value must be recognised as h+ (rare with conditional
// effects, whose relaxed operators each count the operator's full cost in the relaxed plan).
void check_heuristic_order(const Task& task, int samples, int walk, bool some_exact = true) {
  AxiomEvaluator axioms(task);
  StateRegistry reg(task);
  SuccessorGenerator gen(task);
  auto hmax = make_heuristic("hmax", task, CostType::kNormal);
  auto lmcut = make_heuristic("lmcut", task, CostType::kNormal);
  auto alt = make_heuristic("lmcut-alt", task, CostType::kNormal);
  auto blind = make_heuristic("blind", task, CostType::kNormal);
  std::mt19937 rng(12345);
  std::vector<uint32_t> ops;
  int exact = 0;
  for (int s = 0; s < samples; ++s) {
    std::vector<uint64_t> bits = reg.initial_bits(axioms), next(bits.size());
    int steps = static_cast<int>(rng() % (walk + 1));
    for (int k = 0; k < steps; ++k) {
      gen.applicable(bits.data(), ops);
      if (ops.empty()) break;
      gen.apply(ops[rng() % ops.size()], bits.data(), next.data());
      axioms.evaluate(next.data());
      bits.swap(next);
    }
    int64_t star = optimal_cost_from(task, bits.data());
    EvaluationRequest ask;
    gen.applicable(bits.data(), ops);
    ask.h_plus = true;
    ask.losses_of = &ops;
    Evaluation ec, ea;
    lmcut->evaluate(Heuristic::kNoState, bits.data(), ask, ec);
    alt->evaluate(Heuristic::kNoState, bits.data(), ask, ea);
    const int64_t hm = hmax->value(bits.data()), lc = ec.value, la = ea.value;
    const bool lc_exact = ec.is_h_plus, la_exact = ea.is_h_plus;
    // A value known to be h+ bounds every other delete-relaxation estimate.
    if (lc_exact) {
      EXPECT_LE(la, lc) << "sample " << s;
    }
    if (la_exact) {
      EXPECT_LE(lc, la) << "sample " << s;
    }
    exact += lc_exact ? 1 : 0;
    EXPECT_LE(hm, lc) << "sample " << s;
    EXPECT_LE(hm, la) << "sample " << s;
    EXPECT_EQ(lc == Heuristic::kDeadEnd, la == Heuristic::kDeadEnd) << "sample " << s;
    EXPECT_LE(blind->value(bits.data()), star) << "sample " << s;
    if (star == Heuristic::kDeadEnd) {
      continue;  // a dead end: any value is admissible
    }
    EXPECT_LE(lc, star) << "sample " << s;
    EXPECT_LE(la, star) << "sample " << s;
    // Successor bounds (deferred evaluation): value minus the operator's loss is at most the
    // successor's h*. Checked on a few samples: each successor needs a blind search.
    if (s % 8 != 0) continue;
    gen.applicable(bits.data(), ops);
    for (uint32_t op : ops) {
      std::vector<uint64_t> child(bits.size());
      gen.apply(op, bits.data(), child.data());
      axioms.evaluate(child.data());
      int64_t child_star = optimal_cost_from(task, child.data());
      int64_t loss = ec.successor_loss(op), loss_alt = ea.successor_loss(op);
      EXPECT_GE(loss, 0);
      EXPECT_LE(loss, task.operators[op].cost);
      if (child_star == Heuristic::kDeadEnd) continue;
      EXPECT_LE(lc - loss, child_star) << "sample " << s << " op " << op;
      EXPECT_LE(la - loss_alt, child_star) << "sample " << s << " op " << op;
    }
  }
  if (some_exact) {
    EXPECT_GT(exact, 0) << "no sampled value was recognised as h+";
  }
}

// The one list of heuristics: every name makes its heuristic, of that name; an unknown one none.
TEST(Heuristics, TheRegistryMakesEveryHeuristicItNames) {
  auto l = load_files(BETTY_SOURCE_DIR "/domains/tool-use/domain.pddl",
                      BETTY_SOURCE_DIR "/problems/tool-use/three-sticks.pddl");
  for (const HeuristicInfo& info : heuristics()) {
    std::unique_ptr<Heuristic> h = make_heuristic(info.name, l->t, CostType::kNormal);
    ASSERT_NE(h, nullptr) << info.name;
    EXPECT_EQ(h->name(), info.name);
    EXPECT_EQ(heuristic_info(info.name), &info);
  }
  EXPECT_EQ(make_heuristic("nonsense", l->t, CostType::kNormal), nullptr);
  EXPECT_EQ(heuristic_info("nonsense"), nullptr);
  EXPECT_EQ(heuristic_names(true), "blind, hmax, lmcut, lmcut-alt");
}

TEST(Heuristics, HmaxBelowLmCutBelowOptimalOnSampledStates) {
  auto blocks = load_files(kBench + "/blocks/domain.pddl", kBench + "/blocks/probBLOCKS-6-0.pddl");
  check_heuristic_order(blocks->t, 25, 20);
  auto depot = load_files(kBench + "/depot/domain.pddl", kBench + "/depot/p02.pddl");
  check_heuristic_order(depot->t, 15, 15);
}

TEST(Heuristics, AdmissibleWithConditionalEffectsAndAxioms) {
  // A lift whose stop action serves, with conditional effects, every passenger for that floor;
  // `all-served` is derived. Shared costs keep LM-cut admissible here.
  const char* domain = R"(
  (define (domain lift) (:requirements :adl :derived-predicates)
    (:types floor passenger)
    (:predicates (lift-at ?f - floor) (boarded ?p - passenger) (served ?p - passenger)
                 (destin ?p - passenger ?f - floor) (origin ?p - passenger ?f - floor) (next ?a ?b - floor)
                 (all-served))
    (:derived (all-served) (forall (?p - passenger) (served ?p)))
    (:action stop :parameters (?f - floor) :precondition (lift-at ?f)
      :effect (and (forall (?p - passenger) (when (and (boarded ?p) (destin ?p ?f))
                                               (and (served ?p) (not (boarded ?p)))))
                   (forall (?p - passenger) (when (and (origin ?p ?f) (not (served ?p))) (boarded ?p)))))
    (:action move :parameters (?a ?b - floor) :precondition (and (lift-at ?a) (or (next ?a ?b) (next ?b ?a)))
      :effect (and (lift-at ?b) (not (lift-at ?a)))))
  )";
  const char* problem = R"(
  (define (problem p) (:domain lift)
    (:objects f1 f2 f3 f4 - floor p1 p2 p3 p4 - passenger)
    (:init (lift-at f2) (next f1 f2) (next f2 f3) (next f3 f4)
           (origin p1 f1) (destin p1 f4) (origin p2 f4) (destin p2 f1)
           (origin p3 f2) (destin p3 f3) (origin p4 f3) (destin p4 f1))
    (:goal (all-served))))";
  auto l = load_strings(domain, problem);
  ASSERT_TRUE(l->t.has_conditional_effects());
  ASSERT_TRUE(l->t.has_axioms());
  check_heuristic_order(l->t, 30, 12, /*some_exact=*/false);
  SearchResult blind = solve(*l, astar("blind"));
  SearchResult lmcut = solve(*l, astar("lmcut"));
  SearchResult hmax = solve(*l, astar("hmax"));
  ASSERT_EQ(blind.status, SearchStatus::kSolved);
  EXPECT_EQ(lmcut.cost, blind.cost);
  EXPECT_EQ(hmax.cost, blind.cost);
}

// A goal that wants a derived fact false: (alarm) holds while some room has smoke, and venting a
// room clears it. h* = 2. The relaxation reaches "not alarm" once every axiom deriving it has a
// false body (the complement of each (smoke r)), so the heuristics see both vents; dropping the
// condition, as before, gave 0 everywhere.
TEST(Heuristics, NegatedDerivedGoalsCount) {
  auto l = load_strings(R"(
  (define (domain alarm) (:requirements :derived-predicates :negative-preconditions)
    (:predicates (smoke ?r) (room ?r) (alarm))
    (:derived (alarm) (exists (?r) (smoke ?r)))
    (:action vent :parameters (?r) :precondition (and (room ?r) (smoke ?r))
      :effect (not (smoke ?r))))
  )",
                        R"(
  (define (problem p) (:domain alarm) (:objects r1 r2 r3)
    (:init (room r1) (room r2) (room r3) (smoke r1) (smoke r2))
    (:goal (not (alarm))))
  )");
  AxiomEvaluator axioms(l->t);
  StateRegistry reg(l->t);
  auto init = reg.initial_bits(axioms);
  const std::map<std::string, int64_t> want = {
      {"hmax", 1}, {"hadd", 2}, {"ff", 2}, {"lmcut", 2}, {"lmcut-alt", 2}};
  for (const auto& [name, value] : want) {
    auto h = make_heuristic(name, l->t, CostType::kNormal);
    EXPECT_EQ(h->value(init.data()), value) << name;
  }
  EXPECT_EQ(solve(*l, astar("lmcut")).cost, 2);
  check_heuristic_order(l->t, 20, 4);
}

// A derived fact on a positive cycle: (linked a b) holds through a -> c -> b, and (linked c b)
// through c -> a -> c -> b as well; only c -> b can be cut, which makes both false. The negated
// bodies alone would need "not (linked a b)" to reach "not (linked c b)" and the other way round,
// and a least fixpoint reaches neither: a false dead end. Such negations are left free instead
// (h = 0 <= h* = 1).
TEST(Heuristics, NegatedCyclicDerivedFactsStayFree) {
  auto l = load_strings(R"(
  (define (domain links) (:requirements :derived-predicates :negative-preconditions)
    (:predicates (edge ?x ?y) (linked ?x ?y) (cuttable ?x ?y))
    (:derived (linked ?x ?y) (or (edge ?x ?y) (exists (?z) (and (edge ?x ?z) (linked ?z ?y)))))
    (:action cut :parameters (?x ?y) :precondition (and (cuttable ?x ?y) (edge ?x ?y))
      :effect (not (edge ?x ?y))))
  )",
                        R"(
  (define (problem p) (:domain links) (:objects a b c)
    (:init (edge a c) (edge c a) (edge c b) (cuttable c b))
    (:goal (not (linked a b))))
  )");
  AxiomEvaluator axioms(l->t);
  StateRegistry reg(l->t);
  auto init = reg.initial_bits(axioms);
  for (const char* name : {"hmax", "hadd", "ff", "lmcut"}) {
    auto h = make_heuristic(name, l->t, CostType::kNormal);
    EXPECT_EQ(h->value(init.data()), 0) << name;
  }
  SearchResult r = solve(*l, astar("lmcut"));
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_EQ(r.cost, 1);
}

TEST(Heuristics, LmCutCountsNegativePreconditions) {
  // A door must be closed before it is locked; closing it unlocks the latch as a conditional
  // effect. With "closed" as a negative condition on "open", LM-cut must pay for closing: h* = 2
  // from the start (close, lock). Relaxing the negative precondition away gave 1.
  const char* domain = R"(
  (define (domain door) (:requirements :negative-preconditions :conditional-effects)
    (:predicates (open ?d) (locked ?d) (latched ?d) (door ?d))
    (:action close :parameters (?d) :precondition (door ?d)
      :effect (and (not (open ?d)) (when (latched ?d) (not (latched ?d)))))
    (:action lock :parameters (?d) :precondition (and (door ?d) (not (open ?d)) (not (latched ?d)))
      :effect (locked ?d))
    (:action open :parameters (?d) :precondition (door ?d) :effect (and (open ?d) (latched ?d))))
  )";
  const char* problem = R"(
  (define (problem p) (:domain door) (:objects d1 d2 d3)
    (:init (door d1) (door d2) (door d3) (open d1) (open d2) (latched d2))
    (:goal (and (locked d1) (locked d2) (locked d3) (not (open d3))))))";
  auto l = load_strings(domain, problem);
  AxiomEvaluator axioms(l->t);
  StateRegistry reg(l->t);
  auto init = reg.initial_bits(axioms);
  for (const char* name : {"lmcut", "lmcut-alt"}) {
    auto h = make_heuristic(name, l->t, CostType::kNormal);
    EXPECT_EQ(h->value(init.data()), 5) << name;  // close d1, d2; lock d1, d2, d3
  }
  // The other relaxation heuristics keep the negative conditions too. h_FF: the same five steps
  // (closing d2 also clears its latch); h_max: lock d1 or d2 after closing it; h_add: 2 for d1, 3
  // for d2 (close, close again for the latch, lock), 1 for d3. Dropping them gave 3, 1 and 3.
  const std::map<std::string, int64_t> want = {{"ff", 5}, {"hmax", 2}, {"hadd", 6}};
  for (const auto& [name, value] : want) {
    auto h = make_heuristic(name, l->t, CostType::kNormal);
    EXPECT_EQ(h->value(init.data()), value) << name;
  }
  SearchResult blind = solve(*l, astar("blind"));
  ASSERT_EQ(blind.status, SearchStatus::kSolved);
  EXPECT_EQ(blind.cost, 5);
  EXPECT_EQ(solve(*l, astar("lmcut")).cost, 5);
  EXPECT_EQ(solve(*l, astar("hmax")).cost, 5);
  check_heuristic_order(l->t, 40, 8);
}

TEST(Landmarks, ToolUseChainHasTheExpectedLandmarks) {
  auto l = load_files(BETTY_SOURCE_DIR "/domains/tool-use/domain.pddl",
                      BETTY_SOURCE_DIR "/problems/tool-use/three-sticks.pddl");
  auto h = make_heuristic("lmcount", l->t, CostType::kOne);
  auto* lm = dynamic_cast<LandmarkCountHeuristic*>(h.get());
  ASSERT_NE(lm, nullptr);
  std::set<std::string> names;
  for (size_t i = 0; i < lm->num_landmarks(); ++i) names.insert(lm->name(l->t, i));
  // Every plan holds each stick in turn and brings s2, s3 and the meat within reach.
  for (const char* f :
       {"(holding s1)", "(holding s2)", "(holding s3)", "(in-reach s2)", "(in-reach s3)",
        "(in-reach meat)", "(eaten meat)", "(beak-free)", "(in-reach s1)"}) {
    EXPECT_TRUE(names.count(f)) << f;
  }
  // Orderings: (holding s3) needs (in-reach s3), which needs (holding s2).
  auto index = [&](const std::string& n) {
    for (size_t i = 0; i < lm->landmarks().size(); ++i) {
      if (lm->name(l->t, i) == n) return static_cast<uint32_t>(i);
    }
    return uint32_t{0xffffffff};
  };
  const auto& preds = lm->predecessors()[index("(holding s3)")];
  EXPECT_TRUE(std::count(preds.begin(), preds.end(), index("(in-reach s3)")));
  EXPECT_TRUE(std::count(preds.begin(), preds.end(), index("(holding s2)")));
  EXPECT_FALSE(std::count(preds.begin(), preds.end(), index("(eaten meat)")));
}

TEST(Landmarks, CountFollowsThePath) {
  auto l = load_files(BETTY_SOURCE_DIR "/domains/tool-use/domain.pddl",
                      BETTY_SOURCE_DIR "/problems/tool-use/two-sticks.pddl");
  LandmarkCountHeuristic lm(l->t, CostType::kOne);
  AxiomEvaluator axioms(l->t);
  StateRegistry reg(l->t);
  SuccessorGenerator gen(l->t);
  auto [s0, fresh] = reg.insert(reg.initial_bits(axioms).data());
  lm.notify_initial(s0, reg.bits(s0));
  int64_t h0 = lm.value(reg.bits(s0), s0);
  // Initially true landmarks (beak-free, in-reach short-stick, and the complements "not
  // in-reach" of the long stick and the meat, which raking requires) are accepted already.
  EXPECT_EQ(lm.num_landmarks(), 9u);
  EXPECT_EQ(h0, static_cast<int64_t>(lm.num_landmarks()) - 4);
  std::vector<uint32_t> ops;
  gen.applicable(reg.bits(s0), ops);
  ASSERT_EQ(ops.size(), 1u);  // pick-up short-stick
  // It achieves a landmark due next, (holding short-stick): a preferred operator.
  EvaluationRequest ask;
  ask.preferred = true;
  Evaluation e;
  lm.evaluate(s0, reg.bits(s0), ask, e);
  EXPECT_EQ(e.value, h0);
  EXPECT_NE(std::find(e.preferred.begin(), e.preferred.end(), ops[0]), e.preferred.end());
  std::vector<uint64_t> next(reg.words());
  gen.apply(ops[0], reg.bits(s0), next.data());
  auto [s1, fresh1] = reg.insert(next.data());
  lm.notify_transition(s0, s1, reg.bits(s1), fresh1);
  // (holding short-stick) is accepted now; (beak-free) is false again but is not a goal.
  EXPECT_EQ(lm.value(reg.bits(s1), s1), h0 - 1);
  // Asked without a state (no path to go by), it counts the landmarks false in the state.
  EXPECT_EQ(lm.value(reg.bits(s1)), static_cast<int64_t>(lm.num_landmarks()) - 4);
  // lmcount-gn counts (beak-free) again: every achiever of (holding long-stick), not accepted
  // yet, requires it (a greedy-necessary ordering).
  LandmarkCountHeuristic gn(l->t, CostType::kOne, "lmcount-gn");
  gn.notify_initial(s0, reg.bits(s0));
  gn.notify_transition(s0, s1, reg.bits(s1), true);
  EXPECT_EQ(gn.value(reg.bits(s1), s1), h0);
  // lmcount-natural has no complements: (beak-free), (in-reach short-stick) are accepted at once.
  LandmarkCountHeuristic natural(l->t, CostType::kOne, "lmcount-natural");
  EXPECT_EQ(natural.num_landmarks(), 7u);
  natural.notify_initial(s0, reg.bits(s0));
  EXPECT_EQ(natural.value(reg.bits(s0), s0), 5);
}

constexpr const char* kBlocks = R"(
(define (domain blocks) (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick-up :parameters (?x)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
  (:action put-down :parameters (?x)
    :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
  (:action stack :parameters (?x ?y)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
  (:action unstack :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))
)";

// Building a on b on c from the table: stacking b on c needs (holding b), which is mutex with
// (on a b) (one mutex group holds (clear b), (holding b) and every (on ? b)), so (on b c) is
// reasonably ordered before (on a b); and not the other way round.
TEST(Landmarks, AGoalThatAnotherGoalUndoesComesAfterIt) {
  auto l = testing::load_strings(kBlocks, R"(
(define (problem tower) (:domain blocks) (:objects a b c)
  (:init (ontable a) (ontable b) (ontable c) (clear a) (clear b) (clear c) (handempty))
  (:goal (and (on a b) (on b c))))
)");
  LandmarkCountHeuristic lm(l->t, CostType::kOne);
  auto index = [&](const std::string& n) {
    for (size_t i = 0; i < lm.landmarks().size(); ++i) {
      if (lm.name(l->t, i) == n) return static_cast<uint32_t>(i);
    }
    return uint32_t{0xffffffff};
  };
  const uint32_t ab = index("(on a b)"), bc = index("(on b c)");
  ASSERT_NE(ab, 0xffffffffu);
  ASSERT_NE(bc, 0xffffffffu);
  const auto& before_ab = lm.predecessors()[ab];
  const auto& before_bc = lm.predecessors()[bc];
  EXPECT_TRUE(std::count(before_ab.begin(), before_ab.end(), bc));
  EXPECT_FALSE(std::count(before_bc.begin(), before_bc.end(), ab));
  EXPECT_GE(lm.num_reasonable_orderings(), 1u);
  // Without mutex groups there is nothing to order by.
  Task bare = l->t;
  bare.mutex_groups.clear();
  LandmarkCountHeuristic plain(bare, CostType::kOne);
  EXPECT_EQ(plain.num_reasonable_orderings(), 0u);
}

// Every way to finish needs one key, and there are two: neither is a landmark, (has k1) or
// (has k2) is, ordered before (done). Taking a key reaches it.
TEST(Landmarks, OneOfTwoKeysIsADisjunctiveLandmark) {
  auto l = testing::load_strings(R"(
(define (domain keys) (:requirements :strips :typing)
  (:types key)
  (:predicates (free) (has ?k - key) (done))
  (:action take :parameters (?k - key) :precondition (free) :effect (and (has ?k) (not (free))))
  (:action finish :parameters (?k - key) :precondition (has ?k) :effect (done)))
)",
                                 "(define (problem p) (:domain keys) (:objects k1 k2 - key) "
                                 "(:init (free)) (:goal (done)))");
  const Task& t = l->t;
  LandmarkCountHeuristic lm(t, CostType::kOne);
  ASSERT_EQ(lm.num_disjunctive(), 1u);
  size_t d = lm.num_landmarks(), done = lm.num_landmarks();
  for (size_t i = 0; i < lm.num_landmarks(); ++i) {
    if (lm.members(i).size() == 2) d = i;
    if (lm.name(t, i) == "(done)") done = i;
  }
  ASSERT_LT(d, lm.num_landmarks());
  ASSERT_LT(done, lm.num_landmarks());
  std::set<std::string> names;
  for (FactId f : lm.members(d)) names.insert(t.fact_name(f));
  EXPECT_EQ(names, (std::set<std::string>{"(has k1)", "(has k2)"}));
  const auto& before_done = lm.predecessors()[done];
  EXPECT_TRUE(std::count(before_done.begin(), before_done.end(), d));
  // Both possible first achievers of the disjunction require (free): it holds just before the
  // disjunction is first reached (a greedy-necessary ordering).
  std::vector<uint32_t> gn = lm.greedy_necessary_predecessors(d);
  ASSERT_EQ(gn.size(), 1u);
  EXPECT_EQ(lm.name(t, gn[0]), "(free)");
  // Initially (done) and the disjunction are to go; after taking a key, only (done).
  AxiomEvaluator axioms(t);
  StateRegistry reg(t);
  SuccessorGenerator gen(t);
  auto [s0, fresh] = reg.insert(reg.initial_bits(axioms).data());
  lm.notify_initial(s0, reg.bits(s0));
  EXPECT_EQ(lm.value(reg.bits(s0), s0), 2);
  std::vector<uint32_t> ops;
  gen.applicable(reg.bits(s0), ops);
  ASSERT_EQ(ops.size(), 2u);
  std::vector<uint64_t> next(reg.words());
  gen.apply(ops[1], reg.bits(s0), next.data());
  auto [s1, fresh1] = reg.insert(next.data());
  lm.notify_transition(s0, s1, reg.bits(s1), fresh1);
  EXPECT_EQ(lm.value(reg.bits(s1), s1), 1);
}

// (done) has two achievers, but one of them needs (r), which only (done) leads to: finish-a is the
// only possible first achiever, so what it requires, (p) and (q), holds just before (done) is
// first reached (greedy-necessary orderings); finish-b alone requires just (p).
TEST(Landmarks, GreedyNecessaryOrderingsComeFromTheFirstAchievers) {
  auto l = testing::load_strings(R"(
(define (domain first) (:requirements :strips)
  (:predicates (p) (q) (r) (done) (start))
  (:action get-p :precondition (start) :effect (p))
  (:action get-q :precondition (start) :effect (q))
  (:action finish-a :precondition (and (p) (q)) :effect (done))
  (:action make-r :precondition (done) :effect (r))
  (:action finish-b :precondition (and (p) (r)) :effect (done)))
)",
                                 "(define (problem x) (:domain first) (:init (start)) "
                                 "(:goal (done)))");
  LandmarkCountHeuristic lm(l->t, CostType::kOne);
  auto index = [&](const std::string& n) {
    for (size_t i = 0; i < lm.num_landmarks(); ++i)
      if (lm.name(l->t, i) == n) return static_cast<uint32_t>(i);
    return uint32_t{0xffffffff};
  };
  const uint32_t done = index("(done)"), p = index("(p)"), q = index("(q)");
  ASSERT_NE(done, 0xffffffffu);
  ASSERT_NE(q, 0xffffffffu);
  std::vector<uint32_t> gn = lm.greedy_necessary_predecessors(done);
  std::sort(gn.begin(), gn.end());
  std::vector<uint32_t> want = {p, q};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(gn, want);
}

}  // namespace
}  // namespace betty::planner
