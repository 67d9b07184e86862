// Hostile world inputs: OctoMap files that would crash OctoMap's readers or read as garbage,
// values the world bytes cannot hold, worlds beyond the budget; each refused with its place and
// (through the betty binary) exit 31, never a crash or a silent change of the world.
#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/octomap.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/collision.h"
#include "geometry/octomap_file.h"
#include "geometry/scene.h"
#include "geometry/world_file.h"
#include "geometry/world_schema.h"
#include "tests/run_command.h"

namespace {

using namespace betty::geometry;
namespace fs = std::filesystem;

const std::string kSource = BETTY_SOURCE_DIR;

const char* kMinimal = R"(actor:
  pose: {xyz: [0, 0, 0.1]}
  region:
    - {min: [-0.1, -0.1, 0.05], max: [0.1, 0.1, 0.15]}
bodies:
  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.2, 0, 0.1]}
)";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The table of problems/betty/two-sticks.yaml, as its environment section writes it.
const char* kTwoSticksTable =
    "  resolution: 0.005\n  boxes:\n    - {name: table, min: [0.12, -0.20, 0.085], max: [0.60, "
    "0.20, 0.105]}\n";

// `betty plan` of the two-sticks task (a --world to follow).
std::string plan_two_sticks() {
  return std::string(BETTY_BINARY) + " plan " + kSource + "/domains/betty/domain.pddl " + kSource +
         "/problems/betty/two-sticks.pddl";
}

// A binary STL of n small triangles near the origin: 80 bytes of header, the count, 50 bytes a
// triangle.
std::string binary_stl(uint32_t n) {
  std::string stl(80, '\0');
  stl.append(reinterpret_cast<const char*>(&n), 4);
  for (uint32_t t = 0; t < n; ++t) {
    const float x = 0.02f * static_cast<float>(t % 1000) / 1000, y = 0.001f * (t / 1000 % 10);
    const float v[12] = {0, 0, 1, x, y, 0, x + 0.001f, y, 0.001f, x, y + 0.001f, 0.002f};
    stl.append(reinterpret_cast<const char*>(v), sizeof v);
    stl.append(2, '\0');
  }
  return stl;
}

// A folder of its own for the files a test writes.
struct Files : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("betty-world-input-" + std::to_string(getpid()) + "-" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  // The reason read_octomap_file gives for the file, "" where it reads.
  std::string octomap_error(const std::string& name, const std::string& bytes) const {
    std::string why;
    auto tree = read_octomap_file(write(name, bytes), OctomapLimits{}, &why);
    EXPECT_EQ(tree == nullptr, !why.empty()) << why;
    return why;
  }
};

// A small tree with occupied and free voxels, as OctoMap writes it (.bt or .ot).
octomap::OcTree small_tree() {
  octomap::OcTree tree(0.01);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 5; ++j)
      tree.updateNode(octomap::point3d(0.01f * i, 0.01f * j, 0.05f), true);
  for (int i = 0; i < 10; ++i) tree.updateNode(octomap::point3d(0.01f * i, 0.3f, 0.3f), false);
  tree.updateInnerOccupancy();
  return tree;
}
std::string bt_bytes(const octomap::OcTree& tree) {
  std::ostringstream o;
  tree.writeBinaryConst(o);
  return o.str();
}
std::string ot_bytes(const octomap::AbstractOcTree& tree) {
  std::ostringstream o;
  tree.write(o);
  return o.str();
}

TEST_F(Files, OctomapFilesAsOctomapWritesThemRead) {
  const octomap::OcTree tree = small_tree();
  for (bool binary : {true, false}) {
    const std::string bytes = binary ? bt_bytes(tree) : ot_bytes(tree);
    uint64_t nodes = 0;
    EXPECT_EQ(check_octomap_bytes(bytes, binary, OctomapLimits{}, &nodes), "");
    EXPECT_EQ(nodes, tree.size());
    std::string why;
    auto read = read_octomap_file(write(binary ? "t.bt" : "t.ot", bytes), OctomapLimits{}, &why);
    ASSERT_TRUE(read) << why;
    EXPECT_EQ(read->size(), tree.size());
    EXPECT_EQ(bt_bytes(*read), bt_bytes(tree));
  }
  // An empty tree too.
  octomap::OcTree empty(0.05);
  EXPECT_EQ(octomap_error("e.bt", bt_bytes(empty)), "");
}

TEST_F(Files, OctomapFilesThatWouldCrashOrReadAsGarbageAreRefused) {
  const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 1000\nres 0.01\ndata\n";
  // Every child has children: OctoMap's reader recursed until the stack overflowed.
  EXPECT_EQ(octomap_error("ff.bt", header + std::string(300000, '\xff')),
            "has a tree deeper than OctoMap's 16 levels");
  const std::string good = bt_bytes(small_tree());
  EXPECT_NE(octomap_error("cut.bt", good.substr(0, good.size() - 7)).find("ends inside its tree"),
            std::string::npos);
  EXPECT_EQ(octomap_error("long.bt", good + "xyz"), "goes on for 3 bytes after its tree");
  std::string miscounted = good;
  miscounted.replace(miscounted.find("size "), 5, "size 1");
  EXPECT_NE(octomap_error("count.bt", miscounted).find("nodes"), std::string::npos);
  EXPECT_EQ(octomap_error("text.bt", "hello\n"),
            "is not an OctoMap .bt file (it does not start with '# Octomap OcTree binary file')");
  EXPECT_EQ(octomap_error("nodata.bt", "# Octomap OcTree binary file\nid OcTree\nsize 1\n"),
            "ends in its header (no 'data' line)");
  EXPECT_EQ(octomap_error("res.bt",
                          "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 1e-300\ndata\n"),
            "has a resolution of 1e-300 m (it must lie between 0.0001 and 10 m)");
  // A number followed by a NUL and garbage (found by the OctoMap fuzzer: passed, and OctoMap
  // refused it).
  EXPECT_NE(octomap_error("nul.bt", std::string("# Octomap OcTree binary file\nid OcTree\nsize 0\n"
                                                "res 0.") +
                                        '\0' + "x\ndata\n")
                .find("has a header res that is not a number"),
            std::string::npos);
  EXPECT_EQ(
      octomap_error("nan.bt", "# Octomap OcTree binary file\nid OcTree\nsize 0\nres nan\ndata\n"),
      "has a header res that is not a number: 'nan'");
  // Hexadecimal, which strtod takes and OctoMap's stream does not (found by the fuzzer).
  EXPECT_EQ(
      octomap_error("hex.bt", "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 0X01\ndata\n"),
      "has a header res that is not a number: '0X01'");
  EXPECT_EQ(
      octomap_error("tiny.bt", "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 1e-9\ndata\n"),
      "has a resolution of 1e-09 m (it must lie between 0.0001 and 10 m)");
  EXPECT_EQ(
      octomap_error("huge.bt",
                    "# Octomap OcTree binary file\nid OcTree\nsize 99999999\nres 0.01\ndata\n"),
      "claims 99999999 nodes, more than the 20000000 an OctoMap may have here");
  // A node count OctoMap's unsigned int cannot hold, given before another (found by the fuzzer:
  // OctoMap stops reading at it).
  EXPECT_EQ(octomap_error("over.bt",
                          "# Octomap OcTree binary file\nid OcTree\nsize 66666666666666666\nsize "
                          "0\nres 0.1\ndata\n"),
            "has a header size that is not a count: '66666666666666666'");
  // Garbage after a valid .ot header: no longer read as an octree of garbage.
  std::string garbage;
  for (int i = 0; i < 3000; ++i) garbage.push_back(static_cast<char>((i * 7919) % 251));
  EXPECT_NE(octomap_error("g.ot",
                          "# Octomap OcTree file\nid OcTree\nsize 50\nres 0.01\ndata\n" + garbage),
            "");
  // A log-odds value that is no number.
  std::string nan_node = "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.01\ndata\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  nan_node.append(reinterpret_cast<const char*>(&nan), sizeof nan);
  nan_node.push_back('\0');
  EXPECT_EQ(octomap_error("nan.ot", nan_node),
            "has a node whose occupancy is not a finite number (node 1)");
  // Another kind of tree: its nodes are laid out otherwise.
  octomap::ColorOcTree color(0.01);
  color.updateNode(octomap::point3d(0, 0, 0), true);
  EXPECT_EQ(octomap_error("c.ot", ot_bytes(color)), "holds a ColorOcTree, not an OcTree");
  // Not a file.
  fs::create_directories(dir / "d.bt");
  std::string why;
  EXPECT_FALSE(read_octomap_file((dir / "d.bt").string(), OctomapLimits{}, &why));
  EXPECT_EQ(why, "is a directory, not an OctoMap file");
  EXPECT_FALSE(read_octomap_file((dir / "none.bt").string(), OctomapLimits{}, &why));
  EXPECT_EQ(why, "does not exist");
}

// The message of the WorldFileError reading `text` (as dir/w.yaml) throws, or "".
std::string world_error(const std::string& text, const std::string& path = "w.yaml") {
  try {
    read_world_text(text, path);
  } catch (const WorldFileError& e) {
    return e.what();
  }
  return "";
}
std::string with(const std::string& from, const std::string& to) {
  std::string t = kMinimal;
  const size_t at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

TEST(WorldFile, AKeyGivenTwiceOrASecondDocumentIsRefusedWithBothPlaces) {
  EXPECT_EQ(world_error(std::string(kMinimal) + "actor: {name: x}\n"),
            "w.yaml:9:1: error: key 'actor' is given twice in this map (first at 1:1)");
  EXPECT_EQ(world_error(with("length: 0.1}", "length: 0.1, radius: 0.01}")),
            "w.yaml:7:43: error: key 'radius' is given twice in this map (first at 7:15)");
  EXPECT_EQ(world_error(std::string(kMinimal) + "---\nactor: {name: x}\n"),
            "w.yaml:10:1: error: a second YAML document: a world file is one document");
  EXPECT_EQ(world_error(std::string(kMinimal) + "---\n"), "");  // an empty one is nothing
  // Input on which yaml-cpp's LoadAll loops without end (found by the world fuzzer): an error,
  // at once.
  const std::string loop = read_text(kSource + "/tests/fuzz/world-seeds/regress-loadall-loop.yaml");
  ASSERT_FALSE(loop.empty());
  EXPECT_EQ(world_error(loop),
            "w.yaml:1:1: error: malformed YAML: no document can be read from the world file");
  EXPECT_EQ(world_error("# nothing\n\n"), "w.yaml:1:1: error: the world file is empty");
}

TEST(WorldFile, AnOverlapWithTheEnvironmentSaysItWasMeasuredAgainstVoxels) {
  const std::string e = world_error(
      "environment:\n  resolution: 0.01\n  boxes:\n    - {min: [0.1, -0.1, 0], max: [0.3, 0.1, "
      "0.095]}\n" +
      std::string(kMinimal));
  EXPECT_NE(e.find("w.yaml:12:11: error: stick is in collision with the environment in the "
                   "initial world: it overlaps an occupied voxel (a cube of 10 mm, or a pruned "
                   "cube of them) by "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("their faces lie up to half a voxel (5 mm) beyond the box's"), std::string::npos)
      << e;
}

TEST(WorldFile, ValuesTheWorldBytesCannotHoldAreRefusedWithTheirPlace) {
  EXPECT_EQ(world_error(kMinimal), "");
  EXPECT_EQ(world_error(with("xyz: [0.2, 0, 0.1]", "xyz: [200000.2, 0, 0.1]")),
            "w.yaml:8:17: error: body 'stick' pose xyz (200000, 0, 0.1) lies beyond +-100000 m of "
            "the origin, farther than the world bytes hold at a position quantum of 0.0001 m "
            "(tolerances: position-quantum)");
  // The same at a finer quantum: 1e-6 m holds +-1000 m.
  EXPECT_NE(world_error("tolerances: {contact: 0.001, position-quantum: 0.000001}\n" +
                        with("xyz: [0.2, 0, 0.1]", "xyz: [2000, 0, 0.1]"))
                .find("lies beyond +-1000 m"),
            std::string::npos);
  EXPECT_NE(world_error("tolerances: {position-quantum: 1e-300}\n" + std::string(kMinimal))
                .find("w.yaml:1:32: error: tolerances position-quantum must be a number >= 1e-07"),
            std::string::npos);
  EXPECT_NE(world_error("tolerances: {angle-quantum: 1e-300}\n" + std::string(kMinimal))
                .find("w.yaml:1:29: error: tolerances angle-quantum must be a number >= 1e-08"),
            std::string::npos);
  EXPECT_NE(
      world_error(with("length: 0.1", "length: 1e300"))
          .find("w.yaml:7:38: error: body 'stick' capsule length must be a number > 0, <= 100"),
      std::string::npos);
  EXPECT_NE(world_error(with("max: [0.1, 0.1, 0.15]", "max: [0.1, 0.1, 1e300]"))
                .find("w.yaml:4:38: error: actor region box 1 max (0.1, 0.1, 1e+300) lies beyond"),
            std::string::npos);
  // Near the edge: the region holds, but not with the bodies carried beyond it.
  EXPECT_NE(world_error("tolerances: {contact: 0.001, position-quantum: 0.0000001}\n" +
                        with("max: [0.1, 0.1, 0.15]", "max: [99.9, 0.1, 0.15]"))
                .find("the actor's region with the bodies it may carry in a chain spans"),
            std::string::npos);
}

TEST_F(Files, ArmJointsTheWorldBytesCannotHoldAreRefused) {
  std::string urdf = read_text(kSource + "/robots/betty-arm.urdf");
  std::string world = read_text(kSource + "/problems/betty/seed-s1-arm.yaml");
  const std::string from = "../../robots/betty-arm.urdf";
  ASSERT_NE(world.find(from), std::string::npos);
  world.replace(world.find(from), from.size(), "arm.urdf");
  write("arm.urdf", urdf);
  const std::string path = write("w.yaml", world);
  EXPECT_EQ(world_error(world, path), "");
  // A continuous joint at 1e300 rad: its steps of 1e-5 rad do not fit 32 bits.
  const std::string joints = "joints: [0, 0.4607, 1.9760, 0, 0.7049, 3.14159]";
  ASSERT_NE(world.find(joints), std::string::npos);
  std::string far = world;
  far.replace(far.find(joints), joints.size(), "joints: [0, 0.4607, 1.9760, 0, 0.7049, 1e300]");
  EXPECT_NE(world_error(far, path).find(
                ":22:42: error: arm joint wrist_roll at 1e+300 is beyond what the world bytes "
                "hold (+-10000 rad or m)"),
            std::string::npos)
      << world_error(far, path);
  // Limits beyond it in the URDF.
  const std::string limit = "<limit lower=\"-2.9\" upper=\"2.9\"";
  ASSERT_NE(urdf.find(limit), std::string::npos);
  urdf.replace(urdf.find(limit), limit.size(), "<limit lower=\"-1e300\" upper=\"1e300\"");
  write("arm.urdf", urdf);
  EXPECT_NE(
      world_error(world, path)
          .find("arm.urdf:31:3: error: joint shoulder_pan has limits [-1e+300, 1e+300] beyond "
                "what the world bytes hold (+-10000 rad or m)"),
      std::string::npos)
      << world_error(world, path);
}

// Through the program: exit 31 and the place, never a signal.
TEST_F(Files, TheProgramAnswersABrokenOctomapWithExit31) {
  std::string world = read_text(kSource + "/problems/betty/two-sticks.yaml");
  const std::string boxes = kTwoSticksTable;
  ASSERT_NE(world.find(boxes), std::string::npos);
  world.replace(world.find(boxes), boxes.size(), "  octomap: ff.bt\n");
  write("ff.bt", "# Octomap OcTree binary file\nid OcTree\nsize 1000\nres 0.01\ndata\n" +
                     std::string(300000, '\xff'));
  const std::string w = write("w.yaml", world);
  const auto out = betty::testing::run_command(plan_two_sticks() + " --world " + w);
  EXPECT_EQ(out.code, 31) << out.output;
  EXPECT_NE(out.output.find("w.yaml:10:12: error: octomap file " + (dir / "ff.bt").string() +
                            " has a tree deeper than OctoMap's 16 levels"),
            std::string::npos)
      << out.output;
}

// With --quiet, nothing on stderr: not OctoMap's progress lines either (a world on an octomap,
// .bt and .ot, planned and drawn into a world plan, which writes the tree again).
TEST_F(Files, QuietMeansNothingOnStderrWithAnOctomap) {
  octomap::OcTree tree(0.005);
  for (double x = 0.1225; x < 0.6; x += 0.005)
    for (double y = -0.1975; y < 0.2; y += 0.005)
      for (double z = 0.0875; z < 0.105; z += 0.005)
        tree.updateNode(octomap::point3d(x, y, z), true);
  tree.updateInnerOccupancy();
  std::string world = read_text(kSource + "/problems/betty/two-sticks.yaml");
  const std::string boxes = kTwoSticksTable;
  ASSERT_NE(world.find(boxes), std::string::npos);
  for (const std::string name : {"table.bt", "table.ot"}) {
    write(name, name == "table.bt" ? bt_bytes(tree) : ot_bytes(tree));
    std::string w = world;
    w.replace(w.find(boxes), boxes.size(), "  octomap: " + name + "\n");
    const std::string err = (dir / "stderr.txt").string();
    const auto out = betty::testing::run_command("(" + plan_two_sticks() + " --quiet --plan-file " +
                                                 (dir / "plan").string() + " --world-plan " +
                                                 (dir / "plan.json").string() + " --world " +
                                                 write("w.yaml", w) + " 2>" + err + ")");
    EXPECT_EQ(out.code, 0) << name << out.output;
    EXPECT_EQ(read_text(err), "") << name;
  }
}

// The memory limit passed while a mesh is read is betty's out of memory (exit 22), not a broken
// world file.
TEST_F(Files, TheMemoryLimitWhileAMeshIsReadIsExit22) {
  std::string world = read_text(kSource + "/problems/betty/two-sticks.yaml");
  const std::string stick = "capsule: {radius: 0.004, length: 0.10}";
  ASSERT_NE(world.find(stick), std::string::npos);
  world.replace(world.find(stick), stick.size(), "mesh: {file: m.stl}");
  write("m.stl", binary_stl(200000));
  const auto out = betty::testing::run_command(plan_two_sticks() + " --memory-limit 120 --world " +
                                               write("w.yaml", world));
  EXPECT_EQ(out.code, 22) << out.output;
  EXPECT_NE(out.output.find("out of memory"), std::string::npos) << out.output;
}

// Sticks in rows on a table, n of them, none touching.
std::string many_sticks(int n) {
  std::string w =
      "environment:\n  resolution: 0.005\n  boxes:\n    - {min: [-2, -2, -0.02], max: [2, 2, "
      "0.0]}\nactor:\n  pose: {xyz: [0, 0, 0.3]}\n  region:\n    - {min: [-0.1, -0.1, 0.25], max: "
      "[0.1, 0.1, 0.35]}\nbodies:\n";
  for (int k = 0; k < n; ++k)
    w += "  b" + std::to_string(k) +
         ":\n    capsule: {radius: 0.004, length: 0.05}\n    pose: {xyz: [" +
         std::to_string(-1.5 + 0.075 * (k / 25)) + ", " + std::to_string(-1.5 + 0.1 * (k % 25)) +
         ", 0.0045]}\n";
  return w;
}

TEST_F(Files, AWorldBeyondItsBudgetIsRefusedWhereItIsPassed) {
  const WorldBudget budget;
  EXPECT_EQ(world_error(many_sticks(budget.bodies)), "");
  EXPECT_EQ(world_error(many_sticks(budget.bodies + 1)),
            "w.yaml:10:3: error: the world has 1001 bodies, more than a world's 1000");
  std::string big = std::string(kMinimal) + "notes: " + std::string(budget.file_bytes, 'x') + "\n";
  EXPECT_EQ(world_error(big), "w.yaml: error: the world file is " + std::to_string(big.size()) +
                                  " bytes, more than the 4194304 a world file may have (meshes "
                                  "and octomaps go in files of their own)");
  EXPECT_EQ(read_world_file(write("w.yaml", kMinimal)).bodies.size(), 1u);
  try {
    read_world_file(write("big.yaml", big));
    ADD_FAILURE() << "a world file over its budget was read";
  } catch (const WorldFileError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the 4194304 a world file may have"),
              std::string::npos);
  }
  // Four boxes, each under the voxels of a world, together over them.
  std::string boxes = "environment:\n  resolution: 0.005\n  boxes:\n";
  for (int k = 0; k < 4; ++k)
    boxes += "    - {min: [-4.45, -4.45, " + std::to_string(-9.0 - k) + "], max: [4.45, 4.45, " +
             std::to_string(-0.1 - k) + "]}\n";
  EXPECT_NE(world_error(boxes + kMinimal)
                .find("w.yaml:5:7: error: environment box 2 would bring the environment boxes to "),
            std::string::npos)
      << world_error(boxes + kMinimal);
  // A mesh file too large to read, and one with too many triangles.
  const std::string stick = "capsule: {radius: 0.004, length: 0.1}";
  std::string mesh_world = kMinimal;
  mesh_world.replace(mesh_world.find(stick), stick.size(), "mesh: {file: m.stl}");
  write("m.stl", std::string(budget.mesh_file_bytes + 1, ' '));
  const std::string mesh_path = (dir / "w.yaml").string();
  EXPECT_NE(world_error(mesh_world, mesh_path)
                .find(":7:18: error: mesh file " + (dir / "m.stl").string() +
                      " is 33554433 bytes, "
                      "more than the 33554432 a mesh file may have"),
            std::string::npos)
      << world_error(mesh_world, mesh_path);
  write("m.stl", binary_stl(static_cast<uint32_t>(budget.triangles) + 1));
  EXPECT_NE(world_error(mesh_world, mesh_path)
                .find("has 250001 triangles, which bring the world's meshes to 250001, more than "
                      "a world's 250000"),
            std::string::npos)
      << world_error(mesh_world, mesh_path);
  write("m.stl", "solid nothing\nendsolid nothing\n");
  EXPECT_NE(world_error(mesh_world, mesh_path).find("m.stl has no triangles"), std::string::npos);
  fs::remove(dir / "m.stl");
  fs::create_directories(dir / "m.stl");
  EXPECT_NE(world_error(mesh_world, mesh_path).find("m.stl is a directory"), std::string::npos);
}

// Many bodies: the pairs come from FCL's broadphase; the same collisions as pair by pair.
TEST(Collider, ManyBodiesFindTheSameCollisions) {
  const Scene scene = read_world_text(many_sticks(200), "w.yaml");
  const Collider collider(scene);
  EXPECT_TRUE(collider.collisions(scene, scene.initial).empty());
  WorldState s = scene.initial;
  const int a = scene.body_index("b7"), b = scene.body_index("b8"), c = scene.body_index("b150");
  s.bodies[b].X_WB.translation() = s.bodies[a].X_WB.translation() + Eigen::Vector3d(0.01, 0.004, 0);
  s.bodies[c].X_WB.translation().z() = -0.005;  // into the table
  std::vector<std::pair<std::string, std::string>> found;
  for (const Collision& k : collider.collisions(scene, s))
    found.emplace_back(collider.name(k.a, scene), collider.name(k.b, scene));
  std::sort(found.begin(), found.end());
  const std::vector<std::pair<std::string, std::string>> expected = {{"b7", "b8"},
                                                                     {"the environment", "b150"}};
  EXPECT_EQ(found, expected);
  // Only those with a moved piece.
  const std::vector<Piece> moved = {Piece::of_body(s, c)};
  const auto some = collider.collisions(scene, s, &moved);
  ASSERT_EQ(some.size(), 1u);
  EXPECT_EQ(collider.name(some[0].b, scene), "b150");
}

// The world fuzzer's dictionary holds every key of the schema, so that a new key is fuzzed too.
TEST(WorldFuzz, TheDictionaryHoldsEveryKeyOfTheSchema) {
  const std::string dict = read_text(kSource + "/tests/fuzz/world.dict");
  ASSERT_FALSE(dict.empty());
  for (const WorldKey& k : world_schema())
    EXPECT_NE(dict.find("\"" + std::string(k.key) + ":\""), std::string::npos) << k.key;
}

}  // namespace
