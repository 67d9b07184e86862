#include "validator/validator.h"

#include <gtest/gtest.h>

#include "pddl/parser.h"

namespace betty::validator {
namespace {

const char* kDomain = R"(
(define (domain v) (:requirements :adl :derived-predicates :action-costs)
  (:types node)
  (:predicates (at ?x - node) (edge ?x ?y - node) (open ?x - node) (visited ?x - node) (connected ?x - node)
               (alarm))
  (:functions (total-cost) - number (len ?x ?y - node) - number)
  (:derived (connected ?x - node) (or (at ?x) (exists (?y - node) (and (edge ?y ?x) (open ?x) (connected ?y)))))
  (:action go :parameters (?x ?y - node)
    :precondition (and (at ?x) (connected ?y) (not (= ?x ?y)))
    :effect (and (at ?y) (not (at ?x)) (visited ?y)
                 (forall (?z - node) (when (and (visited ?z) (not (= ?z ?y))) (alarm)))
                 (increase (total-cost) (len ?x ?y))))
  (:action unlock :parameters (?x - node) :precondition (not (open ?x))
    :effect (and (open ?x) (increase (total-cost) 2))))
)";

const char* kProblem = R"(
(define (problem vp) (:domain v) (:objects a b c - node)
  (:init (at a) (edge a b) (edge b c) (= (len a b) 5) (= (len b c) 1) (= (len a c) 9) (= (len b a) 5)
         (= (len c b) 1) (= (len c a) 9))
  (:goal (and (at c) (not (alarm))))
  (:metric minimize (total-cost)))
)";

class ValidatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    d = pddl::parse_domain_string(kDomain);
    p = pddl::parse_problem_string(kProblem, d);
  }
  Result run(const std::string& plan) { return validate(d, p, parse_plan(plan, "plan")); }
  pddl::Domain d;
  pddl::Problem p;
};

TEST_F(ValidatorTest, ValidPlanWithDerivedPredicatesAndCosts) {
  // c is connected only once b and c are open; going a->c directly costs 9.
  Result r = run("(unlock b)\n(unlock c)\n(go a c)\n; cost = 13 (general cost)\n");
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.cost, 2 + 2 + 9);
  EXPECT_FALSE(r.unit_cost);
}

TEST_F(ValidatorTest, DerivedConditionFails) {
  Result r = run("(unlock b)\n(go a c)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_NE(r.message.find("plan:2:1: step 2 (go a c): precondition not satisfied: (connected c)"),
            std::string::npos)
      << r.message;
}

TEST_F(ValidatorTest, ConditionalEffectFiresAndBreaksTheGoal) {
  // Visiting b then c raises the alarm (b was visited before c).
  Result r = run("(unlock b)\n(unlock c)\n(go a b)\n(go b c)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, -1);
  EXPECT_NE(r.message.find("goal not satisfied: (not (alarm))"), std::string::npos) << r.message;
}

TEST_F(ValidatorTest, BadStepsAreInvalidNotErrors) {
  EXPECT_NE(run("(fly a c)").message.find("unknown action 'fly'"), std::string::npos);
  EXPECT_NE(run("(go a)").message.find("takes 2 argument(s), the plan gives 1"), std::string::npos);
  EXPECT_NE(run("(go a zz)").message.find("unknown object 'zz'"), std::string::npos);
  EXPECT_NE(run("(unlock a)\n(unlock a)").message.find("step 2"), std::string::npos);
  EXPECT_FALSE(run("").valid);  // the empty plan does not reach the goal
}

TEST(Validator, TypesOfArgumentsAreChecked) {
  pddl::Domain d = pddl::parse_domain_string(
      "(define (domain t) (:types a b) (:predicates (p ?x - a)) (:action act :parameters (?x - a) "
      ":effect (p ?x)))");
  pddl::Problem p = pddl::parse_problem_string(
      "(define (problem q) (:domain t) (:objects x - a y - b) (:goal (p x)))", d);
  EXPECT_TRUE(validate(d, p, parse_plan("(act x)")).valid);
  Result r = validate(d, p, parse_plan("(act y)"));
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.message.find("does not have the type"), std::string::npos) << r.message;
}

TEST(PlanParser, AcceptsCommentsAndRejectsGarbage) {
  Plan plan = parse_plan("; header\n(a b)\n\n(C D e) ; trailing\n; cost = 2 (unit cost)\n");
  ASSERT_EQ(plan.steps.size(), 2u);
  EXPECT_EQ(plan.steps[1].action, "c");
  EXPECT_EQ(plan.steps[1].args, (std::vector<std::string>{"d", "e"}));
  EXPECT_EQ(plan.steps[1].loc.line, 4u);
  EXPECT_THROW(parse_plan("(a (b))"), pddl::InputError);
  EXPECT_THROW(parse_plan("a b"), pddl::InputError);
  EXPECT_THROW(parse_plan("(a b"), pddl::InputError);
  EXPECT_TRUE(parse_plan("; nothing\n").steps.empty());
}

}  // namespace
}  // namespace betty::validator
