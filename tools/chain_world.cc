// chain_world: writes a k-tool chain for domains/betty, a world file and a PDDL problem
// (tools/chain_layout.h describes the layout, docs/tool-use.md the scenarios).
//
//   build/tools/chain_world K [--variant chain|distractor|too-short|wall] [--blocked J]
//                             [--cage-wall M] [--name NAME] [--out PREFIX] [--quiet]
//
// writes PREFIX.yaml and PREFIX.pddl (PREFIX defaults to the problem's name: chain-K,
// chain-K-distractor, too-short-K, wall-K-J) and prints where each stick lies and what it reaches.
// Exit codes (docs/exit-codes.md): 0 written; 36 a bad command line (K out of 1..20, an unknown
// variant, a caged stick that is not one of 2..K, a cage wall outside 0.005..0.1 m) or an output
// file that cannot be written.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>

#include "tools/chain_layout.h"
#include "tools/exit_codes.h"

int main(int argc, char** argv) {
  using namespace betty;
  CLI::App app{"chain_world: write a k-tool chain (world file and PDDL problem) for domains/betty"};
  chain::Layout layout;
  std::string variant = "chain", out;
  bool quiet = false;
  app.add_option("k", layout.sticks,
                 "Number of sticks in the chain (1 to " + std::to_string(chain::kMaxSticks) + ")")
      ->required();
  app.add_option("--variant", variant,
                 "chain (solvable), distractor (the chain with two useless sticks), too-short "
                 "(unsolvable: the meat beyond stick k), wall (unsolvable: a stick in a cage)");
  app.add_option("--blocked", layout.blocked, "wall: the caged stick, 2 to k (default k)");
  app.add_option("--cage-wall", layout.cage_wall,
                 "Thickness of a cage's walls and lid, m (default 0.045; the plugin's reach "
                 "bounds see the stick shut in down to one voxel, 0.005)");
  app.add_option("--name", layout.name, "The problem's name (default from k and the variant)");
  app.add_option("--out", out, "Write PREFIX.yaml and PREFIX.pddl (default: the problem's name)");
  app.add_flag("--quiet", quiet, "Print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? exit_code::kSuccess : exit_code::kUsageError;
  }
  if (!chain::parse_variant(variant, layout.variant)) {
    std::cerr << "error: unknown variant '" << variant
              << "' (known: chain, distractor, too-short, wall)\n";
    return exit_code::kUsageError;
  }
  if (std::string why = chain::check(layout); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return exit_code::kUsageError;
  }
  if (out.empty()) out = chain::problem_name(layout);
  for (const auto& [suffix, text] :
       {std::pair{std::string(".yaml"), chain::world_yaml(layout)},
        std::pair{std::string(".pddl"), chain::problem_pddl(layout)}}) {
    std::ofstream f(out + suffix);
    f << text;
    f.close();
    if (!f) {
      std::cerr << "error: cannot write " << out + suffix << "\n";
      return exit_code::kUsageError;
    }
  }
  if (!quiet) {
    std::cout << "wrote " << out << ".yaml and " << out << ".pddl (problem "
              << chain::problem_name(layout) << ")\n"
              << chain::summary(layout);
  }
  return exit_code::kSuccess;
}
