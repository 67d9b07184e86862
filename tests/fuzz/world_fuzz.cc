// libFuzzer target over the world-file reader: any bytes either read as a scene (whose initial
// world then encodes and decodes to the same bytes) or give a WorldFileError; never a crash, a
// hang or another exception. The input is read as a file in problems/betty (WORLD_FUZZ_PATH), so
// that the relative paths of the shipped worlds and of the seeds resolve: the arm's URDF, a mesh,
// OctoMap files (tests/fuzz/world-seeds, tests/fuzz/world.dict).
#include <cstddef>
#include <cstdint>
#include <string>

#include "geometry/collision.h"
#include "geometry/scene.h"
#include "geometry/world_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  using namespace betty::geometry;
  try {
    Scene scene = read_world_text(text, WORLD_FUZZ_PATH);
    std::string bytes = encode(scene, scene.initial);
    if (encode(scene, decode(scene, bytes)) != bytes) __builtin_trap();
  } catch (const WorldFileError&) {
  }
  return 0;
}
