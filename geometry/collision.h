// Collision and distance queries on a Scene, through FCL (whose types stay in collision.cc).
//
//   Collider collider(scene);                       // FCL geometry built once per scene
//   Proximity d = collider.proximity(Piece::body(2), X_W2, Piece::environment(), I);
//   for (const Collision& c : collider.collisions(scene, state)) ...   // what penetrates
//
// A Piece is anything with a shape: the environment (the OctoMap tree), the crow's head and beak
// (an arm actor's hand: the head piece of the gripper link's shapes, and no beak), a body, and the
// shapes of an arm's links (geometry/arm.h). A piece of several shapes overlaps as its deepest
// and is as near as its nearest.
// proximity() gives a signed distance (negative: penetration depth), the nearest points and a unit
// normal along which moving the first piece separates it from the second. A pair FCL cannot answer
// (no result, no contact on an overlap) throws GeometryError: it is never reported as "no
// collision".
//
// A state is collision-free when no two pieces overlap by more than the scene's contact
// tolerance, except the pairs that may touch (geometry/contacts.h: the actor's own pieces, a
// holder and what it holds directly, an arm's base and what it stands on).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/contacts.h"
#include "geometry/pieces.h"
#include "geometry/scene.h"

namespace betty::geometry {

class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Proximity {
  double distance = 0;         // signed; negative: penetration depth
  Eigen::Vector3d on_a, on_b;  // nearest points in W (on an overlap: a deepest contact point)
  Eigen::Vector3d normal;      // unit, in W: moving piece a along it increases the distance
};

// An overlap: how deep, and along which unit normal (in W) moving piece a separates it.
struct Overlap {
  double depth = 0;  // > 0; infinity where FCL finds an overlap but no depth (mesh pairs)
  Eigen::Vector3d normal;
  Eigen::Vector3d point;  // a deepest contact point, in W
};

struct Collision {
  Piece a, b;
  double distance;  // < -contact tolerance
};

class Collider {
 public:
  // `links`: the shapes of an arm's links, pieces of kind kLink (Piece::link_shape(k) is
  // links[k]); their frame is the link's (frame_of with the link poses), so overlap() takes the
  // link pose and places the shape by its X_LS. A scene whose actor is an arm (Scene::arm) brings
  // its own (`links` empty or the same): its gripper link's shapes are the head, and
  // collisions() counts the other links where the state's joints (WorldState::q) put them
  // (neighbouring links exempt from each other, the base link from the environment). They are
  // not among pieces().
  explicit Collider(const Scene& scene, const std::vector<LinkShape>& links = {});
  ~Collider();
  Collider(const Collider&) = delete;
  Collider& operator=(const Collider&) = delete;

  // X_Wa, X_Wb: the frames of the pieces (the body frame, the actor frame for head and beak,
  // identity for the environment). At most one of them may be the environment.
  Proximity proximity(Piece a, const Eigen::Isometry3d& X_Wa, Piece b,
                      const Eigen::Isometry3d& X_Wb) const;

  // The deepest overlap of the two pieces, each grown by `padding` (0, or the scene's clearance
  // padding: the contact tolerance / 2, given at construction), or none. A collision query:
  // much cheaper than a distance when the pieces are apart, and exact for spheres and capsules
  // (a grown capsule is a capsule), within `padding` of exact for boxes and meshes.
  std::optional<Overlap> overlap(Piece a, const Eigen::Isometry3d& X_Wa, Piece b,
                                 const Eigen::Isometry3d& X_Wb, bool padded) const;
  double padding() const { return padding_; }

  // The frame of a piece in state s (as proximity() takes it). A link shape's frame is its link's,
  // which s does not hold: the second form takes the link poses in W (X_WL[i] of link i); the
  // first throws GeometryError for a link shape.
  Eigen::Isometry3d frame_of(Piece p, const Scene& scene, const WorldState& s) const;
  Eigen::Isometry3d frame_of(Piece p, const std::vector<Eigen::Isometry3d>& X_WL) const;
  // The link shapes it was built with (Piece::link_shape(k) is link_shapes()[k]).
  const std::vector<LinkShape>& link_shapes() const;
  // Which pairs may touch (built with the scene's actor and these link shapes).
  const ContactRules& contacts() const { return contacts_; }
  // Every pair that may not touch (contacts().may_touch) overlapping by more than the contact
  // tolerance. With `moved` given, only pairs with at least one piece from it.
  std::vector<Collision> collisions(const Scene& scene, const WorldState& s,
                                    const std::vector<Piece>* moved = nullptr) const;
  // Every piece of the scene (environment first if there is one, head, beak, bodies).
  std::vector<Piece> pieces() const;
  std::string name(Piece p, const Scene& scene) const;

  uint64_t queries() const { return queries_; }
  bool has_environment() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ContactRules contacts_;
  double padding_ = 0;
  mutable uint64_t queries_ = 0;
};

}  // namespace betty::geometry
