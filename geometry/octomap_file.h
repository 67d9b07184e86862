// OctoMap files (.bt, the binary occupancy format; .ot, the full format) read only after their
// bytes have been checked: OctoMap's own readers trust the file, recurse once per tree level the
// file claims (a few hundred kilobytes of 0xFF bytes in a .bt overflow the stack) and take
// garbage for a tree. The check walks the file's node stream without recursion and refuses what
// OctoMap could not have written: a header without its keys, a tree type other than OcTree, a
// resolution that is not a positive finite length, a tree deeper than OctoMap's 16 levels, a
// stream that ends early or goes on after the tree, a node count other than the header's, a
// non-finite log-odds value, more nodes than `max_nodes`.
//
//   std::string why;
//   std::shared_ptr<octomap::OcTree> tree = read_octomap_file(path, limits, &why);
//   if (!tree) fail(why);
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace octomap {
class OcTree;
}

namespace betty::geometry {

struct OctomapLimits {
  uint64_t max_bytes = 512ull << 20;  // the file's size
  uint64_t max_nodes = 20'000'000;    // the tree's nodes (inner and leaves)
  double min_resolution = 1e-4;       // metres
  double max_resolution = 10;
};

// What is wrong with `bytes` as an OctoMap file of that kind (binary: .bt, else .ot), or "" where
// OctoMap can read it. `nodes`, where given, receives the tree's node count.
std::string check_octomap_bytes(std::string_view bytes, bool binary, const OctomapLimits& limits,
                                uint64_t* nodes = nullptr);

// The tree in the file at `path` (a .bt by its extension, anything else as .ot), or null with
// the reason in `why` (the file missing or a directory, too large, unreadable, refused by the
// check above).
std::shared_ptr<octomap::OcTree> read_octomap_file(const std::string& path,
                                                   const OctomapLimits& limits, std::string* why);

}  // namespace betty::geometry
