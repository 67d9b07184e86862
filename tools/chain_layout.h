// k-tool chains for domains/betty: a world file (YAML, docs/geometry.md) and a PDDL problem in
// which the crow must use stick 1 to fetch stick 2, stick 2 to fetch stick 3, ..., and stick k to
// fetch the meat (after Wimpenny et al. 2009's short -> medium -> long -> food sequence).
//
//   betty::chain::Layout layout;             // k = 3, the solvable chain
//   layout.sticks = 3;
//   std::string error = betty::chain::check(layout);   // empty when the layout can be built
//   std::string yaml = betty::chain::world_yaml(layout), pddl = betty::chain::problem_pddl(layout);
//
// The layout (all sizes assumed; metres): the crow's head moves in a strip along the near edge of
// a table (x in [0, 0.14], z in [0.13, 0.17]), beak reach 6 cm. Stick 1 lies along x within beak
// reach. Sticks 2..k lie across the table (along y) like the rungs of a ladder, each farther out
// and 3 cm longer than the one before; each has its hook on top of its tip end, all tip ends on
// the line y = 0, the handles out to +y. Stick i, held, reaches stick i+1's hook (1 cm inside its
// reach) and not stick i+2's (by more than 8 mm beyond even the plugin's reach bound, which
// geometry::Steps::connectable_bound uses); the meat lies where stick k reaches and stick k-1 does
// not. Because every hook sits at a tip end, a rigid chain (stick i+1 hanging on stick i) reaches
// no farther than stick i alone, so the only plans are the chain itself: 5k + 1 steps (grab, then
// per stick connect, bring, disconnect, let go, grab). A floor 30 cm below the table catches what
// is let go beyond its edge.
//
// Variants:
//   kChain       the chain;
//   kDistractor  the chain plus two sticks that look useful and are not: a long stick beyond every
//                reach at the far end of the table, and a stick long enough to reach the meat at
//                once, lying within stick 1's reach but shut in a closed cage (voxelised walls and
//                lid) on the -y side;
//   kTooShort    unsolvable: the meat lies beyond stick k's reach bound (every chain too short);
//   kWall        unsolvable: stick `blocked` (2..k) lies off the ladder, as far out as its rung,
//                shut in a closed cage, so the chain breaks there although every distance would
//                do.
#pragma once

#include <string>

namespace betty::chain {

enum class Variant { kChain, kDistractor, kTooShort, kWall };

struct Layout {
  int sticks = 3;  // k, 1..kMaxSticks
  Variant variant = Variant::kChain;
  int blocked = 0;  // kWall: the caged stick, 2..k (0: stick k)
  // Walls and lid of a cage, metres. The plugin's reach bounds see the stick shut in
  // (geometry/enclosure.h), so the heuristics do too, down to one voxel (0.005).
  double cage_wall = 0.045;
  std::string name;  // the problem's name; empty: made from the others (chain-3, ...)
};

inline constexpr int kMaxSticks = 20;

// The variant's name on the command line ("chain", "distractor", "too-short", "wall"), and back
// (false for an unknown name).
const char* variant_name(Variant v);
bool parse_variant(const std::string& text, Variant& out);

// Why the layout cannot be built ("" when it can): k out of range, a blocked stick that is not
// one of 2..k, a blocked stick outside the wall variant, a cage wall thinner than a voxel (5 mm)
// or thicker than 10 cm, a name that is no PDDL name.
std::string check(const Layout& layout);
// The problem's name: layout.name, or chain-K, chain-K-distractor, too-short-K, wall-K-J.
std::string problem_name(const Layout& layout);

// The files (check(layout) must be empty).
std::string world_yaml(const Layout& layout);
std::string problem_pddl(const Layout& layout);
// One line per stick (length, where it lies, its reach) and the meat, for the generator's output.
std::string summary(const Layout& layout);

}  // namespace betty::chain
