// Heuristic benchmark: the cost of one evaluation, per heuristic, on the same states.
//
//   heuristic_bench DOMAIN PROBLEM [--heuristics H1,H2,...] [--states N] [--walk L] [--seed S]
//                   [--repeat R]
//
// Samples N states (default 2000) by random walks of up to L steps (default 30) from the initial
// state, then evaluates every heuristic (default lmcut,lmcut-alt,hmax) on all of them, R times
// (default 3), and prints per heuristic: the sum of the values, the dead ends, how many values
// were recognised as h+, the fastest microseconds per evaluation, and its ratio to the first
// heuristic's, measured in the same process. The states are the same for a given seed, so the
// program also serves for instruction counts (valgrind --tool=callgrind).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pddl/parser.h"
#include "planner/grounder.h"
#include "planner/heuristics/heuristic.h"
#include "planner/state.h"
#include "planner/successors.h"

namespace {

using betty::planner::Heuristic;

struct Result {
  std::string name;
  int64_t sum = 0;
  uint64_t dead = 0, h_plus = 0;
  double best_seconds = 1e30;
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    size_t comma = list.find(',', start);
    if (comma == std::string::npos) comma = list.size();
    if (comma > start) out.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

int usage() {
  std::fprintf(stderr,
               "usage: heuristic_bench DOMAIN PROBLEM [--heuristics H1,H2,...] [--states N] "
               "[--walk L] [--seed S] [--repeat R]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::string heuristics = "lmcut,lmcut-alt,hmax";
  long states = 2000, walk = 30, repeat = 3;
  unsigned long seed = 1;
  for (int i = 1; i < argc; ++i) {
    auto value = [&](long& v) {
      if (i + 1 >= argc) return false;
      char* end = nullptr;
      v = std::strtol(argv[++i], &end, 10);
      return *end == '\0' && v > 0;
    };
    bool ok = true;
    if (std::strcmp(argv[i], "--heuristics") == 0 && i + 1 < argc) {
      heuristics = argv[++i];
    } else if (std::strcmp(argv[i], "--states") == 0) {
      ok = value(states);
    } else if (std::strcmp(argv[i], "--walk") == 0) {
      ok = value(walk);
    } else if (std::strcmp(argv[i], "--repeat") == 0) {
      ok = value(repeat);
    } else if (std::strcmp(argv[i], "--seed") == 0) {
      long s = 0;
      ok = value(s);
      seed = static_cast<unsigned long>(s);
    } else if (argv[i][0] == '-') {
      ok = false;
    } else {
      files.push_back(argv[i]);
    }
    if (!ok) return usage();
  }
  if (files.size() != 2) return usage();
  try {
    betty::pddl::Domain domain = betty::pddl::parse_domain_file(files[0]);
    betty::pddl::Problem problem = betty::pddl::parse_problem_file(files[1], domain);
    betty::planner::Task task = betty::planner::ground(domain, problem);
    if (task.has_attachments()) {
      std::fprintf(stderr, "heuristic_bench: tasks with semantic attachments are not supported\n");
      return 2;
    }
    betty::planner::AxiomEvaluator axioms(task);
    betty::planner::StateRegistry registry(task);
    betty::planner::SuccessorGenerator successors(task);
    std::vector<uint64_t> init = registry.initial_bits(axioms);
    size_t words = init.size();
    std::vector<uint64_t> sample;  // states * words
    std::mt19937_64 rng(seed);
    std::vector<uint32_t> ops;
    std::vector<uint64_t> bits, next(words);
    for (long s = 0; s < states; ++s) {
      bits = init;
      long steps = static_cast<long>(rng() % static_cast<uint64_t>(walk + 1));
      for (long k = 0; k < steps; ++k) {
        successors.applicable(bits.data(), ops);
        if (ops.empty()) break;
        successors.apply(ops[rng() % ops.size()], bits.data(), next.data());
        axioms.evaluate(next.data());
        bits.swap(next);
      }
      sample.insert(sample.end(), bits.begin(), bits.end());
    }
    std::printf("%s: %zu facts, %zu operators; %ld states from walks of up to %ld steps\n",
                files[1].c_str(), task.num_facts(), task.operators.size(), states, walk);
    std::vector<Result> results;
    for (const std::string& name : split(heuristics)) {
      std::unique_ptr<Heuristic> h =
          betty::planner::make_heuristic(name, task, betty::planner::CostType::kNormal);
      if (!h) {
        std::fprintf(stderr, "heuristic_bench: unknown heuristic '%s'\n", name.c_str());
        return 2;
      }
      if (h->info().path_dependent) {
        std::fprintf(stderr, "heuristic_bench: '%s' depends on the path\n", name.c_str());
        return 2;
      }
      Result r;
      r.name = name;
      for (long k = 0; k < repeat; ++k) {
        int64_t sum = 0;
        uint64_t dead = 0, h_plus = 0;
        auto t0 = std::chrono::steady_clock::now();
        betty::planner::EvaluationRequest ask;
        ask.h_plus = true;
        betty::planner::Evaluation e;
        for (long s = 0; s < states; ++s) {
          h->evaluate(Heuristic::kNoState, sample.data() + static_cast<size_t>(s) * words, ask, e);
          if (e.value == Heuristic::kDeadEnd) {
            ++dead;
          } else {
            sum += e.value;
            if (e.is_h_plus) ++h_plus;
          }
        }
        double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        r.best_seconds = std::min(r.best_seconds, t);
        r.sum = sum;
        r.dead = dead;
        r.h_plus = h_plus;
      }
      results.push_back(r);
    }
    std::printf("%-12s %12s %8s %8s %10s %8s\n", "heuristic", "sum", "dead", "h+", "us/eval",
                "ratio");
    for (const Result& r : results) {
      double us = r.best_seconds * 1e6 / static_cast<double>(states);
      double base = results.front().best_seconds;
      std::printf("%-12s %12lld %8llu %8llu %10.2f %8.3f\n", r.name.c_str(),
                  static_cast<long long>(r.sum), static_cast<unsigned long long>(r.dead),
                  static_cast<unsigned long long>(r.h_plus), us,
                  base > 0 ? r.best_seconds / base : 0.0);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heuristic_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
