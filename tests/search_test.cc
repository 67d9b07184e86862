// Search and heuristic tests against the shared benchmarks' reference results and against h*.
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
  std::ifstream in(kBench + "/reference.tsv");
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  std::getline(in, line);
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
      size_t tab = s.find('\t', start);
      out.push_back(s.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) return out;
      start = tab + 1;
    }
  };
  std::vector<std::string> header = split(line);
  while (std::getline(in, line)) {
    auto cols = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cols.size(); ++i) row[header[i]] = cols[i];
    rows.push_back(row);
  }
  return rows;
}

// Runs the search and checks the plan with the lifted validator.
SearchResult solve(const Loaded& l, SearchOptions o) {
  SearchResult r = search(l.t, o);
  if (r.status == SearchStatus::kSolved) {
    validator::Plan plan;
    for (uint32_t op : r.plan) {
      validator::PlanStep s;
      s.action = l.d.actions[l.t.operators[op].action].name;
      for (int a : l.t.operators[op].args) s.args.push_back(l.p.objects[a].name);
      plan.steps.push_back(s);
    }
    validator::Result v = validator::validate(l.d, l.p, plan);
    EXPECT_TRUE(v.valid) << v.message;
    EXPECT_EQ(v.cost, r.cost);
  }
  return r;
}

SearchOptions astar(const std::string& h) {
  SearchOptions o;
  o.algorithm = SearchAlgorithm::kAStar;
  o.heuristic = h;
  return o;
}

// A* with `h`, each state rechecked with `recheck` before expansion.
SearchOptions astar(const std::string& h, const std::string& recheck) {
  SearchOptions o = astar(h);
  o.recheck_heuristic = recheck;
  return o;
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
    int64_t ours = h->evaluate(init.data(), nullptr);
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
    int64_t hm = hmax->evaluate(bits.data(), nullptr), lc = lmcut->evaluate(bits.data(), nullptr);
    bool lc_exact = lmcut->last_value_is_h_plus();
    int64_t la = alt->evaluate(bits.data(), nullptr);
    bool la_exact = alt->last_value_is_h_plus();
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
    EXPECT_LE(blind->evaluate(bits.data(), nullptr), star) << "sample " << s;
    if (star == Heuristic::kDeadEnd) {
      continue;  // a dead end: any value is admissible
    }
    EXPECT_LE(lc, star) << "sample " << s;
    EXPECT_LE(la, star) << "sample " << s;
    // Successor bounds (deferred evaluation): value minus the operator's loss is at most the
    // successor's h*. Checked on a few samples: each successor needs a blind search.
    if (s % 8 != 0) continue;
    alt->evaluate(bits.data(), nullptr);
    lmcut->evaluate(bits.data(), nullptr);
    gen.applicable(bits.data(), ops);
    for (uint32_t op : ops) {
      std::vector<uint64_t> child(bits.size());
      gen.apply(op, bits.data(), child.data());
      axioms.evaluate(child.data());
      int64_t child_star = optimal_cost_from(task, child.data());
      int64_t loss = lmcut->successor_loss(op), loss_alt = alt->successor_loss(op);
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
    EXPECT_EQ(h->evaluate(init.data(), nullptr), 5) << name;  // close d1, d2; lock d1, d2, d3
  }
  SearchResult blind = solve(*l, astar("blind"));
  ASSERT_EQ(blind.status, SearchStatus::kSolved);
  EXPECT_EQ(blind.cost, 5);
  EXPECT_EQ(solve(*l, astar("lmcut")).cost, 5);
  check_heuristic_order(l->t, 40, 8);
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
                                 {SearchAlgorithm::kWeightedAStar, "ff", {}, "hadd"}};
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

TEST(Search, TimeLimitIsHonoured) {
  auto l = load_files(kBench + "/gripper/domain.pddl", kBench + "/gripper/prob12.pddl");
  SearchOptions o = astar("blind");
  o.time_limit_seconds = 0.2;
  SearchResult r = search(l->t, o);
  EXPECT_EQ(r.status, SearchStatus::kOutOfTime);
}

// The recheck heuristic (asked before expansion, the larger value counting) keeps A* optimal, and
// with LM-cut's two tie-breakings it raises some states' values and never costs expansions before
// the last f-layer on these tasks. (Across the shared set, see docs/search.md.)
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
  EXPECT_NE(check_options(several).find("lazy_gbfs only"), std::string::npos);
}

}  // namespace
}  // namespace betty::planner

namespace betty::planner {
namespace {

TEST(Landmarks, ToolUseChainHasTheExpectedLandmarks) {
  auto l = load_files(BETTY_SOURCE_DIR "/domains/tool-use/domain.pddl",
                      BETTY_SOURCE_DIR "/problems/tool-use/three-sticks.pddl");
  auto h = make_heuristic("lmcount", l->t, CostType::kOne);
  auto* lm = dynamic_cast<LandmarkCountHeuristic*>(h.get());
  ASSERT_NE(lm, nullptr);
  std::set<std::string> names;
  for (FactId f : lm->landmarks()) names.insert(l->t.fact_name(f));
  // Every plan holds each stick in turn and brings s2, s3 and the meat within reach.
  for (const char* f :
       {"(holding s1)", "(holding s2)", "(holding s3)", "(in-reach s2)", "(in-reach s3)",
        "(in-reach meat)", "(eaten meat)", "(beak-free)", "(in-reach s1)"}) {
    EXPECT_TRUE(names.count(f)) << f;
  }
  // Orderings: (holding s3) needs (in-reach s3), which needs (holding s2).
  auto index = [&](const std::string& n) {
    for (size_t i = 0; i < lm->landmarks().size(); ++i) {
      if (l->t.fact_name(lm->landmarks()[i]) == n) return static_cast<uint32_t>(i);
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
  LandmarkCountHeuristic lm(l->t);
  AxiomEvaluator axioms(l->t);
  StateRegistry reg(l->t);
  SuccessorGenerator gen(l->t);
  auto [s0, fresh] = reg.insert(reg.initial_bits(axioms).data());
  lm.notify_initial(s0, reg.bits(s0));
  int64_t h0 = lm.evaluate_state(s0, reg.bits(s0), nullptr);
  // Initially true landmarks (beak-free, in-reach short-stick) are accepted already.
  EXPECT_EQ(h0, static_cast<int64_t>(lm.num_landmarks()) - 2);
  std::vector<uint32_t> ops;
  gen.applicable(reg.bits(s0), ops);
  ASSERT_EQ(ops.size(), 1u);  // pick-up short-stick
  std::vector<uint64_t> next(reg.words());
  gen.apply(ops[0], reg.bits(s0), next.data());
  auto [s1, fresh1] = reg.insert(next.data());
  lm.notify_transition(s0, s1, reg.bits(s1), fresh1);
  // (holding short-stick) is accepted now; (beak-free) is false again but is not a goal.
  EXPECT_EQ(lm.evaluate_state(s1, reg.bits(s1), nullptr), h0 - 1);
}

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
