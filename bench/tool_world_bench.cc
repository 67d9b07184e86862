// Tool-world bench: betty plan (its defaults) on worlds from the generator (tools/tool_worlds.h),
// one process per world, and a table per family against the worlds' labels.
//
//   build/bench/tool_world_bench [--per-family N] [--first-seed S] [--limit T] [--only FAMILY]
//                                [--keep DIR] [--verbose]
//
// For each family, seeds S .. S+N-1 (default 1 .. 20): the world is written to a temporary folder
// (or DIR, kept), then `betty plan` runs on it with --time-limit T (default 60 s), its exit code
// read (0 plan, 11 proved unsolvable, 23 out of time, ...). Per family: the worlds by label;
// of the solvable ones, how many planned within 10 s and within T, the median and worst time;
// of the unsolvable ones, how many were proved so within 10 s and within T; of the unlabelled,
// the outcomes; and every contradiction of a label (a solvable world called unsolvable, a plan for
// an unsolvable one), which is a bug of the planner or of the generator's argument. Times are
// wall seconds on this machine, alone; the labels, plans and exit codes are deterministic.
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "tools/tool_worlds.h"

namespace {

namespace fs = std::filesystem;
using namespace betty;

struct Result {
  worlds::World world;
  int exit = -1;
  double seconds = 0;
  int steps = 0;
  std::string last_line;  // of betty's output, for a failure
};

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

Result run(const worlds::World& w, const fs::path& dir, double limit) {
  Result r;
  r.world = w;
  const fs::path prefix = dir / w.name;
  std::ofstream(prefix.string() + ".yaml") << worlds::world_yaml(w, BETTY_ARM_URDF);
  std::ofstream(prefix.string() + ".pddl") << worlds::problem_pddl(w);
  const std::string plan = prefix.string() + ".plan", log = prefix.string() + ".log";
  char limit_text[32];
  std::snprintf(limit_text, sizeof limit_text, "%g", limit);
  const std::string cmd = std::string(BETTY_BINARY) + " plan " + quote(BETTY_DOMAIN) + " " +
                          quote(prefix.string() + ".pddl") + " --world " +
                          quote(prefix.string() + ".yaml") + " --plan-file " + quote(plan) +
                          " --time-limit " + limit_text + " > " + quote(log) + " 2>&1";
  fs::remove(plan);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream p(plan);
  for (std::string line; std::getline(p, line);)
    if (!line.empty() && line[0] == '(') ++r.steps;
  std::ifstream l(log);
  for (std::string line; std::getline(l, line);)
    if (!line.empty()) r.last_line = line;
  return r;
}

const char* outcome(int exit) {
  switch (exit) {
    case 0:
      return "plan";
    case 11:
      return "unsolvable";
    case 12:
      return "incomplete";
    case 22:
      return "memory";
    case 23:
      return "time";
    default:
      return "error";
  }
}

}  // namespace

int main(int argc, char** argv) {
  int per_family = 20;
  uint32_t first = 1;
  double limit = 60;
  std::string only, keep;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "error: %s needs a value\n", a.c_str());
        std::exit(36);
      }
      return argv[++i];
    };
    if (a == "--per-family") {
      per_family = std::atoi(value().c_str());
    } else if (a == "--first-seed") {
      first = static_cast<uint32_t>(std::atol(value().c_str()));
    } else if (a == "--limit") {
      limit = std::atof(value().c_str());
    } else if (a == "--only") {
      only = value();
    } else if (a == "--keep") {
      keep = value();
    } else if (a == "--verbose") {
      verbose = true;
    } else {
      std::fprintf(stderr,
                   "usage: tool_world_bench [--per-family N] [--first-seed S] [--limit T] "
                   "[--only FAMILY] [--keep DIR] [--verbose]\n");
      return 36;
    }
  }
  if (per_family < 1 || !(limit > 0)) {
    std::fprintf(stderr, "error: --per-family must be at least 1 and --limit positive\n");
    return 36;
  }
  const fs::path dir =
      keep.empty() ? fs::temp_directory_path() / "betty_tool_world_bench" : fs::path(keep);
  fs::create_directories(dir);
  const double quick = std::min(10.0, limit);

  std::printf("tool worlds: betty plan's defaults, %d seeds per family from %u, limit %g s\n\n",
              per_family, first, limit);
  std::printf("%-10s %6s | %5s %6s %6s %7s %7s | %5s %6s %6s | %5s %s\n", "family", "worlds",
              "solv", "<10s", "<limit", "median", "worst", "unsol", "<10s", "<limit", "unlab",
              "outcomes (unlabelled)");
  int contradictions = 0, all_solvable = 0, all_quick = 0, all_in_limit = 0, all_unsolvable = 0,
      all_proved_quick = 0;
  for (worlds::Family f : worlds::kAllFamilies) {
    if (!only.empty() && only != worlds::family_name(f)) continue;
    std::vector<Result> results;
    for (int k = 0; k < per_family; ++k) {
      worlds::Spec spec{f, first + static_cast<uint32_t>(k)};
      Result r = run(worlds::generate(spec), dir, limit);
      if (verbose)
        std::fprintf(stderr, "%-16s %-10s %-10s %7.2f s %3d steps  %s\n", r.world.name.c_str(),
                     worlds::label_name(r.world.label), outcome(r.exit), r.seconds, r.steps,
                     r.world.summary.c_str());
      results.push_back(std::move(r));
    }
    int solvable = 0, quick_plans = 0, plans = 0, unsolvable = 0, quick_proofs = 0, proofs = 0,
        unlabelled = 0;
    std::vector<double> times;
    double worst = 0;
    std::map<std::string, int> others;
    std::vector<std::string> wrong;
    for (const Result& r : results) {
      switch (r.world.label) {
        case worlds::Label::kSolvable:
          ++solvable;
          if (r.exit == 0) {
            ++plans;
            if (r.seconds <= quick) ++quick_plans;
            times.push_back(r.seconds);
          }
          worst = std::max(worst, r.exit == 0 ? r.seconds : limit);
          if (r.exit == 11) wrong.push_back(r.world.name + " (solvable) was called unsolvable");
          break;
        case worlds::Label::kUnsolvable:
          ++unsolvable;
          if (r.exit == 11) {
            ++proofs;
            if (r.seconds <= quick) ++quick_proofs;
          }
          if (r.exit == 0) wrong.push_back(r.world.name + " (unsolvable) got a plan");
          break;
        case worlds::Label::kUnknown:
          ++unlabelled;
          ++others[outcome(r.exit)];
          break;
      }
      if (r.exit != 0 && r.exit != 11 && r.exit != 23 && r.exit != 22)
        wrong.push_back(r.world.name + ": exit " + std::to_string(r.exit) + ": " + r.last_line);
    }
    std::string other_text;
    for (const auto& [what, n] : others)
      other_text += (other_text.empty() ? "" : ", ") + std::to_string(n) + " " + what;
    std::printf("%-10s %6zu | %5d %6d %6d %7.2f %7.2f | %5d %6d %6d | %5d %s\n",
                worlds::family_name(f), results.size(), solvable, quick_plans, plans,
                bench::median(times), worst, unsolvable, quick_proofs, proofs, unlabelled,
                other_text.c_str());
    for (const std::string& w : wrong) std::printf("    !! %s\n", w.c_str());
    contradictions += static_cast<int>(wrong.size());
    all_solvable += solvable;
    all_quick += quick_plans;
    all_in_limit += plans;
    all_unsolvable += unsolvable;
    all_proved_quick += quick_proofs;
  }
  std::printf(
      "\nsolvable: %d of %d planned within 10 s (%.0f%%), %d within %g s; unsolvable: %d of %d "
      "proved within 10 s; %d contradiction(s) or error(s)\n",
      all_quick, all_solvable, all_solvable ? 100.0 * all_quick / all_solvable : 0.0, all_in_limit,
      limit, all_proved_quick, all_unsolvable, contradictions);
  if (keep.empty()) fs::remove_all(dir);
  return contradictions == 0 ? 0 : 1;
}
