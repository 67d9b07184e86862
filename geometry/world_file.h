// Reading a world file (YAML; the format is documented in docs/geometry.md).
//
//   Scene scene = read_world_file("problems/betty/two-sticks.yaml", {"short-stick", "long-stick",
//                                 "meat", "betty"});
//
// Every error is a WorldFileError whose what() starts with file:line:column (1-based, from
// yaml-cpp's marks) and says what was expected: an unknown key, a wrong type or a value out of
// range, a missing or unreadable mesh or octomap file, a frame that does not exist, an actor
// outside its region, two things in collision in the initial world, a body that is no object of
// the problem, a world beyond its budget (below). `objects` are the names the bodies and the
// actor must be among (compared in lower case); empty: any names. A std::bad_alloc (betty's
// --memory-limit) passes through as it is.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/scene.h"

namespace betty::geometry {

class WorldFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What one world may hold, so that reading it takes memory and time in proportion to what it
// says (docs/geometry.md, "Budgets"). Passing one is a WorldFileError at the place it is passed.
struct WorldBudget {
  uint64_t file_bytes = 4ull << 20;  // the world file itself
  int bodies = 1000;
  double voxels = 2e7;                     // voxels on the surfaces of all environment boxes
  uint64_t mesh_file_bytes = 32ull << 20;  // each mesh file, before it is read
  uint64_t triangles = 250'000;            // of all meshes together
  uint64_t octomap_file_bytes = 512ull << 20;
  uint64_t octomap_nodes = 20'000'000;
};

Scene read_world_file(const std::string& path, const std::vector<std::string>& objects = {});
// The same from text in memory (`path` only names it in messages; relative mesh and octomap
// files are resolved against its folder).
Scene read_world_text(const std::string& text, const std::string& path,
                      const std::vector<std::string>& objects = {});

}  // namespace betty::geometry
