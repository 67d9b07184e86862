// The pieces of a scene that collision checks speak of: the environment, the actor's head and
// beak (an arm's hand), a body in one of its forms, a shape of an arm's link; and what the
// motion planner and the steps' solves pair up: a piece moving with the actor, an obstacle that
// stays, a pair of them to keep apart. Plain values; geometry/collision.h queries them and
// geometry/contacts.h says which pairs may touch.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "geometry/scene.h"

namespace betty::geometry {

struct Piece {
  enum Kind : uint8_t { kEnvironment, kHead, kBeak, kBody, kLink };
  Kind kind = kEnvironment;
  int body = -1;   // kBody: the index of the body in Scene::bodies
  int form = 0;    // kBody: its form (Body::kStraight or kBent), which says its shape
  int shape = -1;  // kLink: the index of the link shape among those the Collider was built with
  static Piece environment() { return {kEnvironment, -1}; }
  static Piece head() { return {kHead, -1}; }
  static Piece beak() { return {kBeak, -1}; }
  static Piece of_body(int b, int form = 0) { return {kBody, b, form}; }
  // Body b in the form it has in state s.
  static Piece of_body(const WorldState& s, int b) { return {kBody, b, s.bodies[b].form}; }
  static Piece link_shape(int k) { return {kLink, -1, 0, k}; }
  // The form is not compared: a body is one piece whatever its shape.
  bool operator==(const Piece& o) const {
    return kind == o.kind && body == o.body && shape == o.shape;
  }
  bool moves_with_actor() const { return kind == kHead || kind == kBeak; }
};

// A piece that moves with the actor, an obstacle that stays, and a pair of them to keep apart
// (the motion planner's and the steps' solves).
struct MovingPiece {
  Piece piece;
  Eigen::Isometry3d X_AP;  // the piece's frame in the actor's
};
struct Obstacle {
  Piece piece;
  Eigen::Isometry3d X_WO;
};
struct Pair {
  MovingPiece m;
  Obstacle o;
  bool padded = true;  // false for the pair that touches on purpose (beak and what it takes)
  // The motion check's bound on the pair's depth; 0: twice the contact tolerance (a pair that
  // touches on purpose at an end of a step: how deep it is there, and the tolerance).
  double allowed = 0;
};

// A collision shape fixed to a link of an arm (geometry/arm.h): the link's index in its chain and
// the shape's pose in the link frame L (cylinders and capsules along the shape frame's x, as
// everywhere in betty).
struct LinkShape {
  int link = 0;
  Shape shape;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
};

}  // namespace betty::geometry
