// The physics (geometry/physics.h) against the real MuJoCo, no mocks: what is let go falls, tips
// and comes to rest where a simulation puts it, and the steps that let go use it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/collision.h"
#include "geometry/motion.h"
#include "geometry/physics.h"
#include "geometry/scene.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"
#include "tests/table_world.h"

namespace {

using namespace betty::geometry;

const std::string kSource = BETTY_SOURCE_DIR;

using betty::testing::table_world;

Eigen::Isometry3d at(double x, double y, double z, double yaw = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

using World = betty::testing::TableWorld;

TEST(Physics, AStickLetGoOnABallEndsOnTheTable) {
  // The ball lies on the table; the stick is let go across its top, exactly above its centre
  // (a balance no stick keeps).
  World w(table_world(R"(  ball:
    sphere: {radius: 0.02}
    pose: {xyz: [0.3, 0, 0.12]}
  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.3, 0.1, 0.1045]}
)"));
  const WorldState s = w.holding("stick", at(0.3, 0, 0.1445, 0.3));
  std::optional<StepOutcome> out = w.steps.release(s, w.scene.body_index("stick"));
  ASSERT_TRUE(out);
  const Eigen::Isometry3d& X = w.pose(out->state, "stick");
  // It lies with one end on the table and leans on the ball, or lies on the table beside it:
  // not on top of the ball.
  EXPECT_LT(X.translation().z(), 0.13) << X.translation().transpose();
  EXPECT_EQ(out->state.bodies[w.scene.body_index("stick")].holder, BodyState::kFree);
  EXPECT_GT(w.steps.stats().settles, 0u);
}


// A stick let go along x over the table's near edge (x = 0.1), its centre of mass `over` beyond
// the edge (negative: on the table).
struct OverTheEdge {
  std::optional<StepOutcome> out;
  Eigen::Isometry3d X;
};
// floor false: no floor; stuck: the head's region is the head's pose alone (it cannot carry the
// stick anywhere first).
std::string edge_world(bool floor, bool stuck) {
  std::string text = table_world(R"(  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.3, 0.1, 0.1045]}
)");
  if (!floor) text.replace(text.find("    - {name: floor"), text.find("    - {name: table") - text.find("    - {name: floor"), "");
  if (stuck) {
    const std::string region = "    - {min: [0.0, -0.15, 0.13], max: [0.14, 0.15, 0.17]}";
    text.replace(text.find(region), region.size(),
                 "    - {min: [0.05, 0, 0.15], max: [0.05, 0, 0.15]}");
  }
  return text;
}

OverTheEdge let_go_over_the_edge(double over, bool floor = true, bool stuck = false) {
  const std::string text = edge_world(floor, stuck);
  World w(text);
  const WorldState s = w.holding("stick", at(0.1 - over, -0.1, 0.12));
  OverTheEdge r;
  r.out = w.steps.release(s, w.scene.body_index("stick"));
  if (r.out) r.X = w.pose(r.out->state, "stick");
  return r;
}

TEST(Physics, AStickLetGoOverTheTablesEdgeStaysWhereItsCentreIsOverTheTable) {
  for (double over : {-0.03, -0.01, -0.003}) {
    const OverTheEdge r = let_go_over_the_edge(over);
    ASSERT_TRUE(r.out) << over;
    EXPECT_NEAR(r.X.translation().z(), 0.104, 3e-4) << over;
    EXPECT_NEAR(r.X.translation().x(), 0.1 - over, 1e-3) << over;
    EXPECT_NEAR(Eigen::AngleAxisd(r.X.rotation()).angle(), 0, 0.01) << over;
  }
}

// Lying there free, it tips off onto the floor (the engine alone); the beak lets it go on the
// table instead, carried or turned there first (a release lets go tidily where it can:
// Steps::tidy_release).
TEST(Physics, AStickLetGoOverTheTablesEdgeTipsOffWhereItsCentreIsBeyondIt) {
  for (double over : {0.003, 0.01, 0.03}) {
    World w(edge_world(true, false));
    const int stick = w.scene.body_index("stick");
    WorldState s = w.holding("stick", at(0.1 - over, -0.1, 0.12));
    s.bodies[stick].holder = BodyState::kFree;
    ASSERT_TRUE(lower_onto_support(w.scene, w.collider, s, stick));
    const Physics physics(w.scene);
    const std::optional<WorldState> rest = physics.settle(s, {stick});
    ASSERT_TRUE(rest) << over;
    const Eigen::Isometry3d& X = w.pose(*rest, "stick");
    // On the floor (z = 0), or leaning on the table's side with an end on the floor.
    EXPECT_LT(X.translation().z(), 0.06) << over << ": " << X.translation().transpose();
    EXPECT_LT(X.translation().x(), 0.1) << over;
    const OverTheEdge free = let_go_over_the_edge(over, true, false);
    ASSERT_TRUE(free.out) << over;
    EXPECT_GT(free.X.translation().x(), 0.1) << over << ": " << free.X.translation().transpose();
    EXPECT_NEAR(free.X.translation().z(), 0.104, 3e-4) << over;
  }
}

TEST(Physics, AStickThatWouldTipOffIntoNothingIsCarriedOntoTheTableFirst) {
  const OverTheEdge on = let_go_over_the_edge(-0.01, false);
  ASSERT_TRUE(on.out);
  // Over the table it is laid down straight below where it is held (the head lowered with it),
  // not carried.
  ASSERT_TRUE(on.out->via);
  const int stick = 0;
  EXPECT_EQ(on.out->via->bodies[stick].holder, BodyState::kActor);
  EXPECT_NEAR(on.out->via->bodies[stick].X_WB.translation().x(), 0.11, 1e-3);
  EXPECT_NEAR(on.out->via->bodies[stick].X_WB.translation().z(), 0.104, 5e-4);
  for (double over : {0.003, 0.01, 0.03}) {
    const OverTheEdge r = let_go_over_the_edge(over, false);
    ASSERT_TRUE(r.out) << over;
    // Carried along its heading (+x) until its centre is over the table, then let go: it lies
    // on the table, level.
    ASSERT_TRUE(r.out->via) << over;
    const int stick = 0;
    EXPECT_EQ(r.out->via->bodies[stick].holder, BodyState::kActor);
    EXPECT_GT(r.out->via->X_WA.translation().x(), 0.05) << over;
    EXPECT_GT(r.X.translation().x(), 0.1) << over << ": " << r.X.translation().transpose();
    EXPECT_NEAR(r.X.translation().z(), 0.104, 3e-4) << over;
    EXPECT_NEAR(Eigen::AngleAxisd(r.X.rotation()).angle(), 0, 0.01) << over;
  }
}

// The carry is part of the release's motion: to where it lets go with the stick, then empty.
TEST(Physics, TheMotionOfACarryingReleasePassesWhereItLetsGo) {
  World w(edge_world(false, false));
  const int stick = w.scene.body_index("stick");
  const WorldState s = w.holding("stick", at(0.09, -0.1, 0.12));
  const std::optional<StepOutcome> out = w.steps.release(s, stick);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->via);
  MotionPlanner planner(w.scene, w.collider);
  const Motion m = planner.plan(s, *out->via, out->state);
  ASSERT_TRUE(m.found) << m.reason;
  ASSERT_EQ(m.path.size(), m.worlds.size());
  size_t at_via = m.path.size();
  for (size_t i = 0; i < m.path.size(); ++i)
    if ((m.path[i].translation() - out->via->X_WA.translation()).norm() < 1e-9) at_via = i;
  ASSERT_LT(at_via, m.path.size() - 1);
  EXPECT_GT(at_via, 0u);
  EXPECT_EQ(m.worlds[at_via].bodies[stick].holder, BodyState::kActor);
  EXPECT_EQ(m.worlds.back().bodies[stick].holder, BodyState::kFree);
  EXPECT_GE(m.length, (out->via->X_WA.translation() - s.X_WA.translation()).norm());
  // Either part not found: the joined motion is not either, and says which part.
  WorldState blocked = *out->via;
  blocked.X_WA.translation().z() -= 0.2;  // the head inside the table
  const Motion none = planner.plan(s, blocked, out->state);
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.reason.find("carrying it to where it is let go"), std::string::npos) << none.reason;
}

// Where the head cannot move, it may still turn about the vertical where it is: the stick swings
// round onto the table. Where nothing is below within reach of any carry or turn, no outcome.
TEST(Physics, AStickThatTipsOffIntoNothingAndCannotBeCarriedHasNoOutcome) {
  EXPECT_TRUE(let_go_over_the_edge(-0.01, false, true).out);
  const OverTheEdge turned = let_go_over_the_edge(0.01, false, true);
  ASSERT_TRUE(turned.out);
  ASSERT_TRUE(turned.out->via);
  EXPECT_GT(turned.X.translation().x(), 0.1) << turned.X.translation().transpose();
  EXPECT_NEAR(turned.X.translation().z(), 0.104, 3e-4);
  // The table far beyond every reach (the stick lies on it at the start).
  World w(R"(environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [1.5, -0.2, 0.0], max: [1.9, 0.2, 0.1]}
actor:
  pose: {xyz: [0.05, 0, 0.15]}
  region:
    - {min: [0.0, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
physics: {settle: true}
bodies:
  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [1.7, 0.1, 0.1045]}
)");
  const WorldState s = w.holding("stick", at(0.09, -0.1, 0.12));
  EXPECT_FALSE(w.steps.release(s, w.scene.body_index("stick")));
}


// The engine's environment is the tree's occupied leaves, merged: every leaf inside one box,
// the same volume, fewer boxes.
TEST(Physics, TheEnvironmentIsTheTreesLeavesMergedIntoBoxes) {
  for (const char* floor : {"[-2, -2, -0.02], max: [2, 2, 0.0]", "[0.003, -0.2, 0.0], max: [0.5, 0.2, 0.1]"}) {
    const Scene scene = read_world_text(std::string("physics: {initial: keep}\nenvironment:\n  resolution: 0.005\n  boxes:\n    - {min: ") + floor + "}\n" + R"(actor:
  pose: {xyz: [0, 0, 0.3]}
  region:
    - {min: [-0.1, -0.1, 0.25], max: [0.1, 0.1, 0.35]}
)", "w.yaml");
    const Physics physics(scene);
    const std::vector<Eigen::AlignedBox3d>& boxes = physics.environment_boxes();
    const std::vector<Eigen::AlignedBox3d> leaves = scene.environment->occupied_boxes();
    double merged = 0, total = 0;
    for (const auto& b : boxes) merged += b.volume();
    for (const auto& l : leaves) {
      total += l.volume();
      bool inside = false;
      for (const auto& b : boxes) inside = inside || b.contains(l.center());
      ASSERT_TRUE(inside) << l.center().transpose();
    }
    EXPECT_NEAR(merged, total, 1e-9 * total);
    EXPECT_LT(boxes.size(), leaves.size());
  }
}


// The initial world: a body written in the air is settled first, with a warning that names its
// place, or refused, or kept, as the world file says; one written at rest is read as written.
TEST(Physics, ABodyNotAtRestInTheInitialWorldIsSettledWithAWarningOrRefused) {
  const std::string floating = R"(  ball:
    sphere: {radius: 0.02}
    pose: {xyz: [0.3, 0, 0.62]}
  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.3, 0.1, 0.1045]}
)";
  const Scene settled = read_world_text(table_world(floating, ""), "w.yaml");
  ASSERT_EQ(settled.warnings.size(), 1u);
  EXPECT_EQ(settled.warnings[0].rfind("w.yaml:13:11: warning: body 'ball' is not at rest in the "
                                      "initial world: it moves 5",
                                      0),
            0u)
      << settled.warnings[0];
  const Eigen::Vector3d ball = settled.initial.bodies[settled.body_index("ball")].X_WB.translation();
  EXPECT_NEAR(ball.z(), 0.12, 3e-4);
  EXPECT_NEAR(ball.head<2>().norm(), 0.3, 0.01);
  // The stick lay on the table as written: its pose is the file's.
  const Eigen::Vector3d stick =
      settled.initial.bodies[settled.body_index("stick")].X_WB.translation();
  EXPECT_LT((stick - Eigen::Vector3d(0.3, 0.1, 0.1045)).norm(), 1e-9);

  try {
    read_world_text(table_world(floating, "physics: {initial: refuse}\n"), "w.yaml");
    ADD_FAILURE() << "a world not at rest was read with initial: refuse";
  } catch (const WorldFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("w.yaml:14:11: error: body 'ball' is not at rest", 0),
              0u)
        << e.what();
  }
  const Scene kept = read_world_text(table_world(floating, "physics: {initial: keep}\n"), "w.yaml");
  EXPECT_TRUE(kept.warnings.empty());
  EXPECT_NEAR(kept.initial.bodies[kept.body_index("ball")].X_WB.translation().z(), 0.62, 1e-9);
}

TEST(Physics, AnInitialStickOverTheEdgeTipsOntoTheFloorAndOneOverNothingIsRefused) {
  const std::string over = R"(  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.08, -0.1, 0.1045]}
)";
  const Scene tipped = read_world_text(table_world(over, ""), "w.yaml");
  ASSERT_EQ(tipped.warnings.size(), 1u);
  EXPECT_LT(tipped.initial.bodies[0].X_WB.translation().z(), 0.06);
  std::string text = table_world(over, "");
  text.replace(text.find("    - {name: floor"),
               text.find("    - {name: table") - text.find("    - {name: floor"), "");
  try {
    read_world_text(text, "w.yaml");
    ADD_FAILURE() << "a stick that falls into nothing was read";
  } catch (const WorldFileError& e) {
    EXPECT_NE(std::string(e.what()).find("'stick' falls out of the world"), std::string::npos)
        << e.what();
  }
}


// A mesh collides as its convex hull and weighs as its box half full: a 2 cm cube given as a mesh
// and written 5 cm above the table comes to rest on it, level, where it was written; also where
// the cube lies off its body frame's origin (MuJoCo moves a mesh to its centre of mass: the body
// must not move with it).
TEST(Physics, AMeshCubeInTheAirComesToRestOnTheTable) {
  for (double off : {0.0, 0.02}) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("betty-physics-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    {
      std::ofstream obj(dir / "cube.obj");
      for (int k = 0; k < 8; ++k)
        obj << "v " << off + (k & 1 ? 0.01 : -0.01) << " " << (k & 2 ? 0.01 : -0.01) << " "
            << (k & 4 ? 0.01 : -0.01) << "\n";
      // Faces of the cube (1-based, outward).
      obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    }
    const Scene scene = read_world_text(table_world(R"(  cube:
    mesh: {file: cube.obj}
    pose: {xyz: [0.3, 0, 0.16]}
    frames: {handle: [0, 0, 0], tip: [0.01, 0, 0], hook: [0, 0, 0.01]}
)", ""),
                                        (dir / "w.yaml").string());
    std::filesystem::remove_all(dir);
    ASSERT_EQ(scene.warnings.size(), 1u) << off;
    const Eigen::Isometry3d& X = scene.initial.bodies[0].X_WB;
    EXPECT_NEAR(X.translation().z(), 0.11, 5e-4) << off << ": " << X.translation().transpose();
    EXPECT_NEAR(X.translation().x(), 0.3, 1e-3) << off;
    EXPECT_NEAR(X.translation().y(), 0, 1e-3) << off;
    EXPECT_NEAR(Eigen::AngleAxisd(X.rotation()).angle(), 0, 0.01) << off;
  }
}

}  // namespace

// A drag keeps what it drags on the table: a box and a ball raked in with a stick end the
// bring within 1 mm of the height they lay at, level as they lay.
TEST(Physics, ADraggedBoxAndBallStayOnTheTable) {
  std::ifstream in(kSource + "/problems/betty/one-stick.yaml");
  std::stringstream text;
  text << in.rdbuf();
  for (const std::string shape : {"box", "ball"}) {
    SCOPED_TRACE(shape);
    std::string world = text.str();
    if (shape == "box") {
      const std::string ball = "    sphere: {radius: 0.01}\n    pose: {xyz: [0.25, 0.09, 0.1155]}";
      ASSERT_NE(world.find(ball), std::string::npos);
      world.replace(world.find(ball), ball.size(),
                    "    box: {size: [0.02, 0.02, 0.02]}\n    pose: {xyz: [0.25, 0.09, 0.1155]}");
    }
    const Scene scene = read_world_text(world, "one-stick.yaml");
    ASSERT_TRUE(scene.physics.settle);
    const Collider collider(scene);
    const Steps steps(scene, collider);
    const int stick = scene.body_index("short-stick"), meat = scene.body_index("meat");
    const std::vector<StepOutcome> held = steps.grasp(scene.initial, stick);
    ASSERT_FALSE(held.empty());
    const std::vector<StepOutcome> hooked = steps.hook(held[0].state, meat, stick);
    ASSERT_FALSE(hooked.empty());
    const std::vector<StepOutcome> brought = steps.bring(hooked[0].state, meat);
    ASSERT_FALSE(brought.empty());
    const Eigen::Isometry3d& X0 = scene.initial.bodies[meat].X_WB;
    for (const StepOutcome& o : brought) {
      const Eigen::Isometry3d& X = o.state.bodies[meat].X_WB;
      EXPECT_GT((X.translation() - X0.translation()).head<2>().norm(), 0.02);  // it was dragged
      EXPECT_NEAR(X.translation().z(), X0.translation().z(), 1e-3);
      EXPECT_GT(X.rotation().col(2).dot(X0.rotation().col(2)), std::cos(M_PI / 180));
      EXPECT_EQ(o.state.bodies[meat].holder, stick);
    }
  }
}
