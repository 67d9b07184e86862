// The world file's schema: every key of every section, with what its value must be (type and
// range), its default and the one line of help that an error about it quotes. The reader
// (geometry/world_file.cc) takes keys, types, ranges and defaults from this table only, and a
// test checks docs/geometry.md's table of keys against it (world_schema_markdown), so that a new
// key is one row here (and what the reader makes of it).
//
//   const WorldKey* k = find_world_key("tolerances", "contact");
//   k->help   // "how far apart two things may be and still touch, and how deep they may overlap
//   (m)"
//
// Sections: "world" (the file's top level), "tolerances", "environment", "box" (an axis-aligned
// box: an environment box, a region box), "actor" (a crow), "arm actor" (an actor of kind arm),
// "pose", "body", "bent" (a body's bent form), and a shape's keys: "shape box", "shape sphere",
// "shape cylinder", "shape capsule", "shape mesh".
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

namespace betty::geometry {

enum class WorldValue {
  kMap,      // a map of the keys of the section `of`
  kList,     // a list; `of`: a section (a list of maps) or "number"
  kNames,    // a map from names to values; `of`: a section or "point" (three numbers)
  kNumber,   // a finite number within the range
  kInteger,  // a whole number within the range
  kText,     // a string
  kFile,     // a path, relative to the world file's folder
  kChoice,   // one of `choices` (comma-separated)
  kBool,     // true or false
  kPoint,    // three numbers, each within the range
};

struct WorldKey {
  const char* section;
  const char* key;
  WorldValue value;
  const char* of = "";       // kMap, kList, kNames: what the elements are
  const char* choices = "";  // kChoice
  // kNumber, kInteger, kPoint: lo < v (lo_open) or lo <= v, and v <= hi.
  double lo = -std::numeric_limits<double>::infinity();
  bool lo_open = false;
  double hi = std::numeric_limits<double>::infinity();
  bool required = false;
  const char* fallback = "";  // the default, as written in the file ("" for none)
  const char* help = "";
};

// Every key, section by section, in the order the docs list them.
std::span<const WorldKey> world_schema();
// The key of a section, or null.
const WorldKey* find_world_key(const std::string& section, const std::string& key);
// The keys of a section, in the table's order.
std::vector<const WorldKey*> world_section(const std::string& section);

// What the value must be, for messages and the docs: "a number > 0", "a whole number from 1 to
// 32", "plan, require or off", "a map (pose)", ...
std::string world_value_text(const WorldKey& key);
// The table of keys in docs/geometry.md (Markdown: section, key, value, default, meaning).
std::string world_schema_markdown();

}  // namespace betty::geometry
