// The world file of a table (top at z = 0.1) on a floor (top at z = 0), a crow at its near edge,
// and `bodies` (YAML under `bodies:`): for the physics and replay tests.
#pragma once

#include <string>

namespace betty::testing {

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
