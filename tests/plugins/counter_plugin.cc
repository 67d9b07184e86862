// A test plugin through the C++ wrapper. The world is a counter, stored as its decimal digits.
//   predicate (at-least ?x): the counter is at least the index of object ?x
//   effect (step): two outcomes, counter + 1 at cost 1 and counter + 2 at cost 3
//   check_transition rejects reaching the counter value of option "forbid"
#include <betty/plugin.hpp>
#include <string>

namespace {

const betty_symbol kPredicates[] = {{"at-least", 1}, {"explode", 0}};
const betty_symbol kEffects[] = {{"step", 0}};

class Counter : public betty::Plugin {
 public:
  void configure(const std::map<std::string, std::string>& options,
                 const std::vector<std::string>&) override {
    auto it = options.find("start");
    start_ = it == options.end() ? 0 : std::stoi(it->second);
    it = options.find("forbid");
    forbid_ = it == options.end() ? -1 : std::stoi(it->second);
    if (start_ < 0) throw std::invalid_argument("option start must not be negative");
  }
  std::string initial_world() override { return std::to_string(start_); }
  bool predicate(uint32_t id, const int32_t* args, betty::World world) override {
    if (id == 1) throw std::runtime_error("boom");
    return std::stoi(std::string(world.bytes())) >= args[0];
  }
  void effect(uint32_t, const int32_t*, betty::World world, betty::Outcomes& out) override {
    int c = std::stoi(std::string(world.bytes()));
    out.add(std::to_string(c + 1), 1);
    out.add(std::to_string(c + 2), 3);
  }
  bool check_transition(std::string_view, const int32_t*, size_t, betty::World,
                        betty::World to) override {
    return std::stoi(std::string(to.bytes())) != forbid_;
  }

 private:
  int start_ = 0, forbid_ = -1;
};

}  // namespace

BETTY_PLUGIN(Counter, "counter", "1.0", BETTY_CAP_DETERMINISTIC, kPredicates, kEffects)
