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
  // During the searches after a rejection (SearchOptions::learn_rejections): whether the model
  // already knows that accepts() would reject this step, so the search leaves it out before it
  // is found in a plan (plugins' known_rejection). True only where accepts() would be false.
  virtual bool knows_rejections() const { return false; }
  virtual bool known_rejected(int /*action*/, const std::vector<int>& /*args*/, WorldId /*from*/,
                              WorldId /*to*/) {
    return false;
  }
  // For an accepted step of a found plan: what it costs beyond its outcomes' cost (plugins'
  // transition_cost), >= 0. The search adds it wherever it takes the transition again.
  virtual bool has_extra_costs() const { return false; }
  virtual int64_t extra_cost(int /*action*/, const std::vector<int>& /*args*/, WorldId /*from*/,
                             WorldId /*to*/) {
    return 0;
  }
  // Time spent in plugin calls so far, for progress lines.
  virtual double plugin_seconds() const { return 0; }

  // Relaxed forms for heuristics (betty/plugin.h, "Relaxed forms"). relaxed_holds() is an
  // over-approximation of holds() for the predicates with has_relaxation(); only the influences
  // listed turn it from false to true: effect `effect` (index into Domain::attached_effects) may
  // make predicate `predicate` true for atoms whose i-th argument is the effect's argument
  // args[i] (or any object where args[i] is -1). A model without relaxed forms keeps the defaults.
  struct Influence {
    int effect = -1;
    int predicate = -1;
    std::vector<int> args;
  };
  virtual bool has_relaxation(int /*predicate*/) const { return false; }
  virtual bool relaxed_holds(int /*predicate*/, const std::vector<int>& /*args*/, WorldId /*w*/) {
    return true;
  }
  virtual std::vector<Influence> influences() const { return {}; }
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

// The task heuristics see when `task` has attachments. Without relaxed forms it is
// optimistic_projection(task). With them, the atoms of predicates that have a relaxed form stay
// in every condition as ordinary facts (same numbers; `relaxed_facts` lists them), whose truth in
// a state is the relaxed answer in the state's world (the search sets those bits), and every
// operator adds, unconditionally, the atoms its attached effects influence. Other attached atoms
// are dropped from conditions as in optimistic_projection. Every plan of `task` is then a plan of
// the projection's delete relaxation (the contract of relaxed forms), so an admissible heuristic
// stays admissible and a dead end of the projection is one of the task.
struct HeuristicProjection {
  Task task;
  std::vector<FactId> relaxed_facts;  // ascending
};
HeuristicProjection heuristic_projection(const Task& task, const WorldModel& model);

// The successor worlds of operator `op` from `w`: its attached effects applied in order (each
// outcome of one feeds the next; costs add up). An operator without attached effects keeps `w`
// at cost 0. `out` is cleared first; `scratch` is reused storage.
void operator_outcomes(const Task& task, WorldModel& model, uint32_t op, WorldId w,
                       std::vector<WorldOutcome>& out, std::vector<WorldOutcome>& scratch);

}  // namespace betty::planner
