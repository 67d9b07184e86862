#include "geometry/contacts.h"

#include <cstdlib>

#include "geometry/arm.h"

namespace betty::geometry {

ContactRules::ContactRules(const Scene& scene, const std::vector<LinkShape>* links)
    : arm_(scene.arm != nullptr),
      gripper_link_(scene.arm ? scene.arm->gripper.link : -1),
      links_(links) {}

ContactRules::ContactRules(const Arm& arm)
    : arm_(true), gripper_link_(arm.gripper.link), links_(&arm.shapes) {}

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
