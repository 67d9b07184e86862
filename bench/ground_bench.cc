// Grounding benchmark: for every instance of the shared benchmark set, parse and ground it and
// print the time beside Fast Downward's translator time (reference.tsv: fd_translate_s, which
// covers parsing, normalising and grounding) with the ratio betty / Fast Downward.
//
//   ground_bench [BENCHMARKS_DIR] [--repeat N]
//
// Each instance is parsed and grounded N times (default 3) and the fastest run is reported, to
// damp the noise of a shared machine. Beside the times: the mutex groups that invariant synthesis
// found (planner/invariants.h), the finite-domain variables chosen from them, and a state's size
// in the registry, unpacked (a bit per fact) and packed (planner/state.h), in 64-bit words. The
// last lines are the summary: median and worst time ratio, and the median and smallest ratio of
// packed to unpacked words.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/invariants.h"
#include "planner/state.h"

namespace {

struct Row {
  std::string domain, problem;
  double fd_s;
};

std::vector<Row> read_reference(const std::string& dir) {
  std::ifstream in(dir + "/reference.tsv");
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(c);
    if (cols.size() < 7) continue;
    rows.push_back({cols[1], cols[2], cols[6].empty() ? 0.0 : std::stod(cols[6])});
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = BETTY_BENCHMARKS_DIR;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      dir = argv[i];
    }
  }
  auto rows = read_reference(dir);
  if (rows.empty()) {
    std::fprintf(stderr, "no instances found in %s/reference.tsv\n", dir.c_str());
    return 1;
  }
  std::printf("%-48s %8s %8s %7s %7s %6s %6s %6s %10s %9s %10s %7s\n", "instance", "facts", "ops",
              "axioms", "groups", "vars", "words", "packed", "betty_s", "inv_s", "fd_s", "ratio");
  std::vector<double> ratios, packing;
  std::string worst;
  double worst_ratio = 0;
  for (const Row& r : rows) {
    double best = 1e30;
    size_t facts = 0, ops = 0, axioms = 0, groups = 0, vars = 0, words = 0, packed = 0;
    double inv_s = 0;
    try {
      for (int k = 0; k < repeat; ++k) {
        auto t0 = std::chrono::steady_clock::now();
        betty::pddl::Domain d = betty::pddl::parse_domain_file(dir + "/" + r.domain);
        betty::pddl::Problem p = betty::pddl::parse_problem_file(dir + "/" + r.problem, d);
        betty::planner::GroundingStats stats;
        betty::planner::Task task = betty::planner::ground(d, p, &stats);
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (s < best) inv_s = stats.invariant_seconds;
        best = std::min(best, s);
        groups = task.mutex_groups.size();
        betty::planner::StatePacker packer(task);
        vars = packer.num_variables();
        words = packer.unpacked_words();
        packed = packer.packed_words();
        facts = task.num_facts();
        ops = task.operators.size();
        axioms = task.axioms.size();
      }
    } catch (const std::exception& e) {
      std::printf("%-48s error: %s\n", r.problem.c_str(), e.what());
      continue;
    }
    double ratio = r.fd_s > 0 ? best / r.fd_s : 0;
    ratios.push_back(ratio);
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = r.problem;
    }
    if (words) packing.push_back(static_cast<double>(packed) / static_cast<double>(words));
    std::printf("%-48s %8zu %8zu %7zu %7zu %6zu %6zu %6zu %10.5f %9.5f %10.3f %7.3f\n",
                r.problem.c_str(), facts, ops, axioms, groups, vars, words, packed, best, inv_s,
                r.fd_s, ratio);
  }
  double median = betty::bench::median(ratios);
  std::printf("summary: %zu instances, median ratio %.3f, worst ratio %.3f (%s)\n", ratios.size(),
              median, worst_ratio, worst.c_str());
  std::printf("packed state words / unpacked: median %.3f, smallest %.3f\n",
              betty::bench::median(packing),
              packing.empty() ? 0.0 : *std::min_element(packing.begin(), packing.end()));
  return 0;
}
