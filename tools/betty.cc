// The `betty` command line program. See README.md and docs/cli.md.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <new>

#include "pddl/parser.h"
#include "planner/grounder.h"
#include "tools/common.h"
#include "tools/exit_codes.h"
#include "tools/plan_command.h"
#include "validator/validator.h"

namespace betty::cli {

void print_warnings(const pddl::Domain& d, const pddl::Problem* p) {
  for (const auto& w : d.warnings) std::cerr << w.to_string() << "\n";
  if (p) {
    for (const auto& w : p->warnings) std::cerr << w.to_string() << "\n";
  }
}

int run_ground(const std::string& domain_file, const std::string& problem_file, bool list) {
  auto t0 = std::chrono::steady_clock::now();
  pddl::Domain d = pddl::parse_domain_file(domain_file);
  pddl::Problem p = pddl::parse_problem_file(problem_file, d);
  print_warnings(d, &p);
  auto t1 = std::chrono::steady_clock::now();
  planner::GroundingStats stats;
  planner::Task task = planner::ground(d, p, &stats);
  size_t derived = 0;
  for (const auto& f : task.facts) derived += f.derived ? 1 : 0;
  if (list) {
    for (size_t f = 0; f < task.num_facts(); ++f) {
      std::cout << (task.facts[f].derived ? "derived " : "atom ")
                << task.fact_name(static_cast<planner::FactId>(f)) << "\n";
    }
    for (size_t o = 0; o < task.operators.size(); ++o) {
      const auto& op = task.operators[o];
      std::cout << "operator " << task.operator_name(o) << " cost " << op.cost << "\n  pre";
      for (auto f : op.pre_pos) std::cout << " " << task.fact_name(f);
      for (auto f : op.pre_neg) std::cout << " (not " << task.fact_name(f) << ")";
      std::cout << "\n";
      for (const auto& e : op.effects) {
        std::cout << "  " << (e.add ? "add " : "del ") << task.fact_name(e.fact);
        if (!e.cond_pos.empty() || !e.cond_neg.empty()) {
          std::cout << " when";
          for (auto f : e.cond_pos) std::cout << " " << task.fact_name(f);
          for (auto f : e.cond_neg) std::cout << " (not " << task.fact_name(f) << ")";
        }
        std::cout << "\n";
      }
    }
    for (const auto& ax : task.axioms) {
      std::cout << "axiom " << task.fact_name(ax.head) << " stratum " << ax.stratum << " :-";
      for (auto f : ax.body_pos) std::cout << " " << task.fact_name(f);
      for (auto f : ax.body_neg) std::cout << " (not " << task.fact_name(f) << ")";
      std::cout << "\n";
    }
    std::cout << "goal";
    for (auto f : task.goal_pos) std::cout << " " << task.fact_name(f);
    for (auto f : task.goal_neg) std::cout << " (not " << task.fact_name(f) << ")";
    std::cout << "\n";
  }
  double parse_s = std::chrono::duration<double>(t1 - t0).count();
  std::printf("facts: %zu (%zu derived, %zu auxiliary)\n", task.num_facts(), derived,
              stats.auxiliary_facts);
  std::printf("operators: %zu (from %zu reachable action instances)\n", task.operators.size(),
              stats.action_instances);
  std::printf("axioms: %zu in %d strata\n", task.axioms.size(), task.num_strata);
  std::printf("relaxed reachability facts: %zu\n", stats.relaxed_facts);
  std::printf("costs: %s\n", task.unit_cost ? "unit" : "general (minimize total-cost)");
  std::printf("goal: %s\n", task.goal_unreachable ? "unreachable (proved while grounding)"
                                                  : "possibly reachable");
  std::printf("parse time: %.6f s\ngrounding time: %.6f s\n", parse_s, stats.seconds);
  return exit_code::kSuccess;
}

int run_validate(const std::string& domain_file, const std::string& problem_file,
                 const std::string& plan_file) {
  pddl::Domain d = pddl::parse_domain_file(domain_file);
  pddl::Problem p = pddl::parse_problem_file(problem_file, d);
  print_warnings(d, &p);
  validator::Plan plan = validator::parse_plan_file(plan_file);
  validator::Result r = validator::validate(d, p, plan);
  if (r.valid) {
    std::printf("plan valid: %zu step(s), cost %lld (%s)\n", plan.steps.size(),
                static_cast<long long>(r.cost), r.unit_cost ? "unit cost" : "general cost");
    return exit_code::kSuccess;
  }
  std::printf("plan invalid: %s\n", r.message.c_str());
  return exit_code::kPlanInvalid;
}

}  // namespace betty::cli

int main(int argc, char** argv) {
  using namespace betty;
  CLI::App app{"betty: a task-and-motion planner for sequential tool use"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "betty 0.1.0");

  std::string domain, problem, plan_file;
  bool list = false;
  auto* ground = app.add_subcommand("ground", "Parse and ground a task; print counts and times");
  ground->add_option("domain", domain, "Domain file")->required();
  ground->add_option("problem", problem, "Problem file")->required();
  ground->add_flag("--list", list, "Print every fact, operator, axiom and the goal");

  auto* validate = app.add_subcommand("validate", "Check a plan against a domain and problem");
  validate->add_option("domain", domain, "Domain file")->required();
  validate->add_option("problem", problem, "Problem file")->required();
  validate->add_option("plan", plan_file, "Plan file (IPC format)")->required();

  cli::PlanOptions plan_opts;
  auto* plan = cli::add_plan_command(app, plan_opts);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? exit_code::kSuccess : exit_code::kUsageError;
  }
  try {
    if (*ground) return cli::run_ground(domain, problem, list);
    if (*validate) return cli::run_validate(domain, problem, plan_file);
    if (*plan) return cli::run_plan(plan_opts);
  } catch (const pddl::InputError& e) {
    std::cerr << e.what() << "\n";
    return e.category() == pddl::ErrorCategory::kUnsupported ? exit_code::kUnsupported
                                                             : exit_code::kInputError;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return exit_code::kOutOfMemory;
  } catch (const std::exception& e) {
    std::cerr << "critical error: " << e.what() << "\n";
    return exit_code::kCriticalError;
  }
  return exit_code::kUsageError;
}
