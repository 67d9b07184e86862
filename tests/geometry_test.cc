// The geometric world against the real libraries: world files and their errors, FCL distances and
// overlaps against hand-computed cases, canonical world bytes, and the crow's steps (grasp,
// release, hook, unhook, bring) with properties checked by FCL calls independent of
// geometry/collision.cc.
#include <fcl/fcl.h>
#include <gtest/gtest.h>
#include <octomap/octomap.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "geometry/collision.h"
#include "geometry/motion.h"
#include "geometry/motion_pipeline.h"
#include "geometry/scene.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"
#include "geometry/world_schema.h"
#include "tests/fcl_check.h"

namespace {

using namespace betty::geometry;

const std::string kSource = BETTY_SOURCE_DIR;
const std::string kTwoSticks = kSource + "/problems/betty/two-sticks.yaml";

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The message of the WorldFileError that reading `text` throws, or "" if it reads.
std::string world_error(const std::string& text) {
  try {
    read_world_text(text, "w.yaml");
  } catch (const WorldFileError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(actor:
  pose: {xyz: [0, 0, 0.1]}
  region:
    - {min: [-0.1, -0.1, 0.05], max: [0.1, 0.1, 0.15]}
bodies:
  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.2, 0, 0.1]}
)";

TEST(WorldFile, ReadsTheTwoSticksWorld) {
  Scene s = read_world_file(kTwoSticks, {"base", "short-stick", "long-stick", "meat"});
  ASSERT_EQ(s.bodies.size(), 3u);
  EXPECT_EQ(s.bodies[0].name, "long-stick");  // bodies in name order
  EXPECT_EQ(s.actor.name, "base");
  ASSERT_TRUE(s.environment->tree);
  EXPECT_GT(s.environment->occupied_leaves, 1000u);
  // Default frames at the ends of the stick along x.
  int stick = s.body_index("short-stick");
  EXPECT_NEAR(s.bodies[stick].frame("handle").x(), -0.054, 1e-12);
  EXPECT_NEAR(s.bodies[stick].frame("tip").x(), 0.054, 1e-12);
}

TEST(WorldFile, ErrorsNameTheLineColumnAndWhatWasExpected) {
  EXPECT_EQ(world_error(kMinimal), "");
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kMinimal;
    size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  EXPECT_EQ(world_error(with("capsule:", "capsul:")),
            "w.yaml:7:5: error: unknown key 'capsul' in body 'stick' (expected one of: box, "
            "sphere, cylinder, capsule, mesh, pose, frames, bent, needs-hook, density, friction)");
  EXPECT_EQ(
      world_error(with("radius: 0.004", "radius: thin")),
      "w.yaml:7:23: error: body 'stick' capsule radius must be a number > 0, <= 100, not 'thin'; "
      "radius: the capsule's radius (m)");
  EXPECT_EQ(
      world_error(with("radius: 0.004", "radius: -1")),
      "w.yaml:7:23: error: body 'stick' capsule radius must be a number > 0, <= 100, not '-1'; "
      "radius: the capsule's radius (m)");
  EXPECT_EQ(world_error(with("xyz: [0.2, 0, 0.1]", "xyz: [0.2, 0]")),
            "w.yaml:8:17: error: body 'stick' pose xyz must be a list of three numbers; xyz: the "
            "position (m)");
  EXPECT_EQ(world_error(with("xyz: [0, 0, 0.1]", "xyz: [0, 0, 0.3]")),
            "w.yaml:2:9: error: the actor's head at (0, 0, 0.3) is outside its region");
  // The stick overlaps the head.
  EXPECT_NE(world_error(with("xyz: [0.2, 0, 0.1]", "xyz: [0.03, 0, 0.1]"))
                .find("w.yaml:8:11: error: crow's head and stick are in collision in the initial "
                      "world"),
            std::string::npos);
  EXPECT_NE(world_error(with("pose: {xyz: [0.2, 0, 0.1]}",
                             "pose: {xyz: [0.2, 0, 0.1]}\n    frames: {hook: [0, 1, 0]}"))
                .find("frame 'hook' at (0, 1, 0) lies far outside the body"),
            std::string::npos);
  EXPECT_NE(world_error("actor: [1, 2")
                .find("w.yaml:1:1: error: malformed YAML: end of sequence flow not found"),
            std::string::npos);
  EXPECT_NE(world_error(with("bodies:", "environment: {octomap: missing.bt}\nbodies:"))
                .find("octomap file missing.bt does not exist"),
            std::string::npos);
  try {
    read_world_text(kMinimal, "w.yaml", {"crow", "other"});
    ADD_FAILURE() << "a body that is no object was accepted";
  } catch (const WorldFileError& e) {
    EXPECT_STREQ(e.what(), "w.yaml:6:3: error: body 'stick' is not an object of the problem");
  }
  EXPECT_NE(world_error("").find("the world file is empty"), std::string::npos);
}

// A capsule's or a sphere's overlap with the environment is exact where its axis stays outside
// the voxels (the independent check: a ternary search per leaf), and never less where it enters
// one (an axis move that clears the voxel grown by the radius).
TEST(Collider, CapsuleAndSphereDepthsInTheEnvironmentAreExact) {
  const std::string text = R"(environment:
  resolution: 0.005
  boxes:
    - {min: [0, 0, 0], max: [0.1, 0.1, 0.02]}
    - {min: [0.04, 0.04, 0.02], max: [0.06, 0.06, 0.04]}
actor:
  pose: {xyz: [0.05, 0.05, 0.2]}
  region:
    - {min: [0, 0, 0.15], max: [0.1, 0.1, 0.25]}
bodies:
  stick:
    capsule: {radius: 0.004, length: 0.03}
    pose: {xyz: [0.05, 0.05, 0.1]}
  ball:
    sphere: {radius: 0.006}
    pose: {xyz: [0.02, 0.02, 0.1]}
)";
  const Scene s = read_world_text(text, "w.yaml");
  const Collider c(s);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> at(0.0, 0.1), height(0.012, 0.05), angle(-3.2, 3.2);
  int outside = 0, inside = 0;
  for (int i = 0; i < 400; ++i) {
    for (int b = 0; b < 2; ++b) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = Eigen::Vector3d(at(rng), at(rng), height(rng));
      X.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(angle(rng) / 3, Eigen::Vector3d::UnitY()))
                       .toRotationMatrix();
      const Shape& shape = s.bodies[b].shape;
      Eigen::Vector3d p = X.translation(), q = p;
      double r = 0;
      if (auto* cap = std::get_if<Capsule>(&shape)) {
        p = X * Eigen::Vector3d(-cap->length / 2, 0, 0);
        q = X * Eigen::Vector3d(cap->length / 2, 0, 0);
        r = cap->radius;
      } else {
        r = std::get<Sphere>(shape).radius;
      }
      const double expected = swept_ball_into_tree(*s.environment->tree, p, q, r);
      const std::optional<Overlap> o = c.overlap(Piece::of_body(b), X, Piece::environment(),
                                                 Eigen::Isometry3d::Identity(), false);
      const double depth = o ? o->depth : 0;
      if (expected < r - 1e-9) {
        // The axis outside every voxel: r less its distance, exactly.
        EXPECT_NEAR(depth, expected, 1e-6) << i;
        if (expected > 0) {
          ++outside;
          EXPECT_NEAR(o->normal.norm(), 1, 1e-9) << i;
        }
      } else {
        EXPECT_GE(depth, expected - 1e-6) << i;
        ++inside;
      }
    }
  }
  EXPECT_GT(outside, 50);
  EXPECT_GT(inside, 50);
}

// A ball whose handle the file does not give is taken from the side the crow can reach: behind
// the crow, its default handle (the -x side) is out of beak reach, its near side is not.
TEST(Steps, ARoundBodyBehindTheCrowIsTakenFromTheNearSide) {
  const std::string text = R"(environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [-0.3, -0.3, 0.055], max: [0.5, 0.3, 0.105]}
actor:
  pose: {xyz: [0.07, 0, 0.15]}
  region:
    - {min: [0, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
bodies:
  food:
    sphere: {radius: 0.01}
    pose: {xyz: [-0.055, 0, 0.116]}
  marked:
    sphere: {radius: 0.01}
    pose: {xyz: [-0.055, 0.1, 0.116]}
    frames: {handle: [-0.01, 0, 0]}
)";
  const Scene scene = read_world_text(text, "w.yaml");
  const Collider collider(scene);
  const Steps steps(scene, collider);
  const int food = scene.body_index("food"), marked = scene.body_index("marked");
  EXPECT_TRUE(scene.bodies[food].round);
  EXPECT_FALSE(scene.bodies[marked].round);  // its handle is given: taken there only
  // The default handle lies 6.5 cm behind the region, beyond the beak's 6 cm.
  EXPECT_GT(-(scene.initial.bodies[food].X_WB * scene.bodies[food].frame("handle")).x(), 0.062);
  const auto taken = steps.grasp(scene.initial, food);
  ASSERT_FALSE(taken.empty());
  for (const StepOutcome& o : taken) {
    const WorldState& w = o.state;
    // The beak tip on the ball's surface, on its near (+x) half, and the ball held there.
    const Eigen::Vector3d tip = w.X_WA * scene.actor.grasp_point_A();
    const Eigen::Vector3d c = w.bodies[food].X_WB.translation();
    EXPECT_NEAR((tip - c).norm(), 0.01, scene.tolerances.contact);
    EXPECT_EQ(w.bodies[food].holder, BodyState::kActor);
    EXPECT_LE(deepest_overlap(scene, w), scene.tolerances.contact);
    EXPECT_TRUE(steps.reachable(scene.initial, food));
  }
  EXPECT_TRUE(steps.grasp(scene.initial, marked).empty());
  EXPECT_FALSE(steps.reachable(scene.initial, marked));
}

// Voxelised boxes give the tree that inserting their voxels one by one gives (octomap's
// updateNode per voxel centre, overlaps counted twice), pruned: the same bytes.
TEST(WorldFile, VoxelisedBoxesAreTheTreeOfTheirVoxels) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(-0.3, 0.3), size(0.004, 0.2);
  for (int round = 0; round < 6; ++round) {
    std::string world = "environment:\n  resolution: 0.01\n  boxes:\n";
    octomap::OcTree expected(0.01);
    for (int b = 0; b < 5; ++b) {
      double lo[3], hi[3];
      for (int i = 0; i < 3; ++i) {
        lo[i] = at(rng);
        hi[i] = lo[i] + std::max(0.012, size(rng));
      }
      char line[200];
      std::snprintf(line, sizeof line, "    - {min: [%.4f, %.4f, %.4f], max: [%.4f, %.4f, %.4f]}\n",
                    lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
      world += line;
      // Read back as written, then every voxel centre inside, one update each.
      double l[3], h[3];
      std::sscanf(line, "    - {min: [%lf, %lf, %lf], max: [%lf, %lf, %lf]}", &l[0], &l[1], &l[2],
                  &h[0], &h[1], &h[2]);
      int k0[3], k1[3];
      for (int i = 0; i < 3; ++i) {
        k0[i] = static_cast<int>(std::ceil(l[i] / 0.01 - 0.5));
        k1[i] = static_cast<int>(std::floor(h[i] / 0.01 - 0.5));
      }
      for (int x = k0[0]; x <= k1[0]; ++x)
        for (int y = k0[1]; y <= k1[1]; ++y)
          for (int z = k0[2]; z <= k1[2]; ++z)
            expected.updateNode(
                octomap::point3d((x + 0.5) * 0.01, (y + 0.5) * 0.01, (z + 0.5) * 0.01), true, true);
    }
    expected.updateInnerOccupancy();
    expected.prune();
    world +=
        "actor:\n  pose: {xyz: [0, 0, 2]}\n  region:\n    - {min: [-0.1, -0.1, 1.9], max: [0.1, "
        "0.1, 2.1]}\n";
    const Scene s = read_world_text(world, "w.yaml");
    std::ostringstream a, b;
    s.environment->tree->writeBinaryConst(a);
    expected.writeBinaryConst(b);
    EXPECT_EQ(a.str(), b.str()) << world;
    EXPECT_EQ(s.environment->tree->size(), expected.size());
  }
  // A box beyond the octree's keys is an error, never dropped.
  EXPECT_NE(world_error("environment:\n  resolution: 0.005\n  boxes:\n    - {min: [200, 0, 0], "
                        "max: [201, 1, 1]}\n" +
                        std::string(kMinimal))
                .find("reaches beyond what the octree can hold"),
            std::string::npos);
}

// The table of keys in docs/geometry.md is the reader's schema.
TEST(WorldSchema, TheDocsTableIsTheSchema) {
  const std::string docs = read_file(kSource + "/docs/geometry.md");
  const std::string begin = "<!-- world-keys begin -->\n", end = "<!-- world-keys end -->";
  const size_t a = docs.find(begin), b = docs.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(docs.substr(a + begin.size(), b - a - begin.size()), world_schema_markdown())
      << "docs/geometry.md's table of keys differs from geometry/world_schema.cc; the schema's "
         "table is:\n"
      << world_schema_markdown();
}

// Every section a key names exists, every default is a value its key accepts, and the reader
// applies the defaults (those of the structs it fills, too).
TEST(WorldSchema, SectionsExistAndDefaultsAreValuesTheReaderApplies) {
  for (const WorldKey& k : world_schema()) {
    const std::string of = k.of;
    if ((k.value == WorldValue::kMap || k.value == WorldValue::kList ||
         k.value == WorldValue::kNames) &&
        of != "number" && of != "point")
      EXPECT_FALSE(world_section(of).empty()) << k.section << " " << k.key << " names " << of;
    EXPECT_FALSE(k.required && *k.fallback) << k.key << ": required and a default";
    EXPECT_NE(std::string(k.help), "") << k.key;
    if ((k.value == WorldValue::kNumber || k.value == WorldValue::kInteger) && *k.fallback) {
      const double v = std::stod(k.fallback);
      EXPECT_TRUE(k.lo_open ? v > k.lo : v >= k.lo) << k.key;
      EXPECT_LE(v, k.hi) << k.key;
    }
  }
  EXPECT_EQ(find_world_key("tolerances", "nope"), nullptr);
  const Scene s = read_world_text(kMinimal, "w.yaml");
  auto fallback = [](const char* section, const char* key) {
    return std::stod(find_world_key(section, key)->fallback);
  };
  EXPECT_EQ(s.tolerances.contact, fallback("tolerances", "contact"));
  EXPECT_EQ(s.tolerances.position_quantum, fallback("tolerances", "position-quantum"));
  EXPECT_EQ(s.tolerances.angle_quantum, fallback("tolerances", "angle-quantum"));
  EXPECT_EQ(s.refine.max_outcomes, fallback("world", "outcomes"));
  EXPECT_EQ(s.refine.motion, find_world_key("world", "motion")->fallback);
  EXPECT_EQ(s.actor.name, find_world_key("actor", "name")->fallback);
  EXPECT_EQ(s.actor.head_radius, fallback("actor", "head-radius"));
  EXPECT_EQ(s.actor.beak_length, fallback("actor", "beak-length"));
  EXPECT_EQ(s.actor.beak_radius, fallback("actor", "beak-radius"));
  EXPECT_FALSE(s.bodies[0].needs_hook);
  // The structs' own defaults are the schema's (code that builds a Scene without a file).
  const Tolerances t;
  EXPECT_EQ(t.contact, s.tolerances.contact);
  EXPECT_EQ(t.position_quantum, s.tolerances.position_quantum);
  EXPECT_EQ(t.angle_quantum, s.tolerances.angle_quantum);
  const Crow c;
  EXPECT_EQ(c.head_radius, s.actor.head_radius);
  EXPECT_EQ(c.beak_length, s.actor.beak_length);
  EXPECT_EQ(c.beak_radius, s.actor.beak_radius);
  EXPECT_EQ(RefineOptions().max_outcomes, s.refine.max_outcomes);
}

// A range and a required key come from the table, with the key's help in the message.
TEST(WorldSchema, ErrorsQuoteTheKeysHelp) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kMinimal;
    return t.replace(t.find(from), from.size(), to);
  };
  EXPECT_EQ(world_error("outcomes: 33\n" + std::string(kMinimal)),
            "w.yaml:1:11: error: outcomes must be a whole number from 1 to 32, not '33'; outcomes: "
            "the distinct outcomes kept per step (geometric backtracking)");
  EXPECT_EQ(world_error("outcomes: 2.5\n" + std::string(kMinimal)).substr(0, 60),
            "w.yaml:1:11: error: outcomes must be a whole number from 1 t");
  EXPECT_EQ(world_error("tolerances: {angle-quantum: 0.02}\n" + std::string(kMinimal)),
            "w.yaml:1:29: error: tolerances angle-quantum must be a number >= 1e-08, <= 0.01, not "
            "'0.02'; angle-quantum: the step of quaternion components in the world bytes");
  EXPECT_EQ(world_error(with("    pose: {xyz: [0.2, 0, 0.1]}\n", "")),
            "w.yaml:7:5: error: body 'stick' needs 'pose': its initial pose");
  EXPECT_EQ(world_error("motion: fast\n" + std::string(kMinimal)),
            "w.yaml:1:9: error: motion must be plan, require or off, not 'fast'; motion: the "
            "geometry plugin's motion option where the command line gives none");
  EXPECT_NE(
      world_error(with("capsule: {radius: 0.004, length: 0.1}", "box: {size: [0.1, 0, 0.01]}"))
          .find("body 'stick' box size must be a list of three numbers, each > 0, <= 100, not '0'"),
      std::string::npos);
}

TEST(WorldBytes, EqualWorldsAreEqualBytesWhateverTheFileOrder) {
  std::string text = read_file(kTwoSticks);
  Scene a = read_world_text(text, "a.yaml");
  // The same bodies in another order.
  size_t bodies = text.find("bodies:\n");
  std::string head = text.substr(0, bodies + 8), rest = text.substr(bodies + 8);
  size_t meat = rest.find("  meat:");
  std::string reordered = head + rest.substr(meat) + rest.substr(0, meat);
  Scene b = read_world_text(reordered, "b.yaml");
  EXPECT_EQ(encode(a, a.initial), encode(b, b.initial));
  // Round trip.
  WorldState d = decode(a, encode(a, a.initial));
  EXPECT_EQ(encode(a, d), encode(a, a.initial));
  // q and -q are one rotation, one encoding.
  WorldState flipped = a.initial;
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  flipped.X_WA.linear() = q.toRotationMatrix();
  std::string e1 = encode(a, flipped);
  Eigen::Quaterniond minus(-q.w(), -q.x(), -q.y(), -q.z());
  flipped.X_WA.linear() = minus.toRotationMatrix();
  EXPECT_EQ(encode(a, flipped), e1);
  EXPECT_THROW(decode(a, "garbage"), std::invalid_argument);
}

// Distances by FCL directly, against hand-computed values.
TEST(Collider, SignedDistancesAgainstHandComputedCases) {
  Scene s = read_world_text(kMinimal, "w.yaml");
  Collider c(s);
  int stick = s.body_index("stick");
  // A capsule (radius 4 mm, segment 10 cm along x) and the head sphere (radius 2 cm).
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity(), X_WA = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.2, 0, 0);
  // Nearest capsule point: the segment end at x = 0.15, minus the radius; head surface at 0.02.
  Proximity d = c.proximity(Piece::head(), X_WA, Piece::of_body(stick), X_WB);
  EXPECT_NEAR(d.distance, 0.15 - 0.004 - 0.02, 1e-6);
  EXPECT_NEAR(d.normal.x(), -1, 1e-6);  // moving the head along -x separates it
  // Overlapping by 3 mm: an overlap of that depth, separated along -x.
  X_WB.translation() = Eigen::Vector3d(0.05 + 0.004 + 0.02 - 0.003, 0, 0);
  auto o = c.overlap(Piece::head(), X_WA, Piece::of_body(stick), X_WB, false);
  ASSERT_TRUE(o);
  EXPECT_NEAR(o->depth, 0.003, 1e-5);
  EXPECT_LT(o->normal.x(), -0.99);
  // Padded by half the contact tolerance, a gap of 0.2 mm overlaps by 0.3 mm.
  X_WB.translation().x() += 0.003 + 0.0002;
  EXPECT_FALSE(c.overlap(Piece::head(), X_WA, Piece::of_body(stick), X_WB, false));
  o = c.overlap(Piece::head(), X_WA, Piece::of_body(stick), X_WB, true);
  ASSERT_TRUE(o);
  EXPECT_NEAR(o->depth, 2 * c.padding() - 0.0002, 1e-5);
}

// Two 4 mm sticks crossing at right angles, their axes 5 mm apart: 3 mm deep exactly, pushed
// apart along the line between the axes, however they slide along each other (libccd's
// penetration search gave such pairs depths beyond the 8 mm their radii allow).
TEST(Collider, CrossingSticksOverlapAsDeepAsTheirAxesAllow) {
  const char* two = R"(actor:
  pose: {xyz: [0, 0, 0.3]}
  region:
    - {min: [-0.1, -0.1, 0.25], max: [0.1, 0.1, 0.35]}
bodies:
  a:
    capsule: {radius: 0.004, length: 0.2}
    pose: {xyz: [0, 0, 0]}
  b:
    capsule: {radius: 0.004, length: 0.2}
    pose: {xyz: [0, 0, 0.02], rpy: [0, 0, 1.5707963]}
)";
  Scene s = read_world_text(two, "two.yaml");
  Collider c(s);
  int a = s.body_index("a"), b = s.body_index("b");
  for (double slide : {-0.08, -0.03, 0.0, 0.05}) {
    SCOPED_TRACE(slide);
    Eigen::Isometry3d X_a = Eigen::Isometry3d::Identity(), X_b = Eigen::Isometry3d::Identity();
    X_a.translation() = Eigen::Vector3d(slide, 0, 0);
    X_b.linear() = Eigen::Matrix3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
    X_b.translation() = Eigen::Vector3d(0, 0.6 * slide, 0.005);
    auto o = c.overlap(Piece::of_body(a), X_a, Piece::of_body(b), X_b, false);
    ASSERT_TRUE(o);
    EXPECT_NEAR(o->depth, 0.003, 1e-9);
    EXPECT_NEAR(o->normal.z(), -1, 1e-9);  // a, below, separates downward
    EXPECT_NEAR(o->point.z(), 0.0025, 1e-9);
  }
}

TEST(Collider, BoxAgainstAnOctree) {
  const char* text = R"(environment:
  resolution: 0.01
  boxes:
    - {min: [0, 0, 0], max: [0.2, 0.2, 0.02]}
actor:
  pose: {xyz: [0.1, 0.1, 0.2]}
  region:
    - {min: [0, 0, 0.1], max: [0.2, 0.2, 0.3]}
bodies:
  block:
    box: {size: [0.02, 0.02, 0.02]}
    pose: {xyz: [0.1, 0.1, 0.05]}
)";
  Scene s = read_world_text(text, "w.yaml");
  Collider c(s);
  // Voxels with centres in the box: z centres 0.005 and 0.015, so the slab's top is z = 0.02.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.1, 0.05);
  Proximity d =
      c.proximity(Piece::of_body(0), X, Piece::environment(), Eigen::Isometry3d::Identity());
  EXPECT_NEAR(d.distance, 0.05 - 0.01 - 0.02, 1e-6);
  EXPECT_NEAR(d.normal.z(), 1, 1e-6);
  // Sunk 5 mm into the slab: an overlap pushing up.
  X.translation().z() = 0.02 + 0.01 - 0.005;
  auto o =
      c.overlap(Piece::of_body(0), X, Piece::environment(), Eigen::Isometry3d::Identity(), false);
  ASSERT_TRUE(o);
  EXPECT_NEAR(o->depth, 0.005, 1e-4);
  EXPECT_GT(o->normal.z(), 0.9);
}

struct TwoSticks : ::testing::Test {
  Scene scene = read_world_file(kTwoSticks);
  Collider collider{scene};
  Steps steps{scene, collider};
  int long_stick = scene.body_index("long-stick"), meat = scene.body_index("meat"),
      short_stick = scene.body_index("short-stick");
  void expect_clean(const WorldState& s, const std::string& what) {
    EXPECT_LE(deepest_overlap(scene, s), scene.tolerances.contact) << what;
    EXPECT_EQ(quantised(scene, s).bodies.size(), s.bodies.size());
    EXPECT_EQ(encode(scene, quantised(scene, s)), encode(scene, s)) << what << ": not quantised";
  }
};

TEST_F(TwoSticks, WhatTheBeakReachesAtTheStart) {
  EXPECT_TRUE(steps.reachable(scene.initial, short_stick));
  EXPECT_FALSE(steps.reachable(scene.initial, long_stick));
  EXPECT_FALSE(steps.reachable(scene.initial, meat));
  // reachable exactly when a grasp has an outcome (the beak is empty here).
  for (int b : {short_stick, long_stick, meat})
    EXPECT_EQ(steps.reachable(scene.initial, b), !steps.grasp(scene.initial, b).empty());
}

TEST_F(TwoSticks, AGraspedBodyMovesWithTheActorAndAReleasedOneStays) {
  auto grasped = steps.grasp(scene.initial, short_stick);
  ASSERT_FALSE(grasped.empty());
  for (const StepOutcome& o : grasped) {
    expect_clean(o.state, "grasp");
    EXPECT_EQ(o.state.bodies[short_stick].holder, BodyState::kActor);
    // The beak tip is at the handle, within the tolerance.
    Eigen::Vector3d tip = o.state.X_WA * scene.actor.grasp_point_A();
    Eigen::Vector3d handle =
        o.state.bodies[short_stick].X_WB * scene.bodies[short_stick].frame("handle");
    EXPECT_LE((tip - handle).norm(), scene.tolerances.contact);
    EXPECT_GT(o.motion, 0);
  }
  const WorldState& held = grasped[0].state;
  // Hook the long stick: the actor moves, the short stick with it, rigidly.
  auto hooked = steps.hook(held, long_stick, short_stick);
  ASSERT_FALSE(hooked.empty());
  const WorldState& h = hooked[0].state;
  expect_clean(h, "hook");
  Eigen::Isometry3d grip_before = held.X_WA.inverse() * held.bodies[short_stick].X_WB;
  Eigen::Isometry3d grip_after = h.X_WA.inverse() * h.bodies[short_stick].X_WB;
  EXPECT_LE((grip_before.translation() - grip_after.translation()).norm(), 5e-4);
  EXPECT_EQ(h.bodies[long_stick].holder, short_stick);
  EXPECT_TRUE(steps.touching(h, Piece::of_body(long_stick), Piece::of_body(short_stick)));
  // Bring the long stick in: it moves, and the empty beak could then take it.
  auto brought = steps.bring(h, long_stick);
  ASSERT_FALSE(brought.empty());
  WorldState b = brought[0].state;
  expect_clean(b, "bring");
  EXPECT_GT(
      (b.bodies[long_stick].X_WB.translation() - h.bodies[long_stick].X_WB.translation()).norm(),
      0.01);
  // Unhook and release: each comes to rest below where it was let go (it lies as it lay at the
  // start, turned about the vertical, then the physics lets it tip where it lands across
  // another stick), no higher than it was, and the beak can take the long stick then.
  auto unhooked = steps.unhook(b, long_stick, short_stick);
  ASSERT_TRUE(unhooked);
  expect_clean(unhooked->state, "unhook");
  auto came_to_rest = [&](const WorldState& before, const WorldState& after, int x) {
    SCOPED_TRACE(scene.bodies[x].name);
    Eigen::Vector3d p0 = before.bodies[x].X_WB.translation(),
                    p1 = after.bodies[x].X_WB.translation();
    EXPECT_LE((p1 - p0).head<2>().norm(), 0.01);
    EXPECT_LE(p1.z(), p0.z() + 2e-4);
    // Resting: on the table or on another body (within the contact tolerance and the
    // quantum), not in the air.
    Collider independent(scene);
    double gap = independent
                     .proximity(Piece::environment(), Eigen::Isometry3d::Identity(),
                                Piece::of_body(x), after.bodies[x].X_WB)
                     .distance;
    for (size_t o = 0; o < scene.bodies.size(); ++o) {
      if (static_cast<int>(o) == x || held_by_actor(after, static_cast<int>(o))) continue;
      gap = std::min(gap, independent
                              .proximity(Piece::of_body(static_cast<int>(o)), after.bodies[o].X_WB,
                                         Piece::of_body(x), after.bodies[x].X_WB)
                              .distance);
    }
    EXPECT_LE(gap, scene.tolerances.contact + 1e-3);
    // Lying about as at the start (leaning on another stick at most): its own z axis within
    // 15 degrees of where it was.
    Eigen::Vector3d up0 = scene.initial.bodies[x].X_WB.rotation().col(2);
    Eigen::Vector3d up1 = after.bodies[x].X_WB.rotation().col(2);
    EXPECT_GT(up0.dot(up1), std::cos(15 * M_PI / 180));
  };
  came_to_rest(b, unhooked->state, long_stick);
  auto released = steps.release(unhooked->state, short_stick);
  ASSERT_TRUE(released);
  expect_clean(released->state, "release");
  // Let go where the beak held it, or where it carried it first (it would not lie where held).
  came_to_rest(released->via ? *released->via : unhooked->state, released->state, short_stick);
  // reachable exactly when a grasp has an outcome, there too.
  EXPECT_EQ(steps.reachable(released->state, long_stick),
            !steps.grasp(released->state, long_stick).empty());
  // What a bring promises holds for every outcome: unhooked and with the tool let go (each
  // coming to rest, the tool perhaps on what it brought), the empty beak can take it.
  for (const StepOutcome& o : brought) {
    auto u = steps.unhook(o.state, long_stick, short_stick);
    ASSERT_TRUE(u);
    auto r = steps.release(u->state, short_stick);
    ASSERT_TRUE(r);
    EXPECT_TRUE(steps.reachable(r->state, long_stick));
  }
}

TEST_F(TwoSticks, LettingGoOverNothingHasNoOutcome) {
  auto grasped = steps.grasp(scene.initial, short_stick);
  ASSERT_FALSE(grasped.empty());
  // Turned to face away from the table: the stick in the beak hangs over the void (no floor in
  // this world), and would fall out of the world if let go.
  WorldState away = grasped[0].state;
  Eigen::Isometry3d X = away.X_WA;
  X.linear() = Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  X.translation() = Eigen::Vector3d(0.02, 0, 0.15);
  move_actor(away, X);
  ASSERT_LT((away.bodies[short_stick].X_WB * scene.bodies[short_stick].frame("tip")).x(), 0);
  EXPECT_FALSE(steps.release(away, short_stick));
  // Over the table it lies down.
  EXPECT_TRUE(steps.release(grasped[0].state, short_stick));
}

TEST_F(TwoSticks, TakingAStickTurnsItAlongTheBeakAndLettingGoLaysItDown) {
  auto grasped = steps.grasp(scene.initial, short_stick);
  ASSERT_FALSE(grasped.empty());
  const WorldState& g = grasped[0].state;
  // Held pointing ahead: its handle-to-tip direction along the heading, on the horizontal.
  const Body& stick = scene.bodies[short_stick];
  Eigen::Vector3d along =
      g.bodies[short_stick].X_WB.rotation() * (stick.frame("tip") - stick.frame("handle"));
  Eigen::Vector3d heading = g.X_WA.rotation() * Eigen::Vector3d::UnitX();
  along.z() = heading.z() = 0;
  EXPECT_GT(along.normalized().dot(heading.normalized()), 0.999);
  auto released = steps.release(g, short_stick);
  ASSERT_TRUE(released);
  expect_clean(released->state, "release");
  // The head is back at rest and the stick lies on the table where it was let go.
  EXPECT_LE((released->state.X_WA.translation() - scene.initial.X_WA.translation()).norm(), 2e-4);
  EXPECT_LE(released->state.bodies[short_stick].X_WB.translation().z(),
            g.bodies[short_stick].X_WB.translation().z() + 2e-4);
  // Taking it again from there and letting go gives back that world, up to a few quanta (the
  // heading of the new grip is a solver's result): no drift.
  auto again = steps.grasp(released->state, short_stick);
  ASSERT_FALSE(again.empty());
  auto released_again = steps.release(again[0].state, short_stick);
  ASSERT_TRUE(released_again);
  const Eigen::Isometry3d& a = released->state.bodies[short_stick].X_WB;
  const Eigen::Isometry3d& b = released_again->state.bodies[short_stick].X_WB;
  EXPECT_LE((a.translation() - b.translation()).norm(), 5e-4);
  EXPECT_LE(Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle(), 1e-3);
}

TEST_F(TwoSticks, TurnTurnsTheToolInTheBeakAboutItsHandle) {
  // Here the short stick, taken from the table, points 0.46 rad above the bill; turned along it
  // or below, it would go into the table from every place of the region: no outcome.
  auto grasped = steps.grasp(scene.initial, short_stick);
  ASSERT_FALSE(grasped.empty());
  EXPECT_TRUE(steps.turn(grasped[0].state, short_stick).empty());
  EXPECT_TRUE(steps.turn(scene.initial, short_stick).empty());  // not in the beak
  // With room above the table (the region 13 cm higher), the head rises and turns it.
  std::string text = read_file(kTwoSticks);
  const std::string region = "max: [0.14, 0.15, 0.17]";
  ASSERT_NE(text.find(region), std::string::npos);
  text.replace(text.find(region), region.size(), "max: [0.14, 0.15, 0.30]");
  const Scene tall = read_world_text(text, kTwoSticks);
  const Collider tall_collider{tall};
  const Steps tall_steps{tall, tall_collider};
  grasped = tall_steps.grasp(tall.initial, short_stick);
  ASSERT_FALSE(grasped.empty());
  const WorldState& held = grasped[0].state;
  const Body& body = tall.bodies[short_stick];
  auto direction_A = [&](const WorldState& w) {
    const Eigen::Isometry3d X_AB = w.X_WA.inverse() * w.bodies[short_stick].X_WB;
    return Eigen::Vector3d(
        (X_AB.rotation() * (body.frame("tip", 0) - body.frame("handle", 0))).normalized());
  };
  auto turned = tall_steps.turn(held, short_stick);
  ASSERT_FALSE(turned.empty());
  const Eigen::Vector3d before = direction_A(held);
  bool along_the_bill = false;
  for (const StepOutcome& t : turned) {
    const WorldState& w = t.state;
    EXPECT_EQ(w.bodies[short_stick].holder, BodyState::kActor);
    EXPECT_LE(deepest_overlap(tall, w), tall.tolerances.contact);
    // Still held by its handle, at the beak's tip; pointing along the bill or 0.5 rad off it in
    // the bill's vertical plane, and not where it pointed before.
    const Eigen::Vector3d handle = w.bodies[short_stick].X_WB * body.frame("handle", 0);
    EXPECT_LE((handle - w.X_WA * tall.actor.grasp_point_A()).norm(), 1e-3);
    const Eigen::Vector3d d = direction_A(w);
    EXPECT_NEAR(d.y(), 0.0, 1e-3);
    const double pitch = std::atan2(-d.z(), d.x());
    EXPECT_TRUE(std::abs(pitch) < 1e-3 || std::abs(std::abs(pitch) - 0.5) < 1e-3) << pitch;
    EXPECT_GT(std::acos(std::clamp(d.dot(before), -1.0, 1.0)), 0.05);
    EXPECT_GT(t.motion, 0.0);
    along_the_bill = along_the_bill || std::abs(pitch) < 1e-3;
    // Turned once more, never back to where it points now.
    for (const StepOutcome& again : tall_steps.turn(w, short_stick))
      EXPECT_GT(std::acos(std::clamp(direction_A(again.state).dot(d), -1.0, 1.0)), 0.05);
  }
  EXPECT_TRUE(along_the_bill);
}

TEST_F(TwoSticks, StepsThatCannotBeDoneHaveNoOutcome) {
  EXPECT_TRUE(steps.grasp(scene.initial, meat).empty());                    // out of reach
  EXPECT_TRUE(steps.hook(scene.initial, long_stick, short_stick).empty());  // nothing held
  EXPECT_FALSE(steps.release(scene.initial, short_stick));
  EXPECT_TRUE(steps.bring(scene.initial, long_stick).empty());
  auto grasped = steps.grasp(scene.initial, short_stick);
  ASSERT_FALSE(grasped.empty());
  EXPECT_TRUE(steps.grasp(grasped[0].state, long_stick).empty());        // the beak is full
  EXPECT_FALSE(steps.connectable(grasped[0].state, meat, short_stick));  // too short
  EXPECT_TRUE(steps.connectable(grasped[0].state, long_stick, short_stick));
}

}  // namespace

namespace betty::geometry {
namespace {

// Weir et al.'s wire: a tool that bends into a hook, and a bucket only a hook can take.
struct Weir : ::testing::Test {
  Scene scene = read_world_file(kSource + "/problems/betty/weir-2002.yaml");
  Collider collider{scene};
  Steps steps{scene, collider};
  int wire = scene.body_index("wire"), bucket = scene.body_index("bucket");
};

TEST_F(Weir, OnlyTheBentWireHooksTheBucket) {
  ASSERT_TRUE(scene.bodies[wire].bent);
  ASSERT_TRUE(scene.bodies[bucket].needs_hook);
  EXPECT_FALSE(steps.reachable(scene.initial, bucket));  // at the bottom of the tube
  auto grasped = steps.grasp(scene.initial, wire);
  ASSERT_FALSE(grasped.empty());
  const WorldState& held = grasped[0].state;
  EXPECT_TRUE(steps.hook(held, bucket, wire).empty());  // straight: no hook
  EXPECT_FALSE(steps.connectable(held, bucket, wire));
  EXPECT_FALSE(steps.bend(scene.initial, wire));  // not in the beak
  auto bent = steps.bend(held, wire);
  ASSERT_TRUE(bent);
  const WorldState& b = bent->state;
  EXPECT_EQ(b.bodies[wire].form, Body::kBent);
  EXPECT_LE(deepest_overlap(scene, b), scene.tolerances.contact);
  // The grip stays: the bent form's handle at the beak tip.
  Eigen::Vector3d handle = b.bodies[wire].X_WB * scene.bodies[wire].frame("handle", Body::kBent);
  EXPECT_LE((handle - b.X_WA * scene.actor.grasp_point_A()).norm(), scene.tolerances.contact);
  EXPECT_FALSE(steps.bend(b, wire));  // bent already
  // The form is part of the world: its bytes differ, and decode gives it back.
  EXPECT_NE(encode(scene, b), encode(scene, held));
  EXPECT_EQ(decode(scene, encode(scene, b)).bodies[wire].form, Body::kBent);
  EXPECT_NE(describe_json(scene, b).find("\"form\":\"bent\""), std::string::npos);
  // Bent, it reaches the bucket's handle and hooks it, from one of the grasps at least, as it is
  // gripped or turned in the grip (as the planner finds: not every grip points the hook where
  // the bore lets it in, and a grasp turns the wire by a quarter turn at most).
  bool hooked_once = false;
  for (const StepOutcome& g : grasped) {
    auto bg = steps.bend(g.state, wire);
    if (!bg) continue;
    std::vector<WorldState> grips{bg->state};
    for (const StepOutcome& t : steps.turn(bg->state, wire)) grips.push_back(t.state);
    for (const WorldState& w : grips) {
      bool c = steps.connectable(w, bucket, wire);
      auto hooked = steps.hook(w, bucket, wire);
      EXPECT_EQ(c, !hooked.empty());  // connectable exactly when hook has an outcome
      for (const StepOutcome& h : hooked) {
        EXPECT_LE(deepest_overlap(scene, h.state), scene.tolerances.contact);
        EXPECT_EQ(h.state.bodies[bucket].holder, wire);
      }
      hooked_once = hooked_once || !hooked.empty();
    }
  }
  EXPECT_TRUE(hooked_once);
  // The reach bound of a tool that bends holds for either form (bend is no influence).
  EXPECT_TRUE(steps.connectable_bound(scene.initial, bucket, wire));
}

TEST(WorldFile, BentFormsAndNeedsHookAreChecked) {
  const std::string base = read_file(kSource + "/problems/betty/weir-2002.yaml");
  auto error_of = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const std::string path =
        (std::filesystem::temp_directory_path() / "betty-weir-bad.yaml").string();
    std::ofstream(path) << text;
    try {
      read_world_file(path);
    } catch (const WorldFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      error_of("needs-hook: true", "needs-hook: maybe").find("needs-hook must be true or false"),
      std::string::npos);
  EXPECT_NE(
      error_of("      capsule: {radius: 0.0015, length: 0.072}\n",
               "      capsule: {radius: 0.0015, length: 0.072}\n      pose: {xyz: [0, 0, 0]}\n")
          .find("unknown key"),
      std::string::npos);
}

}  // namespace
}  // namespace betty::geometry

namespace betty::geometry {
namespace {

// Samples of the path every millimetre or so, each world checked by FCL directly (fcl_check.h);
// `exempt`, a body taken or let go in the step, is moved out of the way first (it touches the
// beak on purpose). The deepest overlap met.
double deepest_along(const Scene& scene, const WorldState& along,
                     const std::vector<Eigen::Isometry3d>& path, int exempt) {
  double worst = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    for (int j = 0; j <= 20; ++j) {
      double t = j / 20.0;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(path[i].rotation())
                       .slerp(t, Eigen::Quaterniond(path[i + 1].rotation()))
                       .toRotationMatrix();
      X.translation() = (1 - t) * path[i].translation() + t * path[i + 1].translation();
      WorldState w = along;
      move_actor(w, X);
      if (exempt >= 0) w.bodies[exempt].X_WB.translation() += Eigen::Vector3d(100, 0, 0);
      worst = std::max(worst, deepest_overlap(scene, w));
    }
  }
  return worst;
}

TEST_F(TwoSticks, TheMotionOfAGraspIsFreeOfCollisionAllTheWay) {
  auto grasped = steps.grasp(scene.initial, short_stick);
  ASSERT_FALSE(grasped.empty());
  MotionPlanner planner(scene, collider);
  Motion m = planner.plan(scene.initial, grasped[0].state);
  ASSERT_TRUE(m.found) << m.reason;
  ASSERT_GE(m.path.size(), 3u);
  EXPECT_EQ(m.worlds.size(), m.path.size());
  EXPECT_TRUE(m.path.front().isApprox(scene.initial.X_WA));
  EXPECT_TRUE(m.path.back().isApprox(grasped[0].state.X_WA));
  EXPECT_GT(m.checked, 0);
  EXPECT_TRUE(m.reason.empty());
  EXPECT_LE(deepest_along(scene, scene.initial, m.path, short_stick),
            2 * scene.tolerances.contact + 1e-4);
  // The beak against the stick it takes, on the way too: no deeper than where it takes it (and
  // the tolerance), only that final contact exempt from the bound of every other pair.
  {
    WorldState end = scene.initial;
    move_actor(end, m.path.back());
    const double at_end = deepest_overlap(scene, end);
    EXPECT_LE(at_end, scene.tolerances.contact + 1e-4);
    EXPECT_LE(deepest_along(scene, scene.initial, m.path, -1),
              std::max(2 * scene.tolerances.contact, at_end + scene.tolerances.contact) + 1e-4);
  }
  // Carrying the stick to where it hooks the long one: the stick moves with the head.
  auto hooked = steps.hook(grasped[0].state, long_stick, short_stick);
  ASSERT_FALSE(hooked.empty());
  Motion h = planner.plan(grasped[0].state, hooked[0].state);
  ASSERT_TRUE(h.found) << h.reason;
  EXPECT_LE(deepest_along(scene, grasped[0].state, h.path, long_stick),
            2 * scene.tolerances.contact + 1e-4);
  const WorldState& mid = h.worlds[h.worlds.size() / 2];
  Eigen::Isometry3d grip = mid.X_WA.inverse() * mid.bodies[short_stick].X_WB;
  Eigen::Isometry3d grip0 =
      grasped[0].state.X_WA.inverse() * grasped[0].state.bodies[short_stick].X_WB;
  EXPECT_LE((grip.translation() - grip0.translation()).norm(), 5e-4);
}

// A crow's head between two places with a wall between them: over it when the region lets the
// head rise above the wall, else no motion, and the reason names the wall.
std::string wall_world(double wall_top) {
  char text[1024];
  std::snprintf(text, sizeof text, R"(physics: {initial: keep}
environment:
  resolution: 0.01
  boxes:
    - {name: wall, min: [0.09, -0.3, 0.0], max: [0.11, 0.3, %.3f]}
actor:
  pose: {xyz: [0.0, 0, 0.15]}
  region:
    - {min: [-0.1, -0.1, 0.1], max: [0.3, 0.1, 0.4]}
bodies:
  ball:
    sphere: {radius: 0.01}
    pose: {xyz: [0.0, 0.3, 0.5]}
)",
                wall_top);
  return text;
}

// `w` with the head moved to p, its orientation kept.
WorldState head_at(const WorldState& w, const Eigen::Vector3d& p) {
  WorldState out = w;
  Eigen::Isometry3d X = w.X_WA;
  X.translation() = p;
  move_actor(out, X);
  return out;
}

// The wall world with its collider and motion planner.
struct Wall {
  explicit Wall(double top)
      : scene(read_world_text(wall_world(top), "wall.yaml")),
        collider(scene),
        planner(scene, collider) {}
  // The head across the wall from where it starts.
  WorldState across() const { return head_at(scene.initial, {0.2, 0, 0.15}); }
  Scene scene;
  Collider collider;
  MotionPlanner planner;
};

TEST(Motion, OverAWallOrNotAtAll) {
  for (double top : {0.25, 0.6}) {
    SCOPED_TRACE(top);
    Wall wall(top);
    const Scene& scene = wall.scene;
    const MotionPlanner& planner = wall.planner;
    const WorldState to = wall.across();
    Motion m = planner.plan(scene.initial, to);
    ASSERT_FALSE(m.blocks.empty());  // the straight path goes through the wall
    EXPECT_EQ(m.blocks[0].obstacle.kind, Piece::kEnvironment);
    EXPECT_GT(m.blocks[0].depth, 2 * scene.tolerances.contact);  // the first sample too deep
    if (top < 0.4) {
      ASSERT_TRUE(m.found) << m.reason;
      EXPECT_GT(m.attempts, 1);
      EXPECT_LE(deepest_along(scene, scene.initial, m.path, -1),
                2 * scene.tolerances.contact + 1e-4);
      double highest = 0;
      for (const Eigen::Isometry3d& p : m.path) highest = std::max(highest, p.translation().z());
      EXPECT_GT(highest, top + scene.actor.head_radius);
      EXPECT_FALSE(planner.separated(scene.initial, to));
    } else {
      EXPECT_FALSE(m.found);
      EXPECT_EQ(m.blocks.size(), static_cast<size_t>(m.attempts));
      EXPECT_NE(m.reason.find("passes through the environment"), std::string::npos) << m.reason;
      EXPECT_NE(m.reason.find("% of the way"), std::string::npos) << m.reason;
      // The wall parts the region: no path of the head alone, said without trying more paths.
      EXPECT_TRUE(planner.separated(scene.initial, to));
      EXPECT_EQ(m.attempts, 1);
      EXPECT_NE(m.reason.find("no collision-free motion can exist"), std::string::npos) << m.reason;
      // Where the head can get to from the start: the start's side of the wall only.
      double slack = 0;
      std::vector<Eigen::Vector3d> cells =
          planner.head_cells(scene.initial.X_WA.translation(), slack);
      ASSERT_FALSE(cells.empty());
      EXPECT_GT(slack, 0);
      for (const Eigen::Vector3d& c : cells) EXPECT_LT(c.x(), 0.2) << c.transpose();
    }
    // Separation is sound: wherever a motion is found between two head positions, they are not
    // separated (random positions on both sides of the wall, at several heights).
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(-0.1, 0.3), uy(-0.1, 0.1), uz(0.1, 0.4);
    int found = 0, apart = 0;
    for (int i = 0; i < 12; ++i) {
      const Eigen::Vector3d pa(ux(rng), uy(rng), uz(rng));
      const Eigen::Vector3d pb(ux(rng), uy(rng), uz(rng));
      const WorldState a = head_at(scene.initial, pa), b = head_at(scene.initial, pb);
      const bool parted = planner.separated(a, b);
      Motion ab = planner.plan(a, b);
      found += ab.found;
      apart += parted;
      if (ab.found) {
        EXPECT_FALSE(parted) << pa.transpose() << " to " << pb.transpose();
      }
    }
    EXPECT_GT(found, 0);
    if (top > 0.4) {
      EXPECT_GT(apart, 0);
    }
  }
}

// The separation grid (MotionPlanner::separated) rests on the head's depth in the environment
// changing no faster than its centre moves, which holds for exact depths: the head's overlap
// with the octree is, leaf by leaf, that of a sphere with a box, computed here by hand.
TEST(Motion, TheHeadsDepthInTheEnvironmentIsExactAsTheSeparationGridNeeds) {
  Wall wall(0.6);
  const Scene& scene = wall.scene;
  const Collider& collider = wall.collider;
  const double r = scene.actor.head_radius;
  const std::vector<Eigen::AlignedBox3d> leaves = scene.environment->occupied_boxes();
  ASSERT_FALSE(leaves.empty());
  auto exact = [&](const Eigen::Vector3d& c) {
    double deepest = -std::numeric_limits<double>::infinity();
    for (const Eigen::AlignedBox3d& b : leaves) {
      const double outside = b.exteriorDistance(c);
      double inside = 0;
      if (outside == 0) inside = std::min((c - b.min()).minCoeff(), (b.max() - c).minCoeff());
      deepest = std::max(deepest, r - outside + inside);
    }
    return deepest;
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.05, 0.15), uy(-0.05, 0.05), uz(0.1, 0.4);
  int overlapping = 0;
  for (int i = 0; i < 300; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
    const double want = exact(X.translation());
    std::optional<Overlap> o = collider.overlap(Piece::head(), X, Piece::environment(),
                                                Eigen::Isometry3d::Identity(), false);
    if (want > 1e-6) {
      ASSERT_TRUE(o) << X.translation().transpose() << " " << want;
      EXPECT_NEAR(o->depth, want, 1e-4) << X.translation().transpose();
      ++overlapping;
    } else if (want < -1e-6) {
      EXPECT_FALSE(o) << X.translation().transpose() << " " << o->depth;
    }
  }
  EXPECT_GT(overlapping, 50);
}

// A capsule that stays outside the environment's leaves meets their merged boxes
// (Environment::merged_boxes) in place of the leaves: its depth must be the radius less its
// distance to the nearest leaf, computed here leaf by leaf (the distance of points along its axis
// to each box), for a stick by a table and a step.
TEST(Collision, ACapsuleOutsideTheLeavesHasTheDepthOfTheNearestLeaf) {
  const Scene scene = read_world_text(R"(physics: {initial: keep}
environment:
  resolution: 0.01
  boxes:
    - {name: table, min: [-0.2, -0.2, 0.0], max: [0.2, 0.2, 0.05]}
    - {name: step, min: [0.0, -0.2, 0.05], max: [0.2, 0.0, 0.08]}
actor:
  pose: {xyz: [-0.3, 0, 0.3]}
  region:
    - {min: [-0.4, -0.1, 0.2], max: [-0.2, 0.1, 0.4]}
bodies:
  stick:
    capsule: {radius: 0.01, length: 0.16}
    pose: {xyz: [0, 0, 0.2]}
)",
                                      "step.yaml");
  const Collider collider(scene);
  const int stick = scene.body_index("stick");
  const std::vector<Eigen::AlignedBox3d> leaves = scene.environment->occupied_boxes();
  ASSERT_FALSE(leaves.empty());
  EXPECT_LT(scene.environment->merged_boxes().size(), leaves.size());
  const double r = 0.01, half = 0.08;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-0.25, 0.25), uz(0.04, 0.11), turn(-3.14, 3.14),
      tilt(-0.3, 0.3);
  int touching = 0, apart = 0;
  for (int i = 0; i < 200; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = (Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    X.translation() = Eigen::Vector3d(ux(rng), ux(rng), uz(rng));
    const Eigen::Vector3d a = X * Eigen::Vector3d(-half, 0, 0), b = X * Eigen::Vector3d(half, 0, 0);
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 400; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 400.0);
      for (const Eigen::AlignedBox3d& leaf : leaves)
        nearest = std::min(nearest, leaf.exteriorDistance(p));
    }
    if (nearest < 1e-4) continue;  // the axis enters a leaf: depths there are the leaves'
    const std::optional<Overlap> o = collider.overlap(
        Piece::of_body(stick), X, Piece::environment(), Eigen::Isometry3d::Identity(), false);
    const double want = r - nearest;
    if (want > 2e-4) {
      ASSERT_TRUE(o) << X.translation().transpose() << " " << want;
      EXPECT_NEAR(o->depth, want, 2e-4) << X.translation().transpose();
      ++touching;
    } else if (want < -2e-4) {
      EXPECT_FALSE(o) << X.translation().transpose() << " " << o->depth;
      ++apart;
    }
  }
  EXPECT_GT(touching, 30);
  EXPECT_GT(apart, 30);
}

// A motion not found is recognised in a step with the same inputs (a body far from every path
// tried moved), without planning; a body moved onto the path makes it another step.
TEST(Motion, AStepWithTheSameInputsIsRecognisedAndOneWithABodyInTheWayIsNot) {
  Wall wall(0.6);
  const Scene& scene = wall.scene;
  const MotionPlanner& planner = wall.planner;
  const WorldState to = wall.across();
  Motion failed = planner.plan(scene.initial, to);
  ASSERT_FALSE(failed.found);
  const int ball = scene.body_index("ball");
  ASSERT_GE(ball, 0);
  auto moved = [&](WorldState w, const Eigen::Vector3d& p) {
    w.bodies[ball].X_WB.translation() = p;
    return quantised(scene, w);
  };
  const std::vector<const Motion*> known = {&failed};
  // Far from every path tried: the same inputs, and indeed the same outcome.
  const Eigen::Vector3d far(-0.05, 0.09, 0.39);
  WorldState a = moved(scene.initial, far), b = moved(to, far);
  EXPECT_EQ(planner.recognise(known, a, b), Likeness::kSame);
  Motion again = planner.plan(a, b);
  EXPECT_FALSE(again.found);
  EXPECT_EQ(again.reason, failed.reason);
  // On the straight path: not the same inputs (shared ends: alike, worth planning).
  const Eigen::Vector3d on_path(0.1, 0.0, 0.15);
  WorldState c = moved(scene.initial, on_path), d = moved(to, on_path);
  EXPECT_EQ(planner.recognise(known, c, d), Likeness::kAlike);
  // Another start and end, elsewhere: unlike.
  const WorldState e = head_at(scene.initial, {-0.05, 0.05, 0.35});
  const WorldState f = head_at(to, {-0.05, -0.05, 0.35});
  EXPECT_EQ(planner.recognise(known, e, f), Likeness::kUnlike);
}

// A wall across the whole region but for a window near one side: the head can pass only
// through it, far off the straight line, and only the sampled try finds the way. With a ball in
// the window (the environment alone leaves the way open, so no proof), nothing passes: the
// sampled try spends its budget and says so, without calling it impossible.
std::string window_world(bool ball_in_window) {
  char text[1024];
  std::snprintf(text, sizeof text, R"(physics: {initial: keep}
environment:
  resolution: 0.01
  boxes:
    - {name: wall-low, min: [0.09, -0.3, 0.0], max: [0.11, 0.3, 0.20]}
    - {name: wall-high, min: [0.09, -0.3, 0.28], max: [0.11, 0.3, 0.5]}
    - {name: wall-left, min: [0.09, -0.3, 0.20], max: [0.11, -0.12, 0.28]}
    - {name: wall-right, min: [0.09, -0.04, 0.20], max: [0.11, 0.3, 0.28]}
actor:
  pose: {xyz: [0.0, 0.1, 0.15]}
  region:
    - {min: [-0.1, -0.2, 0.1], max: [0.3, 0.2, 0.45]}
bodies:
  ball:
    sphere: {radius: 0.03}
    pose: {xyz: [%s]}
)",
                ball_in_window ? "0.10, -0.08, 0.24" : "0.0, -0.15, 0.5");
  return text;
}

// The deepest overlap (FCL directly) on samples at most 1 mm and 0.005 rad apart along a path.
double deepest_densely(const Scene& scene, const WorldState& along,
                       const std::vector<Eigen::Isometry3d>& path) {
  double worst = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Quaterniond a(path[i].rotation()), b(path[i + 1].rotation());
    const double span = std::max((path[i + 1].translation() - path[i].translation()).norm() / 1e-3,
                                 a.angularDistance(b) / 0.005);
    const int n = std::max(1, static_cast<int>(std::ceil(span)));
    for (int j = 0; j <= n; ++j) {
      const double t = static_cast<double>(j) / n;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = a.slerp(t, b).toRotationMatrix();
      X.translation() = (1 - t) * path[i].translation() + t * path[i + 1].translation();
      WorldState w = along;
      move_actor(w, X);
      worst = std::max(worst, deepest_overlap(scene, w));
    }
  }
  return worst;
}

TEST(Motion, ADetourThroughAWindowIsFoundByTheSampledTryAlone) {
  const Scene scene = read_world_text(window_world(false), "window.yaml");
  const Collider collider(scene);
  const MotionPlanner planner(scene, collider);
  const WorldState to = head_at(scene.initial, {0.2, 0.1, 0.15});
  const Motion m = planner.plan(scene.initial, to);
  ASSERT_TRUE(m.found) << m.reason;
  ASSERT_FALSE(m.tries.empty());
  // Every try before it ran and was blocked; the sampled one found it (and no later one ran).
  EXPECT_EQ(m.tries.back().name, "sampled");
  EXPECT_TRUE(m.tries.back().found);
  EXPECT_GT(m.tries.back().first_length, 0);
  // Through the window: some pose of the path within it.
  bool through = false;
  for (const Eigen::Isometry3d& X : m.path) {
    const Eigen::Vector3d p = X.translation();
    through |= p.x() > 0.05 && p.x() < 0.15 && p.y() > -0.12 && p.y() < -0.04;
  }
  EXPECT_TRUE(through);
  // Clear by an independent check, sampled every millimetre.
  EXPECT_LE(deepest_densely(scene, scene.initial, m.path), 2 * scene.tolerances.contact + 1e-4);
  // The same step, the same path: in another planner too.
  const MotionPlanner again(scene, collider);
  const Motion n = again.plan(scene.initial, to);
  ASSERT_TRUE(n.found);
  ASSERT_EQ(n.path.size(), m.path.size());
  for (size_t i = 0; i < m.path.size(); ++i) EXPECT_TRUE(n.path[i].isApprox(m.path[i], 1e-12)) << i;
  for (size_t i = 0; i + 1 < m.tries.size(); ++i) EXPECT_FALSE(m.tries[i].found) << m.tries[i].name;
  // Without the sampled try, no motion: the optimised paths fail too.
  MotionOptions without;
  without.sampled = false;
  EXPECT_FALSE(MotionPlanner(scene, collider, without).plan(scene.initial, to).found);
}

// The head's straight way past a box's edge comes deepest between two samples of the dense check
// (2.02 mm at the closest approach, 1.91 mm at the nearest sample): the check looks between the
// samples where their depths leave less than half the step to the bound, and finds it.
TEST(Motion, TheDenseCheckFindsTheDeepestPointBetweenItsSamples) {
  const Scene scene = read_world_text(R"(physics: {initial: keep}
environment:
  resolution: 0.01
  boxes:
    - {name: block, min: [-0.1, -0.1, -0.1], max: [0.0, 0.1, 0.0]}
actor:
  pose: {xyz: [0.0, 0, 0.15], rpy: [0, -1.5707963, 0]}
  region:
    - {min: [-0.05, -0.1, -0.05], max: [0.1, 0.1, 0.2]}
bodies:
  ball:
    sphere: {radius: 0.01}
    pose: {xyz: [0.05, 0.09, 0.19]}
)",
                                      "edge.yaml");
  const Collider collider(scene);
  MotionOptions options;
  options.waypoints = 3;
  options.check_step = 0.01;
  options.sampled = false;
  const MotionPlanner planner(scene, collider, options);
  const double rho = scene.actor.head_radius - 0.00202;  // the closest approach to the edge
  const Eigen::Vector3d c = rho * Eigen::Vector3d(1, 0, 1).normalized(),
                        u = Eigen::Vector3d(1, 0, -1).normalized();
  const WorldState from = head_at(scene.initial, c - 0.009 * u),
                   to = head_at(scene.initial, c + 0.005 * u);
  // By FCL directly: deeper than the bound at the closest approach, not at the path's middle
  // waypoint (2 mm before it), where the check samples.
  WorldState mid = from;
  move_actor(mid, interpolate(from.X_WA, to.X_WA, 0.5));
  EXPECT_LT(deepest_overlap(scene, mid), 2 * scene.tolerances.contact);
  EXPECT_GT(deepest_densely(scene, from, {from.X_WA, to.X_WA}), 2 * scene.tolerances.contact);
  const Motion m = planner.plan(from, to);
  ASSERT_FALSE(m.blocks.empty());
  EXPECT_EQ(m.blocks[0].obstacle.kind, Piece::kEnvironment);  // the straight path, blocked
  EXPECT_GT(m.blocks[0].depth, 2 * scene.tolerances.contact);
  if (m.found) EXPECT_LE(deepest_densely(scene, from, m.path), 2 * scene.tolerances.contact + 1e-4);
}

TEST(Motion, AWayNoSamplerFindsEndsAtItsBudgetAsNotFoundNotAsImpossible) {
  const Scene scene = read_world_text(window_world(true), "window.yaml");
  const Collider collider(scene);
  MotionOptions options;
  options.sampled_samples = 1500;
  const MotionPlanner planner(scene, collider, options);
  const WorldState to = head_at(scene.initial, {0.2, 0.1, 0.15});
  EXPECT_FALSE(planner.separated(scene.initial, to));  // the environment leaves the window open
  const Motion m = planner.plan(scene.initial, to);
  EXPECT_FALSE(m.found);
  EXPECT_EQ(m.tries.size(), default_motion_tries(false).size());  // every try ran
  EXPECT_NE(m.reason.find("sampled (RRT-Connect), no path within its budget (1500 samples"),
            std::string::npos)
      << m.reason;
  EXPECT_NE(m.reason.find("which proves nothing"), std::string::npos);
  EXPECT_EQ(m.reason.find("can exist"), std::string::npos) << m.reason;
  // Its inputs are every pair of the step: a ball moved anywhere makes it another step.
  EXPECT_TRUE(m.inputs.all_pairs);
  EXPECT_EQ(planner.recognise({&m}, scene.initial, to), Likeness::kSame);
}
}  // namespace
}  // namespace betty::geometry
