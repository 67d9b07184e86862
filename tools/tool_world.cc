// tool_world: writes a generated tool-use world for domains/betty, a world file and a PDDL problem
// (tools/tool_worlds.h describes the families, docs/tool-use.md the measurements).
//
//   build/tools/tool_world FAMILY SEED [--tools N] [--ratio R] [--out PREFIX] [--urdf FILE]
//   build/tools/tool_world --list
//
// writes PREFIX.yaml and PREFIX.pddl (PREFIX defaults to FAMILY-SEED) and prints the world's label
// (solvable, unsolvable, unlabelled), the argument for it and what the world holds. Exit codes
// (docs/exit-codes.md): 0 written; 36 a bad command line (an unknown family, tools outside 0..12,
// a ratio outside 1.05..3) or an output file that cannot be written.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "tools/exit_codes.h"
#include "tools/tool_worlds.h"

int main(int argc, char** argv) {
  using namespace betty;
  CLI::App app{"tool_world: write a generated tool-use world (world file and PDDL problem)"};
  std::string family, out, urdf = BETTY_ARM_URDF;
  uint32_t seed = 1;
  worlds::Spec spec;
  bool list = false, quiet = false;
  app.add_option("family", family,
                 "fan, scattered, tubes, distract, caged, too-short, behind, hole, arm");
  app.add_option("seed", seed, "The seed (the same world for the same family and seed)");
  app.add_option("--tools", spec.tools, "Sticks in the chain, 1 to 12 (default: drawn)");
  app.add_option("--ratio", spec.ratio,
                 "Each stick this many times the one before (default: drawn, 1.2-2)");
  app.add_option("--out", out, "Write PREFIX.yaml and PREFIX.pddl (default: FAMILY-SEED)");
  app.add_option("--urdf", urdf, "The arm's URDF as the world file names it (arm family)");
  app.add_flag("--list", list, "List the families");
  app.add_flag("--quiet", quiet, "Print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? exit_code::kSuccess : exit_code::kUsageError;
  }
  if (list) {
    for (worlds::Family f : worlds::kAllFamilies) std::cout << worlds::family_name(f) << "\n";
    return exit_code::kSuccess;
  }
  if (!worlds::parse_family(family, spec.family)) {
    std::cerr << "error: unknown family '" << family << "' (tool_world --list names them)\n";
    return exit_code::kUsageError;
  }
  spec.seed = seed;
  worlds::World w;
  try {
    w = worlds::generate(spec);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_code::kUsageError;
  }
  if (out.empty()) out = w.name;
  for (const auto& [suffix, text] : {std::pair{std::string(".yaml"), worlds::world_yaml(w, urdf)},
                                     std::pair{std::string(".pddl"), worlds::problem_pddl(w)}}) {
    std::ofstream f(out + suffix);
    f << text;
    f.close();
    if (!f) {
      std::cerr << "error: cannot write " << out << suffix << "\n";
      return exit_code::kUsageError;
    }
  }
  if (!quiet)
    std::cout << w.name << ": " << worlds::label_name(w.label) << " (" << w.argument << ")\n"
              << w.summary << "\nwrote " << out << ".yaml and " << out << ".pddl\n";
  return exit_code::kSuccess;
}
