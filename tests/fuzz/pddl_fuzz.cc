// libFuzzer target for the PDDL front end, grounding, export and the validator.
//
// The input is split at the first NUL byte into a domain and a problem (and, after a second NUL, a
// plan). Any InputError is an expected outcome; anything else (a crash, a sanitizer report, an
// uncaught exception, a hang, an export that does not parse back) is a bug. Build with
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
#include "validator/validator.h"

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
