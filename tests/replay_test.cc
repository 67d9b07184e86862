// The replay (geometry/replay.h) against the real MuJoCo, no mocks: a plan whose steps are
// physical replays within millimetres; one that teleports a body, lets one go in mid-air or takes
// one where it is not is caught.
#include <gtest/gtest.h>

#include <string>

#include "geometry/collision.h"
#include "geometry/physics.h"
#include "geometry/replay.h"
#include "geometry/scene.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"
#include "tests/table_world.h"

namespace {

using namespace betty::geometry;

using betty::testing::table_world;

struct World : betty::testing::TableWorld {
  using TableWorld::TableWorld;
  ReplayReport replay(const std::vector<std::vector<WorldState>>& worlds) const {
    std::vector<ReplayStep> replayed;
    for (size_t i = 0; i < worlds.size(); ++i)
      replayed.push_back({"(step " + std::to_string(i + 1) + ")", worlds[i]});
    return betty::geometry::replay(scene, steps.physics(), replayed);
  }
};

const char* kStick = R"(  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.17, 0, 0.104]}
  ball:
    sphere: {radius: 0.01}
    pose: {xyz: [0.25, 0.08, 0.11]}
)";

TEST(Replay, AGraspAndAReleaseAsPlannedHoldUp) {
  World w(table_world(kStick));
  const int stick = w.body("stick");
  const WorldState s0 = w.scene.initial;
  const std::vector<StepOutcome> taken = w.steps.grasp(s0, stick);
  ASSERT_FALSE(taken.empty());
  const WorldState s1 = taken.front().state;
  // Carried 3 cm to the side and 2 cm up, then let go: it falls onto the table.
  WorldState up = s1;
  Eigen::Isometry3d X = up.X_WA;
  X.translation() += Eigen::Vector3d(0, 0.03, 0.01);
  move_actor(up, X);
  const std::optional<StepOutcome> let_go = w.steps.release(up, stick);
  ASSERT_TRUE(let_go);
  const ReplayReport r = w.replay({{s0, s1}, {s1, up}, {up, let_go->state}});
  ASSERT_TRUE(r.complete) << r.failure;
  ASSERT_EQ(r.steps.size(), 3u);
  for (const ReplayedStep& s : r.steps) {
    EXPECT_LT(s.worst.mm, 5) << s.worst.body;
    EXPECT_LT(s.worst.deg, 5);
    EXPECT_TRUE(s.events.empty()) << s.events.front();
    EXPECT_TRUE(s.at_rest);
  }
  // In the grip after the first step, free and on the table after the last.
  EXPECT_EQ(r.steps[0].end.bodies[stick].holder, BodyState::kActor);
  EXPECT_EQ(r.steps[2].end.bodies[stick].holder, BodyState::kFree);
  EXPECT_NEAR(r.steps[2].end.bodies[stick].X_WB.translation().z(), 0.104, 0.002);
  EXPECT_TRUE(r.holds);
  EXPECT_GT(r.steps[2].engine_steps, 0);
}

TEST(Replay, ABodyThePlanMovesByItselfIsSeenWhereItStays) {
  World w(table_world(kStick));
  const int ball = w.body("ball");
  WorldState moved = w.scene.initial;
  moved.bodies[ball].X_WB.translation().y() -= 0.05;  // nothing touches it
  const ReplayReport r = w.replay({{w.scene.initial, moved}});
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.steps[0].worst.body, ball);
  EXPECT_NEAR(r.steps[0].worst.mm, 50, 2);
}

TEST(Replay, ABodyLetGoInMidAirFalls) {
  World w(table_world(kStick));
  const int stick = w.body("stick");
  WorldState held = w.scene.initial;
  held.bodies[stick].holder = BodyState::kActor;
  held.bodies[stick].X_WB.translation().z() += 0.05;
  WorldState floating = held;  // the plan says it stays where it was let go
  floating.bodies[stick].holder = BodyState::kFree;
  const ReplayReport r = w.replay({{held, floating}});
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.steps[0].worst.body, stick);
  EXPECT_NEAR(r.steps[0].worst.mm, 50, 3);
  EXPECT_NEAR(r.steps[0].end.bodies[stick].X_WB.translation().z(), 0.104, 0.002);
}

TEST(Replay, ATakeWhereTheBodyIsNotMisses) {
  World w(table_world(kStick));
  const int stick = w.body("stick");
  const std::vector<StepOutcome> taken = w.steps.grasp(w.scene.initial, stick);
  ASSERT_FALSE(taken.empty());
  // The plan takes the stick 3 cm above where it lies.
  WorldState high = taken.front().state;
  Eigen::Isometry3d X = high.X_WA;
  X.translation().z() += 0.03;
  move_actor(high, X);
  const ReplayReport r = w.replay({{w.scene.initial, high}});
  ASSERT_TRUE(r.complete);
  ASSERT_FALSE(r.steps[0].events.empty());
  EXPECT_NE(r.steps[0].events[0].find("'stick' is not taken"), std::string::npos)
      << r.steps[0].events[0];
  EXPECT_EQ(r.steps[0].end.bodies[stick].holder, BodyState::kFree);
  EXPECT_FALSE(r.holds);
  EXPECT_NEAR(r.steps[0].worst.mm, 30, 2);
}

// A ball hooked on the held stick's tip is dragged 4 cm along the table: welded to the tool (the
// default hold), it follows it and stays on the table.
TEST(Replay, ADraggedBodyFollowsTheTool) {
  World w(table_world(R"(  stick:
    capsule: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.17, 0, 0.104]}
  ball:
    sphere: {radius: 0.01}
    pose: {xyz: [0.24, 0, 0.11]}
)"));
  const int stick = w.body("stick"), ball = w.body("ball");
  WorldState s0 = w.scene.initial;
  s0.bodies[stick].holder = BodyState::kActor;
  s0.bodies[stick].X_WB.translation() = Eigen::Vector3d(0.186, 0, 0.124);  // its tip on the ball
  s0.bodies[ball].holder = stick;
  WorldState s1 = s0;
  Eigen::Isometry3d X = s1.X_WA;
  X.translation().x() -= 0.04;
  move_actor(s1, X);
  const ReplayReport r = w.replay({{s0, s1}});
  ASSERT_TRUE(r.complete) << r.failure;
  EXPECT_LT(r.steps[0].errors[ball].mm, 3);
  EXPECT_NEAR(r.steps[0].end.bodies[ball].X_WB.translation().x(), 0.20, 0.003);
  EXPECT_NEAR(r.steps[0].end.bodies[ball].X_WB.translation().z(), 0.11, 0.002);
}

TEST(Replay, ErrorsIgnoreTurnsThatLeaveAShapeAsItWas) {
  World w(table_world(kStick));
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a;
  b.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // A stick (capsule) turned about its own axis is where it was; a ball turned any way too.
  EXPECT_NEAR(body_error(w.scene, w.body("stick"), 0, a, b).deg, 0, 1e-6);
  EXPECT_NEAR(body_error(w.scene, w.body("ball"), 0, a, b).deg, 0, 1e-6);
  b.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(body_error(w.scene, w.body("stick"), 0, a, b).deg, 0.5 * 180 / M_PI, 1e-3);
}

}  // namespace
