// Grounding tests on small tasks whose counts are worked out by hand in the comments.
#include "planner/grounder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "pddl/parser.h"
#include "tests/test_util.h"

namespace betty::planner {
namespace {

using testing::Loaded;

std::unique_ptr<Loaded> load(const std::string& domain, const std::string& problem) {
  return testing::load_strings(domain, problem);
}

std::set<std::string> fact_names(const Task& t) {
  std::set<std::string> s;
  for (size_t f = 0; f < t.num_facts(); ++f) s.insert(t.fact_name(static_cast<FactId>(f)));
  return s;
}

std::set<std::string> operator_names(const Task& t) {
  std::set<std::string> s;
  for (size_t o = 0; o < t.operators.size(); ++o) s.insert(t.operator_name(o));
  return s;
}

TEST(Grounder, ReachabilityPrunesAtomsAndOperators) {
  // Rooms a, b, c; c is not adjacent to anything, and a-a is "adjacent" but excluded by (not (=)).
  auto l = load(testing::kGripper, R"(
    (define (problem p) (:domain g)
      (:objects a b c - room x - ball l r - gripper)
      (:init (at-robby a) (at x a) (free l) (free r) (adjacent a b) (adjacent b a) (adjacent a a))
      (:goal (at x b))))");
  const Task& t = *&l->t;
  // at-robby {a,b}, at x {a,b}, free {l,r}, carry x {l,r}; adjacent is static and folded away.
  EXPECT_EQ(fact_names(t),
            (std::set<std::string>{"(at-robby a)", "(at-robby b)", "(at x a)", "(at x b)",
                                   "(free l)", "(free r)", "(carry x l)", "(carry x r)"}));
  // move a->b, b->a; pick and drop: 2 rooms x 2 grippers each.
  EXPECT_EQ(t.operators.size(), 10u);
  EXPECT_TRUE(operator_names(t).count("(move a b)"));
  EXPECT_FALSE(operator_names(t).count("(move a a)"));
  EXPECT_FALSE(operator_names(t).count("(pick x c l)"));
  for (const auto& op : t.operators) {
    EXPECT_TRUE(op.pre_neg.empty());
    EXPECT_EQ(op.cost, 1);
  }
  EXPECT_TRUE(t.unit_cost);
  EXPECT_EQ(t.init.size(), 4u);
  ASSERT_EQ(t.goal_pos.size(), 1u);
  EXPECT_EQ(t.fact_name(t.goal_pos[0]), "(at x b)");
  EXPECT_FALSE(t.goal_unreachable);
  EXPECT_FALSE(t.has_axioms());
}

TEST(Grounder, StaticallyFalseGoalIsDetected) {
  auto l = load(testing::kGripper, R"(
    (define (problem p) (:domain g)
      (:objects a b c - room x - ball l - gripper)
      (:init (at-robby a) (at x a) (free l) (adjacent a b))
      (:goal (and (at x c) (adjacent a b)))))");
  EXPECT_TRUE(l->t.goal_unreachable);
}

TEST(Grounder, ConditionalEffectsWithForall) {
  const char* domain = R"(
  (define (domain lift) (:requirements :adl)
    (:types floor passenger)
    (:predicates (lift-at ?f - floor) (boarded ?p - passenger) (served ?p - passenger)
                 (destin ?p - passenger ?f - floor) (origin ?p - passenger ?f - floor))
    (:action stop :parameters (?f - floor) :precondition (lift-at ?f)
      :effect (and (forall (?p - passenger) (when (and (boarded ?p) (destin ?p ?f))
                                               (and (served ?p) (not (boarded ?p)))))
                   (forall (?p - passenger) (when (and (origin ?p ?f) (not (served ?p))) (boarded ?p)))))
    (:action up :parameters (?a ?b - floor) :precondition (lift-at ?a)
      :effect (and (lift-at ?b) (not (lift-at ?a)))))
  )";
  auto l = load(domain, R"(
    (define (problem p) (:domain lift)
      (:objects f1 f2 - floor p1 p2 - passenger)
      (:init (lift-at f1) (origin p1 f1) (destin p1 f2) (origin p2 f2) (destin p2 f1))
      (:goal (and (served p1) (served p2)))))");
  const Task& t = l->t;
  // lift-at {f1,f2}, boarded {p1,p2}, served {p1,p2}
  EXPECT_EQ(t.num_facts(), 6u);
  // stop f1, stop f2, up x 4 (including a->a, which has an effect and is kept)
  EXPECT_EQ(t.operators.size(), 6u);
  for (size_t o = 0; o < t.operators.size(); ++o) {
    if (t.operator_name(o) != "(stop f1)") continue;
    // p2 is delivered at f1 (2 effects, condition boarded p2), p1 boards at f1 (1 effect,
    // conditions: not served p1). Static origin/destin are folded.
    const auto& op = t.operators[o];
    ASSERT_EQ(op.effects.size(), 3u);
    int with_pos = 0, with_neg = 0;
    for (const auto& e : op.effects) {
      with_pos += e.cond_pos.size() == 1 ? 1 : 0;
      with_neg += e.cond_neg.size() == 1 ? 1 : 0;
    }
    EXPECT_EQ(with_pos, 2);
    EXPECT_EQ(with_neg, 1);
  }
  EXPECT_TRUE(t.has_conditional_effects());
}

const char* kGraph = R"(
(define (domain graph) (:requirements :adl :derived-predicates)
  (:types node)
  (:predicates (start ?x - node) (edge ?x ?y - node) (reach ?x - node) (blocked ?x - node))
  (:derived (reach ?x - node)
     (and (not (blocked ?x)) (or (start ?x) (exists (?y - node) (and (edge ?y ?x) (reach ?y))))))
  (:action unset :parameters (?x - node) :precondition (start ?x) :effect (not (start ?x)))
  (:action block :parameters (?x - node) :precondition (reach ?x) :effect (blocked ?x)))
)";

TEST(Grounder, DerivedPredicatesBecomeAxioms) {
  auto l = load(kGraph, R"(
    (define (problem p) (:domain graph)
      (:objects n1 n2 n3 n4 - node)
      (:init (start n1) (edge n1 n2) (edge n2 n3) (edge n4 n1))
      (:goal (reach n3))))");
  const Task& t = l->t;
  // start n1; reach n1..n3 (n4 has no start and no incoming edge); blocked n1..n3.
  EXPECT_EQ(fact_names(t),
            (std::set<std::string>{"(start n1)", "(reach n1)", "(reach n2)", "(reach n3)",
                                   "(blocked n1)", "(blocked n2)", "(blocked n3)"}));
  // reach n1 :- not blocked n1, start n1;  reach n2 :- not blocked n2, reach n1;  reach n3
  // likewise.
  ASSERT_EQ(t.axioms.size(), 3u);
  for (const auto& ax : t.axioms) {
    EXPECT_EQ(ax.body_pos.size(), 1u);
    EXPECT_EQ(ax.body_neg.size(), 1u);
    EXPECT_EQ(ax.stratum, 0);
  }
  EXPECT_EQ(t.num_strata, 1);
  // unset n1; block n1..n3
  EXPECT_EQ(t.operators.size(), 4u);
}

TEST(Grounder, NegationThroughRecursionIsRefused) {
  const char* domain = R"(
  (define (domain bad) (:requirements :adl :derived-predicates)
    (:predicates (p) (q) (r))
    (:derived (p) (not (q)))
    (:derived (q) (not (p)))
    (:action a :effect (r)))
  )";
  pddl::Domain d = pddl::parse_domain_string(domain);
  pddl::Problem p = pddl::parse_problem_string("(define (problem x) (:domain bad) (:goal (p)))", d);
  try {
    ground(d, p);
    FAIL();
  } catch (const pddl::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not stratifiable"), std::string::npos) << e.what();
  }
}

TEST(Grounder, StrataOrderNegatedDerivedPredicates) {
  const char* domain = R"(
  (define (domain s) (:requirements :adl :derived-predicates)
    (:predicates (base) (low) (high))
    (:derived (low) (base))
    (:derived (high) (not (low)))
    (:action toggle :precondition (not (base)) :effect (base)))
  )";
  auto l = load(domain, "(define (problem x) (:domain s) (:goal (high)))");
  EXPECT_EQ(l->t.num_strata, 2);
  for (const auto& ax : l->t.axioms) {
    EXPECT_EQ(ax.stratum, l->t.fact_name(ax.head) == "(high)" ? 1 : 0);
  }
}

TEST(Grounder, DisjunctionsBecomeAuxiliaryFacts) {
  const char* domain = R"(
  (define (domain d) (:requirements :adl)
    (:predicates (p ?x) (q ?x) (done ?x))
    (:action a :parameters (?x) :precondition (and (or (p ?x) (q ?x)) (not (done ?x))) :effect (done ?x))
    (:action mk :parameters (?x) :precondition (p ?x) :effect (q ?x))
    (:action unp :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))
  )";
  auto l =
      load(domain,
           R"((define (problem x) (:domain d) (:objects o1 o2) (:init (p o1)) (:goal (done o1))))");
  const Task& t = l->t;
  // Facts: p o1, q o1, done o1 (o2 has nothing), plus one auxiliary for (or (p o1) (q o1)).
  EXPECT_EQ(t.num_facts(), 4u);
  int aux = 0;
  for (const auto& f : t.facts) aux += f.predicate < 0 ? 1 : 0;
  EXPECT_EQ(aux, 1);
  EXPECT_EQ(t.axioms.size(), 2u);
  // a o1, mk o1, unp o1; a o2 needs (p o2) or (q o2), both unreachable.
  EXPECT_EQ(operator_names(t), (std::set<std::string>{"(a o1)", "(mk o1)", "(unp o1)"}));
}

TEST(Grounder, ActionCostsFromFunctions) {
  const char* domain = R"(
  (define (domain c) (:requirements :typing :action-costs)
    (:types place)
    (:predicates (at ?p - place))
    (:functions (total-cost) - number (dist ?a ?b - place) - number)
    (:action go :parameters (?a ?b - place) :precondition (at ?a)
      :effect (and (at ?b) (not (at ?a)) (increase (total-cost) (dist ?a ?b)))))
  )";
  auto l = load(domain, R"(
    (define (problem x) (:domain c) (:objects a b - place)
      (:init (at a) (= (dist a b) 7) (= (dist b a) 3) (= (dist a a) 0) (= (dist b b) 0))
      (:goal (at b)) (:metric minimize (total-cost))))");
  EXPECT_FALSE(l->t.unit_cost);
  for (size_t o = 0; o < l->t.operators.size(); ++o) {
    std::string n = l->t.operator_name(o);
    int64_t expected = n == "(go a b)" ? 7 : n == "(go b a)" ? 3 : 0;
    EXPECT_EQ(l->t.operators[o].cost, expected) << n;
  }
  pddl::Domain d = pddl::parse_domain_string(domain);
  pddl::Problem p = pddl::parse_problem_string(
      "(define (problem x) (:domain c) (:objects a b - place) (:init (at a)) (:goal (at b)) "
      "(:metric minimize (total-cost)))",
      d);
  EXPECT_THROW(ground(d, p), pddl::InputError);
}

TEST(Grounder, EitherTypesAndConstants) {
  const char* domain = R"(
  (define (domain e) (:requirements :typing)
    (:types cat dog bird)
    (:constants rex - dog)
    (:predicates (fed ?x - (either cat dog)) (hungry ?x - object))
    (:action feed :parameters (?x - (either cat dog)) :precondition (hungry ?x) :effect (fed ?x))
    (:action wake :parameters () :precondition () :effect (hungry rex)))
  )";
  auto l = load(domain, R"((define (problem x) (:domain e) (:objects tom - cat tweety - bird)
      (:init (hungry tom) (hungry tweety)) (:goal (and (fed rex) (fed tom)))))");
  // feed tom, feed rex (after wake); never feed tweety, a bird.
  EXPECT_EQ(operator_names(l->t), (std::set<std::string>{"(feed tom)", "(feed rex)", "(wake)"}));
}

}  // namespace
}  // namespace betty::planner

namespace betty::planner {
namespace {

TEST(Grounder, IrrelevantOperatorsAndFactsArePruned) {
  // Only ?a's position matters for the goal: moving b is irrelevant, and so is (lit ?x), which
  // only irrelevant operators would need.
  const char* domain = R"(
  (define (domain r) (:requirements :strips) (:constants b)
    (:predicates (at ?o ?p) (lit ?p) (road ?p ?q))
    (:action move :parameters (?o ?p ?q) :precondition (and (at ?o ?p) (road ?p ?q))
      :effect (and (at ?o ?q) (not (at ?o ?p))))
    (:action light :parameters (?p) :precondition (at b ?p) :effect (lit ?p)))
  )";
  auto l = load(domain, R"((define (problem x) (:domain r) (:objects a p1 p2)
      (:init (at a p1) (at b p1) (road p1 p2) (road p2 p1)) (:goal (at a p2))))");
  EXPECT_EQ(operator_names(l->t), (std::set<std::string>{"(move a p1 p2)", "(move a p2 p1)"}));
  EXPECT_EQ(fact_names(l->t), (std::set<std::string>{"(at a p1)", "(at a p2)"}));
}

}  // namespace
}  // namespace betty::planner
