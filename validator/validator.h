// betty's plan validator.
//
// It executes a sequential plan on the *lifted* task, directly from the parsed domain and problem,
// with PDDL's full semantics: typed parameters, quantified and disjunctive conditions, equality,
// conditional effects (conditions read the state before the step; deletes apply before adds),
// derived predicates (stratified least fixpoint, recomputed in every state) and action costs.
// It shares no code with grounding or search, so it also checks them.
//
//   auto plan = validator::parse_plan_file("sas_plan");
//   validator::Result r = validator::validate(domain, problem, plan);
//   if (!r.valid) std::cerr << r.message << "\n";
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pddl/ast.h"
#include "planner/world.h"

namespace betty::validator {

struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  pddl::SourceLocation loc;
};

struct Plan {
  std::string file;
  std::vector<PlanStep> steps;
};

// Plan files hold one "(action arg...)" per step; ';' starts a comment. Throws pddl::InputError
// on text that is not such a list.
Plan parse_plan(const std::string& text, const std::string& file = "plan");
Plan parse_plan_file(const std::string& path);

struct Result {
  bool valid = false;
  int64_t cost = 0;       // total-cost under the metric, else the number of steps; plus the
                          // costs of attached-effect outcomes
  bool unit_cost = true;  // no (:metric minimize (total-cost)) and no attached-effect costs
  int failed_step = -1;   // 0-based; -1 when valid or when the goal failed
  std::string message;    // why it is invalid (names the step and the condition)
  // Not decided: with attached effects of several outcomes, more combinations of outcomes than
  // the validator follows (kMaxBranches, then kBeam), and none of those it followed made the plan
  // valid;
  // `valid` is false but the plan may be valid.
  bool undecided = false;
  // Valid, and every combination of outcomes was followed: `cost` is the cheapest. False where
  // more than kMaxBranches were possible: `cost` is the cheapest among those followed.
  bool followed_all = true;
  // With a world model and a valid plan: the world before each step and after the last, along
  // the cheapest sequence of outcomes that makes the plan valid (what `betty render` draws).
  std::vector<planner::WorldId> worlds;
  // With a valid plan: each step's action (index into Domain::actions) and objects (indices as
  // the world model takes them).
  std::vector<int> actions;
  std::vector<std::vector<int>> args;
};

// With semantic attachments the domain's plugins answer through `world`: attached predicates in
// the world of each step, attached effects giving the next world. Where an effect has several
// outcomes the validator follows all of them, up to kMaxBranches combinations (the plan is valid
// if some sequence of outcomes makes it valid; the cost is the cheapest such), unless `worlds`
// (the world before each step, and the
// last) names the outcome each step took, as search reports it. Every step is put to the world's
// transition check (WorldModel::accepts), as planning does: an outcome it rejects is not
// followed, and a step with no accepted outcome makes the plan invalid.
// How many combinations of outcomes the validator follows after each step: all of them up to
// kMaxBranches; where more are possible, from then on the kBeam cheapest so far (the others are
// set aside: a plan they alone would make valid is undecided, never invalid).
constexpr size_t kMaxBranches = 2000, kBeam = 256;

// How the combinations of outcomes are followed.
enum class Follow {
  // Every combination at once, step by step (up to kMaxBranches, then the kBeam cheapest): the
  // cost is the cheapest (of those followed). Every outcome of every branch is put to the
  // transition check, which with geometric plugins plans a motion: slow on long plans.
  kCheapest,
  // Depth first: each step's outcomes in order of cost (the one `worlds` names first, where it
  // names one), backtracking where a step or the goal fails, a (step, state, world) that failed
  // once never followed again; only the outcome followed is put to the transition check. The
  // plan is valid along the first combination that reaches the goal (`cost` is its cost; where
  // an outcome was left untried, followed_all is false). Complete: with the combinations all
  // tried and none valid, the plan is invalid; undecided only after kMaxBranches transition
  // checks more than the plan has steps. With `worlds` that a step does not reach, it goes on from
  // the outcomes there.
  kFirst,
};

// `worlds` with kCheapest: every step must reach the world it names (the search's worlds).
Result validate(const pddl::Domain& domain, const pddl::Problem& problem, const Plan& plan,
                planner::WorldModel* world = nullptr,
                const std::vector<planner::WorldId>* worlds = nullptr,
                Follow follow = Follow::kCheapest);

}  // namespace betty::validator
