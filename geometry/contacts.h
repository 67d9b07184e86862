// Which pairs of pieces may overlap on purpose: one place for the rule that every collision check
// of betty asks (the collider's world check, the arm's link check, the motion's dense check and
// the steps' solves), so that a new exemption is one rule here and no check forgets it.
//
//   const ContactRules& rules = collider.contacts();   // or ContactRules(scene)
//   if (!rules.may_touch(a, b, s)) ...                  // a and b must be clear of each other
//
// In a world s, a pair may touch (overlap by any depth) when
//   1. both are the actor's own: the head and the beak of a crow; an arm's link shapes of one
//      link or of links neighbouring in the chain (joined at their joint), the hand (the head
//      piece) counting as the gripper link;
//   2. one holds the other directly: the actor (any of its pieces: the head, the beak, an arm's
//      hand or a gripper link shape) and a body in its grip, or a tool and the body hooked on it;
//   3. one cannot move and stands on the other: an arm's base link and the environment.
// A motion between two worlds (joined_at_an_end) exempts less: only a body taken, hooked or let
// go in the step, with the piece that grips it (a crow's beak, an arm's hand) or the tool that
// hooks it, at either end. A step's solve exempts the pair the step joins (joined_by_step) beside
// those of its world.
#pragma once

#include <cstdlib>
#include <vector>

#include "geometry/pieces.h"
#include "geometry/scene.h"

namespace betty::geometry {

class ContactRules {
 public:
  // The scene's actor (an arm's gripper link) and the link shapes (LinkShape::link) of the pieces
  // of kind kLink: an arm's (Arm::shapes), or those a Collider was built with. `links` must
  // outlive the rules (it is not copied); null: none.
  ContactRules() = default;
  ContactRules(const Scene& scene, const std::vector<LinkShape>* links);
  // An arm's (its gripper link and shapes), whatever the scene's actor.
  explicit ContactRules(const Arm& arm);

  // Rules 1-3 in world s.
  bool may_touch(Piece a, Piece b, const WorldState& s) const;
  // Rule 1 alone: the actor's own pieces (needs no world).
  bool same_actor(Piece a, Piece b) const;
  // Rule 2 alone, one way: `holder` holds body `held` directly in s.
  bool holds(Piece holder, Piece held, const WorldState& s) const;
  // Rule 2 both ways.
  bool held_together(Piece a, Piece b, const WorldState& s) const {
    return holds(a, b, s) || holds(b, a, s);
  }
  // Rule 3.
  bool stands_on(Piece a, Piece b) const;

  // The motion from `from` to `to`: `moving` (a piece that moves with the actor) and `obstacle`
  // (a body that does not) touch on purpose at an end of the step: the obstacle is taken, hooked
  // or let go in it (carried at one end only), and `moving` grips it (a crow's beak, an arm's
  // hand) or is the tool it hangs on, in either world.
  bool joined_at_an_end(Piece moving, Piece obstacle, const WorldState& from,
                        const WorldState& to) const;
  // A step that brings `toucher` into contact with body `touched` (a grasp: the actor's pieces,
  // as one; a hook: the tool): the pair (a, b), a moving and b an obstacle, is the one it joins.
  static bool joined_by_step(Piece toucher, int touched, Piece a, Piece b);

  // The link of an arm's piece (a link shape, or the hand: the gripper link), else -1.
  int link_of(Piece p) const;
  // The piece that grips what the actor takes: the beak, or an arm's hand (the head piece).
  Piece grip() const { return arm_ ? Piece::head() : Piece::beak(); }

 private:
  bool arm_ = false;
  int gripper_link_ = -1;
  const std::vector<LinkShape>* links_ = nullptr;
};

// Asked for every pair of every check: inline.
inline int ContactRules::link_of(Piece p) const {
  if (p.kind == Piece::kLink) return (*links_)[p.shape].link;
  return p.moves_with_actor() ? gripper_link_ : -1;
}

inline bool ContactRules::same_actor(Piece a, Piece b) const {
  const int la = link_of(a), lb = link_of(b);
  if (la >= 0 && lb >= 0) return std::abs(la - lb) <= 1;
  return a.moves_with_actor() && b.moves_with_actor();
}

inline bool ContactRules::holds(Piece holder, Piece held, const WorldState& s) const {
  if (held.kind != Piece::kBody) return false;
  const int by = s.bodies[held.body].holder;
  if (holder.moves_with_actor()) return by == BodyState::kActor;
  if (holder.kind == Piece::kLink)
    return by == BodyState::kActor && link_of(holder) == gripper_link_;
  return holder.kind == Piece::kBody && by == holder.body;
}

inline bool ContactRules::stands_on(Piece a, Piece b) const {
  return (b.kind == Piece::kEnvironment && link_of(a) == 0) ||
         (a.kind == Piece::kEnvironment && link_of(b) == 0);
}

inline bool ContactRules::may_touch(Piece a, Piece b, const WorldState& s) const {
  return same_actor(a, b) || held_together(a, b, s) || stands_on(a, b);
}

}  // namespace betty::geometry
