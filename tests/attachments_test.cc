// Semantic attachments end to end, with real plugins: the gridworld example and the counter test
// plugin, through PluginWorld, grounding, search, refinement and the validator.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "attachments/plugin_world.h"
#include "planner/search/search.h"
#include "tests/test_util.h"
#include "validator/validator.h"

namespace betty {
namespace {

using attachments::PluginError;
using attachments::PluginWorld;
using planner::SearchAlgorithm;
using planner::SearchOptions;
using planner::SearchResult;
using planner::SearchStatus;

const std::string kSource = BETTY_SOURCE_DIR;
const std::string kGrid = kSource + "/domains/gridworld/domain.pddl";
std::string grid_problem(const std::string& name) {
  return kSource + "/problems/gridworld/" + name;
}

// The gridworld plugin on `map`; `forbid` ("X-Y") makes its transition check reject walks X to Y.
PluginWorld::Config grid_config(const std::string& map, bool cache = true,
                                const std::string& forbid = "") {
  PluginWorld::Config c;
  c.plugin_files = {GRIDWORLD_PLUGIN};
  c.options["gridworld"] = {{"map", grid_problem(map)}};
  if (!forbid.empty()) c.options["gridworld"].emplace_back("forbid", forbid);
  c.cache = cache;
  return c;
}

SearchOptions astar(const std::string& h, planner::WorldModel* world) {
  SearchOptions o;
  o.algorithm = SearchAlgorithm::kAStar;
  o.heuristic = h;
  o.world = world;
  return o;
}

std::vector<std::string> names(const testing::Loaded& l, const SearchResult& r) {
  std::vector<std::string> out;
  for (uint32_t op : r.plan) out.push_back(l.t.operator_name(op));
  return out;
}

// The plan as the validator sees it, checked along the worlds the search went through.
validator::Result check(const testing::Loaded& l, const SearchResult& r, planner::WorldModel* w,
                        bool with_worlds = true) {
  validator::Plan plan;
  for (uint32_t op : r.plan) {
    const planner::Operator& o = l.t.operators[op];
    validator::PlanStep s;
    s.action = l.d.actions[o.action].name;
    for (int a : o.args) s.args.push_back(l.p.objects[a].name);
    plan.steps.push_back(s);
  }
  return validator::validate(l.d, l.p, plan, w, with_worlds ? &r.worlds : nullptr);
}

TEST(Attachments, GroundingNumbersAttachedFactsLastAndKeepsAttachedEffects) {
  auto l = testing::load_files(kGrid, grid_problem("corridor.pddl"));
  const planner::Task& t = l->t;
  ASSERT_GT(t.num_attached_facts, 0u);
  for (size_t f = 0; f < t.num_facts(); ++f) {
    EXPECT_EQ(t.facts[f].attached, t.is_attached(static_cast<planner::FactId>(f))) << f;
  }
  bool walk_has_effect = false;
  for (const planner::Operator& op : t.operators) {
    if (l->d.actions[op.action].name == "walk") {
      ASSERT_EQ(op.attached_effects.size(), 1u);
      walk_has_effect = true;
      // (reachable ?from ?to) is an attached precondition.
      EXPECT_TRUE(std::any_of(op.pre_pos.begin(), op.pre_pos.end(),
                              [&](planner::FactId f) { return t.is_attached(f); }));
    }
  }
  EXPECT_TRUE(walk_has_effect);
  planner::Task proj = planner::optimistic_projection(t);
  EXPECT_EQ(proj.num_facts(), t.num_state_facts());
  for (const planner::Operator& op : proj.operators) {
    for (planner::FactId f : op.pre_pos) EXPECT_LT(f, proj.num_facts());
  }
}

TEST(Attachments, OptimalPlanDependsOnThePluginsAnswers) {
  auto l = testing::load_files(kGrid, grid_problem("corridor.pddl"));
  PluginWorld near(l->d, l->p, grid_config("corridor-near.map"));
  PluginWorld far(l->d, l->p, grid_config("corridor-far.map"));
  SearchResult rn = planner::search(l->t, astar("lmcut", &near));
  SearchResult rf = planner::search(l->t, astar("lmcut", &far));
  ASSERT_EQ(rn.status, SearchStatus::kSolved);
  ASSERT_EQ(rf.status, SearchStatus::kSolved);
  EXPECT_EQ(rn.cost, 15);  // open the door (1 + 2 * 3), then 8 steps
  EXPECT_EQ(names(*l, rn), (std::vector<std::string>{"(open a door1)", "(walk a b)"}));
  EXPECT_EQ(rf.cost, 16);  // the long way round
  EXPECT_EQ(names(*l, rf), (std::vector<std::string>{"(walk a b)"}));
  EXPECT_TRUE(check(*l, rn, &near).valid);
  EXPECT_EQ(check(*l, rn, &near).cost, 15);
  EXPECT_TRUE(check(*l, rf, &far).valid);
}

TEST(Attachments, AStarWithAdmissibleHeuristicsFindsTheBlindOptimum) {
  for (std::string name : {"corridor", "rooms", "warehouse"}) {
    auto l = testing::load_files(kGrid, grid_problem(name + ".pddl"));
    std::string map = name == "corridor" ? "corridor-near.map" : name + ".map";
    PluginWorld world(l->d, l->p, grid_config(map));
    SearchResult blind = planner::search(l->t, astar("blind", &world));
    ASSERT_EQ(blind.status, SearchStatus::kSolved) << name;
    for (std::string h : {"hmax", "lmcut"}) {
      SearchResult r = planner::search(l->t, astar(h, &world));
      ASSERT_EQ(r.status, SearchStatus::kSolved) << name << " " << h;
      EXPECT_EQ(r.cost, blind.cost) << name << " " << h;
      validator::Result v = check(*l, r, &world);
      EXPECT_TRUE(v.valid) << v.message;
      EXPECT_EQ(v.cost, r.cost);
    }
  }
}

TEST(Attachments, CacheIsHitAndNeverChangesAnAnswer) {
  auto l = testing::load_files(kGrid, grid_problem("rooms.pddl"));
  PluginWorld cached(l->d, l->p, grid_config("rooms.map", true));
  PluginWorld uncached(l->d, l->p, grid_config("rooms.map", false));
  for (std::string h : {"blind", "lmcut"}) {
    SearchResult a = planner::search(l->t, astar(h, &cached));
    SearchResult b = planner::search(l->t, astar(h, &uncached));
    EXPECT_EQ(names(*l, a), names(*l, b));
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.stats.expanded, b.stats.expanded);
  }
  uint64_t hits = 0, calls_cached = 0, calls_uncached = 0, hits_uncached = 0;
  for (const auto& ps : cached.stats()) {
    for (const auto& s : ps.symbols) {
      hits += s.cache_hits;
      calls_cached += s.calls;
    }
  }
  for (const auto& ps : uncached.stats()) {
    for (const auto& s : ps.symbols) {
      hits_uncached += s.cache_hits;
      calls_uncached += s.calls;
    }
  }
  EXPECT_GT(hits, 0u);
  EXPECT_EQ(hits_uncached, 0u);
  // Every question the uncached model asked, the cached one either asked once or answered from
  // its cache.
  EXPECT_LT(calls_cached, calls_uncached);
}

TEST(Attachments, SameInputSamePlan) {
  auto l = testing::load_files(kGrid, grid_problem("rooms.pddl"));
  for (SearchAlgorithm alg : {SearchAlgorithm::kAStar, SearchAlgorithm::kLazyGreedy}) {
    std::vector<std::string> first;
    for (int run = 0; run < 2; ++run) {
      PluginWorld world(l->d, l->p, grid_config("rooms.map"));
      SearchOptions o = astar("lmcut", &world);
      o.algorithm = alg;
      if (alg == SearchAlgorithm::kLazyGreedy) o.heuristic = "ff";
      SearchResult r = planner::search(l->t, o);
      ASSERT_EQ(r.status, SearchStatus::kSolved);
      EXPECT_TRUE(check(*l, r, &world).valid);
      if (run == 0) {
        first = names(*l, r);
      } else {
        EXPECT_EQ(names(*l, r), first);
      }
    }
  }
}

TEST(Attachments, RefinementForbidsRejectedTransitionsUntilThePlanIsAccepted) {
  auto l = testing::load_files(kGrid, grid_problem("rooms.pddl"));
  PluginWorld free_world(l->d, l->p, grid_config("rooms.map"));
  SearchResult free_plan = planner::search(l->t, astar("lmcut", &free_world));
  ASSERT_EQ(free_plan.status, SearchStatus::kSolved);
  EXPECT_EQ(free_plan.stats.searches, 1u);
  ASSERT_EQ(names(*l, free_plan)[0], "(walk a c)");
  // Forbid walking from a to c: the plan must change, and cost at least as much.
  PluginWorld world(l->d, l->p, grid_config("rooms.map", true, "A-C"));
  SearchResult r = planner::search(l->t, astar("lmcut", &world));
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  EXPECT_GE(r.stats.searches, 2u);
  EXPECT_GE(r.stats.rejected_transitions, 1u);
  ASSERT_FALSE(r.rejections.empty());
  EXPECT_NE(r.rejections[0].find("(walk a c)"), std::string::npos) << r.rejections[0];
  EXPECT_NE(r.rejections[0].find("gridworld"), std::string::npos) << r.rejections[0];
  for (const std::string& step : names(*l, r)) EXPECT_NE(step, "(walk a c)");
  EXPECT_GE(r.cost, free_plan.cost);
  EXPECT_TRUE(check(*l, r, &world).valid);
}

TEST(Attachments, RefinementProvesUnsolvabilityWhenEveryPlanIsRejected) {
  auto l = testing::load_files(kGrid, grid_problem("corridor.pddl"));
  PluginWorld world(l->d, l->p, grid_config("corridor-near.map", true, "A-B"));
  SearchOptions exact = astar("lmcut", &world);
  exact.learn_rejections = false;
  SearchResult r = planner::search(l->t, exact);
  EXPECT_EQ(r.status, SearchStatus::kUnsolvable);
  // (walk a b) is rejected with the door open and with it closed.
  EXPECT_EQ(r.stats.rejected_transitions, 2u);
  EXPECT_EQ(r.stats.known_rejections, 0u);
  EXPECT_EQ(r.stats.searches, 3u);
  // Learning: having rejected it once, the plugin knows (walk a b) is rejected in every world,
  // and the second search leaves it out before it finds a plan with it.
  PluginWorld learning(l->d, l->p, grid_config("corridor-near.map", true, "A-B"));
  SearchResult learned = planner::search(l->t, astar("lmcut", &learning));
  EXPECT_EQ(learned.status, SearchStatus::kUnsolvable);
  EXPECT_EQ(learned.stats.rejected_transitions, 1u);
  EXPECT_EQ(learned.stats.known_rejections, 1u);
  EXPECT_EQ(learned.stats.searches, 2u);
}

// The counter plugin: the world is a number; (step) adds 1 at cost 1 or 2 at cost 3;
// (at-least ?x) compares with the index of object ?x; option forbid=N rejects reaching N.
const char* kCounterDomain = R"(
(define (domain counting)
  (:requirements :strips :typing :negative-preconditions :conditional-effects
                 :derived-predicates :existential-preconditions :semantic-attachments)
  (:types level)
  (:predicates (target ?x - level) (done) (marked) (high))
  (:attached-predicates counter (at-least ?x - level))
  (:attached-effects counter (step))
  (:derived (high) (exists (?x - level) (and (target ?x) (at-least ?x))))
  (:action inc :parameters () :effect (step))
  (:action mark :parameters (?x - level)
    :precondition (and (target ?x) (not (marked)))
    :effect (when (at-least ?x) (marked)))
  (:action finish :parameters () :precondition (and (high) (marked)) :effect (done)))
)";
const char* kCounterProblem = R"(
(define (problem four) (:domain counting)
  (:objects l0 l1 l2 l3 l4 l5 - level)
  (:init (target l4))
  (:goal (done)))
)";

PluginWorld::Config counter_config(const std::string& forbid = "") {
  PluginWorld::Config c;
  c.plugin_files = {COUNTER_PLUGIN};
  if (!forbid.empty()) c.options["counter"] = {{"forbid", forbid}};
  return c;
}

TEST(Attachments, OutcomesDerivedPredicatesAndConditionalEffects) {
  auto l = testing::load_strings(kCounterDomain, kCounterProblem);
  PluginWorld world(l->d, l->p, counter_config());
  SearchResult blind = planner::search(l->t, astar("blind", &world));
  ASSERT_EQ(blind.status, SearchStatus::kSolved);
  // Reaching 4 costs 8 whichever outcomes are taken (each unit costs 2), then mark and finish.
  EXPECT_EQ(blind.cost, 10);
  for (std::string h : {"hmax", "lmcut"}) {
    SearchResult r = planner::search(l->t, astar(h, &world));
    EXPECT_EQ(r.cost, blind.cost) << h;
    validator::Result v = check(*l, r, &world);
    EXPECT_TRUE(v.valid) << v.message;
    EXPECT_EQ(v.cost, 10);
  }
  // Greedy search takes the same transitions through the lazy outcome entries.
  SearchOptions lazy;
  lazy.world = &world;
  SearchResult g = planner::search(l->t, lazy);
  ASSERT_EQ(g.status, SearchStatus::kSolved);
  EXPECT_TRUE(check(*l, g, &world).valid);
}

TEST(Attachments, RefinementWithSeveralOutcomes) {
  auto l = testing::load_strings(kCounterDomain, kCounterProblem);
  PluginWorld world(l->d, l->p, counter_config("4"));
  SearchResult r = planner::search(l->t, astar("lmcut", &world));
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  // 4 may not be reached: 0 -> ... -> 3 -> 5 costs 10, then mark and finish.
  EXPECT_EQ(r.cost, 12);
  EXPECT_GE(r.stats.rejected_transitions, 1u);
  EXPECT_TRUE(check(*l, r, &world).valid);
}

TEST(Attachments, ValidatorFollowsEveryOutcomeWithoutWorlds) {
  auto l = testing::load_strings(kCounterDomain, R"(
(define (problem three) (:domain counting)
  (:objects l0 l1 l2 l3 - level)
  (:goal (at-least l3)))
)");
  PluginWorld world(l->d, l->p, counter_config());
  validator::Plan plan = validator::parse_plan("(inc)\n(inc)\n");
  validator::Result v = validator::validate(l->d, l->p, plan, &world);
  EXPECT_TRUE(v.valid) << v.message;  // 0 -> 1 -> 3 or 0 -> 2 -> 3 or 0 -> 2 -> 4 ...
  EXPECT_EQ(v.cost, 2 + 1 + 3);       // the cheapest combination that reaches 3: +1 then +2
  EXPECT_FALSE(v.unit_cost);
  validator::Plan one = validator::parse_plan("(inc)\n");
  EXPECT_FALSE(validator::validate(l->d, l->p, one, &world).valid);
  // Without the plugins the validator refuses instead of guessing.
  validator::Result none = validator::validate(l->d, l->p, plan);
  EXPECT_FALSE(none.valid);
  EXPECT_NE(none.message.find("plugins"), std::string::npos);
  // The search agrees: A* finds cost 6 for the attached goal.
  SearchResult r = planner::search(l->t, astar("lmcut", &world));
  EXPECT_EQ(r.cost, 6);
}

// The validator applies the plugins' transition checks as planning does: an outcome the check
// rejects is not followed (so the cost is that of an accepted one), and a step whose every outcome
// is rejected makes the plan invalid.
TEST(Attachments, ValidatorAppliesTheTransitionChecks) {
  auto l = testing::load_strings(kCounterDomain, R"(
(define (problem three) (:domain counting)
  (:objects l0 l1 l2 l3 - level)
  (:goal (at-least l3)))
)");
  validator::Plan plan = validator::parse_plan("(inc)\n(inc)\n");
  PluginWorld forbid3(l->d, l->p, counter_config("3"));
  validator::Result v = validator::validate(l->d, l->p, plan, &forbid3);
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_EQ(v.cost, 2 + 3 + 3);  // 0 -> 2 -> 4: reaching 3 is rejected
  validator::Plan one = validator::parse_plan("(inc)\n");
  auto two = testing::load_strings(kCounterDomain, R"(
(define (problem two) (:domain counting) (:objects l0 l1 l2 - level) (:goal (at-least l2))))");
  PluginWorld forbid2_of_two(two->d, two->p, counter_config("2"));
  v = validator::validate(two->d, two->p, one, &forbid2_of_two);
  EXPECT_FALSE(v.valid);  // 0 -> 1 does not reach the goal, 0 -> 2 is rejected
  EXPECT_NE(v.message.find("after 1 step(s)"), std::string::npos) << v.message;
  // A step without attached effects is checked too (the world stays the same): with start=2 and
  // forbid=2, (mark l2) leaves the world at 2, which the check rejects.
  auto marked = testing::load_strings(kCounterDomain, R"(
(define (problem m) (:domain counting) (:objects l0 l1 l2 - level) (:init (target l2))
  (:goal (marked))))");
  PluginWorld::Config c = counter_config("2");
  c.options["counter"].emplace_back("start", "2");
  PluginWorld start2(marked->d, marked->p, c);
  v = validator::validate(marked->d, marked->p, validator::parse_plan("(mark l2)\n"), &start2);
  EXPECT_FALSE(v.valid);
  EXPECT_NE(v.message.find("step 1 (mark l2): the transition check rejects it"), std::string::npos)
      << v.message;
}

// Depth first (Follow::kFirst, what `betty validate` and `betty render` do): each step's
// cheapest outcome first, backtracking; the same verdicts as following every combination, the
// cost that of the first combination found, and only the outcomes followed put to the check.
TEST(Attachments, ValidatorDepthFirstFindsAValidCombinationAndProvesInvalidity) {
  auto l = testing::load_strings(kCounterDomain, R"(
(define (problem three) (:domain counting)
  (:objects l0 l1 l2 l3 - level)
  (:goal (at-least l3)))
)");
  const auto first = validator::Follow::kFirst;
  PluginWorld world(l->d, l->p, counter_config());
  validator::Plan plan = validator::parse_plan("(inc)\n(inc)\n");
  validator::Result v = validator::validate(l->d, l->p, plan, &world, nullptr, first);
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_EQ(v.cost, 2 + 1 + 3);  // +1 (the cheaper), then +1 fails the goal, +2 reaches it
  EXPECT_FALSE(v.followed_all);  // the first step's other outcome was not tried
  ASSERT_EQ(v.worlds.size(), 3u);
  validator::Plan one = validator::parse_plan("(inc)\n");
  validator::Result u = validator::validate(l->d, l->p, one, &world, nullptr, first);
  EXPECT_FALSE(u.valid);
  EXPECT_FALSE(u.undecided);  // every combination tried: invalid, proved
  EXPECT_NE(u.message.find("after 1 step(s)"), std::string::npos) << u.message;
  // The transition check: the outcome it rejects is passed over, as planning does.
  PluginWorld forbid3(l->d, l->p, counter_config("3"));
  v = validator::validate(l->d, l->p, plan, &forbid3, nullptr, first);
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_EQ(v.cost, 2 + 3 + 3);  // 0 -> 2 -> 4
  // A classical plan: the same message as following all (there is one combination).
  validator::Plan bad = validator::parse_plan("(mark l2)\n");
  EXPECT_EQ(validator::validate(l->d, l->p, bad, &world, nullptr, first).message,
            validator::validate(l->d, l->p, bad, &world).message);
}

TEST(Attachments, BindingErrorsNameThePluginAndThePredicate) {
  auto fails = [](const std::string& domain, PluginWorld::Config c) -> std::string {
    auto l = testing::load_strings(
        domain, R"((define (problem p) (:domain d) (:objects x) (:goal (and))))");
    try {
      PluginWorld w(l->d, l->p, c);
    } catch (const PluginError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string head = "(define (domain d) (:requirements :semantic-attachments) ";
  std::string msg = fails(head + "(:attached-predicates counter (nope ?x)))", counter_config());
  EXPECT_NE(msg.find("provides no predicate 'nope'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("domain.pddl:1:"), std::string::npos) << msg;
  msg = fails(head + "(:attached-predicates counter (at-least ?x ?y)))", counter_config());
  EXPECT_NE(msg.find("takes 2 argument(s) in the domain but 1"), std::string::npos) << msg;
  msg = fails(head + "(:attached-effects counter (jump)))", counter_config());
  EXPECT_NE(msg.find("provides no effect 'jump'"), std::string::npos) << msg;
  msg = fails(head + "(:attached-predicates nosuch (p)))", {});
  EXPECT_NE(msg.find("needs plugin 'nosuch'"), std::string::npos) << msg;
}

TEST(Attachments, PluginFailuresDuringSearchNameTheCall) {
  auto l = testing::load_strings(R"(
(define (domain d) (:requirements :strips :semantic-attachments)
  (:predicates (done))
  (:attached-predicates counter (explode))
  (:action go :parameters () :precondition (explode) :effect (done))))",
                                 "(define (problem p) (:domain d) (:goal (done)))");
  PluginWorld world(l->d, l->p, counter_config());
  try {
    planner::search(l->t, astar("blind", &world));
    FAIL() << "no error";
  } catch (const PluginError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("predicate (explode): boom"), std::string::npos) << msg;
  }
}

// Relaxed forms (tests/plugins/line_plugin.cc): the position on a line only grows, one step at a
// time or two.
const char* kLineDomain = R"(
(define (domain line)
  (:requirements :strips :action-costs :semantic-attachments)
  (:functions (total-cost) - number)
  (:attached-predicates line (at-least ?x) (below ?x))
  (:attached-effects line (step))
  (:action walk :parameters () :precondition (and)
    :effect (and (step) (increase (total-cost) 1))))
)";
std::string line_problem(const std::string& goal) {
  return "(define (problem p) (:domain line) (:objects o0 o1 o2 o3 o4 o5 o6)"
         " (:init (= (total-cost) 0)) (:goal " +
         goal + ") (:metric minimize (total-cost)))";
}
PluginWorld::Config line_config() {
  PluginWorld::Config c;
  c.plugin_files = {LINE_PLUGIN};
  return c;
}

TEST(Attachments, TheHeuristicProjectionKeepsRelaxedAtomsAndAddsWhatEffectsInfluence) {
  auto l = testing::load_strings(kLineDomain, line_problem("(at-least o5)"));
  PluginWorld w(l->d, l->p, line_config());
  planner::HeuristicProjection hp = planner::heuristic_projection(l->t, w);
  // Every attached atom has a relaxed form here: all are kept, as ordinary facts.
  EXPECT_EQ(hp.relaxed_facts.size(), l->t.num_attached_facts);
  EXPECT_EQ(hp.task.num_attached_facts, 0u);
  ASSERT_EQ(hp.task.goal_pos.size(), 1u);
  // walk's (step) influences every (at-least ?x), none of (below ?x).
  size_t adds = 0;
  for (const planner::Operator& op : hp.task.operators) {
    for (const planner::Effect& e : op.effects) {
      ASSERT_TRUE(e.add);
      EXPECT_EQ(l->d.predicates[hp.task.facts[e.fact].predicate].name, "at-least");
      ++adds;
    }
  }
  EXPECT_GT(adds, 0u);
}

TEST(Attachments, RelaxedFormsKeepAStarOptimal) {
  auto l = testing::load_strings(kLineDomain, line_problem("(at-least o5)"));
  PluginWorld blind_world(l->d, l->p, line_config()), lmcut_world(l->d, l->p, line_config());
  SearchResult blind = planner::search(l->t, astar("blind", &blind_world));
  SearchResult lmcut = planner::search(l->t, astar("lmcut", &lmcut_world));
  ASSERT_EQ(blind.status, SearchStatus::kSolved);
  ASSERT_EQ(lmcut.status, SearchStatus::kSolved);
  // Five steps of +1 (1 + 1 each) beat any use of +2 (1 + 3).
  EXPECT_EQ(blind.cost, 10);
  EXPECT_EQ(lmcut.cost, blind.cost);
  EXPECT_LE(lmcut.stats.expanded, blind.stats.expanded);
}

TEST(Attachments, RelaxedFormsProveAnInfiniteTaskUnsolvable) {
  // The line has no end, so no search could exhaust it; the relaxed form of (below o0) is false
  // and no effect influences it, so the initial state is a dead end.
  auto l = testing::load_strings(kLineDomain, line_problem("(below o0)"));
  for (const char* h : {"lmcut", "hmax"}) {
    PluginWorld w(l->d, l->p, line_config());
    SearchOptions o = astar(h, &w);
    o.time_limit_seconds = 60;  // a regression would run into it instead of hanging
    SearchResult r = planner::search(l->t, o);
    EXPECT_EQ(r.status, SearchStatus::kUnsolvable) << h;
    EXPECT_EQ(r.stats.expanded, 0u) << h;
  }
}

}  // namespace
}  // namespace betty
