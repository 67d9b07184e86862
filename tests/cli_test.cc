// End-to-end tests: run the `betty` binary on real files and check exit codes and output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/run_command.h"

namespace {

namespace fs = std::filesystem;

const std::string kBetty = BETTY_BINARY;
const std::string kBench = BETTY_BENCHMARKS_DIR;
const std::string kSource = BETTY_SOURCE_DIR;

using betty::testing::Outcome;

Outcome run(const std::string& args) {
  return betty::testing::run_command(kBetty + " " + args);
}

std::string temp_file(const std::string& name, const std::string& content) {
  fs::path dir = fs::temp_directory_path() / "betty_cli_test";
  fs::create_directories(dir);
  fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

std::vector<std::vector<std::string>> read_tsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(c);
    rows.push_back(cols);
  }
  return rows;
}

// The problem files in the shared set's domain folders (the domain files have "domain" in
// their names: domain.pddl, pNN-domain.pddl, domain_pNN.pddl).
std::set<std::string> benchmark_problem_files() {
  std::set<std::string> files;
  for (const auto& dir : fs::directory_iterator(kBench)) {
    if (!dir.is_directory() || dir.path().filename() == "plans") continue;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      std::string name = f.path().filename().string();
      if (f.path().extension() == ".pddl" && name.find("domain") == std::string::npos)
        files.insert(dir.path().filename().string() + "/" + name);
    }
  }
  return files;
}

TEST(Cli, EveryBenchmarkInstanceParsesAndGrounds) {
  auto rows = read_tsv(kBench + "/reference.tsv");
  // The set only grows (74 instances at first, 124 in 20 domains now); reference.tsv has one row
  // per problem file on disk, so a partly read table or a missing file shows here.
  ASSERT_GE(rows.size(), 74u) << "benchmarks not found at " << kBench;
  std::set<std::string> listed;
  for (const auto& r : rows) listed.insert(r[2]);
  EXPECT_EQ(listed.size(), rows.size()) << "a problem file is listed twice";
  EXPECT_EQ(listed, benchmark_problem_files());
  for (const auto& r : rows) {
    Outcome res = run("ground " + kBench + "/" + r[1] + " " + kBench + "/" + r[2]);
    EXPECT_EQ(res.code, 0) << r[2] << ": " << res.output;
    EXPECT_NE(res.output.find("operators: "), std::string::npos) << r[2];
    EXPECT_NE(res.output.find("goal: possibly reachable"), std::string::npos) << r[2];
  }
}

TEST(Cli, ValidatorVerdictsEqualVal) {
  auto rows = read_tsv(kBench + "/plans/verdicts.tsv");
  // One verdict per plan file (481 at first, 749 now).
  ASSERT_GE(rows.size(), 481u) << "verdicts not found under " << kBench;
  size_t plan_files = 0;
  for (const auto& f : fs::recursive_directory_iterator(kBench + "/plans"))
    plan_files += f.path().extension() == ".plan" ? 1 : 0;
  EXPECT_EQ(plan_files, rows.size());
  int valid = 0, invalid = 0;
  for (const auto& r : rows) {
    Outcome res = run("validate " + kBench + "/" + r[1] + " " + kBench + "/" + r[2] + " " + kBench +
                      "/plans/" + r[3]);
    const std::string& verdict = r[4];
    ASSERT_TRUE(res.code == 0 || res.code == 1) << r[3] << ": " << res.output;
    EXPECT_EQ(res.code == 0 ? "valid" : "invalid", verdict) << r[3] << ": " << res.output;
    (res.code == 0 ? valid : invalid)++;
  }
  EXPECT_GT(valid, 100);
  EXPECT_GT(invalid, 100);
}

TEST(Cli, ValidatorReportsCostOfReferencePlans) {
  // elevators p03: Fast Downward's lama-first plan has cost 130 (reference.tsv).
  Outcome res = run("validate " + kBench + "/elevators-sat08-strips/domain.pddl " + kBench +
                    "/elevators-sat08-strips/p03.pddl " + kBench +
                    "/plans/elevators-sat08-strips/p03.lama.plan");
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("cost 130 (general cost)"), std::string::npos) << res.output;
}

TEST(Cli, InputErrorsHaveLocationsAndExitCodes) {
  std::string dom = temp_file(
      "bad_domain.pddl", "(define (domain x)\n  (:predicates (p))\n  (:action a :effect (q)))\n");
  std::string prob = temp_file("prob.pddl", "(define (problem y) (:domain x) (:goal (p)))");
  Outcome res = run("ground " + dom + " " + prob);
  EXPECT_EQ(res.code, 31) << res.output;
  EXPECT_NE(res.output.find("bad_domain.pddl:3:23: error: unknown predicate 'q'"),
            std::string::npos)
      << res.output;

  res = run("ground " + dom + ".missing " + prob);
  EXPECT_EQ(res.code, 31) << res.output;
  EXPECT_NE(res.output.find("cannot open file"), std::string::npos) << res.output;

  std::string unsup =
      temp_file("unsup.pddl", "(define (domain x) (:requirements :durative-actions))");
  res = run("ground " + unsup + " " + prob);
  EXPECT_EQ(res.code, 34) << res.output;
  EXPECT_NE(
      res.output.find("unsup.pddl:1:35: error: requirement ':durative-actions' is not supported"),
      std::string::npos)
      << res.output;

  std::string garbage = temp_file("garbage.pddl", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  res = run("ground " + garbage + " " + prob);
  EXPECT_EQ(res.code, 31) << res.output;
  EXPECT_NE(res.output.find("garbage.pddl:1:1: error: unexpected byte 0x89"), std::string::npos)
      << res.output;

  std::string good =
      temp_file("good.pddl", "(define (domain x) (:predicates (p)) (:action a :effect (p)))");
  std::string other = temp_file("other.pddl", "(define (problem y) (:domain z) (:goal (p)))");
  res = run("ground " + good + " " + other);
  EXPECT_EQ(res.code, 31) << res.output;
  EXPECT_NE(res.output.find("problem is for domain 'z'"), std::string::npos) << res.output;

  std::string nested = temp_file("nested.pddl", std::string(1 << 20, '('));
  res = run("ground " + nested + " " + prob);
  EXPECT_EQ(res.code, 31) << res.output;
  EXPECT_NE(res.output.find("nested deeper than 1000"), std::string::npos) << res.output;

  std::string plan = temp_file("bad.plan", "(a (b))");
  res = run("validate " + good + " " + prob + " " + plan);
  EXPECT_EQ(res.code, 31) << res.output;
}

TEST(Cli, UsageErrors) {
  Outcome res = run("");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("ground onlyone.pddl");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("frobnicate");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("--help");
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("ground"), std::string::npos);
}

TEST(Cli, PlanWritesAValidatedPlan) {
  std::string dir = kSource + "/domains/tool-use/";
  std::string plan = (fs::temp_directory_path() / "betty_cli_test" / "two-sticks.plan").string();
  fs::create_directories(fs::path(plan).parent_path());
  fs::remove(plan);
  std::string problem = kSource + "/problems/tool-use/two-sticks.pddl";
  Outcome res = run("plan " + dir + "domain.pddl " + problem + " --plan-file " + plan);
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("plan length: 7"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("expanded: "), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("peak memory: "), std::string::npos) << res.output;
  res = run("validate " + dir + "domain.pddl " + problem + " " + plan);
  EXPECT_EQ(res.code, 0) << res.output;
  std::ifstream in(plan);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("(pick-up short-stick)\n"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("; cost = 7 (unit cost)"), std::string::npos) << text.str();

  // Optimal planning on the wire-hook scenario: A* with LM-cut.
  res = run("plan " + dir + "domain.pddl " + kSource +
            "/problems/tool-use/wire-hook.pddl --search astar --plan-file " + plan);
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("plan cost: 6"), std::string::npos) << res.output;
}

TEST(Cli, PlanExitCodes) {
  std::string dom =
      temp_file("lock_domain.pddl",
                "(define (domain lock) (:requirements :strips :negative-preconditions)\n"
                "(:predicates (a) (b) (locked))\n"
                "(:action go :precondition (and (a) (not (locked))) :effect (b)))");
  std::string unsolvable = temp_file(
      "lock_problem.pddl", "(define (problem p) (:domain lock) (:init (a) (locked)) (:goal (b)))");
  Outcome res = run("plan " + dom + " " + unsolvable + " --plan-file /dev/null");
  EXPECT_EQ(res.code, 11) << res.output;
  EXPECT_NE(res.output.find("unsolvable"), std::string::npos) << res.output;

  std::string impossible =
      temp_file("static_goal.pddl", "(define (problem p) (:domain lock) (:goal (and (a) (b))))");
  res = run("plan " + dom + " " + impossible + " --plan-file /dev/null");
  EXPECT_EQ(res.code, 11) << res.output;
  EXPECT_NE(res.output.find("proved while grounding"), std::string::npos) << res.output;

  res = run("plan " + dom + " " + unsolvable + " --plan-file /nonexistent/dir/plan");
  EXPECT_EQ(res.code, 36) << res.output;
  EXPECT_NE(res.output.find("cannot write the plan file"), std::string::npos) << res.output;

  std::string g = kBench + "/gripper/";
  res = run("plan " + g + "domain.pddl " + g +
            "prob20.pddl --search astar --heuristic blind --time-limit 0.5 --plan-file /dev/null");
  EXPECT_EQ(res.code, 23) << res.output;
  EXPECT_NE(res.output.find("out of time"), std::string::npos) << res.output;

  res = run("plan " + g + "domain.pddl " + g +
            "prob20.pddl --search astar --heuristic blind --memory-limit 64M "
            "--time-limit 120 --plan-file /dev/null");
  EXPECT_EQ(res.code, 22) << res.output;
  EXPECT_NE(res.output.find("out of memory"), std::string::npos) << res.output;

  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --search astar --heuristic ff");
  EXPECT_EQ(res.code, 36) << res.output;
  EXPECT_NE(res.output.find("not admissible"), std::string::npos) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --search astar --recheck hadd");
  EXPECT_EQ(res.code, 36) << res.output;
  EXPECT_NE(res.output.find("'hadd' is not admissible"), std::string::npos) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --recheck hmax");
  EXPECT_EQ(res.code, 36) << res.output;
  EXPECT_NE(res.output.find("eager searches"), std::string::npos) << res.output;
  res = run("plan " + g + "domain.pddl " + g +
            "prob03.pddl --search astar --recheck lmcut-alt --plan-file /dev/null");
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("rechecked with lmcut-alt"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("rechecked: "), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("recheck choice: lmcut-alt alone after "), std::string::npos)
      << res.output;
  EXPECT_NE(res.output.find("recheck: lmcut-alt was never below lmcut in 1000 rechecks"),
            std::string::npos)
      << res.output;
  EXPECT_NE(res.output.find("plan cost: 23"), std::string::npos) << res.output;
  res = run("plan " + g + "domain.pddl " + g +
            "prob03.pddl --search astar --recheck lmcut-alt --recheck-sample 0 --plan-file "
            "/dev/null");
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("recheck choice: both heuristics"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("plan cost: 23"), std::string::npos) << res.output;
  // A* with LM-cut rechecks with the other tie-breaking unless told not to.
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --search astar --plan-file /dev/null");
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("astar with lmcut, rechecked with lmcut-alt"), std::string::npos)
      << res.output;
  EXPECT_NE(res.output.find("deferred: "), std::string::npos) << res.output;
  res = run("plan " + g + "domain.pddl " + g +
            "prob03.pddl --search astar --recheck none --no-deferred --plan-file /dev/null");
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(res.output.find("rechecked"), std::string::npos) << res.output;
  EXPECT_EQ(res.output.find("deferred: "), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("plan cost: 23"), std::string::npos) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --search astar --recheck-sample -3");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --time-limit -3");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --memory-limit lots");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --search dfs");
  EXPECT_EQ(res.code, 36) << res.output;
}

// The peak resident memory `plan` reports, in KB, or -1.
long peak_kb(const std::string& output) {
  size_t at = output.find("peak memory: ");
  return at == std::string::npos ? -1 : std::stol(output.substr(at + 13));
}

// A limit of 100 MiB is the limit: the peak stays within 5 % of it (it reached 164 MiB when the
// address space was capped at 1.5 times the limit plus 256 MiB).
TEST(Cli, MemoryLimitBoundsThePeakResidentMemory) {
  std::string l = kBench + "/logistics00/";
  Outcome res = run("plan " + l + "domain.pddl " + l +
                    "probLOGISTICS-8-0.pddl --search astar --heuristic blind --memory-limit 100M "
                    "--time-limit 120 --plan-file /dev/null");
  EXPECT_EQ(res.code, 22) << res.output;
  EXPECT_NE(res.output.find("result: out of memory"), std::string::npos) << res.output;
  long peak = peak_kb(res.output);
  EXPECT_GT(peak, 0) << res.output;
  EXPECT_LE(peak, 100 * 1024 * 105 / 100) << res.output;
  // Running out while grounding is exit 22 as well.
  std::string w = kBench + "/woodworking-sat08-strips/";
  res = run("plan " + w + "domain.pddl " + w + "p17.pddl --memory-limit 8M --plan-file /dev/null");
  EXPECT_EQ(res.code, 22) << res.output;
  EXPECT_NE(res.output.find("out of memory"), std::string::npos) << res.output;
}

// A task whose grounding alone takes seconds: 30^4 instances of `make`.
std::pair<std::string, std::string> slow_grounding_task() {
  std::string objects, init;
  for (int i = 0; i < 30; ++i) {
    objects += " o" + std::to_string(i);
    init += " (q o" + std::to_string(i) + ")";
  }
  std::string d = temp_file(
      "slow-ground-d.pddl",
      "(define (domain big) (:requirements :strips)\n"
      "(:predicates (q ?x) (r ?a ?b ?c ?d) (goal-reached))\n"
      "(:action make :parameters (?a ?b ?c ?d) :precondition (and (q ?a) (q ?b) (q ?c) (q ?d))\n"
      "  :effect (r ?a ?b ?c ?d))\n"
      "(:action finish :parameters (?a) :precondition (r ?a ?a ?a ?a) :effect (goal-reached)))");
  std::string p =
      temp_file("slow-ground-p.pddl", "(define (problem b) (:domain big) (:objects" + objects +
                                          ") (:init" + init + ") (:goal (and (goal-reached))))");
  return {d, p};
}

// Runs betty and returns the outcome with the wall-clock seconds it took.
Outcome run_timed(const std::string& args, double& seconds) {
  auto t0 = std::chrono::steady_clock::now();
  Outcome res = run(args);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

// The time limit holds wherever the time goes: grounding, a plugin call that takes seconds, a
// plugin call that never returns. (Generous bound: limit + 1 s.)
TEST(Cli, TimeLimitHoldsWhereverTheTimeGoes) {
  fs::path dir = fs::temp_directory_path() / "betty_cli_test" / "timed";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string plan = (dir / "plan").string();
  auto [gd, gp] = slow_grounding_task();
  double seconds = 0;
  Outcome res =
      run_timed("plan " + gd + " " + gp + " --time-limit 0.5 --plan-file " + plan, seconds);
  EXPECT_EQ(res.code, 23) << res.output;
  EXPECT_NE(res.output.find("out of time: the time limit passed during grounding"),
            std::string::npos)
      << res.output;
  EXPECT_LT(seconds, 1.5) << res.output;

  std::string domain =
      temp_file("slow-d.pddl",
                "(define (domain s) (:requirements :strips :semantic-attachments)\n"
                "(:predicates (done))\n(:attached-predicates slow (slow ?x))\n"
                "(:action go :parameters (?x) :precondition (slow ?x) :effect (done)))");
  std::string problem = temp_file(
      "slow-p.pddl", "(define (problem p) (:domain s) (:objects a b c d) (:goal (done)))");
  std::string base = "plan " + domain + " " + problem + " --plugin " + SLOW_PLUGIN +
                     " --search astar --heuristic blind --plan-file " + plan;
  res = run_timed(base + " --time-limit 1", seconds);  // 3 s per call
  EXPECT_EQ(res.code, 23) << res.output;
  EXPECT_NE(res.output.find("result: out of time"), std::string::npos) << res.output;
  EXPECT_LT(seconds, 2.0) << res.output;
  res = run_timed(base + " --plugin-option slow:forever=1 --time-limit 1", seconds);
  EXPECT_EQ(res.code, 23) << res.output;
  EXPECT_LT(seconds, 2.0) << res.output;
  // Nothing is left behind: no plan, no temporary file.
  EXPECT_TRUE(fs::is_empty(dir)) << fs::directory_iterator(dir)->path();

  // A run that ends in time is not ended by the watchdog, and its plan file is complete.
  res = run_timed(base + " --plugin-option slow:seconds=0.01 --time-limit 30", seconds);
  EXPECT_EQ(res.code, 0) << res.output;
  std::ifstream in(plan);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "(go a)\n; cost = 1 (unit cost)\n");
}

// IPC-style domains as published: a byte order mark and (at?y - portable) in an ADL domain,
// tokens touching everywhere the BNF allows in a typed STRIPS one.
TEST(Cli, PlansIpcStyleDomainsWithTouchingTokensAndAByteOrderMark) {
  std::string data = kSource + "/tests/data/";
  Outcome r = run("plan " + data + "briefcase-bom-domain.pddl " + data +
                  "briefcase-problem.pddl --search astar --plan-file /dev/null");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("plan cost: 4"), std::string::npos) << r.output;
  r = run("plan " + data + "touching-tokens-domain.pddl " + data +
          "touching-tokens-problem.pddl --search astar --plan-file /dev/null");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("plan cost: 6"), std::string::npos) << r.output;
}

TEST(Cli, ShippedToolUseExampleValidates) {
  std::string dir = kSource + "/domains/tool-use/";
  Outcome res =
      run("validate " + dir + "domain.pddl " + kSource + "/problems/tool-use/two-sticks.pddl " +
          kSource + "/problems/tool-use/two-sticks.plan");
  EXPECT_EQ(res.code, 0) << res.output;
}

}  // namespace

namespace {

const std::string kGridDomain = kSource + "/domains/gridworld/domain.pddl";
const std::string kGridProblems = kSource + "/problems/gridworld/";

// --anytime writes every cheaper plan as it is found (PLAN.1, PLAN.2, ...), each validated, and
// here, on a small task, proves the last one optimal. Without the plan neighbourhood search, whose
// first plan is already the optimal one here (the next test).
TEST(Cli, AnytimeWritesEachCheaperPlan) {
  const std::string plan = temp_file("anytime.plan", "");
  for (int k = 1; k < 50; ++k) fs::remove(plan + "." + std::to_string(k));
  const std::string domain = kBench + "/blocks/domain.pddl";
  const std::string problem = kBench + "/blocks/probBLOCKS-8-0.pddl";
  Outcome res = run("plan " + domain + " " + problem +
                    " --anytime --neighbourhood-states 0 --plan-file " + plan);
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("cheapest proved optimal: yes"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("plan cost: 18\n"), std::string::npos) << res.output;
  int plans = 0;
  long previous = -1;
  while (fs::exists(plan + "." + std::to_string(plans + 1))) {
    ++plans;
    std::ifstream in(plan + "." + std::to_string(plans));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find("; cost = ");
    ASSERT_NE(at, std::string::npos) << text;
    const long cost = std::stol(text.substr(at + 9));
    if (previous >= 0) {
      EXPECT_LT(cost, previous);
    }
    previous = cost;
    Outcome v =
        run("validate " + domain + " " + problem + " " + plan + "." + std::to_string(plans));
    EXPECT_EQ(v.code, 0) << v.output;
  }
  EXPECT_GE(plans, 2) << res.output;  // the first (greedy) plan costs more here
  EXPECT_EQ(previous, 18);
  EXPECT_NE(res.output.find("plans: " + std::to_string(plans) + "\n"), std::string::npos)
      << res.output;
  // Not with semantic attachments (usage error).
  res = run("plan " + kGridDomain + " " + kGridProblems + "corridor.pddl --world " + kGridProblems +
            "corridor-near.map --anytime --plan-file " + plan);
  EXPECT_EQ(res.code, 36) << res.output;
  EXPECT_NE(res.output.find("--anytime is for tasks without semantic attachments"),
            std::string::npos)
      << res.output;
}

// The plan neighbourhood search, on by default: the summary says what it took off (here down to
// the optimum, 18, which the anytime test above proves); --neighbourhood-states 0 turns it off,
// and a negative count is a usage error.
TEST(Cli, PlanNeighbourhoodSearchIsOnByDefault) {
  const std::string plan = temp_file("neighbourhood.plan", "");
  const std::string domain = kBench + "/blocks/domain.pddl";
  const std::string problem = kBench + "/blocks/probBLOCKS-8-0.pddl";
  Outcome res = run("plan " + domain + " " + problem + " --plan-file " + plan);
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("plan cost: 18\n"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("plan neighbourhood search: cost 4 less"), std::string::npos)
      << res.output;
  res = run("plan " + domain + " " + problem + " --neighbourhood-states 0 --plan-file " + plan);
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find("plan cost: 22\n"), std::string::npos) << res.output;
  EXPECT_EQ(res.output.find("plan neighbourhood search"), std::string::npos) << res.output;
  res = run("plan " + domain + " " + problem + " --neighbourhood-states auto --plan-file " + plan);
  EXPECT_NE(res.output.find("plan cost: 18\n"), std::string::npos) << res.output;
  for (const char* bad : {"-5", "many", ""}) {
    res = run("plan " + domain + " " + problem + " --neighbourhood-states '" + bad +
              "' --plan-file " + plan);
    EXPECT_EQ(res.code, 36) << bad << "\n" << res.output;
  }
}

TEST(CliAttachments, PlansWithThePluginFromTheDefaultPath) {
  std::string plan = temp_file("grid.plan", "");
  Outcome r = run("plan " + kGridDomain + " " + kGridProblems + "corridor.pddl --world " +
                  kGridProblems + "corridor-near.map --search astar --stats --plan-file " + plan);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("plan cost: 15"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("predicate reachable"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cache hits"), std::string::npos) << r.output;
  std::ifstream in(plan);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "(open a door1)\n(walk a b)\n; cost = 15 (general cost)\n");
  // betty validate reads the same plan with the same plugin and world.
  Outcome v = run("validate " + kGridDomain + " " + kGridProblems + "corridor.pddl " + plan +
                  " --world " + kGridProblems + "corridor-near.map");
  EXPECT_EQ(v.code, 0) << v.output;
  EXPECT_NE(v.output.find("plan valid: 2 step(s), cost 15"), std::string::npos) << v.output;
  // Plugin options before the positional arguments take one value each.
  Outcome first = run("plan --plugin " + kSource + "/build-does-not-matter.so --world " +
                      kGridProblems + "corridor-far.map " + kGridDomain + " " + kGridProblems +
                      "corridor.pddl --plan-file " + plan);
  EXPECT_EQ(first.code, 33) << first.output;  // the file does not exist: but it was read as one
  EXPECT_NE(first.output.find("build-does-not-matter.so does not exist"), std::string::npos)
      << first.output;
  // In the other world the same plan costs more, and the optimum is another plan.
  v = run("validate " + kGridDomain + " " + kGridProblems + "corridor.pddl " + plan + " --world " +
          kGridProblems + "corridor-far.map");
  EXPECT_EQ(v.code, 0) << v.output;
  EXPECT_NE(v.output.find("cost 21"), std::string::npos) << v.output;
}

// A plugin written from docs/plugins.md alone, on a domain written in mixed case: the rover
// must recharge on the way (cost 8: six steps, plus 2 for the charge it lacks at the charger).
TEST(CliAttachments, APluginWrittenFromTheDocsPlansAndValidates) {
  std::string d = kSource + "/tests/data/rover-battery-domain.pddl",
              p = kSource + "/tests/data/rover-battery-problem.pddl";
  std::string plan = temp_file("rover.plan", "");
  Outcome r = run("plan " + d + " " + p + " --plugin " + BATTERY_PLUGIN +
                  " --search astar --quiet --plan-file " + plan);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(plan);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text,
            "(move l0 l1)\n(move l1 l2)\n(charge l2)\n(move l2 l3)\n(move l3 l4)\n(move l4 l5)\n"
            "; cost = 8 (general cost)\n");
  r = run("validate " + d + " " + p + " " + plan + " --plugin " + BATTERY_PLUGIN);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("cost 8 (general cost)"), std::string::npos) << r.output;
  // With two units of charge the last three moves cannot be made.
  r = run("plan " + d + " " + p + " --plugin " + BATTERY_PLUGIN +
          " --plugin-option battery:capacity=2 --quiet --plan-file /dev/null");
  EXPECT_EQ(r.code, 11) << r.output;
}

// Rejections say which outcome was rejected; "unsolvable" after rejections says it holds with
// them forbidden; progress timestamps have one format; --quiet leaves out every progress line.
TEST(CliAttachments, RejectionsProgressAndQuiet) {
  std::string args = "plan " + kGridDomain + " " + kGridProblems + "corridor.pddl --world " +
                     kGridProblems + "corridor-near.map --search astar --plan-file /dev/null";
  Outcome r = run(args + " --plugin-option gridworld:forbid=A-B --rejections exact");
  EXPECT_EQ(r.code, 11) << r.output;
  EXPECT_NE(r.output.find("rejected: step 1 (walk a b), the outcome of step cost 16 into world #"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("rejected by plugin 'gridworld' ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("from its world \"0\" to \"0\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("from its world \"1\" to \"1\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("result: unsolvable with the 2 rejected transition(s) forbidden"),
            std::string::npos)
      << r.output;
  std::regex stamp(R"(\[t=([0-9.e-]+)s\])");
  int stamps = 0;
  for (std::sregex_iterator it(r.output.begin(), r.output.end(), stamp), end; it != end; ++it) {
    ++stamps;
    EXPECT_TRUE(std::regex_match((*it)[1].str(), std::regex(R"([0-9]+\.[0-9]{2})")))
        << it->str() << "\n"
        << r.output;
  }
  EXPECT_GE(stamps, 3) << r.output;  // search done (x3) and the rejection rounds
  // Learning (the default): the walk rejected with the door closed is known to be rejected with
  // it open, one search fewer.
  Outcome learned = run(args + " --plugin-option gridworld:forbid=A-B");
  EXPECT_EQ(learned.code, 11) << learned.output;
  EXPECT_NE(learned.output.find("searches: 2\nrejected transitions: 1\nknown rejections: 1"),
            std::string::npos)
      << learned.output;
  EXPECT_NE(learned.output.find("result: unsolvable with the 1 rejected transition(s) forbidden "
                                "(and 1 known rejection(s)"),
            std::string::npos)
      << learned.output;
  // --quiet: no progress, grounding, attachment or search lines; the summary stays.
  Outcome q = run(args + " --quiet");
  EXPECT_EQ(q.code, 0) << q.output;
  for (const char* line : {"grounded:", "attachments:", "search:", "[t="}) {
    EXPECT_EQ(q.output.find(line), std::string::npos) << line << "\n" << q.output;
  }
  EXPECT_NE(q.output.find("plan cost: 15"), std::string::npos) << q.output;
  // The C++ wrapper registers a transition check only for a class that overrides it.
  Outcome info = run(std::string("plugin-info ") + SLOW_PLUGIN);
  EXPECT_NE(info.output.find("transition check: no"), std::string::npos) << info.output;
  info = run(std::string("plugin-info ") + COUNTER_PLUGIN);
  EXPECT_NE(info.output.find("transition check: yes"), std::string::npos) << info.output;
  // ... and known_rejection and transition_cost likewise (ABI version 6).
  EXPECT_NE(info.output.find("known rejections: no"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("transition costs: no"), std::string::npos) << info.output;
  info = run("plugin-info gridworld");
  EXPECT_NE(info.output.find("known rejections: yes"), std::string::npos) << info.output;
}

// The plugin command line: a directory as world, the same plugin twice, a file that reports
// another name than the domain needs, an option for a plugin nobody has, plugin-info's options.
TEST(CliAttachments, PluginCommandLineMistakesAreReported) {
  std::string args = "plan " + kGridDomain + " " + kGridProblems + "corridor.pddl --plan-file " +
                     temp_file("cl.plan", "");
  std::string world = " --world " + kGridProblems + "corridor-near.map";
  Outcome r = run(args + " --world " + kGridProblems);
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_NE(r.output.find("is a directory"), std::string::npos) << r.output;
  // The same file twice is one plugin, without a warning.
  Outcome info = run("plugin-info gridworld");
  ASSERT_NE(info.output.find("file: "), std::string::npos) << info.output;
  std::string grid_file = info.output.substr(info.output.find("file: ") + 6);
  grid_file = grid_file.substr(0, grid_file.find('\n'));
  r = run(args + world + " --plugin " + grid_file + " --plugin " + grid_file);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  // A file that reports another name: say which.
  std::string problem = temp_file("cl-p.pddl", "(define (problem p) (:domain d) (:goal (done)))");
  std::string needs_nosuch = temp_file(
      "cl-d.pddl",
      "(define (domain d) (:requirements :strips :semantic-attachments) (:predicates (done))\n"
      "(:attached-predicates nosuch (ok)) (:action go :precondition (ok) :effect (done)))");
  r = run("plan " + needs_nosuch + " " + problem + " --plugin " + COUNTER_PLUGIN);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find(std::string(COUNTER_PLUGIN) + " reports the name 'counter'"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("give it with --plugin FILE"), std::string::npos) << r.output;
  // An option for a plugin the domain does not use is a usage error.
  r = run(args + world + " --plugin-option gridwrold:forbid=A-B");
  EXPECT_EQ(r.code, 36) << r.output;
  EXPECT_NE(r.output.find("the domain uses no plugin 'gridwrold' (it uses 'gridworld')"),
            std::string::npos)
      << r.output;
  // plugin-info spells options as plan does, takes --world, and says it starts with no objects.
  info = run("plugin-info gridworld --world " + kGridProblems + "corridor-near.map");
  EXPECT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("started: with 1 option(s) and no objects"), std::string::npos)
      << info.output;
  info = run("plugin-info gridworld --plugin-option gridworld:map=" + kGridProblems +
             "corridor-near.map");
  EXPECT_EQ(info.code, 0) << info.output;
  info = run("plugin-info gridworld --plugin-option other:map=x");
  EXPECT_EQ(info.code, 36) << info.output;
  info = run("plugin-info gridworld --option map=" + kGridProblems + "corridor-near.map");
  EXPECT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("deprecated"), std::string::npos) << info.output;
}

// `validate` applies the transition checks as `plan` does: a plan through a transition the plugin
// rejects is invalid, also when `plan` proves the task unsolvable with those transitions forbidden.
TEST(CliAttachments, ValidateAppliesTheTransitionChecks) {
  std::string plan = temp_file("forbidden.plan", "(walk a b)\n");
  std::string args = kGridDomain + " " + kGridProblems + "corridor.pddl";
  std::string world = " --world " + kGridProblems + "corridor-far.map";
  Outcome v = run("validate " + args + " " + plan + world);
  EXPECT_EQ(v.code, 0) << v.output;
  Outcome p = run("plan " + args + world +
                  " --plugin-option gridworld:forbid=A-B --search astar --plan-file /dev/null");
  EXPECT_EQ(p.code, 11) << p.output;
  v = run("validate " + args + " " + plan + world + " --plugin-option gridworld:forbid=A-B");
  EXPECT_EQ(v.code, 1) << v.output;
  EXPECT_NE(v.output.find("step 1 (walk a b): the transition check rejects"), std::string::npos)
      << v.output;
}

TEST(CliAttachments, PluginProblemsExitWith33AndSayWhat) {
  std::string problem = temp_file("att-p.pddl", "(define (problem p) (:domain d) (:goal (done)))");
  auto domain = [](const std::string& body) {
    return temp_file("att-d.pddl",
                     "(define (domain d) (:requirements :strips :semantic-attachments)\n"
                     "(:predicates (done))\n" +
                         body + ")");
  };
  std::string uses_nosuch =
      domain("(:attached-predicates nosuch (ok))\n(:action go :precondition (ok) :effect (done))");
  Outcome r = run("plan " + uses_nosuch + " " + problem);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("att-d.pddl:3:23: the domain needs plugin 'nosuch'"), std::string::npos)
      << r.output;
  r = run("plan " + uses_nosuch + " " + problem + " --plugin /no/such/plugin.so");
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  r = run("plan " + uses_nosuch + " " + problem + " --plugin " + BROKEN_ABI_PLUGIN);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("ABI"), std::string::npos) << r.output;
  std::string wrong_arity = domain(
      "(:attached-predicates counter (at-least))\n(:action go :precondition (at-least) :effect "
      "(done))");
  r = run("plan " + wrong_arity + " " + problem + " --plugin " + COUNTER_PLUGIN);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("'at-least' takes 0 argument(s) in the domain but 1"), std::string::npos)
      << r.output;
  std::string throws = domain(
      "(:attached-predicates counter (explode))\n(:action go :precondition (explode) :effect "
      "(done))");
  r = run("plan " + throws + " " + problem + " --plugin " + COUNTER_PLUGIN);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("failed on predicate (explode): boom"), std::string::npos) << r.output;
  // A plugin that answers garbage: no initial world at all.
  std::string garbage =
      domain("(:attached-predicates broken (p))\n(:action go :precondition (p) :effect (done))");
  r = run("plan " + garbage + " " + problem + " --plugin " + GARBAGE_PLUGIN);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("plugin 'broken'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gave 0 initial worlds"), std::string::npos) << r.output;
  // A plugin that ends the process with exit(0) inside a call: never success, never silence.
  r = run("plan " + garbage + " " + problem + " --plugin " + EXIT_PLUGIN);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("plugin error: the process was ended by a call of exit() before betty "
                          "had a result"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("result:"), std::string::npos) << r.output;
  // A plugin that crashes: the crash is said, and the status is the signal's (128 + 11).
  r = run("plan " + garbage + " " + problem + " --plugin " + CRASH_PLUGIN);
  EXPECT_EQ(r.code, 139) << r.output;
  EXPECT_NE(r.output.find("critical error: betty crashed (SIGSEGV), in its own code or in a "
                          "plugin it loaded"),
            std::string::npos)
      << r.output;
  // A plugin that refuses its options.
  std::string ok = domain(
      "(:attached-predicates counter (explode))\n(:action go :parameters () :effect (done))");
  r = run("plan " + ok + " " + problem + " --plugin " + COUNTER_PLUGIN +
          " --plugin-option counter:start=-3");
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("start must not be negative"), std::string::npos) << r.output;
  r = run("plan " + ok + " " + problem + " --plugin " + COUNTER_PLUGIN +
          " --plugin-option start=3");
  EXPECT_EQ(r.code, 36) << r.output;
  EXPECT_NE(r.output.find("NAME:KEY=VALUE"), std::string::npos) << r.output;
  r = run("plan " + ok + " " + problem + " --plugin " + COUNTER_PLUGIN + " --world /no/such.map");
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_NE(r.output.find("/no/such.map"), std::string::npos) << r.output;
  // An attached predicate in an effect is an input error with its place.
  std::string in_effect = domain(
      "(:attached-predicates counter (explode))\n(:action go :parameters () :effect (explode))");
  r = run("plan " + in_effect + " " + problem + " --plugin " + COUNTER_PLUGIN);
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_NE(r.output.find("att-d.pddl:4:36"), std::string::npos) << r.output;
}

TEST(CliAttachments, PlainExportIsReadByBettyAndPlans) {
  std::string dout = temp_file("plain-d.pddl", ""), pout = temp_file("plain-p.pddl", "");
  Outcome r = run("export --plain " + kGridDomain + " " + kGridProblems + "rooms.pddl --world " +
                  kGridProblems + "rooms.map --domain-out " + dout + " --problem-out " + pout);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("attached atoms: 40 evaluated in the initial world"), std::string::npos)
      << r.output;
  std::ifstream in(dout);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("attached"), std::string::npos) << text;
  EXPECT_EQ(text.find("semantic-attachments"), std::string::npos) << text;
  EXPECT_NE(text.find("(reachable ?from - place ?to - place)"), std::string::npos) << text;
  std::string plan = temp_file("plain.plan", "");
  r = run("plan " + dout + " " + pout + " --search astar --plan-file " + plan);
  EXPECT_EQ(r.code, 0) << r.output;
  // Without --plain the attachments stay, and the export reads back the same.
  std::string dfull = temp_file("full-d.pddl", ""), pfull = temp_file("full-p.pddl", "");
  r = run("export " + kGridDomain + " " + kGridProblems + "rooms.pddl --domain-out " + dfull +
          " --problem-out " + pfull);
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("plan " + dfull + " " + pfull + " --world " + kGridProblems +
          "rooms.map --search astar --plan-file " + plan);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("plan cost: 40"), std::string::npos) << r.output;
}

TEST(CliAttachments, ExportRoundTripsTheBenchmarkDomains) {
  auto rows = read_tsv(kBench + "/reference.tsv");
  ASSERT_GE(rows.size(), 74u) << "benchmarks not found at " << kBench;
  std::set<std::string> seen;
  for (const auto& row : rows) {
    if (!seen.insert(row[1]).second) continue;  // one instance per domain file
    std::string d = temp_file("rt-d.pddl", ""), p = temp_file("rt-p.pddl", "");
    Outcome e = run("export " + kBench + "/" + row[1] + " " + kBench + "/" + row[2] +
                    " --domain-out " + d + " --problem-out " + p);
    ASSERT_EQ(e.code, 0) << row[1] << ": " << e.output;
    Outcome a = run("ground " + kBench + "/" + row[1] + " " + kBench + "/" + row[2]);
    Outcome b = run("ground " + d + " " + p);
    ASSERT_EQ(b.code, 0) << row[1] << ": " << b.output;
    auto counts = [](const std::string& out) {
      std::string keep;
      std::istringstream ss(out);
      for (std::string line; std::getline(ss, line);) {
        if (line.rfind("facts:", 0) == 0 || line.rfind("operators:", 0) == 0 ||
            line.rfind("axioms:", 0) == 0)
          keep += line + "\n";
      }
      return keep;
    };
    EXPECT_EQ(counts(a.output), counts(b.output)) << row[1];
    EXPECT_FALSE(counts(a.output).empty());
  }
}

// The geometric Betty scenario end to end: world file, geometry plugin (found by name in
// build/plugins), a validated plan, and a world plan whose last world has the meat in the beak.
TEST(CliGeometry, PlansTheOneStickScenarioAndWritesTheWorldPlan) {
  std::string dir = kSource + "/problems/betty/";
  std::string plan = temp_file("one-stick.plan", ""), world_plan = temp_file("one-stick.json", "");
  Outcome r =
      run("plan " + kSource + "/domains/betty/domain.pddl " + dir + "one-stick.pddl --world " +
          dir + "one-stick.yaml --plan-file " + plan + " --world-plan " + world_plan + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("plan validated"), std::string::npos) << r.output;
  std::ifstream in(world_plan);
  nlohmann::json wp = nlohmann::json::parse(in);
  ASSERT_FALSE(wp["steps"].empty());
  EXPECT_EQ(wp["steps"].back()["action"], "(grab meat base)");
  bool meat_held = false;
  for (const auto& b : wp["final"]["geometry"]["bodies"])
    if (b["name"] == "meat") meat_held = b["held_by"] == "base";
  EXPECT_TRUE(meat_held) << wp["final"].dump();
  // The meat moved toward the crow on the way: it starts out of beak reach.
  auto meat_x = [](const nlohmann::json& world) {
    for (const auto& b : world["geometry"]["bodies"])
      if (b["name"] == "meat") return b["pose"]["xyz"][0].get<double>();
    return 0.0;
  };
  EXPECT_LT(meat_x(wp["final"]), meat_x(wp["steps"][0]["world"]) - 0.03);
  // Every step moves along a trajectory of waypoints (the motion between the worlds).
  for (const auto& step : wp["steps"]) {
    ASSERT_TRUE(step.contains("trajectory")) << step["action"];
    EXPECT_GE(step["trajectory"].size(), 1u);
    EXPECT_FALSE(step.contains("blocked"));
  }
  // Without motion planning, none.
  Outcome off = run("plan " + kSource + "/domains/betty/domain.pddl " + dir +
                    "one-stick.pddl --world " + dir + "one-stick.yaml --plan-file " + plan +
                    " --world-plan " + world_plan + " --plugin-option geometry:motion=off");
  ASSERT_EQ(off.code, 0) << off.output;
  EXPECT_EQ(off.output.find("motion:"), std::string::npos) << off.output;
  std::ifstream in_off(world_plan);
  nlohmann::json wp_off = nlohmann::json::parse(in_off);
  for (const auto& step : wp_off["steps"]) EXPECT_FALSE(step.contains("trajectory"));
  Outcome bad =
      run("plan " + kSource + "/domains/betty/domain.pddl " + dir + "one-stick.pddl --world " +
          dir + "one-stick.yaml --plan-file " + plan + " --plugin-option geometry:motion=maybe");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("option motion takes off, plan or require, not 'maybe'"),
            std::string::npos)
      << bad.output;
  // The plan file validates with the world.
  Outcome v = run("validate " + kSource + "/domains/betty/domain.pddl " + dir + "one-stick.pddl " +
                  plan + " --world " + dir + "one-stick.yaml");
  EXPECT_EQ(v.code, 0) << v.output;
}

// A plan whose outcomes branch into more combinations than the validator follows (chain-3's 16
// steps, up to 3 outcomes each): valid along the first combination found depth first, said so;
// with --cheapest along the cheapest of those it follows, said so; its first 15 steps (the goal
// not reached) are undecided, not invalid: a combination not tried might reach it.
TEST(CliGeometry, AValidatorBeamValidatesALongGeometricPlan) {
  std::string dir = kSource + "/problems/betty/";
  std::string plan = temp_file("chain-3.plan", ""), prefix = temp_file("chain-3-prefix.plan", "");
  const std::string task = kSource + "/domains/betty/domain.pddl " + dir + "chain-3.pddl ";
  // The validator's beam over outcomes is what is tested, not physics: bodies let go are
  // lowered straight down (with settling, the thousands of steps it follows take minutes).
  std::string world;
  {
    std::ifstream in(dir + "chain-3.yaml");
    std::stringstream text;
    text << in.rdbuf() << "physics: {settle: false}\n";
    world = temp_file("chain-3-lowered.yaml", text.str());
  }
  Outcome r = run("plan " + task + "--world " + world + " --plan-file " + plan + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  Outcome v = run("validate " + task + plan + " --world " + world);
  EXPECT_EQ(v.code, 0) << v.output;
  EXPECT_NE(v.output.find("plan valid: 16 step(s)"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("along the first combination of outcomes that makes it valid"),
            std::string::npos)
      << v.output;
  v = run("validate " + task + plan + " --world " + world + " --cheapest");
  EXPECT_EQ(v.code, 0) << v.output;
  EXPECT_NE(v.output.find("plan valid: 16 step(s)"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("the cheapest among those it followed"), std::string::npos) << v.output;
  {
    std::ifstream in(plan);
    std::ofstream out(prefix);
    std::string line;
    for (int k = 0; k < 15 && std::getline(in, line);) {
      if (line.empty() || line[0] == ';') continue;
      out << line << "\n";
      ++k;
    }
  }
  Outcome u = run("validate " + task + prefix + " --world " + world);
  EXPECT_EQ(u.code, 34) << u.output;
  EXPECT_NE(u.output.find("cannot validate: after 2015 transition checks of outcomes the "
                          "validator stops; none of the combinations of outcomes followed made "
                          "the plan valid, the furthest failing at the goal"),
            std::string::npos)
      << u.output;
}

// `betty simulate`: a plan replayed in MuJoCo (docs/physics.md, "Replay"). Seed Scenario 3 (the
// crow turns its head and takes the target behind it) holds up within the tolerance; with a
// tolerance below what soft contacts allow it does not (exit 1); the world plan carries the
// simulated worlds; a domain without attachments and a plan that is not valid are refused.
TEST(CliGeometry, SimulateReplaysAPlanAndJudgesIt) {
  const std::string dir = kSource + "/problems/betty/";
  const std::string dom = kSource + "/domains/betty/domain.pddl";
  const std::string world = " --world " + dir + "seed-s3.yaml";
  std::string plan = temp_file("seed-s3.plan", ""), world_plan = temp_file("seed-s3.sim.json", "");
  Outcome p = run("plan " + dom + " " + dir + "seed-s3.pddl" + world + " --plan-file " + plan +
                  " --quiet --simulate");
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("simulation: the plan holds up"), std::string::npos) << p.output;
  Outcome r = run("simulate " + dom + " " + dir + "seed-s3.pddl " + plan + world +
                  " --world-plan " + world_plan);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("(grab target base)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the beak holds what the plan has it hold"), std::string::npos)
      << r.output;
  std::ifstream in(world_plan);
  nlohmann::json wp = nlohmann::json::parse(in);
  ASSERT_EQ(wp["steps"].size(), 1u);
  const nlohmann::json& step = wp["steps"][0];
  ASSERT_TRUE(step.contains("simulated")) << step.dump();
  bool held = false;
  for (const auto& b : step["simulated"]["geometry"]["bodies"])
    if (b["name"] == "target") held = b["held_by"] == "base";
  EXPECT_TRUE(held);
  EXPECT_LE(step["replay"]["geometry"]["error"]["mm"].get<double>(), 5.0);
  EXPECT_TRUE(wp["replay"]["geometry"]["holds"].get<bool>());

  Outcome strict =
      run("simulate " + dom + " " + dir + "seed-s3.pddl " + plan + world + " --tolerance-mm 0.01");
  EXPECT_EQ(strict.code, 1) << strict.output;
  EXPECT_NE(strict.output.find("the plan does not hold up"), std::string::npos) << strict.output;

  const std::string other = temp_file("seed-s3-bad.plan", "(grab t1 base)\n(grab target base)\n");
  Outcome invalid = run("simulate " + dom + " " + dir + "seed-s3.pddl " + other + world);
  EXPECT_EQ(invalid.code, 1) << invalid.output;
  EXPECT_NE(invalid.output.find("plan invalid"), std::string::npos) << invalid.output;

  const std::string g = kBench + "/gripper/";
  Outcome none = run("simulate " + g + "domain.pddl " + g + "prob03.pddl " + plan);
  EXPECT_EQ(none.code, 34) << none.output;
  EXPECT_NE(none.output.find("nothing to simulate"), std::string::npos) << none.output;
}

// Every shipped scenario that has a plan (problems/betty, crow and arm), planned with the defaults
// and replayed in MuJoCo (betty plan --simulate): the plan holds up, every body within 5 mm and
// 5 degrees of its planned pose after every step, and at the end the beak or hand holds the
// target (issue 30's measure of a physical plan; docs/physics.md, "The replay"). Left out:
// weir-2002, whose bent wire is stood in the tube when let go (it cannot be laid down from above
// the tube's mouth); the plan's settling keeps it standing, the replay has it lean 14 degrees
// (docs/physics.md, "Not yet").
std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> names;
  std::error_code ec;  // (no folder: no instances, and the suite says so; never a throw here)
  for (const auto& e : std::filesystem::directory_iterator(kSource + "/problems/betty", ec)) {
    const std::string name = e.path().stem().string();
    if (e.path().extension() == ".pddl" && name.rfind("unsolvable", 0) != 0 && name != "weir-2002")
      names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

class ShippedReplay : public testing::TestWithParam<std::string> {};

// And a crow's drags keep what they drag on its support on the way (MotionPlanner::Setup::plane):
// no dragged body rises by more than 2 mm above where the drag starts it, unless betty notes
// that the drag was lifted.
TEST_P(ShippedReplay, PlanHoldsUpInSimulation) {
  const std::string dir = kSource + "/problems/betty/", name = GetParam();
  const std::string world_plan = temp_file(name + ".replay.json", "");
  Outcome p = run("plan " + kSource + "/domains/betty/domain.pddl " + dir + name +
                  ".pddl --world " + dir + name + ".yaml --simulate --world-plan " + world_plan +
                  " --plan-file " + temp_file(name + ".replay.plan", ""));
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("simulation: the plan holds up"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("holds what the plan has it hold"), std::string::npos) << p.output;
  if (name.size() > 4 && name.compare(name.size() - 4, 4, "-arm") == 0) return;
  std::ifstream in(world_plan);
  const nlohmann::json wp = nlohmann::json::parse(in);
  const std::string actor = wp["steps"][0]["world"]["geometry"]["actor"]["name"];
  for (size_t i = 0; i < wp["steps"].size(); ++i) {
    const nlohmann::json& trajectory = wp["steps"][i]["trajectory"];
    if (!trajectory.is_array() || trajectory.empty()) continue;
    if (p.output.find("note: step " + std::to_string(i + 1) + " ") != std::string::npos) continue;
    // From the step's start (its world before; the trajectory holds the waypoints between).
    for (const auto& start : wp["steps"][i]["world"]["geometry"]["bodies"]) {
      const nlohmann::json& holder = start["held_by"];
      if (!holder.is_string() || holder == actor) continue;  // dragged: hangs on a tool
      const double z0 = start["pose"]["xyz"][2].get<double>();
      for (const auto& w : trajectory)
        for (const auto& b : w["geometry"]["bodies"])
          if (b["name"] == start["name"])
            EXPECT_LE(b["pose"]["xyz"][2].get<double>(), z0 + 0.002)
                << "step " << i + 1 << " lifts " << b["name"];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CliGeometry, ShippedReplay, testing::ValuesIn(shipped_scenarios()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// Seed Scenario 3 with a pane between the crow and the target (problems/betty/seed-s3-pane):
// the direct grasp is a pose the beak can take but no motion reaches it. Motions required (the
// world file's default), the part of the region the head can get to counts, and the plan takes
// the target with the stick through the slot; motions only planned, the one-step grasp is warned.
// The motions after the search stop where less than 3 s of the time limit is left (2.9 s leaves
// less from the start, whatever the machine): the plan is still written, its steps warned.
TEST(CliGeometry, MotionsAreNotPlannedWhereTheTimeLimitIsNearAndThePlanIsStillWritten) {
  std::string dir = kSource + "/problems/betty/";
  std::string plan = temp_file("near-limit.plan", "");
  Outcome r =
      run("plan " + kSource + "/domains/betty/domain.pddl " + dir + "one-stick.pddl --world " +
          dir + "one-stick.yaml --plan-file " + plan + " --time-limit 2.9");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: the motions of steps 1 to 6 are not planned: less than 3 s of "
                          "the time limit is left"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("result: solved, plan validated and written to"), std::string::npos);
  std::ifstream in(plan);
  std::string first;
  EXPECT_TRUE(std::getline(in, first) && first.rfind("(", 0) == 0) << first;
}

TEST(CliGeometry, ThePaneScenarioNeedsTheStickWhenMotionsAreRequired) {
  std::string dir = kSource + "/problems/betty/";
  std::string plan = temp_file("pane.plan", "");
  std::string args = "plan " + kSource + "/domains/betty/domain.pddl " + dir +
                     "seed-s3-pane.pddl --world " + dir + "seed-s3-pane.yaml --plan-file " + plan;
  Outcome r = run(args);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("plan length: 6\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("motion: 6 of 6 step(s) with a collision-free motion"), std::string::npos)
      << r.output;
  std::ifstream in(plan);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "(grab t2 base)");
  Outcome p = run(args + " --quiet --plugin-option geometry:motion=plan");
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("plan length: 1\n"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("no collision-free motion can exist"), std::string::npos) << p.output;
}

// Learned rejections never cost a plan: A* over the pane scenario (without its long stick, to
// keep it small) with the whole region counted (the obvious grasp is tried, and rejected for its
// motion) finds the same optimal cost with rejections learned as with only the rejected
// transitions forbidden, in fewer searches.
TEST(CliGeometry, LearnedRejectionsKeepTheOptimalCostInFewerSearches) {
  std::string dir = kSource + "/tests/data/";
  std::string args = "plan " + kSource + "/domains/betty/domain.pddl " + dir +
                     "pane-small.pddl --world " + dir +
                     "pane-small.yaml --plan-file /dev/null --quiet --search astar "
                     "--plugin-option geometry:head-space=region --plugin-option "
                     "geometry:outcomes=2 --time-limit 300";
  auto number = [](const std::string& out, const std::string& key) {
    size_t at = out.find("\n" + key + ": ");
    return at == std::string::npos ? -1LL : std::atoll(out.c_str() + at + key.size() + 3);
  };
  Outcome exact = run(args + " --rejections exact");
  Outcome learned = run(args + " --rejections learn");
  ASSERT_EQ(exact.code, 0) << exact.output;
  ASSERT_EQ(learned.code, 0) << learned.output;
  EXPECT_EQ(number(learned.output, "plan cost"), number(exact.output, "plan cost"));
  EXPECT_GT(number(exact.output, "plan cost"), 0);
  EXPECT_LT(number(learned.output, "searches"), number(exact.output, "searches"));
  EXPECT_LT(number(learned.output, "rejected transitions"),
            number(exact.output, "rejected transitions"));
  EXPECT_GT(number(learned.output, "known rejections"), 0);
  EXPECT_EQ(number(exact.output, "known rejections"), 0);
}

// Costs from motion (cost=motion): a step costs its motion's length where that is longer than
// its estimate. A* with LM-cut (which does not see those costs, so stays admissible) finds the
// same optimal cost as blind A*, and on this world the motions cost more than the estimates.
TEST(CliGeometry, MotionCostsKeepAStarOptimalAgainstBlindSearch) {
  std::string dir = kSource + "/tests/data/";
  // Motion costs are what is tested, on a world whose optimal plan has motions dearer than its
  // steps' estimates; bodies let go are lowered straight down (with settling, drags keep to the
  // table and the optimal plan's motions are as estimated: nothing to top up).
  std::string world;
  {
    std::ifstream in(dir + "pane-small.yaml");
    std::stringstream text;
    text << in.rdbuf() << "physics: {settle: false}\n";
    world = temp_file("pane-small-lowered.yaml", text.str());
  }
  std::string args = "plan " + kSource + "/domains/betty/domain.pddl " + dir +
                     "pane-small.pddl --world " + world +
                     " --plan-file /dev/null --quiet --search astar --time-limit 300";
  auto number = [](const std::string& out, const std::string& key) {
    size_t at = out.find("\n" + key + ": ");
    return at == std::string::npos ? -1LL : std::atoll(out.c_str() + at + key.size() + 3);
  };
  Outcome estimate = run(args);
  Outcome lmcut = run(args + " --plugin-option geometry:cost=motion");
  Outcome blind = run(args + " --plugin-option geometry:cost=motion --heuristic blind");
  ASSERT_EQ(estimate.code, 0) << estimate.output;
  ASSERT_EQ(lmcut.code, 0) << lmcut.output;
  ASSERT_EQ(blind.code, 0) << blind.output;
  EXPECT_EQ(number(lmcut.output, "plan cost"), number(blind.output, "plan cost"));
  EXPECT_GT(number(lmcut.output, "plan cost"), number(estimate.output, "plan cost"));
  EXPECT_NE(lmcut.output.find("dearer than their outcomes said"), std::string::npos)
      << lmcut.output;
  Outcome bad = run(args + " --plugin-option geometry:cost=time");
  EXPECT_NE(bad.output.find("option cost takes step or motion, not 'time'"), std::string::npos)
      << bad.output;
}

TEST(CliGeometry, ABadWorldFileIsAnInputErrorWithItsPlace) {
  std::string world = temp_file("bad.yaml",
                                "actor:\n  pose: {xyz: [0, 0, 0.1]}\n  region:\n"
                                "    - {min: [-1, -1, 0], max: [1, 1, 1]}\nbodies:\n"
                                "  meat: {sphere: {radius: big}, pose: {xyz: [0.5, 0, 0.1]}}\n");
  Outcome r = run("plan " + kSource + "/domains/betty/domain.pddl " + kSource +
                  "/problems/betty/one-stick.pddl --world " + world + " --quiet");
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:6:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("body 'meat' sphere radius must be a number > 0, <= 100, not 'big'"),
            std::string::npos)
      << r.output;
}

}  // namespace
