// Template of a betty plugin: copy this folder, rename, and fill in your predicates and effects.
//
// This one models a one-dimensional world: objects are positions on a line (their index), the world
// is the position of an agent with a reach of `reach` (an option, default 1).
//   predicate (within-reach ?x): |position(x) - agent| <= reach
//   effect    (move-toward ?x):  the agent steps one position toward x, at cost 1
#include <betty/plugin.hpp>
#include <cstdlib>
#include <string>

namespace {

const betty_symbol kPredicates[] = {{"within-reach", 1}};
const betty_symbol kEffects[] = {{"move-toward", 1}};

class Reach : public betty::Plugin {
 public:
  void configure(const std::map<std::string, std::string>& options,
                 const std::vector<std::string>&) override {
    if (auto it = options.find("reach"); it != options.end()) reach_ = std::stoi(it->second);
    if (reach_ < 0) throw std::invalid_argument("reach must not be negative");
  }
  std::string initial_world() override { return "0"; }
  bool predicate(uint32_t, const int32_t* args, betty::World world) override {
    return std::abs(args[0] - agent(world)) <= reach_;
  }
  void effect(uint32_t, const int32_t* args, betty::World world, betty::Outcomes& out) override {
    int a = agent(world);
    if (a == args[0]) return;  // already there: no outcome, the step is impossible
    out.add(std::to_string(a < args[0] ? a + 1 : a - 1), 1);
  }

 private:
  static int agent(betty::World w) { return std::stoi(std::string(w.bytes())); }
  int reach_ = 1;
};

}  // namespace

BETTY_PLUGIN(Reach, "reach", "1.0", BETTY_CAP_DETERMINISTIC, kPredicates, kEffects)
