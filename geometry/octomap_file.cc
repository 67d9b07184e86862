#include "geometry/octomap_file.h"

#include <octomap/octomap.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "geometry/quiet_stderr.h"

namespace betty::geometry {

namespace {

// OctoMap's trees have 16 levels below the root: a node at depth 16 is a leaf.
constexpr int kTreeDepth = 16;

struct Header {
  std::string id;
  uint64_t size = 0;
  double resolution = 0;
  size_t data = 0;  // where the node stream starts
};

// The header as OctoMap's readers take it: a first line, then whitespace-separated keywords
// (`id`, `size`, `res`), comment lines, and `data` ending it at its line's end.
std::string read_header(std::string_view bytes, bool binary, Header& h) {
  const std::string_view first = binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  if (bytes.substr(0, first.size()) != first)
    return "is not an OctoMap " + std::string(binary ? ".bt" : ".ot") +
           " file (it does not start with '" + std::string(first) + "')";
  size_t at = bytes.find('\n');
  if (at == std::string_view::npos) return "ends in its header";
  ++at;
  auto skip_space = [&] {
    while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
  };
  auto token = [&] {
    skip_space();
    const size_t from = at;
    while (at < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
    return std::string(bytes.substr(from, at - from));
  };
  auto to_line_end = [&] {
    while (at < bytes.size() && bytes[at] != '\n') ++at;
    if (at < bytes.size()) ++at;
  };
  bool have_size = false, have_res = false;
  for (;;) {
    skip_space();
    if (at >= bytes.size()) return "ends in its header (no 'data' line)";
    if (at > (1 << 16)) return "has a header longer than 64 KiB";
    const std::string key = token();
    if (key == "data") {
      to_line_end();
      break;
    }
    if (key[0] == '#') {
      to_line_end();
    } else if (key == "id") {
      h.id = token();
    } else if (key == "size" || key == "res") {
      // Read as OctoMap reads them (a stream into an unsigned int, a double), and only where
      // that takes the whole token: strtod would take hex ("0X01") where the stream stops at 0.
      const std::string v = token();
      std::istringstream in(v);
      if (key == "size") {
        unsigned n = 0;
        in >> n;
        if (v.empty() || v[0] == '-' || in.fail() || !in.eof())
          return "has a header size that is not a count: '" + v.substr(0, 40) + "'";
        h.size = n;
        have_size = true;
      } else {
        double r = 0;
        in >> r;
        if (v.empty() || in.fail() || !in.eof())
          return "has a header res that is not a number: '" + v.substr(0, 40) + "'";
        h.resolution = r;
        have_res = true;
      }
    } else {
      return "has an unknown header keyword '" + key.substr(0, 40) + "'";
    }
  }
  if (h.id.empty()) return "has no tree type in its header (id)";
  if (h.id != "OcTree") return "holds a " + h.id.substr(0, 40) + ", not an OcTree";
  if (!have_size) return "has no node count in its header (size)";
  if (!have_res) return "has no resolution in its header (res)";
  h.data = at;
  return "";
}

}  // namespace

std::string check_octomap_bytes(std::string_view bytes, bool binary, const OctomapLimits& limits,
                                uint64_t* nodes_out) {
  if (bytes.size() > limits.max_bytes)
    return "is " + std::to_string(bytes.size()) + " bytes, more than the " +
           std::to_string(limits.max_bytes) + " an OctoMap file may have here";
  Header h;
  if (std::string why = read_header(bytes, binary, h); !why.empty()) return why;
  if (!std::isfinite(h.resolution) || h.resolution < limits.min_resolution ||
      h.resolution > limits.max_resolution) {
    std::ostringstream o;
    o << "has a resolution of " << h.resolution << " m (it must lie between "
      << limits.min_resolution << " and " << limits.max_resolution << " m)";
    return o.str();
  }
  if (h.size > limits.max_nodes)
    return "claims " + std::to_string(h.size) + " nodes, more than the " +
           std::to_string(limits.max_nodes) + " an OctoMap may have here";
  size_t at = h.data;
  uint64_t nodes = 0;
  if (h.size > 0) {
    // The node stream in the order OctoMap's recursive readers take it (depth first, children
    // in index order), walked with an explicit stack: per level, the children still to read.
    std::vector<int> left;
    left.reserve(kTreeDepth + 1);
    auto truncated = [&] {
      return "ends inside its tree (after " + std::to_string(nodes) + " of " +
             std::to_string(h.size) + " nodes)";
    };
    for (bool root = true; root || !left.empty();) {
      if (!root && left.back() == 0) {
        left.pop_back();
        continue;
      }
      if (!root) --left.back();
      const int depth = static_cast<int>(left.size());  // the node's, about to be read
      root = false;
      int children = 0;
      if (binary) {
        // Two bytes, bits 2i and 2i+1 for child i: (1, 0) a free leaf, (0, 1) an occupied leaf,
        // (1, 1) an inner node, (0, 0) none.
        if (bytes.size() - at < 2) return truncated();
        const unsigned bits = static_cast<unsigned char>(bytes[at]) |
                              static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 8;
        at += 2;
        ++nodes;
        for (int i = 0; i < 8; ++i) {
          const unsigned b = (bits >> (2 * i)) & 3u;
          if (b == 3u) {
            ++children;  // read next, as a node of its own
          } else if (b != 0u) {
            ++nodes;  // a leaf, here and now
          }
        }
        if (children > 0 && depth + 1 >= kTreeDepth)
          return "has a tree deeper than OctoMap's " + std::to_string(kTreeDepth) + " levels";
      } else {
        // A float log-odds value, then a byte: bit i set where child i follows.
        if (bytes.size() - at < 5) return truncated();
        float value;
        std::memcpy(&value, bytes.data() + at, sizeof value);
        const unsigned bits = static_cast<unsigned char>(bytes[at + 4]);
        at += 5;
        ++nodes;
        if (!std::isfinite(value))
          return "has a node whose occupancy is not a finite number (node " +
                 std::to_string(nodes) + ")";
        for (int i = 0; i < 8; ++i) children += (bits >> i) & 1u;
        if (children > 0 && depth >= kTreeDepth)
          return "has a tree deeper than OctoMap's " + std::to_string(kTreeDepth) + " levels";
      }
      if (nodes > h.size) return "holds more nodes than its header's " + std::to_string(h.size);
      if (children > 0) left.push_back(children);
    }
    if (nodes != h.size)
      return "holds " + std::to_string(nodes) + " nodes where its header says " +
             std::to_string(h.size);
  }
  if (at != bytes.size())
    return "goes on for " + std::to_string(bytes.size() - at) + " bytes after its tree";
  if (nodes_out) *nodes_out = nodes;
  return "";
}

std::shared_ptr<octomap::OcTree> read_octomap_file(const std::string& path,
                                                   const OctomapLimits& limits, std::string* why) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    *why = "does not exist";
    return nullptr;
  }
  if (std::filesystem::is_directory(status)) {
    *why = "is a directory, not an OctoMap file";
    return nullptr;
  }
  if (!std::filesystem::is_regular_file(status)) {
    *why = "is not a regular file";
    return nullptr;
  }
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > limits.max_bytes) {
    *why = "is " + std::to_string(size) + " bytes, more than the " +
           std::to_string(limits.max_bytes) + " an OctoMap file may have here";
    return nullptr;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!in) {
    *why = "cannot be read";
    return nullptr;
  }
  const std::string bytes = std::move(buffer).str();
  const bool binary = path.size() > 3 && path.compare(path.size() - 3, 3, ".bt") == 0;
  *why = check_octomap_bytes(bytes, binary, limits);
  if (!why->empty()) return nullptr;
  // Checked: OctoMap reads what it wrote, from these bytes (not the file again).
  std::istringstream stream(bytes);
  std::shared_ptr<octomap::OcTree> tree;
  const QuietStderr quiet;  // OctoMap's progress lines
  if (binary) {
    tree = std::make_shared<octomap::OcTree>(0.1);
    if (!tree->readBinary(stream)) tree.reset();
  } else {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(stream));
    if (auto* t = dynamic_cast<octomap::OcTree*>(any.get())) {
      any.release();
      tree.reset(t);
    }
  }
  if (!tree) *why = "cannot be read by OctoMap";
  return tree;
}

}  // namespace betty::geometry
