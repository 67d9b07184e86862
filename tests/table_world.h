// The world file of a table (top at z = 0.1) on a floor (top at z = 0), a crow at its near edge,
// and `bodies` (YAML under `bodies:`), and the world read from it: for the physics and replay
// tests.
#pragma once

#include <string>

#include "geometry/collision.h"
#include "geometry/scene.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"

namespace betty::testing {

// A world read from its text, with its collider and steps.
struct TableWorld {
  geometry::Scene scene;
  geometry::Collider collider;
  geometry::Steps steps;
  explicit TableWorld(const std::string& text)
      : scene(geometry::read_world_text(text, "w.yaml")), collider(scene), steps(scene, collider) {}
  int body(const std::string& name) const { return scene.body_index(name); }
  // The beak holding body `name` at X_WB (the head where it is), as if it had been taken.
  geometry::WorldState holding(const std::string& name, const Eigen::Isometry3d& X_WB) const {
    geometry::WorldState s = scene.initial;
    const int b = scene.body_index(name);
    s.bodies[b].holder = geometry::BodyState::kActor;
    s.bodies[b].X_WB = X_WB;
    return s;
  }
  const Eigen::Isometry3d& pose(const geometry::WorldState& s, const std::string& name) const {
    return s.bodies[scene.body_index(name)].X_WB;
  }
};

inline std::string table_world(const std::string& bodies,
                               const std::string& physics = "physics: {settle: true}\n") {
  return R"(environment:
  resolution: 0.005
  boxes:
    - {name: floor, min: [-0.5, -0.5, -0.02], max: [1.0, 0.5, 0.0]}
    - {name: table, min: [0.1, -0.2, 0.0], max: [0.5, 0.2, 0.1]}
actor:
  pose: {xyz: [0.05, 0, 0.15]}
  region:
    - {min: [0.0, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
)" + physics + "bodies:\n" +
         bodies;
}

}  // namespace betty::testing
