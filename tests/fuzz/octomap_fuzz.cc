// libFuzzer target over the OctoMap file check (geometry/octomap_file.h): the first byte says .bt
// (even) or .ot (odd), the rest is the file. Bytes the check passes are read by OctoMap, and the
// tree has the node count the check found; never a crash, a hang or an exception.
#include <octomap/octomap.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "geometry/octomap_file.h"
#include "geometry/quiet_stderr.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  using namespace betty::geometry;
  const bool binary = data[0] % 2 == 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  OctomapLimits limits;
  limits.max_nodes = 1'000'000;
  uint64_t nodes = 0;
  if (!check_octomap_bytes(bytes, binary, limits, &nodes).empty()) return 0;
  std::istringstream in(bytes);
  std::unique_ptr<octomap::AbstractOcTree> read;
  {
    const QuietStderr quiet;
    if (binary) {
      auto tree = std::make_unique<octomap::OcTree>(0.1);
      if (tree->readBinary(in)) read = std::move(tree);
    } else {
      read.reset(octomap::AbstractOcTree::read(in));
    }
  }
  if (!read || read->size() != nodes) __builtin_trap();
  return 0;
}
