// The physics (geometry/physics.h) on the shipped scenarios: per scenario, the time to read the
// world with its initial-world check against reading it as written (physics: {initial: keep}),
// and, for every body the beak can take at the start, a grasp and a release with settling in
// simulation against the same release lowered straight down, in one run: time per release,
// simulated time, and how far the simulated resting pose lies from the lowered one.
//
//   physics_bench [--repeat N]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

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

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: physics_bench [--repeat N]\n");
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
  return 0;
}
