// A test plugin with relaxed forms (ABI version 3). The world is a position on a line, stored as
// its decimal digits; objects stand for the numbers 0, 1, 2, ... by their index.
//   predicate (at-least ?x)  the position is at least x; relaxed: the same (exact), turned on only
//                            by step (influence {step, at-least, {-1}})
//   predicate (below ?x)     the position is below x; relaxed: the same, which no effect turns on
//                            (the position only grows), so it has no influence
//   effect (step)            two outcomes: position + 1 at cost 1, + 2 at cost 3
// The line has no end: without the relaxed forms a search for (below o0) never ends.
#include <betty/plugin.hpp>
#include <string>

namespace {

enum : uint32_t { kAtLeast, kBelow };
enum : uint32_t { kStep };
const betty_symbol kPredicates[] = {{"at-least", 1}, {"below", 1}};
const betty_symbol kEffects[] = {{"step", 0}};
const uint32_t kRelaxed[] = {kAtLeast, kBelow};
const int32_t kAny[] = {-1};
const betty_influence kInfluences[] = {{kStep, kAtLeast, kAny}};

class Line : public betty::Plugin {
 public:
  std::string initial_world() override { return "0"; }
  bool predicate(uint32_t id, const int32_t* args, betty::World world) override {
    int at = std::stoi(std::string(world.bytes()));
    return id == kAtLeast ? at >= args[0] : at < args[0];
  }
  bool relaxed(uint32_t id, const int32_t* args, betty::World world) override {
    return predicate(id, args, world);
  }
  void effect(uint32_t, const int32_t*, betty::World world, betty::Outcomes& out) override {
    int at = std::stoi(std::string(world.bytes()));
    out.add(std::to_string(at + 1), 1);
    out.add(std::to_string(at + 2), 3);
  }
};

}  // namespace

BETTY_PLUGIN_RELAXED(Line, "line", "1.0", BETTY_CAP_DETERMINISTIC, kPredicates, kEffects, kRelaxed,
                     kInfluences)
