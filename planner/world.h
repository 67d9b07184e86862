// The world side of semantic attachments, as search and the validator see it.
//
// A world state is an immutable value interned by a WorldModel: a WorldId names it. The model
// answers attached predicates and applies attached effects by their index in the lifted domain
// (Domain::predicates, Domain::attached_effects) and object indices, so the same model serves the
// ground search and the lifted validator. attachments::PluginWorld implements it over loaded
// plugins, with caching; tests may implement it directly.
//
// A search node packs its world id after the symbolic bits (StateRegistry's extra word), so two
// nodes are the same state exactly when their facts and their worlds are equal.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "planner/task.h"

namespace betty::planner {

using WorldId = uint32_t;

struct WorldOutcome {
  WorldId world;
  int64_t cost;  // >= 0, added to the operator's cost
};

class WorldModel {
 public:
  virtual ~WorldModel() = default;
  virtual WorldId initial_world() = 0;
  // Truth of an attached predicate (index into Domain::predicates) for `args` in world `w`.
  virtual bool holds(int predicate, const std::vector<int>& args, WorldId w) = 0;
  // Appends the successor worlds of attached effect `effect` (index into
  // Domain::attached_effects) for `args` from world `w` to `out`. None: impossible there.
  virtual void apply(int effect, const std::vector<int>& args, WorldId w,
                     std::vector<WorldOutcome>& out) = 0;
  // Whether a step of a found plan, action `action` (index into Domain::actions) with `args`,
  // may go from world `from` to world `to` (the plugins' transition checks). On rejection `why`
  // says who rejected it.
  virtual bool accepts(int action, const std::vector<int>& args, WorldId from, WorldId to,
                       std::string& why) = 0;
  // Time spent in plugin calls so far, for progress lines.
  virtual double plugin_seconds() const { return 0; }
};

// Attached facts of a ground task in one world, asked one at a time when a condition needs them.
class AttachedFacts {
 public:
  AttachedFacts(const Task& task, WorldModel& model) : task_(task), model_(model) {}
  void set_world(WorldId w) { world_ = w; }
  WorldId world() const { return world_; }
  bool holds(FactId f) {
    const FactInfo& info = task_.facts[f];
    return model_.holds(info.predicate, info.args, world_);
  }
  // Attached literals are stored as the fact id, with the top bit set for a negated one.
  static constexpr uint32_t kNegated = 0x80000000u;
  bool holds_literal(uint32_t lit) {
    bool value = holds(lit & ~kNegated);
    return (lit & kNegated) ? !value : value;
  }

 private:
  const Task& task_;
  WorldModel& model_;
  WorldId world_ = 0;
};

// The successor worlds of operator `op` from `w`: its attached effects applied in order (each
// outcome of one feeds the next; costs add up). An operator without attached effects keeps `w`
// at cost 0. `out` is cleared first; `scratch` is reused storage.
void operator_outcomes(const Task& task, WorldModel& model, uint32_t op, WorldId w,
                       std::vector<WorldOutcome>& out, std::vector<WorldOutcome>& scratch);

}  // namespace betty::planner
