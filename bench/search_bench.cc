// Search benchmark: runs `betty plan` with one configuration on every shared instance, end to end
// (a fresh process each: parsing, grounding, search, validation), and prints a table beside Fast
// Downward's reference results, with ratios and betty's peak memory, then a table per domain
// (coverage of both, median time ratio, median and worst cost ratio, median memory) and a summary
// line.
//
//   search_bench --config satisficing|optimal [--limit SECONDS] [--betty PATH] [--only SUBSTRING]
//                [--solved-only] [BENCHMARKS_DIR] [-- EXTRA BETTY ARGUMENTS]
//
// --solved-only skips the instances Fast Downward did not solve.
//
// satisficing: betty's default (lazy greedy best-first, ff, preferred operators) against
//              Fast Downward's lama-first (fd_lama_*). Ratio: betty wall time / FD wall time.
// optimal:     astar with lmcut (betty's default for it: rechecked with lmcut-alt, deferred
//              evaluation; `-- --recheck none` for lmcut alone) against FD's astar(lmcut())
//              (fd_opt_*), on the instances where FD ran; compares costs, expansions before the
//              last f-layer and expansions per second.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_util.h"

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cols;
  size_t start = 0;
  while (true) {
    size_t tab = line.find('\t', start);
    cols.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  return cols;
}

double num(const std::string& s) {
  return s.empty() ? -1 : std::atof(s.c_str());
}

// Value after "key: " in betty's output, or -1.
double field(const std::string& out, const std::string& key) {
  size_t p = out.find("\n" + key + ": ");
  if (p == std::string::npos) return -1;
  return std::atof(out.c_str() + p + key.size() + 3);
}

using betty::bench::median;

// What one domain's instances gave.
struct DomainTally {
  int instances = 0, solved = 0, fd_solved = 0, both = 0;
  std::vector<double> time_ratios, cost_ratios, memory_mb;
};

double worst(const std::vector<double>& v) {
  return v.empty() ? 0 : *std::max_element(v.begin(), v.end());
}

void print_domains(const std::map<std::string, DomainTally>& domains, const char* fd_name) {
  std::printf("\n%-28s %5s %6s %6s %11s %11s %10s %8s\n", "domain", "inst", "betty", fd_name,
              "time_ratio", "cost_ratio", "worst_cost", "mem_MB");
  DomainTally all;
  for (const auto& [name, d] : domains) {
    std::printf("%-28s %5d %6d %6d %11.3f %11.3f %10.3f %8.1f\n", name.c_str(), d.instances,
                d.solved, d.fd_solved, median(d.time_ratios), median(d.cost_ratios),
                worst(d.cost_ratios), median(d.memory_mb));
    all.instances += d.instances;
    all.solved += d.solved;
    all.fd_solved += d.fd_solved;
    all.both += d.both;
    all.time_ratios.insert(all.time_ratios.end(), d.time_ratios.begin(), d.time_ratios.end());
    all.cost_ratios.insert(all.cost_ratios.end(), d.cost_ratios.begin(), d.cost_ratios.end());
    all.memory_mb.insert(all.memory_mb.end(), d.memory_mb.begin(), d.memory_mb.end());
  }
  std::printf("%-28s %5d %6d %6d %11.3f %11.3f %10.3f %8.1f\n", "all", all.instances, all.solved,
              all.fd_solved, median(all.time_ratios), median(all.cost_ratios),
              worst(all.cost_ratios), median(all.memory_mb));
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = BETTY_BENCHMARKS_DIR, betty = BETTY_BINARY, config = "satisficing", only, extra;
  double limit = 60;
  bool solved_only = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) {
      config = argv[++i];
    } else if (a == "--limit" && i + 1 < argc) {
      limit = std::atof(argv[++i]);
    } else if (a == "--betty" && i + 1 < argc) {
      betty = argv[++i];
    } else if (a == "--solved-only") {
      solved_only = true;
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--") {
      for (++i; i < argc; ++i) extra += std::string(" ") + argv[i];
    } else {
      dir = a;
    }
  }
  bool optimal = config == "optimal";
  if (!optimal && config != "satisficing") {
    std::fprintf(stderr, "unknown --config '%s' (satisficing or optimal)\n", config.c_str());
    return 2;
  }
  std::ifstream in(dir + "/reference.tsv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header = split(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  std::string args = optimal ? " --search astar --heuristic lmcut" : "";
  std::printf("config: %s (betty plan%s%s), limit %.0f s per instance\n", config.c_str(),
              args.c_str(), extra.c_str(), limit);
  if (optimal) {
    std::printf("%-44s %6s %6s %10s %10s %9s %9s %8s %8s %7s %7s\n", "instance", "cost", "fd",
                "exp_lj", "fd_exp_lj", "exp/s", "fd_exp/s", "time_s", "fd_s", "ratio", "mem_MB");
  } else {
    std::printf("%-44s %6s %6s %10s %10s %8s %8s %7s %7s\n", "instance", "cost", "fd", "expanded",
                "fd_exp", "time_s", "fd_s", "ratio", "mem_MB");
  }
  std::map<std::string, DomainTally> domains;
  int solved = 0, fd_solved = 0, both = 0, same_cost = 0, cost_mismatch = 0, fewer_exp = 0,
      faster_eps = 0, compared = 0;
  std::vector<double> ratios;
  // One plan file per bench process, so that two benches can run side by side.
  const std::string plan_file = "/tmp/betty_search_bench." + std::to_string(getpid()) + ".plan";
  while (std::getline(in, line)) {
    auto c = split(line);
    std::string problem = c[col["problem_file"]];
    if (!only.empty() && problem.find(only) == std::string::npos) continue;
    std::string status =
        optimal ? c[col["fd_opt_status"]] : (c[col["fd_lama_solved"]] == "y" ? "solved" : "");
    if (optimal && status == "not run") continue;
    bool fd_ok = status == "solved";
    if (solved_only && !fd_ok) continue;
    fd_solved += fd_ok ? 1 : 0;
    std::string cmd = betty + " plan " + dir + "/" + c[col["domain_file"]] + " " + dir + "/" +
                      problem + args + extra + " --quiet --plan-file " + plan_file +
                      " --time-limit " + std::to_string(limit) + " 2>/dev/null";
    auto t0 = std::chrono::steady_clock::now();
    FILE* pipe = popen(cmd.c_str(), "r");
    std::string out = "\n";
    std::array<char, 4096> buf;
    size_t n;
    while (pipe && (n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
    int rc = pipe ? pclose(pipe) : -1;
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    bool ok = code == 0;
    solved += ok ? 1 : 0;
    double cost = field(out, "plan cost");
    double fd_cost = num(c[col[optimal ? "fd_opt_cost" : "fd_lama_cost"]]);
    double fd_s = num(c[col[optimal ? "fd_opt_wall_s" : "fd_lama_wall_s"]]);
    std::string costs =
        ok ? std::to_string(static_cast<long long>(cost)) : "rc=" + std::to_string(code);
    std::string fdc = fd_ok ? std::to_string(static_cast<long long>(fd_cost)) : "-";
    double ratio = ok && fd_ok && fd_s > 0 ? wall / fd_s : -1;
    const double memory_mb = ok ? field(out, "peak memory") / 1024 : -1;
    DomainTally& dom = domains[c[col["domain"]]];
    ++dom.instances;
    dom.solved += ok ? 1 : 0;
    dom.fd_solved += fd_ok ? 1 : 0;
    if (ok) dom.memory_mb.push_back(memory_mb);
    if (ok && fd_ok) {
      ++dom.both;
      if (ratio > 0) dom.time_ratios.push_back(ratio);
      if (fd_cost > 0) dom.cost_ratios.push_back(cost / fd_cost);
      ++both;
      ratios.push_back(ratio);
      if (optimal) {
        if (cost == fd_cost) {
          ++same_cost;
        } else {
          ++cost_mismatch;
        }
      }
    }
    if (optimal) {
      double lj = field(out, "expanded until last jump"), exp = field(out, "expanded"),
             st = field(out, "search time");
      double fd_lj = num(c[col["fd_opt_expansions_until_last_jump"]]),
             fd_exp = num(c[col["fd_opt_expansions"]]);
      double fd_st = num(c[col["fd_opt_search_s"]]);
      double eps = st > 0.05 ? exp / st : -1, fd_eps = fd_st > 0.05 ? fd_exp / fd_st : -1;
      if (ok && fd_ok) {
        fewer_exp += lj <= fd_lj ? 1 : 0;
        if (eps > 0 && fd_eps > 0) {
          ++compared;
          faster_eps += eps >= fd_eps ? 1 : 0;
        }
      }
      std::printf("%-44s %6s %6s %10.0f %10.0f %9.0f %9.0f %8.2f %8.2f %7.3f %7.1f\n",
                  problem.c_str(), costs.c_str(), fdc.c_str(), ok ? lj : -1, fd_lj, eps, fd_eps,
                  wall, fd_s, ratio, memory_mb);
    } else {
      std::printf("%-44s %6s %6s %10.0f %10.0f %8.2f %8.2f %7.3f %7.1f\n", problem.c_str(),
                  costs.c_str(), fdc.c_str(), ok ? field(out, "expanded") : -1,
                  num(c[col["fd_lama_expansions"]]), wall, fd_s, ratio, memory_mb);
    }
    std::fflush(stdout);
  }
  print_domains(domains, optimal ? "fd_opt" : "lama");
  if (optimal) {
    std::printf(
        "summary: solved %d (FD %d), both %d, same optimal cost %d, different cost %d, expansions "
        "until last jump <= "
        "FD on %d of %d, expansions/s >= FD on %d of %d timed, median time ratio %.3f\n",
        solved, fd_solved, both, same_cost, cost_mismatch, fewer_exp, both, faster_eps, compared,
        median(ratios));
  } else {
    std::printf(
        "summary: solved %d (FD lama-first %d), both %d, median end-to-end time ratio %.3f, worst "
        "%.3f\n",
        solved, fd_solved, both, median(ratios),
        ratios.empty() ? 0 : *std::max_element(ratios.begin(), ratios.end()));
  }
  return 0;
}
