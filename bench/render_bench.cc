// render_bench: how the pictures scale with the environment. For OctoMap environments of up to a
// million occupied voxels (built here with OctoMap, written into a world plan as the geometry
// plugin writes it) and a plan of 8 steps, it times reading the world plan, drawing the storyboard
// (9 SVGs, written) and the viewer page, and prints their sizes; with --browser it also loads the
// viewer in headless Chromium and times it until the page reports its first picture.
//
//   build/bench/render_bench [--browser] [--keep DIR]
#include <octomap/octomap.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "render/base64.h"
#include "render/output.h"
#include "render/world_plan.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A terrain n x n voxels of 1 cm, one voxel thick (a scanned surface: nothing to prune), rolling
// hills of some 30 cm; or, with `noise`, voxels scattered at random through a block (nothing to
// merge either: the worst case for the viewer).
std::string octree_bt(int n, bool noise, size_t& voxels) {
  octomap::OcTree tree(0.01);
  uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(state >> 33);
  };
  if (!noise) {
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y) {
        int z = 40 + static_cast<int>(std::lround(15 * std::sin(x / 60.0) * std::cos(y / 45.0) +
                                                  8 * std::sin((x + y) / 23.0)));
        tree.updateNode(octomap::OcTreeKey(32768 + x, 32768 + y, 32768 + z), true, true);
      }
  } else {
    // Every fourth cell, at random, of a block of 4 n^2 cells: about n^2 voxels.
    int side = static_cast<int>(std::cbrt(4.0 * n * n));
    for (int x = 0; x < side; ++x)
      for (int y = 0; y < side; ++y)
        for (int z = 0; z < side; ++z)
          if (next() % 4 == 0)
            tree.updateNode(octomap::OcTreeKey(32768 + x, 32768 + y, 32768 + z), true, true);
  }
  tree.updateInnerOccupancy();
  voxels = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    voxels += tree.isNodeOccupied(*it);
  std::ostringstream out;
  tree.writeBinary(out);
  return out.str();
}

json world(double t, double span) {
  auto pose = [](double x, double y, double z) {
    return json{{"xyz", {x, y, z}}, {"quat_wxyz", {1, 0, 0, 0}}};
  };
  double x = 0.2 * span + 0.5 * span * t, y = 0.5 * span;
  json bodies = json::array();
  bodies.push_back({{"name", "stick"},
                    {"pose", pose(x + 0.3, y, 0.9)},
                    {"held_by", t > 0 ? json("crow") : json()},
                    {"shape", {{"capsule", {{"radius", 0.01}, {"length", 0.5}}}}},
                    {"frames", json::object()}});
  bodies.push_back({{"name", "stone"},
                    {"pose", pose(0.7 * span, 0.4 * span, 0.85)},
                    {"held_by", nullptr},
                    {"shape", {{"box", {{"size", {0.2, 0.15, 0.1}}}}}},
                    {"frames", json::object()}});
  return {{"geometry",
           {{"actor",
             {{"name", "crow"},
              {"pose", pose(x, y, 1.0)},
              {"beak_tip", {x + 0.1, y, 1.0}},
              {"head_radius", 0.04},
              {"beak_radius", 0.006}}},
            {"bodies", bodies}}}};
}

std::string world_plan(const std::string& bt, double span) {
  json steps = json::array();
  for (int k = 0; k < 8; ++k)
    steps.push_back({{"action", "(move crow step-" + std::to_string(k + 1) + ")"},
                     {"world", world(k / 8.0, span)}});
  json plan = {
      {"domain", "bench"},
      {"problem", "terrain"},
      {"cost", 8},
      {"scene",
       {{"geometry",
         {{"actor", {{"region", json::array()}}},
          {"environment",
           {{"source", "render_bench"},
            {"labels", json::array()},
            {"octree",
             {{"format", "octomap-bt"}, {"base64", betty::render::encode_base64(bt)}}}}}}}}},
      {"steps", steps},
      {"final", world(1, span)}};
  return plan.dump();
}

double browser_seconds(const std::string& viewer) {
  for (const char* b : {"chromium-headless-shell", "chromium"}) {
    std::string probe = std::string("command -v ") + b + " >/dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) continue;
    std::string cmd = std::string(b) + (std::string(b) == "chromium" ? " --headless" : "") +
                      " --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader "
                      "--window-size=1200,800 --virtual-time-budget=100 --dump-dom file://" +
                      viewer + " 2>/dev/null | grep -c 'data-status=\"ok\"' >/dev/null";
    auto t0 = std::chrono::steady_clock::now();
    int rc = std::system(cmd.c_str());
    return rc == 0 ? seconds_since(t0) : -1;
  }
  return -2;
}

}  // namespace

int main(int argc, char** argv) {
  bool browser = false;
  std::string keep;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--browser") {
      browser = true;
    } else if (a == "--keep" && i + 1 < argc) {
      keep = argv[++i];
    } else {
      std::fprintf(stderr, "usage: render_bench [--browser] [--keep DIR]\n");
      return 2;
    }
  }
  fs::path base = keep.empty() ? fs::temp_directory_path() / "betty_render_bench" : fs::path(keep);
  std::printf("%-8s %9s %10s %9s %14s %11s %10s %12s %9s%s\n", "map", "voxels", "json_MB",
              "read_ms", "storyboard_ms", "svg_KB", "viewer_ms", "viewer_MB", "boxes",
              browser ? "  browser_s" : "");
  struct Case {
    const char* name;
    int n;
    bool noise;
  };
  for (const Case& c : {Case{"terrain", 100, false}, Case{"terrain", 316, false},
                        Case{"terrain", 1000, false}, Case{"scatter", 1000, true}}) {
    size_t voxels = 0;
    std::string bt = octree_bt(c.n, c.noise, voxels);
    std::string json_text = world_plan(bt, c.n * 0.01);
    auto t0 = std::chrono::steady_clock::now();
    betty::render::WorldPlan plan = betty::render::parse_world_plan(json_text, "bench");
    double read_s = seconds_since(t0);
    fs::path dir = base / (std::string(c.name) + "-" + std::to_string(voxels));
    betty::render::RenderOptions o;
    o.png = false;
    betty::render::RenderReport r = betty::render::render_to_directory(plan, dir.string(), o);
    size_t svg_bytes = 0;
    for (const std::string& s : r.svgs) svg_bytes += fs::file_size(s);
    // The viewer's merged boxes, from its data line.
    std::ifstream html(r.viewer);
    std::string page((std::istreambuf_iterator<char>(html)), {});
    size_t at = page.find("\"count\":");
    long boxes = at == std::string::npos ? 0 : std::atol(page.c_str() + at + 8);
    std::printf("%-8s %9zu %10.2f %9.0f %14.0f %11.0f %10.0f %12.2f %9ld", c.name, voxels,
                json_text.size() / 1e6, read_s * 1000, r.storyboard_seconds * 1000,
                svg_bytes / 1024.0 / r.svgs.size(), r.viewer_seconds * 1000, r.viewer_bytes / 1e6,
                boxes);
    if (browser) std::printf("  %9.1f", browser_seconds(fs::absolute(r.viewer).string()));
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf(
      "(storyboard_ms: 9 SVGs drawn and written; svg_KB: per picture; read_ms: the world "
      "plan parsed and its octree decoded; browser_s: headless Chromium, from its start until "
      "the page has drawn and reported its first picture, in software GL (SwiftShader), -1 "
      "failed, -2 no Chromium)\n");
  return 0;
}
