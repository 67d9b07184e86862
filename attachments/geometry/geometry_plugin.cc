// geometry: betty's built-in geometry plugin, a thin adapter from the plugin ABI to geometry/.
// It is an ordinary plugin (betty/plugin.hpp, nothing else of betty's): the world comes from a
// world file (option `world`, as `betty plan --world FILE` passes it; docs/geometry.md), the
// world state is the canonical bytes of geometry::encode().
//
//   predicate (reachable ?x)        the beak can touch free x's handle, carrying what it holds
//   predicate (grabbable ?x)        the same, under the name of the seed's rule set
//   predicate (connectable ?x ?y)   the tip of y (in the beak) can be brought to x's hook
//   predicate (touching ?a ?b)      a and b touch now (bodies or the actor)
//   effect    (grasp ?x)            the beak takes x by its handle
//   effect    (release ?x)          the beak lets go of x; x comes to rest
//   effect    (hook ?x ?y)          the tip of y (in the beak) engages x's hook; x moves with y
//   effect    (unhook ?x ?y)        y lets go of x; x comes to rest
//   effect    (bring ?x)            drag x (carried through a chain) to where the beak can take it
//   effect    (bend ?x)             x, in the beak, takes its bent form (a hook)
//   effect    (turn ?x)             x, in the beak, turns in it: along the bill, or 0.5 rad off
//
// Relaxed forms (for the planner's heuristics; betty/plugin.h): reachable, grabbable and
// connectable have reach bounds (geometry::Steps::reachable_bound, connectable_bound), which only
// release and unhook of x (reachable) or grasp, hook and bring of x (connectable x y) turn on.
//
// Costs are the motion in millimetres (option cost-per-metre, default 1000), rounded up. Options:
// world=FILE (required), outcomes=K (distinct outcomes per step, overrides the world file),
// cost-per-metre=C, motion=plan|require|off (below), head-space=parts|region (with
// motion=require: whether the predicates and steps count only the part of the region the head
// can get to from where it starts, the default, or the whole region), cost=step|motion (whether a
// step of a found plan costs its estimate, the default, or the length of its motion where that is
// longer: transition_cost).
#include <glog/logging.h>

#include <betty/plugin.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/collision.h"
#include "geometry/motion.h"
#include "geometry/replay.h"
#include "geometry/scene.h"
#include "geometry/steps.h"
#include "geometry/world_file.h"

namespace {

namespace geo = betty::geometry;

const betty_symbol kPredicates[] = {
    {"reachable", 1}, {"grabbable", 1}, {"connectable", 2}, {"touching", 2}};
const betty_symbol kEffects[] = {{"grasp", 1}, {"release", 1}, {"hook", 2}, {"unhook", 2},
                                 {"bring", 1}, {"bend", 1},    {"turn", 1}};
enum Predicate : uint32_t { kReachable, kGrabbable, kConnectable, kTouching };
enum Effect : uint32_t { kGrasp, kRelease, kHook, kUnhook, kBring, kBend, kTurn };

// The contract of relaxed forms: a bound may turn on only where a step sets x free (release or
// unhook x: it lies where it was let go), or, for connectable, where x is taken or hung on a tool
// (grasp, hook or bring x). A tool is one only in the beak, and its reach bound does not depend on
// where it is, so no step on y turns connectable (x, y) on; nor does bend y (the bound of a tool
// that bends holds for either of its forms) or turn y (the bound is the same for any grip).
const uint32_t kRelaxed[] = {kReachable, kGrabbable, kConnectable};
const int32_t kFirst[] = {0};
const int32_t kFirstAny[] = {0, -1};
const betty_influence kInfluences[] = {
    {kRelease, kReachable, kFirst},    {kRelease, kGrabbable, kFirst},
    {kUnhook, kReachable, kFirst},     {kUnhook, kGrabbable, kFirst},
    {kGrasp, kConnectable, kFirstAny}, {kHook, kConnectable, kFirstAny},
    {kBring, kConnectable, kFirstAny},
};

double positive_option(const std::map<std::string, std::string>& options, const std::string& key,
                       double fallback) {
  auto it = options.find(key);
  if (it == options.end()) return fallback;
  size_t pos = 0;
  double v = -1;
  try {
    v = std::stod(it->second, &pos);
  } catch (...) {
  }
  if (pos != it->second.size() || !(v > 0) || !std::isfinite(v))
    throw std::invalid_argument("option " + key + " takes a positive number, not '" + it->second +
                                "'");
  return v;
}

class GeometryPlugin : public betty::Plugin {
 public:
  void configure(const std::map<std::string, std::string>& options,
                 const std::vector<std::string>& objects) override {
    // Ceres reports through glog, which writes warnings to stderr before it is initialised
    // (a solve that fails is betty's to report, as a step without an outcome); errors stay.
    if (FLAGS_minloglevel < google::GLOG_ERROR) FLAGS_minloglevel = google::GLOG_ERROR;
    for (const auto& [key, value] : options) {
      if (key != "world" && key != "outcomes" && key != "cost-per-metre" && key != "motion" &&
          key != "head-space" && key != "cost")
        throw std::invalid_argument(
            "unknown option '" + key +
            "' (known: world, outcomes, cost-per-metre, motion, head-space, cost)");
    }
    if (auto c = options.find("cost"); c != options.end()) {
      if (c->second != "step" && c->second != "motion")
        throw std::invalid_argument("option cost takes step or motion, not '" + c->second + "'");
      motion_cost_ = c->second == "motion";
    }
    bool confine = true;
    if (auto h = options.find("head-space"); h != options.end()) {
      if (h->second != "parts" && h->second != "region")
        throw std::invalid_argument("option head-space takes parts or region, not '" + h->second +
                                    "'");
      confine = h->second == "parts";
    }
    auto world = options.find("world");
    if (world == options.end())
      throw std::invalid_argument("needs a world file: betty plan ... --world FILE.yaml");
    try {
      scene_ = geo::read_world_file(world->second, objects);
    } catch (const geo::WorldFileError& e) {
      throw betty::InputError(e.what());
    }
    for (const std::string& w : scene_.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    // The world file's motion (default plan), unless the option says otherwise.
    const auto given = options.find("motion");
    const std::string motion = given != options.end() ? given->second : scene_.refine.motion;
    if (motion == "off") {
      motion_ = Motion::kOff;
    } else if (motion == "plan") {
      motion_ = Motion::kPlan;
    } else if (motion == "require") {
      motion_ = Motion::kRequire;
    } else {
      throw std::invalid_argument("option motion takes off, plan or require, not '" + motion + "'");
    }
    if (options.count("outcomes")) {
      double k = positive_option(options, "outcomes", 1);
      if (k != std::floor(k) || k > 32)
        throw std::invalid_argument("option outcomes takes 1 to 32");
      scene_.refine.max_outcomes = static_cast<int>(k);
    }
    scene_.refine.cost_per_metre =
        positive_option(options, "cost-per-metre", scene_.refine.cost_per_metre);
    collider_ = std::make_unique<geo::Collider>(scene_);
    steps_ = std::make_unique<geo::Steps>(scene_, *collider_);
    motions_ = std::make_unique<geo::MotionPlanner>(scene_, *collider_);
    // Motions required: the head stays in the part of its region it can get to from where it
    // starts (the environment may part the region, as a pane does), so the bounds, predicates
    // and steps count only head positions there.
    confined_ = motion_ == Motion::kRequire && confine;
    if (confined_) {
      double slack = 0;
      std::vector<Eigen::Vector3d> cells =
          motions_->head_cells(scene_.initial.X_WA.translation(), slack);
      if (!cells.empty()) steps_->confine_head(std::move(cells), slack);
    }
    objects_ = objects;
    for (const std::string& o : objects) {
      if (o == scene_.actor.name) {
        body_of_.push_back(kActorObject);
      } else {
        body_of_.push_back(scene_.body_index(o));
      }
    }
  }

  std::string initial_world() override { return geo::encode(scene_, scene_.initial); }

  bool predicate(uint32_t id, const int32_t* args, betty::World world) override {
    geo::WorldState s = state(world);
    switch (id) {
      case kReachable:
      case kGrabbable:
        return is_body(args[0]) && steps_->reachable(s, body(args[0]));
      case kConnectable:
        return is_body(args[0]) && is_body(args[1]) &&
               steps_->connectable(s, body(args[0]), body(args[1]));
      case kTouching:
        return steps_->touching(s, piece(args[0]), piece(args[1]));
    }
    throw std::logic_error("no such predicate");
  }

  bool relaxed(uint32_t id, const int32_t* args, betty::World world) override {
    geo::WorldState s = state(world);
    switch (id) {
      case kReachable:
      case kGrabbable:
        return is_body(args[0]) && steps_->reachable_bound(s, body(args[0]));
      case kConnectable:
        return is_body(args[0]) && is_body(args[1]) &&
               steps_->connectable_bound(s, body(args[0]), body(args[1]));
    }
    throw std::logic_error("no relaxed form of this predicate");
  }

  void effect(uint32_t id, const int32_t* args, betty::World world, betty::Outcomes& out) override {
    geo::WorldState s = state(world);
    std::vector<geo::StepOutcome> outcomes;
    auto one = [&](std::optional<geo::StepOutcome> o) {
      if (o) outcomes.push_back(std::move(*o));
    };
    bool bodies = is_body(args[0]) && (id == kGrasp || id == kRelease || id == kBring ||
                                       id == kBend || id == kTurn || is_body(args[1]));
    if (bodies) {
      switch (id) {
        case kGrasp:
          outcomes = steps_->grasp(s, body(args[0]));
          break;
        case kRelease:
          one(steps_->release(s, body(args[0])));
          break;
        case kHook:
          outcomes = steps_->hook(s, body(args[0]), body(args[1]));
          break;
        case kUnhook:
          one(steps_->unhook(s, body(args[0]), body(args[1])));
          break;
        case kBring:
          outcomes = steps_->bring(s, body(args[0]));
          break;
        case kBend:
          one(steps_->bend(s, body(args[0])));
          break;
        case kTurn:
          outcomes = steps_->turn(s, body(args[0]));
          break;
      }
    }
    for (const geo::StepOutcome& o : outcomes) {
      // Motions required: an outcome the head cannot get to from here has none.
      if (confined_ && motions_->separated(s, o.state)) continue;
      const std::string to = geo::encode(scene_, o.state);
      const int64_t cost = millimetres(o.motion);
      if (o.via) via_.emplace(key_of(world.bytes(), to), *o.via);
      if (motion_cost_) {
        auto [it, fresh] = outcome_cost_.emplace(key_of(world.bytes(), to), cost);
        if (!fresh) it->second = std::min(it->second, cost);
      }
      out.add(to, cost);
    }
  }

  // The motion between a found plan's worlds (geometry/motion.h). motion=require: a step
  // without one is rejected (betty searches on without it); motion=plan (the default): every
  // step is accepted, and the explanation gives the motion or says why there is none;
  // motion=off: no motion is planned.
  bool check_transition(std::string_view, const int32_t*, size_t, betty::World from,
                        betty::World to) override {
    return motion_ != Motion::kRequire || motion(from, to).found;
  }
  // motion=require, after a rejection: a step whose head cannot get from its start to its end
  // through the region (MotionPlanner::separated) or whose motion has the same inputs as one not
  // found has none either (geometry::Likeness::kSame, no planning); a step alike one not found
  // (the same chain carried, a shared end, or its straight path through the place where one was
  // blocked, with the same obstacle there) has its motion planned now, kept for the check.
  bool known_rejection(std::string_view, const int32_t*, size_t, betty::World from,
                       betty::World to) override {
    if (motion_ != Motion::kRequire || failed_.empty()) return false;
    if (auto it = motion_cache_.find(key_of(from, to)); it != motion_cache_.end())
      return !it->second.found;
    // A step in two parts: its motion is not the one recognise() compares.
    if (via_.count(key_of(from, to))) return false;
    const geo::WorldState a = state(from), b = state(to);
    if (motions_->separated(a, b)) return true;
    switch (motions_->recognise(failed_, a, b)) {
      case geo::Likeness::kSame:
        return true;
      case geo::Likeness::kAlike:
        return !motion(from, to).found;
      case geo::Likeness::kUnlike:
        break;
    }
    return false;
  }
  // cost=motion: a step costs the length of its motion where that is more than the step's
  // estimate (the head's straight travel and turn, the outcome's cost): the difference.
  int64_t transition_cost(std::string_view, const int32_t*, size_t, betty::World from,
                          betty::World to) override {
    if (!motion_cost_ || motion_ == Motion::kOff) return 0;
    auto said = outcome_cost_.find(key_of(from, to));
    if (said == outcome_cost_.end()) return 0;  // not one effect's outcome: no estimate to top up
    const geo::Motion& m = motion(from, to);
    if (!m.found) return 0;
    return std::max<int64_t>(0, millimetres(m.length) - said->second);
  }
  std::string explain_transition(std::string_view, const int32_t*, size_t, betty::World from,
                                 betty::World to) override {
    if (motion_ == Motion::kOff) return {};
    const geo::Motion& m = motion(from, to);
    if (!m.found) return nlohmann::json{{"reason", m.reason}}.dump();
    std::string out = "{\"trajectory\":[";
    for (size_t i = 1; i + 1 < m.worlds.size(); ++i) {
      if (i > 1) out += ",";
      out += geo::describe_json(scene_, m.worlds[i]);
    }
    out += "]";
    if (m.lifted)
      out +=
          ",\"note\":\"what the tool carries is lifted on the way: no path that keeps it at "
          "its height was found\"";
    return out + "}";
  }

  // `betty simulate`: the plan's motions driven through the physics engine (geometry/replay.h).
  // A step without a motion (none found, or motion=off) is driven along the straight path
  // between its ends (through the point where a two-part step lets go).
  std::string simulate_plan(const std::vector<PlanStep>& steps) override {
    std::vector<geo::ReplayStep> replayed;
    std::vector<std::string> straight;  // the steps driven without a planned motion
    for (const PlanStep& p : steps) {
      geo::ReplayStep r;
      r.name = "(" + std::string(p.action);
      for (size_t i = 0; i < p.num_args; ++i) r.name += " " + objects_.at(p.args[i]);
      r.name += ")";
      const geo::Motion* m = motion_ == Motion::kOff ? nullptr : &motion(p.from, p.to);
      if (m && m->found) {
        r.worlds = m->worlds;
      } else {
        r.worlds.push_back(state(p.from));
        if (auto via = via_.find(key_of(p.from, p.to)); via != via_.end())
          r.worlds.push_back(via->second);
        r.worlds.push_back(state(p.to));
        straight.push_back(r.name);
      }
      replayed.push_back(std::move(r));
    }
    const geo::ReplayReport report = geo::replay(scene_, steps_->physics(), replayed);
    auto error_json = [&](const geo::BodyError& e) {
      nlohmann::json j{{"body", e.body >= 0 ? scene_.bodies[e.body].name : ""},
                       {"mm", std::round(e.mm * 100) / 100},
                       {"deg", std::round(e.deg * 100) / 100}};
      if (e.lost) j["lost"] = true;
      return j;
    };
    nlohmann::json out;
    out["complete"] = report.complete;
    out["holds"] = report.holds;
    if (!report.failure.empty()) out["failure"] = report.failure;
    out["seconds"] = report.wall_seconds;
    out["models"] = report.models;
    out["straight"] = straight;
    nlohmann::json js = nlohmann::json::array();
    double worst_mm = 0, worst_deg = 0, simulated = 0;
    for (const geo::ReplayedStep& r : report.steps) {
      nlohmann::json j;
      if (!r.errors.empty()) j["world"] = nlohmann::json::parse(geo::describe_json(scene_, r.end));
      nlohmann::json along = nlohmann::json::array();
      for (const geo::WorldState& w : r.along)
        along.push_back(nlohmann::json::parse(geo::describe_json(scene_, w)));
      j["trajectory"] = std::move(along);
      j["error"] = error_json(r.worst);
      j["error_along"] = error_json(r.worst_along);
      nlohmann::json bodies = nlohmann::json::object();
      for (const geo::BodyError& e : r.errors)
        bodies[scene_.bodies[e.body].name] = {std::round(e.mm * 100) / 100,
                                              std::round(e.deg * 100) / 100};
      j["bodies"] = std::move(bodies);
      j["events"] = r.events;
      j["simulated_seconds"] = r.seconds;
      j["engine_steps"] = r.engine_steps;
      j["at_rest"] = r.at_rest;
      worst_mm = std::max(worst_mm, r.worst.mm);
      worst_deg = std::max(worst_deg, r.worst.deg);
      simulated += r.seconds;
      js.push_back(std::move(j));
    }
    out["steps"] = std::move(js);
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "%s: %zu of %zu step(s) replayed, %.1f s simulated in %.1f s; largest error "
                  "after a step %.1f mm, %.1f deg; at the end the %s %s",
                  report.complete ? "replayed" : "replay stopped", report.steps.size(),
                  steps.size(), simulated, report.wall_seconds, worst_mm, worst_deg,
                  scene_.actor.is_arm() ? "hand" : "beak",
                  report.holds ? "holds what the plan has it hold"
                               : "does not hold what the plan has it hold");
    out["summary"] = buf;
    return out.dump();
  }

  std::string describe(betty::World world) override {
    return geo::describe_json(scene_, state(world));
  }
  std::string describe_scene() override { return geo::describe_scene_json(scene_); }

 private:
  static constexpr int kActorObject = -2;

  geo::WorldState state(betty::World world) const {
    try {
      return geo::decode(scene_, world.bytes());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("bad world bytes: ") + e.what());
    }
  }
  // Whether object `o` is a body (the actor is an object too, but not a body).
  bool is_body(int32_t o) const {
    int b = body_of_.at(o);
    if (b == -1)
      throw std::invalid_argument("object '" + objects_[o] +
                                  "' is neither a body nor the actor of " + scene_.file);
    return b >= 0;
  }
  int body(int32_t o) const { return body_of_.at(o); }
  geo::Piece piece(int32_t o) const {
    if (is_body(o)) return geo::Piece::of_body(body(o));
    return geo::Piece::head();
  }

  // The motion between two worlds, planned once (check and explanation ask for the same).
  int64_t millimetres(double metres) const {
    return static_cast<int64_t>(std::ceil(metres * scene_.refine.cost_per_metre - 1e-9));
  }
  static std::string key_of(std::string_view from, std::string_view to) {
    std::string key(from);
    key += '\0';
    key += to;
    return key;
  }
  static std::string key_of(betty::World from, betty::World to) {
    return key_of(from.bytes(), to.bytes());
  }
  const geo::Motion& motion(betty::World from, betty::World to) {
    std::string key = key_of(from, to);
    auto it = motion_cache_.find(key);
    if (it == motion_cache_.end()) {
      auto via = via_.find(key);
      it =
          motion_cache_
              .emplace(key, via == via_.end() ? motions_->plan(state(from), state(to))
                                              : motions_->plan(state(from), via->second, state(to)))
              .first;
      if (!it->second.found) failed_.push_back(&it->second);
    }
    return it->second;
  }

  geo::Scene scene_;
  std::unique_ptr<geo::Collider> collider_;
  std::unique_ptr<geo::Steps> steps_;
  std::unique_ptr<geo::MotionPlanner> motions_;
  std::map<std::string, geo::Motion> motion_cache_;
  // Per (from, to) of an effect's outcome in two parts (StepOutcome::via): the world between.
  std::map<std::string, geo::WorldState> via_;
  std::vector<const geo::Motion*> failed_;  // the motions not found, in motion_cache_
  enum class Motion { kOff, kPlan, kRequire } motion_ = Motion::kPlan;
  bool confined_ = false;     // motion=require, head-space=parts
  bool motion_cost_ = false;  // cost=motion
  // cost=motion: per (from, to) of an effect's outcome, the cost it was given (the least).
  std::map<std::string, int64_t> outcome_cost_;
  std::vector<std::string> objects_;
  std::vector<int> body_of_;  // per object: body index, kActorObject, or -1
};

}  // namespace

BETTY_PLUGIN_RELAXED(GeometryPlugin, "geometry", "1.0", BETTY_CAP_DETERMINISTIC, kPredicates,
                     kEffects, kRelaxed, kInfluences)
