#include "geometry/contacts.h"

#include <cstdlib>

#include "geometry/arm.h"

namespace betty::geometry {

ContactRules::ContactRules(const Scene& scene, const std::vector<LinkShape>& links) {
  arm_ = scene.arm != nullptr;
  if (arm_) gripper_link_ = scene.arm->gripper.link;
  for (const LinkShape& l : arm_ ? scene.arm->shapes : links) link_of_shape_.push_back(l.link);
}

ContactRules::ContactRules(const Arm& arm) : arm_(true), gripper_link_(arm.gripper.link) {
  for (const LinkShape& l : arm.shapes) link_of_shape_.push_back(l.link);
}

int ContactRules::link_of(Piece p) const {
  if (p.kind == Piece::kLink) return link_of_shape_.at(p.shape);
  return p.moves_with_actor() ? gripper_link_ : -1;
}

bool ContactRules::same_actor(Piece a, Piece b) const {
  const int la = link_of(a), lb = link_of(b);
  if (la >= 0 && lb >= 0) return std::abs(la - lb) <= 1;
  return a.moves_with_actor() && b.moves_with_actor();
}

bool ContactRules::holds(Piece holder, Piece held, const WorldState& s) const {
  if (held.kind != Piece::kBody) return false;
  const int by = s.bodies[held.body].holder;
  if (holder.moves_with_actor()) return by == BodyState::kActor;
  if (holder.kind == Piece::kLink)
    return by == BodyState::kActor && link_of(holder) == gripper_link_;
  return holder.kind == Piece::kBody && by == holder.body;
}

bool ContactRules::stands_on(Piece a, Piece b) const {
  return (link_of(a) == 0 && b.kind == Piece::kEnvironment) ||
         (link_of(b) == 0 && a.kind == Piece::kEnvironment);
}

bool ContactRules::may_touch(Piece a, Piece b, const WorldState& s) const {
  return same_actor(a, b) || held_together(a, b, s) || stands_on(a, b);
}

bool ContactRules::joined_at_an_end(Piece moving, Piece obstacle, const WorldState& from,
                                    const WorldState& to) const {
  if (obstacle.kind != Piece::kBody) return false;
  if (held_by_actor(from, obstacle.body) == held_by_actor(to, obstacle.body)) return false;
  for (const WorldState* w : {&from, &to}) {
    const int holder = w->bodies[obstacle.body].holder;
    if (holder == BodyState::kActor && moving.kind == grip().kind) return true;
    if (holder >= 0 && moving.kind == Piece::kBody && moving.body == holder) return true;
  }
  return false;
}

bool ContactRules::joined_by_step(Piece toucher, int touched, Piece a, Piece b) {
  const bool by_toucher = a == toucher || (toucher.moves_with_actor() && a.moves_with_actor());
  return by_toucher && b == Piece::of_body(touched);
}

}  // namespace betty::geometry
