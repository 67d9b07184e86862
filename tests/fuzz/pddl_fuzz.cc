// libFuzzer target for the PDDL front end, grounding, export, the validator, the heuristics and
// short optimal searches.
//
// The input is split at the first NUL byte into a domain and a problem (and, after a second NUL, a
// plan). Any InputError is an expected outcome; anything else (a crash, a sanitizer report, an
// uncaught exception, a hang, an export that does not parse back, h_max above LM-cut, a plan found
// by search that the validator rejects, optimal configurations that disagree) is a bug. Build with
// -DBETTY_FUZZ=ON and clang:
//
//   CXX=clang++ cmake -S . -B build-fuzz -DBETTY_FUZZ=ON -DBETTY_SANITIZE=ON && cmake --build
//   build-fuzz build-fuzz/tests/fuzz/pddl_fuzz -max_total_time=60 tests/fuzz/corpus
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pddl/parser.h"
#include "pddl/printer.h"
#include "planner/grounder.h"
#include "planner/heuristics/heuristic.h"
#include "planner/search/search.h"
#include "planner/state.h"
#include "planner/successors.h"
#include "validator/validator.h"

namespace {

using betty::planner::Heuristic;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz check failed: %s\n", what);
  std::abort();
}

// The admissible heuristics on the initial state, then A* with each (LM-cut with deferred and
// with immediate evaluation, and rechecked with the other tie-breaking) under a short time limit:
// every plan found must validate with the cost the search reports, and the configurations that
// finish must agree on the optimal cost.
void check_search(const betty::pddl::Domain& d, const betty::pddl::Problem& p,
                  const betty::planner::Task& task) {
  using namespace betty::planner;
  if (task.has_attachments() || task.num_facts() > 2000 || task.operators.size() > 5000) return;
  AxiomEvaluator axioms(task);
  StateRegistry registry(task);
  std::vector<uint64_t> init = registry.initial_bits(axioms);
  auto hmax = make_heuristic("hmax", task, CostType::kNormal);
  auto lmcut = make_heuristic("lmcut", task, CostType::kNormal);
  auto alt = make_heuristic("lmcut-alt", task, CostType::kNormal);
  EvaluationRequest ask;
  ask.h_plus = true;
  Evaluation ec;
  lmcut->evaluate(Heuristic::kNoState, init.data(), ask, ec);
  const int64_t hm = hmax->value(init.data()), lc = ec.value, la = alt->value(init.data());
  const bool exact = ec.is_h_plus;
  if ((hm == Heuristic::kDeadEnd) != (lc == Heuristic::kDeadEnd) ||
      (lc == Heuristic::kDeadEnd) != (la == Heuristic::kDeadEnd))
    fail("the relaxation heuristics disagree on a dead end");
  if (hm > lc || hm > la) fail("h_max above LM-cut");
  if (exact && la > lc) fail("a value flagged h+ is exceeded by the other tie-breaking");
  // Successor bounds: an operator's loss lies between 0 and its cost, and the bound (value minus
  // loss) is 0 at a goal successor, whose h* is 0.
  if (lc != Heuristic::kDeadEnd) {
    SuccessorGenerator successors(task);
    std::vector<uint32_t> ops;
    successors.applicable(init.data(), ops);
    EvaluationRequest with_losses;
    with_losses.losses_of = &ops;
    lmcut->evaluate(Heuristic::kNoState, init.data(), with_losses, ec);
    std::vector<uint64_t> child(init.size());
    for (uint32_t op : ops) {
      int64_t loss = ec.successor_loss(op);
      if (loss < 0 || loss > task.operators[op].cost) fail("a successor loss out of range");
      successors.apply(op, init.data(), child.data());
      axioms.evaluate(child.data());
      bool goal = true;
      for (FactId f : task.goal_pos) goal = goal && test_bit(child.data(), f);
      for (FactId f : task.goal_neg) goal = goal && !test_bit(child.data(), f);
      if (goal && lc - loss > 0) fail("a positive successor bound at a goal state");
    }
  }

  int64_t cost = -1;
  bool exhausted = false;
  for (const char* config : {"blind", "lmcut", "lmcut+eager", "lmcut+recheck"}) {
    SearchOptions o;
    o.algorithm = SearchAlgorithm::kAStar;
    o.heuristic = std::string(config).substr(0, 5) == "blind" ? "blind" : "lmcut";
    if (std::string(config) == "lmcut+recheck") o.recheck_heuristic = "lmcut-alt";
    if (std::string(config) == "lmcut+eager") o.deferred_evaluation = false;
    o.time_limit_seconds = 0.05;
    SearchResult r = search(task, o);
    if (r.status == SearchStatus::kUnsolvable) {
      if (cost >= 0) fail("one configuration proves unsolvable what another solved");
      exhausted = true;
    }
    if (r.status != SearchStatus::kSolved) continue;
    if (exhausted) fail("one configuration solves what another proved unsolvable");
    if (r.plan.size() < 200) {
      betty::validator::Plan plan;
      for (uint32_t op : r.plan) {
        betty::validator::PlanStep step;
        step.action = d.actions[task.operators[op].action].name;
        for (int a : task.operators[op].args) step.args.push_back(p.objects[a].name);
        plan.steps.push_back(step);
      }
      betty::validator::Result v = betty::validator::validate(d, p, plan);
      if (!v.valid || v.cost != r.cost) fail("a plan found by A* does not validate");
    }
    if (cost >= 0 && r.cost != cost) fail("optimal configurations disagree on the cost");
    cost = r.cost;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string input(reinterpret_cast<const char*>(data), size);
  size_t cut = input.find('\0');
  std::string domain_text = input.substr(0, cut);
  std::string rest = cut == std::string::npos ? "" : input.substr(cut + 1);
  size_t cut2 = rest.find('\0');
  std::string problem_text = rest.substr(0, cut2);
  std::string plan_text = cut2 == std::string::npos ? "" : rest.substr(cut2 + 1);
  try {
    betty::pddl::Domain d = betty::pddl::parse_domain_string(domain_text, "domain.pddl");
    betty::pddl::Problem p = betty::pddl::parse_problem_string(problem_text, d, "problem.pddl");
    // Keep grounding bounded: the fuzzer is after crashes, not after huge but valid tasks.
    if (p.objects.size() > 40) return 0;
    betty::planner::Task task = betty::planner::ground(d, p);
    if (task.has_attachments()) betty::planner::optimistic_projection(task);
    check_search(d, p, task);
    // What betty exports must read back.
    for (bool plain : {false, true}) {
      betty::pddl::WriteOptions wo;
      wo.plain = plain;
      std::string dt = betty::pddl::domain_to_pddl(d, wo),
                  pt = betty::pddl::problem_to_pddl(p, d, wo);
      try {
        betty::pddl::Domain d2 = betty::pddl::parse_domain_string(dt, "export.pddl");
        betty::pddl::parse_problem_string(pt, d2, "export-problem.pddl");
      } catch (const betty::pddl::InputError& e) {
        std::fprintf(stderr, "export does not read back: %s\n%s\n%s\n", e.what(), dt.c_str(),
                     pt.c_str());
        std::abort();
      }
    }
    if (!plan_text.empty()) {
      betty::validator::Plan plan = betty::validator::parse_plan(plan_text, "plan");
      if (plan.steps.size() < 50) betty::validator::validate(d, p, plan);
    }
  } catch (const betty::pddl::InputError&) {
  }
  return 0;
}
