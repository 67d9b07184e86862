// The `betty` command line program. See README.md, docs/cli.md and docs/exit-codes.md.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <new>

#include "attachments/loader.h"
#include "attachments/plugin_world.h"
#include "pddl/parser.h"
#include "pddl/printer.h"
#include "planner/grounder.h"
#include "planner/state.h"
#include "render/world_plan.h"
#include "tools/common.h"
#include "tools/exit_codes.h"
#include "tools/plan_command.h"
#include "tools/render_command.h"
#include "tools/simulate_command.h"
#include "validator/validator.h"

namespace betty::cli {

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
      std::cout << (task.facts[f].derived    ? "derived "
                    : task.facts[f].attached ? "attached "
                                             : "atom ")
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
      for (const auto& ae : op.attached_effects) {
        std::cout << "  attached (" << d.attached_effects[ae.effect].name;
        for (int a : ae.args) std::cout << " " << p.objects[a].name;
        std::cout << ")\n";
      }
    }
    for (const auto& ax : task.axioms) {
      std::cout << "axiom " << task.fact_name(ax.head) << " stratum " << ax.stratum << " :-";
      for (auto f : ax.body_pos) std::cout << " " << task.fact_name(f);
      for (auto f : ax.body_neg) std::cout << " (not " << task.fact_name(f) << ")";
      std::cout << "\n";
    }
    for (const auto& group : task.mutex_groups) {
      std::cout << "mutex group";
      for (auto f : group) std::cout << " " << task.fact_name(f);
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
  if (d.has_attachments()) {
    std::printf("attached facts: %zu (computed by %zu plugin(s), not stored in states)\n",
                task.num_attached_facts, d.plugins.size());
  }
  std::printf("operators: %zu (from %zu reachable action instances)\n", task.operators.size(),
              stats.action_instances);
  std::printf("irrelevant: %zu operators and %zu facts pruned\n", stats.irrelevant_operators,
              stats.irrelevant_facts);
  std::printf("axioms: %zu in %d strata\n", task.axioms.size(), task.num_strata);
  {
    planner::StatePacker packer(task);
    std::printf("mutex groups: %zu (%zu candidates checked%s, %.6f s)\n", task.mutex_groups.size(),
                stats.invariant_candidates,
                stats.invariants_truncated ? ", stopped at the work limit" : "",
                stats.invariant_seconds);
    std::printf(
        "state: %zu bits packed in %zu words (%zu finite-domain variables), %zu words "
        "unpacked\n",
        packer.packed_bits(), packer.packed_words(), packer.num_variables(),
        packer.unpacked_words());
  }
  std::printf("relaxed reachability facts: %zu\n", stats.relaxed_facts);
  std::printf("costs: %s\n", task.unit_cost ? "unit" : "general (minimize total-cost)");
  std::printf("goal: %s\n", task.goal_unreachable ? "unreachable (proved while grounding)"
                                                  : "possibly reachable");
  std::printf("parse time: %.6f s\ngrounding time: %.6f s\n", parse_s, stats.seconds);
  return exit_code::kSuccess;
}

int run_validate(const std::string& domain_file, const std::string& problem_file,
                 const std::string& plan_file, const PluginOptions& plugins, bool cheapest) {
  pddl::Domain d = pddl::parse_domain_file(domain_file);
  pddl::Problem p = pddl::parse_problem_file(problem_file, d);
  print_warnings(d, &p);
  validator::Plan plan = validator::parse_plan_file(plan_file);
  std::string usage_error;
  std::unique_ptr<attachments::PluginWorld> world = make_world(d, p, plugins, usage_error);
  if (!usage_error.empty()) {
    std::cerr << "error: " << usage_error << "\n";
    return exit_code::kUsageError;
  }
  validator::Result r =
      validator::validate(d, p, plan, world.get(), nullptr,
                          cheapest ? validator::Follow::kCheapest : validator::Follow::kFirst);
  if (world && plugins.stats) world->print_stats(std::cout);
  if (r.valid) {
    const char* along =
        r.followed_all ? ""
        : cheapest     ? "; more combinations of outcomes were possible than the validator "
                         "follows: the cheapest among those it followed"
                       : "; along the first combination of outcomes that makes it valid (each "
                         "step's cheapest outcome tried first; --cheapest looks for the cheapest)";
    std::printf("plan valid: %zu step(s), cost %lld (%s)%s\n", plan.steps.size(),
                static_cast<long long>(r.cost), r.unit_cost ? "unit cost" : "general cost", along);
    return exit_code::kSuccess;
  }
  if (r.undecided) {
    std::printf("cannot validate: %s\n", r.message.c_str());
    return exit_code::kUnsupported;
  }
  std::printf("plan invalid: %s\n", r.message.c_str());
  return exit_code::kPlanInvalid;
}

// Writes the domain and problem back as PDDL; with `plain`, semantic attachments become ordinary
// predicates whose initial values the plugins give (docs/plugins.md, "Export").
int run_export(const std::string& domain_file, const std::string& problem_file, bool plain,
               const std::string& domain_out, const std::string& problem_out,
               const PluginOptions& plugins) {
  pddl::Domain d = pddl::parse_domain_file(domain_file);
  pddl::Problem p = pddl::parse_problem_file(problem_file, d);
  print_warnings(d, &p);
  pddl::WriteOptions wo;
  wo.plain = plain;
  size_t evaluated = 0;
  if (plain && d.has_attachments()) {
    std::string usage_error;
    std::unique_ptr<attachments::PluginWorld> world = make_world(d, p, plugins, usage_error);
    if (!usage_error.empty()) {
      std::cerr << "error: " << usage_error << "\n";
      return exit_code::kUsageError;
    }
    planner::WorldId w0 = world->initial_world();
    constexpr size_t kMaxAtoms = 10'000'000;
    for (size_t pred = 0; pred < d.predicates.size(); ++pred) {
      const pddl::PredicateDecl& decl = d.predicates[pred];
      if (!decl.attached()) continue;
      std::vector<std::vector<int>> domains;
      size_t combinations = 1;
      for (const auto& v : decl.params) {
        domains.push_back(p.objects_of(v.types));
        combinations *= domains.back().size();
        if (combinations > kMaxAtoms) {
          throw pddl::InputError(d.file, decl.loc,
                                 "attached predicate " + pddl::quote(decl.name) +
                                     " has more than 10^7 groundings to export",
                                 pddl::ErrorCategory::kUnsupported);
        }
      }
      if (combinations == 0) continue;
      std::vector<size_t> idx(domains.size(), 0);
      std::vector<int> args(domains.size());
      while (true) {
        for (size_t i = 0; i < domains.size(); ++i) args[i] = domains[i][idx[i]];
        ++evaluated;
        if (world->holds(static_cast<int>(pred), args, w0))
          wo.extra_init.push_back({static_cast<int>(pred), args});
        size_t i = 0;
        while (i < domains.size() && ++idx[i] == domains[i].size()) idx[i++] = 0;
        if (i == domains.size()) break;
      }
    }
    if (plugins.stats) world->print_stats(std::cout);
  }
  std::string dt = pddl::domain_to_pddl(d, wo), pt = pddl::problem_to_pddl(p, d, wo);
  // What we write must read back.
  pddl::Domain d2 = pddl::parse_domain_string(dt, domain_out);
  pddl::parse_problem_string(pt, d2, problem_out);
  for (const auto& [file, text] : {std::pair{domain_out, dt}, std::pair{problem_out, pt}}) {
    std::ofstream out(file);
    out << text;
    out.close();
    if (!out) {
      std::cerr << "error: cannot write " << file << "\n";
      return exit_code::kUsageError;
    }
  }
  std::printf("wrote %s and %s%s\n", domain_out.c_str(), problem_out.c_str(),
              plain ? " (plain PDDL)" : "");
  if (plain && d.has_attachments()) {
    std::printf("attached atoms: %zu evaluated in the initial world, %zu true\n", evaluated,
                wo.extra_init.size());
  }
  return exit_code::kSuccess;
}

// Loads a plugin (by file, or by name through --plugin-path and BETTY_PLUGIN_PATH), checks it,
// starts an instance with the given options (and no objects) and prints what it offers.
int run_plugin_info(const std::string& plugin, const PluginOptions& o,
                    const std::vector<std::string>& legacy_options) {
  std::vector<std::string> path = o.dirs;
  for (const std::string& d : attachments::plugin_path_from_environment()) path.push_back(d);
  for (const std::string& d : default_plugin_dirs()) path.push_back(d);
  std::vector<std::pair<std::string, std::string>> opts;
  std::vector<std::string> named;  // the NAME of each --plugin-option, checked once loaded
  if (!o.world.empty()) {
    check_world_file(o.world);
    opts.emplace_back("world", o.world);
  }
  for (const std::string& opt : o.options) {
    std::string name, key, value;
    if (!parse_plugin_option(opt, name, key, value)) {
      std::cerr << "error: --plugin-option takes NAME:KEY=VALUE, not '" << opt << "'\n";
      return exit_code::kUsageError;
    }
    named.push_back(name);
    opts.emplace_back(key, value);
  }
  for (const std::string& opt : legacy_options) {
    size_t eq = opt.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "error: --option takes KEY=VALUE, not '" << opt << "'\n";
      return exit_code::kUsageError;
    }
    std::cerr << "warning: --option KEY=VALUE is deprecated; write --plugin-option NAME:" << opt
              << " as for plan, validate and export\n";
    opts.emplace_back(opt.substr(0, eq), opt.substr(eq + 1));
  }
  try {
    auto lib = attachments::LoadedPlugin::open(attachments::find_plugin(plugin, path));
    const betty_plugin_info& info = lib->info();
    std::printf("file: %s\nname: %s\nversion: %s\nabi: %u\n", lib->path().c_str(), info.name,
                info.version ? info.version : "", info.abi_version);
    std::printf("capabilities:%s%s%s\n",
                (info.capabilities & BETTY_CAP_DETERMINISTIC) ? " deterministic" : "",
                (info.capabilities & BETTY_CAP_THREAD_SAFE) ? " thread-safe" : "",
                (info.capabilities & BETTY_CAP_RELAXED) ? " relaxed" : "");
    for (uint32_t i = 0; i < info.num_predicates; ++i) {
      std::printf("predicate: %s/%u\n", info.predicates[i].name, info.predicates[i].arity);
    }
    for (uint32_t i = 0; i < info.num_effects; ++i) {
      std::printf("effect: %s/%u\n", info.effects[i].name, info.effects[i].arity);
    }
    std::printf("transition check: %s\n", info.check_transition ? "yes" : "no");
    std::printf(
        "transition costs: %s\n",
        info.abi_version >= 6 && info.check_transition && info.transition_cost ? "yes" : "no");
    std::printf(
        "known rejections: %s\n",
        info.abi_version >= 6 && info.check_transition && info.known_rejection ? "yes" : "no");
    for (const std::string& name : named) {
      if (name != info.name) {
        std::cerr << "error: --plugin-option for plugin '" << name << "', but " << lib->path()
                  << " is plugin '" << info.name << "'\n";
        return exit_code::kUsageError;
      }
    }
    // No task, so no objects: `create` gets an empty object list (docs/plugins.md).
    attachments::PluginInstance instance(*lib, opts, {});
    std::printf("started: with %zu option(s) and no objects\n", opts.size());
    std::printf("initial world: %zu bytes\n", instance.initial_world().size());
  } catch (const attachments::PluginInputError& e) {
    std::cerr << e.what() << "\n";
    return exit_code::kInputError;
  } catch (const attachments::PluginError& e) {
    std::cerr << "plugin error: " << e.what() << "\n";
    return exit_code::kPluginError;
  }
  return exit_code::kSuccess;
}

}  // namespace betty::cli

namespace {
// Set once the command has its result (main returns): see the handler in main.
std::atomic<bool> finished{false};

// A crash (in betty or in a plugin it loaded) says so on stderr, then ends the process by the
// same signal, so that the exit status is the shell's 128 + signal (docs/exit-codes.md).
void on_crash(int sig) {
  const char* name = sig == SIGSEGV  ? "SIGSEGV"
                     : sig == SIGBUS ? "SIGBUS"
                     : sig == SIGFPE ? "SIGFPE"
                     : sig == SIGILL ? "SIGILL"
                                     : "SIGABRT";
  char message[256];
  const int n = std::snprintf(message, sizeof message,
                              "critical error: betty crashed (%s), in its own code or in a plugin "
                              "it loaded; please report it with the input\n",
                              name);
  if (n > 0 && ::write(2, message, static_cast<size_t>(n)) < 0) {
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void report_crashes() {
  // On a stack of its own: a stack overflow is a SIGSEGV with no stack left.
  static char stack[64 * 1024];
  stack_t alt{};
  alt.ss_sp = stack;
  alt.ss_size = sizeof stack;
  sigaltstack(&alt, nullptr);
  struct sigaction action {};
  action.sa_handler = &on_crash;
  action.sa_flags = SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(sig, &action, nullptr);
}
}  // namespace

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
  ground->add_flag("--list", list, "Print every fact, operator, axiom, mutex group and the goal");

  auto* validate = app.add_subcommand("validate", "Check a plan against a domain and problem");
  validate->add_option("domain", domain, "Domain file")->required();
  validate->add_option("problem", problem, "Problem file")->required();
  validate->add_option("plan", plan_file, "Plan file (IPC format)")->required();
  cli::PluginOptions validate_plugins;
  cli::add_plugin_options(validate, validate_plugins);
  bool cheapest = false;
  validate->add_flag("--cheapest", cheapest,
                     "With attachments: follow every combination of the steps' outcomes at once "
                     "(up to 2000, then the 256 cheapest) for the cheapest that makes the plan "
                     "valid, each put to the transition check; by default the first combination "
                     "found depth first, cheapest outcome first (docs/cli.md)");

  bool plain = false;
  std::string domain_out, problem_out;
  auto* exporter = app.add_subcommand(
      "export", "Write the domain and problem as PDDL (--plain: without semantic attachments)");
  exporter->add_option("domain", domain, "Domain file")->required();
  exporter->add_option("problem", problem, "Problem file")->required();
  exporter->add_flag("--plain", plain,
                     "Standard PDDL: attached predicates become ordinary predicates with their "
                     "values in the initial world; attached effects are dropped");
  exporter->add_option("--domain-out", domain_out, "Where the domain goes")->required();
  exporter->add_option("--problem-out", problem_out, "Where the problem goes")->required();
  cli::PluginOptions export_plugins;
  cli::add_plugin_options(exporter, export_plugins);

  cli::PlanOptions plan_opts;
  auto* plan = cli::add_plan_command(app, plan_opts);

  cli::RenderCommandOptions render_opts;
  auto* render = cli::add_render_command(app, render_opts);

  cli::SimulateOptions simulate_opts;
  auto* simulate = cli::add_simulate_command(app, simulate_opts);

  std::string plugin_name;
  cli::PluginOptions info_plugins;
  std::vector<std::string> legacy_options;
  auto* plugin_info = app.add_subcommand(
      "plugin-info",
      "Load a plugin, check it, start it (with no objects) and print what it offers");
  plugin_info
      ->add_option("plugin", plugin_name, "Plugin file, or name to look up in the plugin path")
      ->required();
  cli::repeatable(plugin_info->add_option("--plugin-path", info_plugins.dirs,
                                          "Directory to search (before BETTY_PLUGIN_PATH)"));
  cli::repeatable(plugin_info->add_option(
      "--plugin-option", info_plugins.options,
      "NAME:KEY=VALUE, an option for the plugin (NAME: its name), as for plan (repeatable)"));
  plugin_info->add_option("--world", info_plugins.world,
                          "World file, given to the plugin as option world");
  cli::repeatable(plugin_info->add_option("--option", legacy_options,
                                          "Deprecated: KEY=VALUE, the same as --plugin-option "
                                          "NAME:KEY=VALUE"))
      ->group("");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? exit_code::kSuccess : exit_code::kUsageError;
  }
  auto run_command = [&]() -> int {
    try {
      if (*ground) return cli::run_ground(domain, problem, list);
      if (*validate)
        return cli::run_validate(domain, problem, plan_file, validate_plugins, cheapest);
      if (*plan) return cli::run_plan(plan_opts);
      if (*exporter) {
        return cli::run_export(domain, problem, plain, domain_out, problem_out, export_plugins);
      }
      if (*plugin_info) return cli::run_plugin_info(plugin_name, info_plugins, legacy_options);
      if (*render) return cli::run_render(render_opts);
      if (*simulate) return cli::run_simulate(simulate_opts);
    } catch (const render::RenderInputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return exit_code::kInputError;
    } catch (const pddl::InputError& e) {
      std::cerr << e.what() << "\n";
      return e.category() == pddl::ErrorCategory::kUnsupported ? exit_code::kUnsupported
                                                               : exit_code::kInputError;
    } catch (const attachments::PluginInputError& e) {
      std::cerr << e.what() << "\n";
      return exit_code::kInputError;
    } catch (const attachments::PluginError& e) {
      std::cerr << "plugin error: " << e.what() << "\n";
      return exit_code::kPluginError;
    } catch (const std::bad_alloc&) {
      std::cerr << "error: out of memory\n";
      return exit_code::kOutOfMemory;
    } catch (const std::exception& e) {
      std::cerr << "critical error: " << e.what() << "\n";
      return exit_code::kCriticalError;
    }
    return exit_code::kUsageError;
  };
  // A plugin that ends the process (exit(), from its own code) ends it before betty has a
  // result: never success, never silence.
  std::atexit([] {
    if (finished) return;
    static const char message[] =
        "plugin error: the process was ended by a call of exit() before betty had a result (a "
        "plugin's code called it)\n";
    if (::write(2, message, sizeof message - 1) < 0) {
    }
    ::_exit(exit_code::kPluginError);
  });
  report_crashes();
  const int rc = run_command();
  finished = true;
  return rc;
}
