// Letting go and coming to rest (geometry/steps.h: release, unhook, settle).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/arm.h"
#include "geometry/physics.h"
#include "geometry/steps_internal.h"

namespace betty::geometry {

using namespace steps_detail;

namespace {
constexpr double kLevelAngle = 0.05;  // rad: a body laid down lies within it of how it lay
}  // namespace

std::optional<WorldState> Steps::let_go(const WorldState& s, Piece holder, int x) const {
  WorldState next = s;
  next.bodies[x].holder = BodyState::kFree;
  // A grip or a hook may overlap what it holds: once let go, the actor draws back along the
  // normal of the overlap until they only touch.
  std::vector<Piece> moved = actor_pieces();
  for (size_t b = 0; b < next.bodies.size(); ++b)
    if (held_by_actor(next, static_cast<int>(b)))
      moved.push_back(Piece::of_body(next, static_cast<int>(b)));
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::optional<Overlap> o;
    for (Piece p : holder.moves_with_actor() ? actor_pieces() : std::vector<Piece>{holder}) {
      auto d = collider_.overlap(p, collider_.frame_of(p, scene_, next), Piece::of_body(next, x),
                                 next.bodies[x].X_WB, false);
      if (d && (!o || d->depth > o->depth)) o = d;
    }
    if (!o || o->depth <= 0.5 * scene_.tolerances.contact) break;
    if (!std::isfinite(o->depth)) return std::nullopt;
    Eigen::Isometry3d back = next.X_WA;
    back.translation() += o->normal * (o->depth + 0.5 * collider_.padding());
    if (!place(next, back)) return std::nullopt;
  }
  if (!settle(next, x)) return std::nullopt;
  next = quantised(scene_, next);
  for (size_t b = 0; b < next.bodies.size(); ++b) {
    if (static_cast<int>(b) == x || root_holder(next, static_cast<int>(b)) == x)
      moved.push_back(Piece::of_body(next, static_cast<int>(b)));
  }
  if (!collider_.collisions(scene_, next, &moved).empty()) return std::nullopt;
  return next;
}

namespace {

// Whether the group (its pieces `moved`) is clear of what it may rest on: the environment and
// the bodies that stay (not the actor and its chain, which draw back next).
bool clear_of_support(const Scene& scene, const Collider& collider, const WorldState& w,
                      const std::vector<Piece>& moved) {
  for (const Collision& c : collider.collisions(scene, w, &moved)) {
    Piece other = std::find(moved.begin(), moved.end(), c.a) != moved.end() ? c.b : c.a;
    if (other.moves_with_actor() || other.kind == Piece::kLink) continue;
    if (other.kind == Piece::kBody && held_by_actor(w, other.body)) continue;
    return false;
  }
  return true;
}

WorldState moved_by(const WorldState& w, const std::vector<int>& group,
                    const Eigen::Isometry3d& delta) {
  WorldState out = w;
  for (int b : group) out.bodies[b].X_WB = delta * w.bodies[b].X_WB;
  return out;
}

}  // namespace

bool lower_onto_support(const Scene& scene, const Collider& collider, WorldState& s, int x,
                        double max_drop) {
  const std::vector<int> group = body_group(s, x);
  std::vector<Piece> moved;
  for (int b : group) moved.push_back(Piece::of_body(s, b));
  if (!clear_of_support(scene, collider, s, moved)) return true;
  // Straight down until it rests on something: coarse steps, then bisection.
  constexpr double kStep = 0.005;
  auto dropped = [&](double d) {
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.translation() = Eigen::Vector3d(0, 0, -d);
    return moved_by(s, group, delta);
  };
  double free_at = 0, blocked_at = -1;
  for (double d = kStep; d <= max_drop + 1e-12; d += kStep) {
    if (!clear_of_support(scene, collider, dropped(d), moved)) {
      blocked_at = d;
      break;
    }
    free_at = d;
  }
  if (blocked_at < 0) return false;  // nothing below: it would fall out of the world
  // It comes to rest on the surface, not in it: at most a quarter of the contact tolerance deep
  // in what it rests on (measured exactly for spheres and capsules on voxels), where the
  // tolerance alone would let it sink to almost all of it, and every later move from there, in
  // the chain or the beak, would start in contact and deepen it.
  const double rest_depth = 0.25 * scene.tolerances.contact;
  const std::vector<Piece> pieces = collider.pieces();
  auto shallow = [&](const WorldState& w) {
    for (Piece m : moved) {
      const Eigen::Isometry3d X_m = collider.frame_of(m, scene, w);
      for (Piece o : pieces) {
        if (std::find(moved.begin(), moved.end(), o) != moved.end()) continue;
        if (o.moves_with_actor()) continue;
        if (o.kind == Piece::kBody && held_by_actor(w, o.body)) continue;
        if (o.kind == Piece::kBody) o.form = w.bodies[o.body].form;
        if (collider.contacts().may_touch(m, o, w)) continue;
        const std::optional<Overlap> k =
            collider.overlap(m, X_m, o, collider.frame_of(o, scene, w), false);
        if (k && k->depth > rest_depth) return false;
      }
    }
    return true;
  };
  while (blocked_at - free_at > rest_depth) {
    double mid = 0.5 * (free_at + blocked_at);
    const WorldState w = dropped(mid);
    (clear_of_support(scene, collider, w, moved) && shallow(w) ? free_at : blocked_at) = mid;
  }
  s = dropped(free_at);
  return true;
}

std::vector<int> moved_roots(const Scene& scene, const WorldState& before, const WorldState& after,
                             const std::vector<int>& roots, double threshold) {
  std::vector<std::pair<double, int>> moved;
  for (int root : roots) {
    double most = 0;
    for (int b : body_group(before, root)) {
      const Eigen::Isometry3d d = before.bodies[b].X_WB.inverse() * after.bodies[b].X_WB;
      const double r = bounding_radius(scene.bodies[b].shape_in(before.bodies[b].form));
      most = std::max(most, d.translation().norm() + Eigen::AngleAxisd(d.rotation()).angle() * r);
    }
    if (most > threshold) moved.emplace_back(after.bodies[root].X_WB.translation().z(), root);
  }
  std::sort(moved.begin(), moved.end());
  std::vector<int> out;
  for (const auto& [z, root] : moved) out.push_back(root);
  return out;
}

bool take_engine_poses(const Scene& scene, const Collider& collider, WorldState& s,
                       const WorldState& engine, const std::vector<int>& roots, std::string* why) {
  WorldState out = s;
  for (int root : roots) {
    const std::vector<int> g = body_group(s, root);
    std::vector<Piece> pieces_g;
    for (int b : g) {
      out.bodies[b].X_WB = engine.bodies[b].X_WB;
      pieces_g.push_back(Piece::of_body(out, b));
    }
    bool placed = false;
    for (double lift : {1.0, 2.0, 4.0}) {
      WorldState up = moved_by(
          out, g, Eigen::Isometry3d(Eigen::Translation3d(0, 0, lift * scene.tolerances.contact)));
      if (!clear_of_support(scene, collider, up, pieces_g)) continue;
      if (!lower_onto_support(scene, collider, up, root)) break;
      out = up;
      placed = true;
      break;
    }
    if (!placed) {
      if (why) *why = "'" + scene.bodies[root].name + "' comes to rest wedged in what it rests on";
      return false;
    }
  }
  s = out;
  return true;
}

bool Steps::settle(WorldState& s, int x, std::string* why) const {
  const std::vector<int> group = body_group(s, x);
  std::vector<Piece> moved;
  for (int b : group) moved.push_back(Piece::of_body(s, b));
  // in collision where it is: the caller's check refuses it
  if (!clear_of_support(scene_, collider_, s, moved)) return true;
  WorldState laid = s;
  if (!lay_down(laid, x, why)) return false;
  // Let go where it lies (within lies_as_laid of the pose it is laid down to), it comes to rest
  // from there. Let go higher (the actor could not lay it down), it falls from where it was let
  // go, as the engine has it: so it does when the plan is replayed (geometry/replay.h).
  if (scene_.physics.settle && !lies_as_laid(s.bodies[x].X_WB, laid.bodies[x].X_WB))
    return settle_from_support(s, x, group, why);
  s = std::move(laid);
  if (!scene_.physics.settle) return true;
  return settle_from_support(s, x, group, why);
}

bool Steps::lies_as_laid(const Eigen::Isometry3d& X_held, const Eigen::Isometry3d& X_laid) {
  constexpr double kLaidDistance = 0.003, kLaidAngle = kLevelAngle;
  return (X_held.translation() - X_laid.translation()).norm() <= kLaidDistance &&
         angle_between(X_held, X_laid) <= kLaidAngle;
}

bool Steps::lay_down(WorldState& s, int x, std::string* why) const {
  const std::vector<int> group = body_group(s, x);
  std::vector<Piece> moved;
  for (int b : group) moved.push_back(Piece::of_body(s, b));
  // Lie as in the initial world, turned about the vertical to keep the heading.
  const Body& body = scene_.bodies[x];
  const int form = s.bodies[x].form;
  const Eigen::Vector3d along_B = body.frame("tip", form) - body.frame("handle", form);
  const Eigen::Isometry3d& X_now = s.bodies[x].X_WB;
  const Eigen::Matrix3d& R_init = scene_.initial.bodies[x].X_WB.rotation();
  Eigen::Vector3d a0 = R_init * along_B, a1 = X_now.rotation() * along_B;
  a0.z() = 0;
  a1.z() = 0;
  if (a0.norm() > 1e-9 && a1.norm() > 1e-9) {
    double turn = std::atan2(a0.x() * a1.y() - a0.y() * a1.x(), a0.dot(a1));
    Eigen::Matrix3d R_rest = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * R_init;
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.linear() = R_rest * X_now.rotation().transpose();
    delta.translation() = X_now.translation() - delta.linear() * X_now.translation();
    WorldState level = moved_by(s, group, delta);
    if (clear_of_support(scene_, collider_, level, moved)) s = level;
  }
  if (!lower_onto_support(scene_, collider_, s, x)) {
    if (why) *why = "'" + body.name + "' would fall out of the world: nothing below it";
    return false;
  }
  return true;
}

std::optional<WorldState> Steps::placed(const WorldState& s, int x) const {
  WorldState low = s;
  low.bodies[x].holder = BodyState::kFree;
  std::vector<Piece> group_pieces;
  for (int b : body_group(low, x)) group_pieces.push_back(Piece::of_body(low, b));
  if (!clear_of_support(scene_, collider_, low, group_pieces) || !lay_down(low, x))
    return std::nullopt;
  const Eigen::Isometry3d delta = low.bodies[x].X_WB * s.bodies[x].X_WB.inverse();
  if (delta.translation().norm() < 0.002 &&
      angle_between(delta, Eigen::Isometry3d::Identity()) < 0.02)
    return std::nullopt;
  const Eigen::Isometry3d X_WA = delta * s.X_WA;
  if (!head_within(X_WA.translation(), 0)) return std::nullopt;
  WorldState via = s;
  if (!place(via, X_WA)) return std::nullopt;
  std::vector<Piece> chain = actor_pieces();
  for (size_t b = 0; b < via.bodies.size(); ++b)
    if (held_by_actor(via, static_cast<int>(b)))
      chain.push_back(Piece::of_body(via, static_cast<int>(b)));
  via = quantised(scene_, via);
  if (!collider_.collisions(scene_, via, &chain).empty()) return std::nullopt;
  return via;
}

bool Steps::settle_from_support(WorldState& s, int x, const std::vector<int>& group,
                                std::string* why) const {
  // From there, physics: it tips, rolls or slides where nothing holds it. What it lies on among
  // the free bodies moves too (a ball under a stick rolls away from under it); the rest of the
  // world stays.
  std::vector<int> roots{x};
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    const int o = static_cast<int>(b);
    if (s.bodies[b].holder != BodyState::kFree || o == x) continue;
    const double r_o = bounding_radius(scene_.bodies[b].shape_in(s.bodies[b].form));
    bool touches = false;
    for (int g : group) {
      const double r_g = bounding_radius(scene_.bodies[g].shape_in(s.bodies[g].form));
      if ((s.bodies[g].X_WB.translation() - s.bodies[b].X_WB.translation()).norm() >
          r_o + r_g + 2 * scene_.tolerances.contact)
        continue;
      for (int m : body_group(s, o)) {
        const Proximity d = collider_.proximity(Piece::of_body(s, g), s.bodies[g].X_WB,
                                                Piece::of_body(s, m), s.bodies[m].X_WB);
        // It lies on it (the way out of the contact is upward for the falling body): the
        // support moves too.
        if (d.distance < 2 * scene_.tolerances.contact && d.normal.z() > 0.5) touches = true;
      }
    }
    if (touches) roots.push_back(o);
  }
  std::optional<WorldState> rest = simulate(s, roots, false, why);
  if (!rest) return false;
  // Where something moved (it tips, rolls, slides), what it may have hit on the way moves too:
  // every free body near it where it started or where it came to rest (their balls about the
  // centres within 1 cm of each other) is simulated with it, from the start.
  if (!moved_roots(scene_, s, *rest, roots, scene_.tolerances.contact).empty()) {
    std::vector<int> more = roots;
    for (size_t b = 0; b < s.bodies.size(); ++b) {
      const int o = static_cast<int>(b);
      if (s.bodies[b].holder != BodyState::kFree ||
          std::find(more.begin(), more.end(), o) != more.end())
        continue;
      const double r_o = bounding_radius(scene_.bodies[b].shape_in(s.bodies[b].form));
      bool near = false;
      for (int r : roots)
        for (int g : body_group(s, r)) {
          const double r_g = bounding_radius(scene_.bodies[g].shape_in(s.bodies[g].form));
          for (const WorldState* w : {&s, &*rest})
            if ((w->bodies[g].X_WB.translation() - s.bodies[b].X_WB.translation()).norm() <=
                r_o + r_g + 0.01)
              near = true;
        }
      if (near) more.push_back(o);
    }
    if (more.size() > roots.size()) {
      roots = std::move(more);
      rest = simulate(s, roots, false, why);
      if (!rest) return false;
    }
  }
  // Every group that stayed (within the contact tolerance at every point) lies where it was:
  // physics confirms that it rests there, and letting a thing go where it was taken gives back
  // the same world bytes. Every other one takes the engine's pose.
  return take_engine_poses(scene_, collider_, s, *rest,
                           moved_roots(scene_, s, *rest, roots, scene_.tolerances.contact), why);
}

std::optional<WorldState> Steps::simulate(const WorldState& s, const std::vector<int>& roots,
                                          bool chain_fixed, std::string* why) const {
  SettleReport report;
  std::optional<WorldState> rest;
  try {
    rest = physics_.settle(s, roots, &report, chain_fixed);
  } catch (const std::runtime_error& e) {  // the engine refuses the model or fails in it
    rest.reset();
    report.why = e.what();
  }
  ++stats_.settles;
  stats_.simulated_seconds += report.seconds;
  if (!rest && why) *why = report.why;
  return rest;
}

bool Steps::drag_settle(WorldState& next, int x, std::string* why) const {
  if (!scene_.physics.settle) return true;
  const int tool = next.bodies[x].holder;
  if (tool < 0) return true;
  // Whether x (with what hangs on it), resting at `rest`, still touches the tool.
  auto on_tool = [&](const WorldState& rest) {
    for (int m : body_group(rest, x)) {
      const Proximity d = collider_.proximity(Piece::of_body(rest, tool), rest.bodies[tool].X_WB,
                                              Piece::of_body(rest, m), rest.bodies[m].X_WB);
      if (d.distance < 2 * scene_.tolerances.contact) return true;
    }
    return false;
  };
  // Resting on its support alone where the drag leaves it (dragged along the table), or within
  // reach of the tip once come to rest (it settles the last millimetre onto the table)? Then it
  // lies there, whatever the tip does (a hook may overlap what it holds by the tolerance, which
  // the engine would take for a push).
  // (Lowered onto what is below first, so that a body lying a hair above the table is judged
  // lying on it, most often without a simulation.)
  WorldState low = next;  // as it is where nothing is below
  lower_onto_support(scene_, collider_, low, x);
  std::optional<WorldState> rest = simulate(low, {x}, false, nullptr);
  if (rest) {
    const std::vector<int> moved = moved_roots(scene_, next, *rest, {x}, scene_.tolerances.contact);
    if (moved.empty()) return true;
    if (on_tool(*rest)) return take_engine_poses(scene_, collider_, next, *rest, moved, why);
  }
  // Else it hangs on the tool, or falls onto what is below and leans on the tip.
  rest = simulate(next, {x}, true, why);
  if (!rest) return false;
  const std::vector<int> moved = moved_roots(scene_, next, *rest, {x}, scene_.tolerances.contact);
  if (moved.empty()) return true;
  if (!on_tool(*rest)) {
    if (why) *why = "'" + scene_.bodies[x].name + "' slips off '" + scene_.bodies[tool].name + "'";
    return false;
  }
  return take_engine_poses(scene_, collider_, next, *rest, moved, why);
}

std::optional<StepOutcome> Steps::release_here(const WorldState& s_held, int x) const {
  // The beak lays x down on its support first, as a hand places a thing, where it can (the
  // step's motion then passes through that pose: StepOutcome::via), and lets go there.
  const std::optional<WorldState> laid = placed(s_held, x);
  const WorldState& s = laid ? *laid : s_held;
  std::optional<StepOutcome> out = release_at(s, x);
  if (out && laid) {
    out->motion += motion(s_held, laid->X_WA);
    out->via = *laid;
  }
  return out;
}

std::optional<StepOutcome> Steps::release_at(const WorldState& s, int x) const {
  std::optional<WorldState> next = let_go(s, Piece::head(), x);
  // With the beak empty the crow draws back to its rest pose (the world file's), so that worlds
  // differ only where things are, not where the head last stopped; where the rest pose is
  // blocked it stays.
  WorldState rest = s;
  rest.bodies[x].holder = BodyState::kFree;
  if (next) {
    rest = *next;
  } else if (!settle(rest, x)) {
    return std::nullopt;
  }
  move_actor(rest, scene_.initial.X_WA);
  rest.q = scene_.initial.q;
  rest = quantised(scene_, rest);
  bool empty = std::none_of(rest.bodies.begin(), rest.bodies.end(),
                            [](const BodyState& b) { return b.holder == BodyState::kActor; });
  std::vector<Piece> moved = actor_pieces();
  moved.push_back(Piece::of_body(x));
  if (empty && collider_.collisions(scene_, rest, &moved).empty())
    return StepOutcome{rest, motion(s, rest.X_WA)};
  if (!next) return std::nullopt;
  return StepOutcome{*next, motion(s, next->X_WA)};
}

namespace {

// The memo's key: which step, its bodies, and the world's bytes.
std::string memo_key(const Scene& scene, const WorldState& s, char step, int x, int y) {
  std::string key(1, step);
  key += std::to_string(x) + ',' + std::to_string(y) + ':';
  key += encode(scene, s);
  return key;
}

// At most so many let-go outcomes are kept; then the memo starts again.
constexpr size_t kMemoSize = 100000;

}  // namespace

std::optional<StepOutcome> Steps::release(const WorldState& s, int x) const {
  if (s.bodies[x].holder != BodyState::kActor) return std::nullopt;
  std::string key = memo_key(scene_, s, 'r', x, -1);
  if (auto it = let_go_memo_.find(key); it != let_go_memo_.end()) return it->second;
  if (let_go_memo_.size() >= kMemoSize) let_go_memo_.clear();
  std::optional<StepOutcome> out = carry_and_release(s, x);
  let_go_memo_.emplace(std::move(key), out);
  return out;
}

int Steps::tidy_pose(const WorldState& from, int x) const {
  // Let go where it lies (laid down first, or held there), lying as it lay in the initial world
  // (about the vertical it may turn): else it stands or leans where it could not be levelled (a
  // wire stood in a tube), which counts as a drop.
  WorldState laid = from;
  laid.bodies[x].holder = BodyState::kFree;
  if (!lay_down(laid, x)) return 0;
  const Eigen::Isometry3d& X_laid = laid.bodies[x].X_WB;
  // (A ball lies as it lay whichever way it has turned.)
  const Eigen::Matrix3d R_init = scene_.initial.bodies[x].X_WB.rotation();
  const bool round = std::holds_alternative<Sphere>(scene_.bodies[x].shape_in(from.bodies[x].form));
  const bool level =
      round || (X_laid.rotation() * R_init.transpose() * Eigen::Vector3d::UnitZ()).z() >
                   std::cos(kLevelAngle);
  if (!clear_of_others(from, laid, x)) return 0;
  // Tidy where it is laid down: lying as it lay, and evidently at rest there (with physics: its
  // centre of mass over its support by a margin, not balanced on a table's edge).
  return lies_as_laid(from.bodies[x].X_WB, X_laid) && level &&
                 (!scene_.physics.settle || physics_.rests_statically(laid, x))
             ? 2
             : 1;
}

bool Steps::clear_of_others(const WorldState& before, const WorldState& after, int x) const {
  const std::vector<int> group = body_group(after, x);
  const double tol = scene_.tolerances.contact;
  for (size_t b = 0; b < after.bodies.size(); ++b) {
    const int o = static_cast<int>(b);
    if (std::find(group.begin(), group.end(), o) != group.end()) continue;
    if (after.bodies[b].holder != BodyState::kFree || before.bodies[b].holder != BodyState::kFree)
      continue;
    const Eigen::Isometry3d& X0 = before.bodies[b].X_WB;
    const Eigen::Isometry3d& X1 = after.bodies[b].X_WB;
    if ((X1.translation() - X0.translation()).norm() > tol || angle_between(X0, X1) > 0.02)
      return false;
    const double r_o = bounding_radius(scene_.bodies[b].shape_in(after.bodies[b].form));
    for (int g : group) {
      const double r_g = bounding_radius(scene_.bodies[g].shape_in(after.bodies[g].form));
      if ((after.bodies[g].X_WB.translation() - X1.translation()).norm() > r_o + r_g + 2 * tol)
        continue;
      const Proximity d = collider_.proximity(Piece::of_body(after, g), after.bodies[g].X_WB,
                                              Piece::of_body(after, o), X1);
      if (d.distance < 2 * tol) return false;
    }
  }
  return true;
}

int Steps::tidy_release(const WorldState& from, const WorldState& next, int x) const {
  const int pose = tidy_pose(from, x);
  if (pose == 0) return 0;
  // At rest where it was laid (not fallen from it, off an edge or a ball, by more than 1 cm),
  // nothing else moved, and x touches nothing else free.
  WorldState laid = from;
  laid.bodies[x].holder = BodyState::kFree;
  lay_down(laid, x);
  constexpr double kFallDrop = 0.01;
  if (next.bodies[x].X_WB.translation().z() < laid.bodies[x].X_WB.translation().z() - kFallDrop)
    return 0;
  return clear_of_others(from, next, x) ? pose : 0;
}

std::optional<StepOutcome> Steps::carry_and_release(const WorldState& s, int x) const {
  // Where it is held, if it comes to rest there tidily (tidy_release); else carried first,
  // horizontally, the nearest pose first, to where it does; else the tidiest outcome found.
  std::optional<StepOutcome> best = release_here(s, x);
  int best_level = best ? tidy_release(best->via ? *best->via : s, best->state, x) : -1;
  if (best_level == 2) return best;
  const Body& body = scene_.bodies[x];
  const int form = s.bodies[x].form;
  Eigen::Vector3d u =
      s.bodies[x].X_WB.rotation() * (body.frame("tip", form) - body.frame("handle", form));
  u.z() = 0;
  if (u.norm() < 1e-9) u = s.X_WA.rotation() * Eigen::Vector3d::UnitX();
  u.z() = 0;
  if (u.norm() < 1e-9) return best;
  u.normalize();
  std::vector<Piece> chain = actor_pieces();
  for (size_t b = 0; b < s.bodies.size(); ++b)
    if (held_by_actor(s, static_cast<int>(b)))
      chain.push_back(Piece::of_body(s, static_cast<int>(b)));
  // One carry: the head (with its chain, rigidly) turned by `yaw` about the vertical through
  // it and moved by `shift`; none where the head leaves its region or the chain collides.
  auto carried_to = [&](double yaw, const Eigen::Vector3d& shift) -> std::optional<WorldState> {
    Eigen::Isometry3d X_WA = s.X_WA;
    X_WA.linear() =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_WA.linear();
    X_WA.translation() += shift;
    if (!head_within(X_WA.translation(), 0)) return std::nullopt;
    WorldState carried = s;
    if (!place(carried, X_WA)) return std::nullopt;
    if (!collider_.collisions(scene_, carried, &chain).empty()) return std::nullopt;
    return carried;
  };
  // The release from there, simulated; true where it is as tidy as `want` (then `best`).
  auto release_from = [&](WorldState carried, int want) {
    std::optional<StepOutcome> out = release_here(carried, x);
    if (!out) return false;
    out->motion += motion(s, carried.X_WA);
    if (!out->via) out->via = std::move(carried);  // (else: carried, then laid down there)
    const int level = tidy_release(*out->via, out->state, x);
    if (level > best_level) {
      best_level = level;
      best = std::move(out);
    }
    return level >= want;
  };
  constexpr double kPi = 3.14159265358979323846;
  // Moved horizontally, along the tool's heading or turned from it, the nearest first.
  std::vector<std::pair<double, Eigen::Vector3d>> moves;
  for (double d : {0.005, 0.01, 0.02, 0.04, 0.07, 0.10, 0.15})
    for (double turn : {0.0, kPi / 4, -kPi / 4, kPi / 2, -kPi / 2, kPi})
      moves.emplace_back(0.0, d * (Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * u));
  // Turned about the vertical (to lie along a table's edge, or clear of a stick in front),
  // then moved along the new heading or back from it.
  for (double yaw : {kPi / 4, -kPi / 4, kPi / 2, -kPi / 2})
    for (double d : {0.0, 0.02, 0.04, -0.02, 0.07})
      moves.emplace_back(yaw, d * (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * u));
  // The release is simulated only where laying the tool down there looks tidy without the
  // physics (tidy_pose 2), in this order; where none is tidy, where it would drop onto a clear
  // place (tidy_pose 1), the lowest drop first (a drop from higher lands less predictably).
  std::vector<std::pair<double, WorldState>> drops;
  for (const auto& [yaw, shift] : moves) {
    std::optional<WorldState> carried = carried_to(yaw, shift);
    if (!carried) continue;
    const std::optional<WorldState> laid = placed(*carried, x);
    const WorldState& from = laid ? *laid : *carried;
    const int pose = tidy_pose(from, x);
    if (pose == 2 && release_from(*carried, 2)) return best;
    if (pose == 1 && best_level < 1) {
      WorldState low = from;
      low.bodies[x].holder = BodyState::kFree;
      lay_down(low, x);
      drops.emplace_back(
          from.bodies[x].X_WB.translation().z() - low.bodies[x].X_WB.translation().z(),
          std::move(*carried));
    }
  }
  if (best_level >= 1) return best;
  std::stable_sort(drops.begin(), drops.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // (The lowest few only: each is simulated, and where the lowest do not land clear, the higher
  // ones, which land less predictably, seldom do: a bent wire over a tube simulated 60 drops,
  // 250 ms a release.)
  constexpr size_t kMaxDrops = 8;
  if (drops.size() > kMaxDrops) drops.resize(kMaxDrops);
  for (auto& [height, carried] : drops)
    if (release_from(std::move(carried), 1)) return best;
  return best;
}

std::optional<StepOutcome> Steps::unhook(const WorldState& s, int x, int y) const {
  if (s.bodies[x].holder != y) return std::nullopt;
  std::string key = memo_key(scene_, s, 'u', x, y);
  if (auto it = let_go_memo_.find(key); it != let_go_memo_.end()) return it->second;
  if (let_go_memo_.size() >= kMemoSize) let_go_memo_.clear();
  std::optional<StepOutcome> out;
  if (std::optional<WorldState> next = let_go(s, Piece::of_body(s, y), x))
    out = StepOutcome{*next, motion(s, next->X_WA)};
  let_go_memo_.emplace(std::move(key), out);
  return out;
}

}  // namespace betty::geometry
