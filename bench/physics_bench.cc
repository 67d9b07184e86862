// The physics (geometry/physics.h) on the shipped scenarios: per scenario, the time to read the
// world with its initial-world check against reading it as written (physics: {initial: keep}),
// and, for every body the beak can take at the start, a grasp and a release with settling in
// simulation against the same release lowered straight down, in one run: time per release,
// simulated time, and how far the simulated resting pose lies from the lowered one. With
// --plans, also `betty plan` (its defaults, --time-limit T, 60 s by default) on every shipped
// scenario as shipped (settling on) and with physics: {settle: false} added to its world, one
// after the other in one run: wall time, steps and exit code of each, and their ratio. With
// --replay, `betty plan --simulate` on every shipped scenario: the plan replayed in MuJoCo
// (docs/physics.md, "Replay"): steps, simulated time, the replay's own time per plan and per
// step, the largest error after a step, and whether the plan holds up.
//
//   physics_bench [--repeat N] [--plans] [--replay] [--time-limit T]
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_util.h"
#include "geometry/collision.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"

namespace {

using namespace betty::geometry;
using Clock = std::chrono::steady_clock;

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct PlanRun {
  double seconds = 0;
  int exit = -1, steps = 0;
};

// `betty plan` on the scenario with the world file `world`; its plan and log beside it in `dir`.
PlanRun plan(const betty::bench::Shipped& sc, const std::string& world, const std::string& dir,
             const std::string& tag, double limit) {
  const std::string prefix = dir + "/" + sc.name + "." + tag;
  char limit_text[32];
  std::snprintf(limit_text, sizeof limit_text, "%g", limit);
  const std::string cmd = std::string(BETTY_BINARY) + " plan '" + BETTY_SOURCE_DIR +
                          "/domains/betty/domain.pddl' '" + sc.problem + "' --world '" + world +
                          "' --plan-file '" + prefix + ".plan' --time-limit " + limit_text +
                          " > '" + prefix + ".log' 2>&1";
  std::filesystem::remove(prefix + ".plan");
  PlanRun r;
  const auto t0 = Clock::now();
  const int status = std::system(cmd.c_str());
  r.seconds = seconds_since(t0);
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream p(prefix + ".plan");
  for (std::string line; std::getline(p, line);)
    if (!line.empty() && line[0] == '(') ++r.steps;
  return r;
}

// The shipped world with physics: {settle: false}, written to `dir`; a relative robot file
// (urdf: ...) made absolute, as it was relative to the shipped world's folder.
std::string lowered_world(const betty::bench::Shipped& sc, const std::string& dir) {
  namespace fs = std::filesystem;
  std::istringstream in(file_text(sc.world));
  std::string out, line;
  while (std::getline(in, line)) {
    const size_t k = line.find("urdf: ");
    if (k != std::string::npos && line.find('/', k) != std::string::npos &&
        line[k + 6] != '/' && line[k + 6] != '"')
      line = line.substr(0, k + 6) +
             (fs::path(sc.world).parent_path() / line.substr(k + 6)).lexically_normal().string();
    out += line + "\n";
  }
  const std::string path = dir + "/" + sc.name + ".lowered.yaml";
  std::ofstream(path) << out << "physics: {settle: false}\n";
  return path;
}

void plans_table(double limit) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "betty_physics_bench";
  fs::create_directories(dir);
  std::printf("\nbetty plan, its defaults, --time-limit %g: settling (as shipped) against "
              "physics: {settle: false}\n",
              limit);
  std::printf("%-22s %10s %6s %5s %10s %6s %5s %7s\n", "scenario", "settle[s]", "steps", "exit",
              "lowered[s]", "steps", "exit", "ratio");
  std::vector<double> ratios;
  for (const betty::bench::Shipped& sc : betty::bench::shipped_scenarios(BETTY_SOURCE_DIR)) {
    const PlanRun on = plan(sc, sc.world, dir.string(), "settle", limit);
    const PlanRun off = plan(sc, lowered_world(sc, dir.string()), dir.string(), "lowered", limit);
    const double ratio = off.seconds > 0 ? on.seconds / off.seconds : 0;
    if (on.exit == 0 && off.exit == 0) ratios.push_back(ratio);
    std::printf("%-22s %10.2f %6d %5d %10.2f %6d %5d %7.2f\n", sc.name.c_str(), on.seconds,
                on.steps, on.exit, off.seconds, off.steps, off.exit, ratio);
  }
  std::sort(ratios.begin(), ratios.end());
  if (!ratios.empty())
    std::printf("planned both ways: %zu; ratio median %.2f, worst %.2f\n", ratios.size(),
                ratios[ratios.size() / 2], ratios.back());
}

void replay_table(double limit) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "betty_physics_bench";
  fs::create_directories(dir);
  std::printf("\nbetty plan --simulate, its defaults, --time-limit %g: the plan replayed in "
              "MuJoCo\n",
              limit);
  std::printf("%-22s %6s %8s %10s %10s %10s %9s %7s %s\n", "scenario", "steps", "sim[s]",
              "replay[s]", "step[ms]", "error[mm]", "[deg]", "holds", "verdict");
  int up = 0, all = 0;
  double replay_total = 0, sim_total = 0;
  for (const betty::bench::Shipped& sc : betty::bench::shipped_scenarios(BETTY_SOURCE_DIR)) {
    const std::string prefix = (dir / (sc.name + ".replay")).string();
    char limit_text[32];
    std::snprintf(limit_text, sizeof limit_text, "%g", limit);
    const std::string cmd = std::string(BETTY_BINARY) + " plan '" + BETTY_SOURCE_DIR +
                            "/domains/betty/domain.pddl' '" + sc.problem + "' --world '" +
                            sc.world + "' --plan-file '" + prefix + ".plan' --world-plan '" +
                            prefix + ".json' --simulate --time-limit " + limit_text + " > '" +
                            prefix + ".log' 2>&1";
    fs::remove(prefix + ".json");
    const int status = std::system(cmd.c_str());
    const int exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const std::string log = file_text(prefix + ".log");
    nlohmann::json wp = nlohmann::json::parse(file_text(prefix + ".json"), nullptr, false);
    if (exit != 0 || !wp.is_object() || !wp.contains("replay")) {
      std::printf("%-22s no replay (exit %d)\n", sc.name.c_str(), exit);
      continue;
    }
    const nlohmann::json& r = wp["replay"]["geometry"];
    double sim = 0, mm = 0, deg = 0;
    for (const auto& st : wp["steps"]) {
      const nlohmann::json& e = st["replay"]["geometry"];
      sim += e.value("simulated_seconds", 0.0);
      mm = std::max(mm, e["error"]["mm"].get<double>());
      deg = std::max(deg, e["error"]["deg"].get<double>());
    }
    const size_t steps = wp["steps"].size();
    const double seconds = r.value("seconds", 0.0);
    const bool holds_up = log.find("simulation: the plan holds up") != std::string::npos;
    ++all;
    up += holds_up;
    replay_total += seconds;
    sim_total += sim;
    std::printf("%-22s %6zu %8.1f %10.2f %10.1f %10.1f %9.1f %7s %s\n", sc.name.c_str(), steps,
                sim, seconds, steps ? 1000 * seconds / steps : 0.0, mm, deg,
                r.value("holds", false) ? "yes" : "no", holds_up ? "holds up" : "does not");
  }
  std::printf("replayed: %d; holding up within 5 mm and 5 deg: %d; %.1f s simulated in %.2f s\n",
              all, up, sim_total, replay_total);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  bool plans = false, replay = false;
  double limit = 60;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--plans") == 0) {
      plans = true;
    } else if (std::strcmp(argv[i], "--replay") == 0) {
      replay = true;
    } else if (std::strcmp(argv[i], "--time-limit") == 0 && i + 1 < argc) {
      limit = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: physics_bench [--repeat N] [--plans] [--replay] [--time-limit T]\n");
      return 2;
    }
  }
  std::printf("%-22s %9s %9s %8s %12s %12s %9s %10s\n", "scenario", "read[ms]", "keep[ms]",
              "releases", "lowered[ms]", "settled[ms]", "sim[s]", "moved[mm]");
  double sum_lowered = 0, sum_settled = 0;
  for (const betty::bench::Shipped& sc : betty::bench::shipped_scenarios(BETTY_SOURCE_DIR)) {
    double read_ms = 0, keep_ms = 0;
    Scene on;
    try {
      for (int r = 0; r < repeat; ++r) {
        auto t0 = Clock::now();
        on = read_world_file(sc.world);
        read_ms += 1000 * seconds_since(t0) / repeat;
        t0 = Clock::now();
        read_world_text("physics: {initial: keep}\n" + file_text(sc.world), sc.world);
        keep_ms += 1000 * seconds_since(t0) / repeat;
      }
    } catch (const std::exception& e) {
      std::printf("%-22s not read: %s\n", sc.name.c_str(), e.what());
      continue;
    }
    Scene off = on;
    on.physics.settle = true;
    off.physics.settle = false;
    const Collider c_on(on), c_off(off);
    const Steps s_on(on, c_on), s_off(off, c_off);
    int releases = 0;
    double lowered = 0, settled = 0, moved = 0;
    for (size_t b = 0; b < on.bodies.size(); ++b) {
      const int x = static_cast<int>(b);
      const std::vector<StepOutcome> taken = s_off.grasp(off.initial, x);
      if (taken.empty()) continue;
      std::optional<StepOutcome> a, z;
      auto t0 = Clock::now();
      for (int r = 0; r < repeat; ++r) a = s_off.release(taken[0].state, x);
      lowered += 1000 * seconds_since(t0) / repeat;
      t0 = Clock::now();
      for (int r = 0; r < repeat; ++r) z = s_on.release(taken[0].state, x);
      settled += 1000 * seconds_since(t0) / repeat;
      ++releases;
      if (a && z)
        moved = std::max(moved, 1000 * (a->state.bodies[b].X_WB.translation() -
                                         z->state.bodies[b].X_WB.translation())
                                            .norm());
    }
    const double sim = releases ? s_on.stats().simulated_seconds / repeat : 0;
    sum_lowered += lowered;
    sum_settled += settled;
    std::printf("%-22s %9.2f %9.2f %8d %12.2f %12.2f %9.2f %10.2f\n", sc.name.c_str(), read_ms,
                keep_ms, releases, lowered, settled, sim, moved);
  }
  std::printf("all releases: settled / lowered = %.1f\n",
              sum_lowered > 0 ? sum_settled / sum_lowered : 0.0);
  if (plans) plans_table(limit);
  if (replay) replay_table(limit);
  return 0;
}
