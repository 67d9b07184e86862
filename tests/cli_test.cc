// End-to-end tests: run the `betty` binary on real files and check exit codes and output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kBetty = BETTY_BINARY;
const std::string kBench = BETTY_BENCHMARKS_DIR;
const std::string kSource = BETTY_SOURCE_DIR;

struct Outcome {
  int code;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& args) {
  std::string cmd = kBetty + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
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

TEST(Cli, EveryBenchmarkInstanceParsesAndGrounds) {
  auto rows = read_tsv(kBench + "/reference.tsv");
  ASSERT_EQ(rows.size(), 74u) << "benchmarks not found at " << kBench;
  for (const auto& r : rows) {
    Outcome res = run("ground " + kBench + "/" + r[1] + " " + kBench + "/" + r[2]);
    EXPECT_EQ(res.code, 0) << r[2] << ": " << res.output;
    EXPECT_NE(res.output.find("operators: "), std::string::npos) << r[2];
    EXPECT_NE(res.output.find("goal: possibly reachable"), std::string::npos) << r[2];
  }
}

TEST(Cli, ValidatorVerdictsEqualVal) {
  auto rows = read_tsv(kBench + "/plans/verdicts.tsv");
  ASSERT_GT(rows.size(), 400u) << "verdicts not found under " << kBench;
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
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --time-limit -3");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --memory-limit lots");
  EXPECT_EQ(res.code, 36) << res.output;
  res = run("plan " + g + "domain.pddl " + g + "prob03.pddl --search dfs");
  EXPECT_EQ(res.code, 36) << res.output;
}

TEST(Cli, ShippedToolUseExampleValidates) {
  std::string dir = kSource + "/domains/tool-use/";
  Outcome res =
      run("validate " + dir + "domain.pddl " + kSource + "/problems/tool-use/two-sticks.pddl " +
          kSource + "/problems/tool-use/two-sticks.plan");
  EXPECT_EQ(res.code, 0) << res.output;
}

}  // namespace
