// The pictures of geometric plans (render/): the voxel views, the world plan read back, the
// storyboard and the viewer page as a library, and `betty render` / `betty plan --render` end to
// end on the one-stick scenario.
#include <gtest/gtest.h>
#include <octomap/octomap.h>
#include <sys/wait.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "render/base64.h"
#include "render/labels.h"
#include "render/mesh_outline.h"
#include "render/silhouette.h"
#include "render/storyboard.h"
#include "render/viewer.h"
#include "render/voxel_views.h"
#include "render/world_plan.h"
#include "tests/run_command.h"

namespace {

namespace fs = std::filesystem;
using namespace betty::render;
using nlohmann::json;

const std::string kBetty = BETTY_BINARY;
const std::string kSource = BETTY_SOURCE_DIR;

Environment slab(int nx, int ny, int nz, int z0 = 0) {
  Environment env;
  env.resolution = 0.01;
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = z0; z < z0 + nz; ++z) env.leaves.push_back({x, y, z, 1});
  return env;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(VoxelViews, ASolidSlabIsOneRectanglePerViewAndOneBox) {
  Environment env = slab(10, 6, 2);
  ViewRaster top = view_raster(env, ViewRaster::Axis::kTop, 1024, 8);
  ASSERT_EQ(top.rects.size(), 1u);
  EXPECT_EQ(top.cells, 60u);
  EXPECT_EQ(top.rects[0].u0, 0);
  EXPECT_EQ(top.rects[0].u1, 10);
  EXPECT_EQ(top.rects[0].v1, 6);
  EXPECT_EQ(top.depth_hi, 2);  // the top face of the slab
  ViewRaster side = view_raster(env, ViewRaster::Axis::kSide, 1024, 8);
  ASSERT_EQ(side.rects.size(), 1u);
  EXPECT_EQ(side.rects[0].v1, 2);
  std::vector<MergedBox> boxes = merged_boxes(env);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].sx, 10);
  EXPECT_EQ(boxes[0].sy, 6);
  EXPECT_EQ(boxes[0].sz, 2);
}

TEST(VoxelViews, AStaircaseHasOneShadePerStepAndItsBoxes) {
  // Four steps along x, 1 to 4 voxels high, 3 deep.
  Environment env;
  env.resolution = 0.01;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z <= x / 2; ++z) env.leaves.push_back({x, y, z, 1});
  ViewRaster top = view_raster(env, ViewRaster::Axis::kTop, 1024, 4);
  ASSERT_EQ(top.rects.size(), 4u);
  std::set<int> levels;
  for (const auto& r : top.rects) {
    EXPECT_EQ(r.u1 - r.u0, 2);
    levels.insert(r.level);
  }
  EXPECT_EQ(levels.size(), 4u);
  // Every voxel is in exactly one merged box.
  size_t volume = 0;
  for (const MergedBox& b : merged_boxes(env)) volume += size_t(b.sx) * b.sy * b.sz;
  EXPECT_EQ(volume, env.leaves.size());
}

TEST(VoxelViews, ALargeMapIsDownsampledToTheCellLimit) {
  Environment env;
  env.resolution = 0.01;
  for (int x = 0; x < 2000; ++x) env.leaves.push_back({x, x % 7, 0, 1});
  ViewRaster top = view_raster(env, ViewRaster::Axis::kTop, 500, 8);
  EXPECT_EQ(top.cell, 4);
  for (const auto& r : top.rects) EXPECT_LE(r.u1 - r.u0, 2000 + 4);
}

// A world plan with one stick that the crow takes and carries, over `env_bt` (a .bt stream).
json world(double stick_x, bool held, double head_x) {
  json stick = {{"name", "stick"},
                {"pose", {{"xyz", {stick_x, 0.0, 0.11}}, {"quat_wxyz", {1, 0, 0, 0}}}},
                {"held_by", held ? json("crow") : json()},
                {"shape", {{"capsule", {{"radius", 0.004}, {"length", 0.1}}}}},
                {"frames", {{"handle", {-0.05, 0, 0}}, {"hook", {0, 0, 0.004}}}}};
  json ball = {{"name", "ball"},
               {"pose", {{"xyz", {0.3, 0.05, 0.11}}, {"quat_wxyz", {1, 0, 0, 0}}}},
               {"held_by", nullptr},
               {"shape", {{"sphere", {{"radius", 0.01}}}}}};
  return {{"geometry",
           {{"actor",
             {{"name", "crow"},
              {"pose", {{"xyz", {head_x, 0.0, 0.15}}, {"quat_wxyz", {1, 0, 0, 0}}}},
              {"beak_tip", {head_x + 0.06, 0.0, 0.15}},
              {"head_radius", 0.02},
              {"beak_radius", 0.003}}},
            {"bodies", {ball, stick}}}}};
}

std::string table_bt() {
  octomap::OcTree tree(0.01);
  for (int x = 5; x < 40; ++x)
    for (int y = -10; y < 10; ++y)
      tree.updateNode(octomap::point3d((x + 0.5) * 0.01, (y + 0.5) * 0.01, 0.095), true);
  std::ostringstream out;
  tree.writeBinary(out);
  return out.str();
}

json small_plan(bool with_trajectory) {
  json steps = json::array();
  steps.push_back({{"action", "(grab stick crow)"}, {"world", world(0.2, false, 0.05)}});
  json carry = {{"action", "(carry stick)"}, {"world", world(0.2, true, 0.09)}};
  if (with_trajectory)
    carry["trajectory"] = {world(0.18, true, 0.07), world(0.16, true, 0.05),
                           world(0.14, true, 0.03)};
  steps.push_back(carry);
  return {{"domain", "d.pddl"},
          {"problem", "p.pddl"},
          {"cost", 42},
          {"scene",
           {{"geometry",
             {{"actor", {{"region", {{{"min", {0, -0.1, 0.13}}, {"max", {0.1, 0.1, 0.17}}}}}}},
              {"environment",
               {{"source", "test"},
                {"labels",
                 {{{"name", "table"}, {"min", {0.05, -0.1, 0.09}}, {"max", {0.4, 0.1, 0.1}}}}},
                {"octree", {{"format", "octomap-bt"}, {"base64", encode_base64(table_bt())}}}}}}}}},
          {"steps", steps},
          {"final", world(0.1, true, 0.0)}};
}

TEST(WorldPlan, ReadsTheWorldsAndTheOctreeItWasGiven) {
  WorldPlan p = parse_world_plan(small_plan(false).dump(), "plan.json");
  ASSERT_EQ(p.steps.size(), 2u);
  EXPECT_EQ(p.steps[1].action, "(carry stick)");
  EXPECT_EQ(p.steps[1].before.bodies[1].held_by, "crow");
  EXPECT_NEAR(p.final.bodies[1].X_WB.translation().x(), 0.1, 1e-12);
  EXPECT_EQ(p.cost, 42);
  ASSERT_EQ(p.region.size(), 1u);
  ASSERT_EQ(p.environment.labels.size(), 1u);
  // 35 x 20 voxels at z index 9; the octree prunes full blocks, the volume stays.
  size_t volume = 0;
  for (const VoxelBox& b : p.environment.leaves) {
    volume += size_t(b.size) * b.size * b.size;
    EXPECT_EQ(b.z, 9 - (9 % b.size)) << "a leaf of size " << b.size;
  }
  EXPECT_EQ(volume, 35u * 20u);
  EXPECT_NEAR(p.environment.bounds().min().x(), 0.05, 1e-9);
  EXPECT_NEAR(p.environment.bounds().max().z(), 0.10, 1e-9);
}

// betty reads OctoMap's binary stream itself: the same occupied voxels as OctoMap's own leaves,
// pruned blocks included, and a clear error for a stream cut short.
TEST(WorldPlan, DecodesAnOctreeStreamAsOctoMapDoes) {
  octomap::OcTree tree(0.05);
  for (int x = -4; x < 4; ++x)  // an 8 x 8 x 4 block about the origin: pruned into larger leaves
    for (int y = -4; y < 4; ++y)
      for (int z = 0; z < 4; ++z)
        tree.updateNode(octomap::point3d((x + 0.5) * 0.05, (y + 0.5) * 0.05, (z + 0.5) * 0.05),
                        true);
  for (int k = 0; k < 30; ++k)  // scattered voxels, some free
    tree.updateNode(octomap::point3d(0.3 + 0.05 * k, -0.2 + 0.013 * k, 0.4 - 0.02 * k), k % 3 != 0);
  tree.prune();
  std::ostringstream out;
  tree.writeBinary(out);
  std::set<std::array<int, 3>> expected, got;
  size_t larger = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    int size = static_cast<int>(std::lround(it.getSize() / 0.05));
    larger += size > 1;
    for (int dx = 0; dx < size; ++dx)
      for (int dy = 0; dy < size; ++dy)
        for (int dz = 0; dz < size; ++dz)
          expected.insert({static_cast<int>(std::lround(it.getX() / 0.05 - size / 2.0)) + dx,
                           static_cast<int>(std::lround(it.getY() / 0.05 - size / 2.0)) + dy,
                           static_cast<int>(std::lround(it.getZ() / 0.05 - size / 2.0)) + dz});
  }
  ASSERT_GT(larger, 0u);
  Environment env = decode_octree(out.str());
  EXPECT_DOUBLE_EQ(env.resolution, 0.05);
  for (const VoxelBox& b : env.leaves)
    for (int dx = 0; dx < b.size; ++dx)
      for (int dy = 0; dy < b.size; ++dy)
        for (int dz = 0; dz < b.size; ++dz) got.insert({b.x + dx, b.y + dy, b.z + dz});
  EXPECT_EQ(got, expected);
  EXPECT_GT(got.size(), 8u * 8 * 4);
  std::string cut = out.str().substr(0, out.str().size() - 3);
  EXPECT_THROW(decode_octree(cut), RenderInputError);
  EXPECT_THROW(decode_octree("# not octomap\ndata\n"), RenderInputError);
}

TEST(WorldPlan, ErrorsNameTheFileAndThePlace) {
  auto message = [](const std::string& text) {
    try {
      parse_world_plan(text, "plan.json");
    } catch (const RenderInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{\"steps\": [").find("plan.json: not JSON"), std::string::npos);
  json p = small_plan(false);
  p["steps"][0]["world"]["geometry"]["bodies"][0].erase("pose");
  EXPECT_EQ(message(p.dump()), "plan.json: steps[0].world.geometry.bodies[0]: no pose");
  p = small_plan(false);
  p["scene"]["geometry"]["environment"]["octree"]["base64"] = "not base64!";
  EXPECT_NE(message(p.dump()).find("plan.json: scene.geometry.environment.octree: "),
            std::string::npos);
  p = small_plan(false);
  p["final"]["geometry"]["bodies"].erase(0);
  EXPECT_NE(message(p.dump()).find("names other bodies than the first world"), std::string::npos);
}

// The SVG of one view ("top", "side") of a picture.
std::string view_svg(const std::string& svg, const std::string& id) {
  size_t a = svg.find("<g id=\"" + id + "\" class=\"view\">");
  if (a == std::string::npos) return "";
  return svg.substr(a, svg.find("\n", a) - a);
}

// A label as drawn: its text and its box in px, measured as render/labels.h places them (7/12
// of the font size a character and 4 px, 3 px taller than the font).
struct DrawnLabel {
  std::string cls, text;
  double x0, y0, x1, y1;
};

std::vector<DrawnLabel> drawn_labels(const std::string& view) {
  std::vector<DrawnLabel> out;
  size_t at = view.find("<g class=\"labels\"");
  if (at == std::string::npos) return out;
  std::string labels = view.substr(at);
  std::regex text("<text(?: class=\"(\\w+)\")? x=\"([-\\d.]+)\" y=\"([-\\d.]+)\"([^>]*)>([^<]*)<");
  for (auto it = std::sregex_iterator(labels.begin(), labels.end(), text);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    DrawnLabel l{m[1], m[5], 0, 0, 0, 0};
    std::smatch size;
    std::string attributes = m[4];
    double font = std::regex_search(attributes, size, std::regex("font-size=\"([\\d.]+)\""))
                      ? std::stod(size[1])
                      : 12;
    double below = font == 12 ? 3.5 : l.cls == "key" ? 4 : 2.5;  // the baseline above the bottom
    l.x0 = std::stod(m[2]) - 2;
    l.y1 = std::stod(m[3]) + below;
    l.x1 = l.x0 + font * 7 / 12 * static_cast<double>(l.text.size()) + 4;
    l.y0 = l.y1 - font - 3;
    out.push_back(l);
  }
  return out;
}

// The names a picture's legend says a view had no room for ("Top view, no room for the labels
// of 1 tube-3-right, tube-3-top, ...", wrapped over lines of class "key").
std::set<std::string> keyed_names(const std::string& svg, const std::string& view) {
  std::string key;
  std::regex line("<text class=\"key\"[^>]*>([^<]*)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), line); it != std::sregex_iterator();
       ++it)
    key += " " + (*it)[1].str();
  std::set<std::string> out;
  size_t at = key.find(view + " view, no room for the labels of ");
  if (at == std::string::npos) return out;
  std::string rest = key.substr(at + view.size() + 33);
  rest = rest.substr(0, rest.find('.'));
  std::regex name("[^ ,]+");
  for (auto it = std::sregex_iterator(rest.begin(), rest.end(), name); it != std::sregex_iterator();
       ++it)
    out.insert((*it)[0]);
  return out;
}

TEST(Storyboard, OnePicturePerStepAndTheFinalWorldEachWithBothViews) {
  WorldPlan p = parse_world_plan(small_plan(false).dump(), "plan.json");
  std::vector<Picture> pics = storyboard(p);
  ASSERT_EQ(pics.size(), 3u);
  EXPECT_EQ(pics[0].file, "step-01.svg");
  EXPECT_EQ(pics[2].file, "final.svg");
  EXPECT_NE(pics[0].svg.find(">Step 1 of 2: (grab stick crow)</text>"), std::string::npos);
  EXPECT_NE(pics[1].svg.find(">Step 2 of 2: (carry stick)</text>"), std::string::npos);
  for (const Picture& pic : pics) {
    EXPECT_EQ(count(pic.svg, "<g id=\"top\" class=\"view\">"), 1u);
    EXPECT_EQ(count(pic.svg, "<g id=\"side\" class=\"view\">"), 1u);
    EXPECT_EQ(count(pic.svg, "data-name=\"stick\""), 2u) << pic.file;  // once per view
    EXPECT_EQ(count(pic.svg, "data-name=\"ball\""), 2u);
    EXPECT_EQ(count(pic.svg, "class=\"environment\""), 2u);
    EXPECT_NE(pic.svg.find(">table</text>"), std::string::npos);
  }
  // Held: marked and said.
  EXPECT_EQ(count(pics[1].svg, "class=\"body held\""), 2u);
  EXPECT_NE(pics[1].svg.find("stick (held by crow)"), std::string::npos);
  EXPECT_NE(pics[1].svg.find("crow holds stick."), std::string::npos);
  EXPECT_EQ(count(pics[0].svg, "class=\"body held\""), 0u);
  // The motion of step 2: the crow and the stick move; the ball does not.
  EXPECT_NE(pics[1].svg.find("The step moves crow 90 mm; stick 100 mm"), std::string::npos);
  EXPECT_EQ(count(pics[1].svg, "class=\"after\""), 4u);
  EXPECT_EQ(count(pics[2].svg, "class=\"after\""), 0u);
  // The same plan, the same bytes.
  std::vector<Picture> again = storyboard(parse_world_plan(small_plan(false).dump(), "plan.json"));
  for (size_t i = 0; i < pics.size(); ++i) EXPECT_EQ(pics[i].svg, again[i].svg);
}

TEST(Storyboard, ATrajectoryIsDrawnAsASweptTrace) {
  WorldPlan p = parse_world_plan(small_plan(true).dump(), "plan.json");
  std::vector<Picture> pics = storyboard(p);
  const std::string& svg = pics[1].svg;
  // Per view: the stick and the crow each swept through 3 waypoints, with a trace of 5 points.
  EXPECT_EQ(count(svg, "class=\"swept\""), 2u * 2u * 3u);
  EXPECT_EQ(count(svg, "class=\"trace\""), 4u);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("class=\"trace\" points=\"([^\"]*)\"")));
  std::string points = m[1].str();
  EXPECT_EQ(std::count(points.begin(), points.end(), ' ') + 1, 10);  // 5 "x y" pairs
  EXPECT_NE(svg.find("Swept along its trajectory of 3 waypoint(s)."), std::string::npos);
  EXPECT_EQ(count(pics[0].svg, "class=\"trace\""), 0u);
}

// 150 named boxes in one place: those with no room in a view are given in the legend's key, in
// their order, and every picture of the plan grows by the key's lines alike.
TEST(Storyboard, NamesWithNoRoomAreGivenInTheLegend) {
  json plan = small_plan(false);
  json& labels = plan["scene"]["geometry"]["environment"]["labels"];
  for (int i = 0; i < 150; ++i)
    labels.push_back({{"name", "box-" + std::to_string(i)},
                      {"min", {0.2, -0.01, 0.09}},
                      {"max", {0.22, 0.01, 0.1}}});
  std::vector<Picture> pics = storyboard(parse_world_plan(plan.dump(), "plan.json"));
  std::vector<Picture> plain = storyboard(parse_world_plan(small_plan(false).dump(), "plan.json"));
  std::regex height("height=\"([\\d.]+)\"");
  std::smatch a, b;
  ASSERT_TRUE(std::regex_search(pics[0].svg, a, height));
  ASSERT_TRUE(std::regex_search(plain[0].svg, b, height));
  const double grown = std::stod(a[1]) - std::stod(b[1]);
  EXPECT_GT(grown, 0);
  EXPECT_EQ(std::fmod(grown, 15), 0);  // whole lines of the key
  for (const Picture& pic : pics) {
    ASSERT_TRUE(std::regex_search(pic.svg, a, height));
    EXPECT_EQ(std::stod(a[1]) - std::stod(b[1]), grown) << pic.file;
    std::string legend = pic.svg.substr(pic.svg.find("<g id=\"legend\""));
    EXPECT_NE(legend.find(">Top view, no room for the labels of "), std::string::npos);
    EXPECT_NE(legend.find("Side view, no room for the labels of "), std::string::npos);
    for (const char* view : {"top", "side"}) {
      std::set<std::string> named, keyed = keyed_names(pic.svg, view[0] == 't' ? "Top" : "Side");
      for (const DrawnLabel& l : drawn_labels(view_svg(pic.svg, view))) named.insert(l.text);
      for (int i = 0; i < 150; ++i) {
        const std::string name = "box-" + std::to_string(i);
        EXPECT_TRUE(named.count(name) || keyed.count(name)) << view << " " << name;
      }
    }
  }
}

TEST(Storyboard, AStepWithoutAMotionSaysWhatBlocksIt) {
  json plan = small_plan(false);
  plan["steps"][1]["blocked"] =
      "geometry: no collision-free motion found: straight, stick passes through the "
      "environment (3.0 mm deep) at 40% of the way; optimised, stick passes through the table";
  std::vector<Picture> pics = storyboard(parse_world_plan(plan.dump(), "plan.json"));
  std::string text = pics[1].svg;
  // Captions wrap: compare the words.
  text = std::regex_replace(text, std::regex("<[^>]*>"), " ");
  text = std::regex_replace(text, std::regex("\\s+"), " ");
  EXPECT_NE(text.find("No collision-free motion found (straight, stick passes through the "
                      "environment (3.0 mm deep) at 40% of the way): the plan holds at its poses "
                      "only."),
            std::string::npos)
      << text;
  EXPECT_EQ(pics[0].svg.find("No collision-free motion"), std::string::npos);
  plan["steps"][1]["blocked"] = 7;
  EXPECT_THROW(parse_world_plan(plan.dump(), "plan.json"), std::exception);
}

// --- meshes by their own outline -----------------------------------------------------------------

using Loops = std::vector<std::vector<Eigen::Vector2d>>;

// Twice the signed area of a loop (px^2).
double twice_area(const std::vector<Eigen::Vector2d>& loop) {
  double a = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector2d &p = loop[i], &q = loop[(i + 1) % loop.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return a;
}

// Corners where a loop turns the other way than it turns overall: a convex outline has none.
int reflex_corners(const std::vector<Eigen::Vector2d>& loop) {
  const double turn = twice_area(loop) > 0 ? 1 : -1;
  int n = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector2d& a = loop[(i + loop.size() - 1) % loop.size()];
    const Eigen::Vector2d &b = loop[i], &c = loop[(i + 1) % loop.size()];
    const double z = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
    n += turn * z < 0;
  }
  return n;
}

// The L of tests/data/l-stick.obj seen from above at 1 px a mm: a shaft of 120 x 8 and a leg of
// 8 x 32 at its right end, as cells of `cell` px, each two triangles, the top face and (turned
// over) the bottom face, as a closed mesh seen from above has them.
void l_cells(double cell, std::vector<Eigen::Vector2d>& points,
             std::vector<std::array<int, 3>>& triangles) {
  auto in_l = [](double x, double y) { return (y < 8) || (x >= 112 && y < 40); };
  for (int face = 0; face < 2; ++face)
    for (double x = 0; x < 120; x += cell)
      for (double y = 0; y < 40; y += cell) {
        if (!in_l(x + cell / 2, y + cell / 2)) continue;
        int i = static_cast<int>(points.size());
        for (auto [dx, dy] : {std::pair{0.0, 0.0}, {cell, 0.0}, {cell, cell}, {0.0, cell}})
          points.emplace_back(x + dx, y + dy);
        if (face == 0) {
          triangles.push_back({i, i + 1, i + 2});
          triangles.push_back({i, i + 2, i + 3});
        } else {
          triangles.push_back({i, i + 2, i + 1});
          triangles.push_back({i, i + 3, i + 2});
        }
      }
}

TEST(MeshOutline, AnLOfThousandsOfTrianglesIsItsSixCorners) {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::array<int, 3>> triangles;
  l_cells(0.5, points, triangles);
  ASSERT_GT(triangles.size(), 9000u);
  Loops loops = union_outline(points, triangles);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 6u);
  EXPECT_EQ(reflex_corners(loops[0]), 1);
  EXPECT_NEAR(std::abs(twice_area(loops[0])) / 2, 120 * 8 + 8 * 32, 1e-6);
  // The coarse mesh, the same outline.
  std::vector<Eigen::Vector2d> coarse_points;
  std::vector<std::array<int, 3>> coarse;
  l_cells(8, coarse_points, coarse);
  EXPECT_EQ(union_outline(coarse_points, coarse), loops);
}

TEST(MeshOutline, OverlapsAndHiddenPartsLeaveOnlyTheUnionsBoundary) {
  // Two squares overlapping at a corner, one of them twice (both faces of a plate) and one turned
  // over: one outline of 8 corners, two of them where the squares' edges cross.
  std::vector<Eigen::Vector2d> p = {{0, 0}, {10, 0}, {10, 10}, {0, 10},
                                    {5, 5}, {15, 5}, {15, 15}, {5, 15}};
  std::vector<std::array<int, 3>> t = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1},
                                       {0, 3, 2}, {4, 6, 5}, {4, 7, 6}};
  Loops loops = union_outline(p, t);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 8u);
  EXPECT_NEAR(std::abs(twice_area(loops[0])) / 2, 100 + 100 - 25, 1e-6);
  // A small square wholly behind a large one: nothing of it is drawn.
  p = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {2, 2}, {4, 2}, {4, 4}, {2, 4}};
  t = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  loops = union_outline(p, t);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 4u);
  // Faces seen edge on add nothing; a ring (a square with a square hole) is two loops, turning
  // opposite ways.
  p = {{0, 0}, {9, 0}, {9, 9}, {0, 9}, {3, 3}, {6, 3}, {6, 6}, {3, 6}, {20, 0}, {20, 9}};
  t = {{0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5}, {2, 3, 7},
       {2, 7, 6}, {3, 0, 4}, {3, 4, 7}, {8, 9, 8}, {1, 8, 1}};
  loops = union_outline(p, t);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_LT(twice_area(loops[0]) * twice_area(loops[1]), 0);
  EXPECT_NEAR(std::abs(twice_area(loops[0]) + twice_area(loops[1])) / 2, 81 - 9, 1e-6);
}

TEST(Viewer, IsOneSelfContainedPage) {
  WorldPlan p = parse_world_plan(small_plan(true).dump(), "plan.json");
  std::string html = viewer_html(p);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(three_js_revision(), "111");
  EXPECT_NE(html.find("REVISION=\"111\""), std::string::npos);
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  // Five scripts: the error hooks, the data, three.js, OrbitControls, the viewer.
  EXPECT_EQ(count(html, "</script>"), 5u);
  size_t a = html.find("<script type=\"application/json\" id=\"plan-data\">");
  ASSERT_NE(a, std::string::npos);
  a = html.find('>', a) + 1;
  json data = json::parse(html.substr(a, html.find("</script>", a) - a));
  EXPECT_EQ(data["steps"].size(), 2u);
  EXPECT_EQ(data["worlds"].size(), 3u);
  EXPECT_EQ(data["trajectories"][1].size(), 3u);
  EXPECT_EQ(data["environment"]["count"], 1);  // the table: one merged box
  EXPECT_EQ(viewer_html(p), html);
}

// Labels at one spot in a small area: full size while there is room, then smaller, then numbers,
// then none; never two over one another; the numbers and names left over listed in order.
TEST(Labels, ShrinkThenNumberThenGoWithoutButNeverOverlap) {
  Bounds2 area;
  area.x0 = 0;
  area.y0 = 0;
  area.x1 = 240;
  area.y1 = 130;
  Bounds2 spot;
  spot.add({120, 65});
  Labels labels(area, {});
  for (int i = 0; i < 60; ++i) labels.add("label-" + std::to_string(100 + i), spot, "#222");
  std::string svg = "<g class=\"labels\">" + labels.svg() + "</g>";
  std::vector<DrawnLabel> drawn = drawn_labels(svg);
  std::map<std::string, int> kinds;
  for (const DrawnLabel& l : drawn) ++kinds[l.cls];
  EXPECT_GT(kinds[""], 0);
  EXPECT_GT(kinds["small"], 0);
  EXPECT_GT(kinds["number"], 0);
  const std::vector<std::string>& left = labels.unplaced();
  EXPECT_EQ(drawn.size() + left.size() - kinds["number"], 60u);
  EXPECT_GT(left.size(), static_cast<size_t>(kinds["number"]));  // some without even a number
  EXPECT_EQ(left.front().rfind("1 label-", 0), 0u) << left.front();
  for (size_t i = 0; i < drawn.size(); ++i)
    for (size_t j = i + 1; j < drawn.size(); ++j)
      EXPECT_FALSE(drawn[i].x0 < drawn[j].x1 - 0.1 && drawn[j].x0 < drawn[i].x1 - 0.1 &&
                   drawn[i].y0 < drawn[j].y1 - 0.1 && drawn[j].y0 < drawn[i].y1 - 0.1)
          << drawn[i].text << " and " << drawn[j].text;
}

// --- end to end --------------------------------------------------------------------------------

using betty::testing::Outcome;

Outcome run(const std::string& args) {
  return betty::testing::run_command(kBetty + " " + args);
}

fs::path temp_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / "betty_render_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The storyboard's SVGs in the order of the plan: step-01.svg ... and final.svg last.
std::vector<fs::path> svgs_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".svg") out.push_back(e.path());
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) {
    return std::pair(a.filename() == "final.svg", a) < std::pair(b.filename() == "final.svg", b);
  });
  return out;
}

const std::string kTask = kSource + "/domains/betty/domain.pddl " + kSource +
                          "/problems/betty/one-stick.pddl --world " + kSource +
                          "/problems/betty/one-stick.yaml";

TEST(RenderCli, PlanWithRenderDrawsEveryStepAndTheViewer) {
  fs::path dir = temp_dir("plan");
  Outcome r =
      run("plan " + kTask + " --quiet --plan-file " + (dir / "plan").string() + " --world-plan " +
          (dir / "plan.json").string() + " --render " + (dir / "pictures").string());
  ASSERT_EQ(r.code, 0) << r.output;
  json wp = json::parse(read(dir / "plan.json"));
  const size_t n = wp["steps"].size();
  ASSERT_GE(n, 4u);
  EXPECT_NE(r.output.find("storyboard: " + std::to_string(n + 1) + " pictures in " +
                          (dir / "pictures").string()),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("viewer: " + (dir / "pictures" / "viewer.html").string()),
            std::string::npos);
  // The environment is in the world plan once, not per world.
  EXPECT_TRUE(wp["scene"]["geometry"].contains("environment"));
  EXPECT_FALSE(wp["steps"][0]["world"]["geometry"].contains("environment"));
  std::vector<fs::path> svgs = svgs_in(dir / "pictures");
  ASSERT_EQ(svgs.size(), wp["steps"].size() + 1);
  for (size_t i = 0; i < svgs.size(); ++i) {
    std::string svg = read(svgs[i]);
    if (i < wp["steps"].size()) {
      std::string caption = "Step " + std::to_string(i + 1) + " of " + std::to_string(n) + ": " +
                            wp["steps"][i]["action"].get<std::string>();
      EXPECT_NE(svg.find(">" + caption + "</text>"), std::string::npos) << svgs[i];
    } else {
      EXPECT_EQ(svgs[i].filename(), "final.svg");
      EXPECT_NE(svg.find("the goal holds"), std::string::npos);
    }
    for (const char* name : {"short-stick", "long-stick", "meat"})
      EXPECT_EQ(count(svg, std::string("data-name=\"") + name + "\""), 2u) << name;
    EXPECT_EQ(count(svg, "<g id=\"top\" class=\"view\">"), 1u);
    EXPECT_EQ(count(svg, "<g id=\"side\" class=\"view\">"), 1u);
  }
  // The final world: the meat in the beak.
  EXPECT_NE(read(svgs.back()).find("meat (held by base)"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "pictures" / "storyboard.html"));
  EXPECT_GT(fs::file_size(dir / "pictures" / "viewer.html"), 500000u);  // three.js inlined
}

// The same world plan, the same bytes. A plan file names the steps, not their outcomes: drawn from
// it, the worlds are those of the first combination of outcomes that makes it valid (they may
// differ from the search's), with the same steps and the same ending.
TEST(RenderCli, RenderIsDeterministicAndDrawsAPlanFileStepByStep) {
  fs::path dir = temp_dir("determinism");
  Outcome r = run("plan " + kTask + " --quiet --plan-file " + (dir / "plan").string() +
                  " --world-plan " + (dir / "plan.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* out : {"a", "b"}) {
    Outcome x = run("render --world-plan " + (dir / "plan.json").string() + " --no-png --out " +
                    (dir / out).string());
    ASSERT_EQ(x.code, 0) << x.output;
  }
  Outcome y =
      run("render " + kSource + "/domains/betty/domain.pddl " + kSource +
          "/problems/betty/one-stick.pddl " + (dir / "plan").string() + " --world " + kSource +
          "/problems/betty/one-stick.yaml --no-png --out " + (dir / "c").string());
  ASSERT_EQ(y.code, 0) << y.output;
  json wp = json::parse(read(dir / "plan.json"));
  const size_t n = wp["steps"].size();
  EXPECT_NE(y.output.find("plan valid: " + std::to_string(n) + " step(s)"), std::string::npos)
      << y.output;
  std::vector<fs::path> a = svgs_in(dir / "a"), b = svgs_in(dir / "b"), c = svgs_in(dir / "c");
  ASSERT_EQ(a.size(), n + 1);
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(c.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(read(a[i]), read(b[i])) << a[i].filename();
    EXPECT_EQ(a[i].filename(), c[i].filename());
    if (i < n) {
      std::string caption = ">Step " + std::to_string(i + 1) + " of " + std::to_string(n) + ": " +
                            wp["steps"][i]["action"].get<std::string>() + "</text>";
      EXPECT_NE(read(c[i]).find(caption), std::string::npos) << c[i];
    }
  }
  EXPECT_NE(read(c.back()).find("meat (held by base)"), std::string::npos);
  EXPECT_EQ(read(dir / "a" / "viewer.html"), read(dir / "b" / "viewer.html"));
}

// The geometric plan of a test world (tests/data/NAME.pddl and NAME.yaml), planned by betty.
WorldPlan plan_test_world(const std::string& name) {
  fs::path dir = temp_dir(name);
  const std::string data = kSource + "/tests/data/" + name;
  Outcome r = run("plan " + kSource + "/domains/betty/domain.pddl " + data + ".pddl --world " +
                  data + ".yaml --quiet --plan-file " + (dir / "plan").string() + " --world-plan " +
                  (dir / "plan.json").string());
  EXPECT_EQ(r.code, 0) << r.output;
  return read_world_plan((dir / "plan.json").string());
}

// The loops of an SVG path of straight lines ("M x y L x y ... Z ...").
Loops path_loops(const std::string& d) {
  Loops out;
  std::regex command("([MLZ])([^MLZ]*)");
  for (auto it = std::sregex_iterator(d.begin(), d.end(), command); it != std::sregex_iterator();
       ++it) {
    std::string c = (*it)[1], args = (*it)[2];
    if (c == "M") out.emplace_back();
    if (c == "Z" || out.empty()) continue;
    std::istringstream in(args);
    double x, y;
    if (in >> x >> y) out.back().emplace_back(x, y);
  }
  return out;
}

// A mesh body (an L-shaped hook stick from an OBJ file) is drawn as its own outline, in every
// picture and both views: one loop, not convex, of the L's area, not its hull's.
TEST(RenderCli, AMeshIsDrawnByItsOwnOutline) {
  WorldPlan plan = plan_test_world("l-stick");
  ASSERT_EQ(plan.final.bodies[0].name, "l-stick");
  ASSERT_EQ(plan.final.bodies[0].shape.kind, Shape::Kind::kMesh);
  std::vector<Picture> pics = storyboard(plan);
  ASSERT_GE(pics.size(), 2u);
  std::regex body("data-name=\"l-stick\"><path [^>]* d=\"([^\"]*)\"");
  for (const Picture& pic : pics) {
    std::smatch m;
    std::string top = view_svg(pic.svg, "top"), side = view_svg(pic.svg, "side");
    ASSERT_TRUE(std::regex_search(top, m, body)) << pic.file;
    Loops loops = path_loops(m[1]);
    ASSERT_EQ(loops.size(), 1u) << pic.file << ": " << m[1];
    EXPECT_EQ(loops[0].size(), 6u) << m[1];
    EXPECT_EQ(reflex_corners(loops[0]), 1) << m[1];
    // Its area against its hull's: the L's 1216 mm^2 in a hull of 3008.
    double hull = std::abs(twice_area(convex_hull(loops[0]))) / 2;
    EXPECT_NEAR(std::abs(twice_area(loops[0])) / 2 / hull, 1216.0 / 3008.0, 0.02) << m[1];
    // From the side, the L lying flat is one bar.
    ASSERT_TRUE(std::regex_search(side, m, body)) << pic.file;
    EXPECT_EQ(path_loops(m[1]).size(), 1u) << m[1];
  }
}

// Many named boxes over one another (a rack of tubes, four boxes each): no label covers another
// (by more than the SVG's rounding), every body and the actor is named, and every box is named,
// numbered or given in the legend's key.
TEST(RenderCli, LabelsOfManyBoxesDoNotOverlap) {
  WorldPlan plan = plan_test_world("tube-rack");
  ASSERT_GE(plan.environment.labels.size(), 24u);
  for (const Picture& pic : storyboard(plan)) {
    for (const std::string id : {"top", "side"}) {
      std::vector<DrawnLabel> labels = drawn_labels(view_svg(pic.svg, id));
      ASSERT_FALSE(labels.empty()) << pic.file << " " << id;
      for (size_t i = 0; i < labels.size(); ++i)
        for (size_t j = i + 1; j < labels.size(); ++j) {
          const DrawnLabel &a = labels[i], &b = labels[j];
          const double e = 0.1;
          EXPECT_FALSE(a.x0 < b.x1 - e && b.x0 < a.x1 - e && a.y0 < b.y1 - e && b.y0 < a.y1 - e)
              << pic.file << " " << id << ": '" << a.text << "' and '" << b.text << "' overlap";
        }
      std::set<std::string> named, keyed = keyed_names(pic.svg, id == "top" ? "Top" : "Side");
      for (const DrawnLabel& l : labels) named.insert(l.text.substr(0, l.text.find(" (held by")));
      EXPECT_TRUE(named.count(plan.final.actor.name)) << id;
      for (const BodyView& b : plan.world(0).bodies) EXPECT_TRUE(named.count(b.name)) << id;
      for (const Environment::Label& l : plan.environment.labels)
        EXPECT_TRUE(named.count(l.name) || keyed.count(l.name))
            << pic.file << " " << id << ": " << l.name << " is neither labelled nor keyed";
    }
  }
}

TEST(RenderCli, BadInputAndBadUseHaveTheirExitCodes) {
  fs::path dir = temp_dir("errors");
  std::ofstream(dir / "bad.json") << "{\"steps\": [}";
  Outcome r = run("render --world-plan " + (dir / "bad.json").string() + " --out " +
                  (dir / "out").string());
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_NE(r.output.find((dir / "bad.json").string() + ": not JSON"), std::string::npos)
      << r.output;
  r = run("render --world-plan " + (dir / "missing.json").string() + " --out " +
          (dir / "out").string());
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_NE(r.output.find("cannot read the world plan"), std::string::npos) << r.output;
  r = run("render --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 36) << r.output;
  r = run("render a b c --world-plan x.json --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 36) << r.output;
  std::ofstream(dir / "file") << "x";
  r = run("render --world-plan " + (dir / "bad.json").string() + " --out " +
          (dir / "file" / "sub").string());
  EXPECT_EQ(r.code, 36) << r.output;
  EXPECT_NE(r.output.find("cannot make the directory"), std::string::npos) << r.output;
  r = run("plan " + kTask + " --quiet --plan-file " + (dir / "plan").string() + " --render " +
          (dir / "file").string());
  EXPECT_EQ(r.code, 36) << r.output;
  // A plan that is not valid is not drawn.
  std::ofstream(dir / "wrong.plan") << "(grab meat base)\n";
  r = run("render " + kSource + "/domains/betty/domain.pddl " + kSource +
          "/problems/betty/one-stick.pddl " + (dir / "wrong.plan").string() + " --world " +
          kSource + "/problems/betty/one-stick.yaml --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("plan invalid"), std::string::npos) << r.output;
}

}  // namespace
