// An overlap check by FCL directly, independent of geometry::Collider, for the tests.
#pragma once

#include <fcl/fcl.h>
#include <gtest/gtest.h>
#include <octomap/octomap.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "geometry/arm.h"
#include "geometry/collision.h"
#include "geometry/scene.h"

namespace betty::geometry {

// FCL's geometry for a betty shape whose frame is X_WS, and where FCL must place it (FCL's
// cylinders and capsules lie along z, betty's along x).
inline std::pair<std::shared_ptr<fcl::CollisionGeometryd>, Eigen::Isometry3d> fcl_shape(
    const Shape& shape, const Eigen::Isometry3d& X_WS) {
  Eigen::Isometry3d along_x = Eigen::Isometry3d::Identity();
  along_x.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  if (auto* cap = std::get_if<Capsule>(&shape))
    return {std::make_shared<fcl::Capsuled>(cap->radius, cap->length), X_WS * along_x};
  if (auto* sp = std::get_if<Sphere>(&shape))
    return {std::make_shared<fcl::Sphered>(sp->radius), X_WS};
  if (auto* box = std::get_if<Box>(&shape)) return {std::make_shared<fcl::Boxd>(box->size), X_WS};
  if (auto* cyl = std::get_if<Cylinder>(&shape))
    return {std::make_shared<fcl::Cylinderd>(cyl->radius, cyl->length), X_WS * along_x};
  ADD_FAILURE() << "shape not covered by this check";
  return {nullptr, X_WS};
}

// The scene's environment as FCL's own octree.
inline std::shared_ptr<fcl::CollisionGeometryd> fcl_environment(const Scene& scene) {
  return std::make_shared<fcl::OcTreed>(
      std::const_pointer_cast<octomap::OcTree>(scene.environment->tree));
}

// The deepest penetration FCL's collide reports between two placed geometries (0: none).
// A sphere or capsule as the segment (in W) and radius it is the ball-sweep of; false otherwise.
inline bool as_swept_ball(const fcl::CollisionGeometryd& g, const Eigen::Isometry3d& X,
                          Eigen::Vector3d& p, Eigen::Vector3d& q, double& r) {
  if (auto* c = dynamic_cast<const fcl::Capsuled*>(&g)) {
    p = X * Eigen::Vector3d(0, 0, -c->lz / 2);
    q = X * Eigen::Vector3d(0, 0, c->lz / 2);
    r = c->radius;
    return true;
  }
  if (auto* s = dynamic_cast<const fcl::Sphered*>(&g)) {
    p = q = X.translation();
    r = s->radius;
    return true;
  }
  return false;
}

// A sphere or a capsule (segment p-q, radius r) against the occupied leaves of an octree: per
// leaf box near it, r less the distance of the segment from the box (a ternary search along the
// segment: the distance to a box is convex), or, where the segment enters the box, r plus the
// depth of its deepest sampled point inside the box (the least it must move to get out). Not
// through FCL: libccd's penetration depth of a capsule lying on a voxel can come out several
// times too deep (6.2 mm along the table for a stick 0.9 mm in it).
inline double swept_ball_into_tree(const octomap::OcTree& tree, const Eigen::Vector3d& p,
                                   const Eigen::Vector3d& q, double r) {
  const Eigen::Vector3d lo = p.cwiseMin(q).array() - r, hi = p.cwiseMax(q).array() + r;
  double worst = 0;
  for (auto it = tree.begin_leafs_bbx(octomap::point3d(lo.x(), lo.y(), lo.z()),
                                      octomap::point3d(hi.x(), hi.y(), hi.z())),
            end = tree.end_leafs_bbx();
       it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d centre(c.x(), c.y(), c.z());
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(it.getSize() / 2);
    const Eigen::Vector3d b0 = centre - half, b1 = centre + half;
    auto to_box = [&](double t) {
      const Eigen::Vector3d x = p + t * (q - p);
      return (b0 - x).cwiseMax(x - b1).cwiseMax(0.0).norm();
    };
    double l = 0, h = 1;
    for (int i = 0; i < 100; ++i) {
      const double m1 = l + (h - l) / 3, m2 = h - (h - l) / 3;
      if (to_box(m1) < to_box(m2)) {
        h = m2;
      } else {
        l = m1;
      }
    }
    const double gap = std::min({to_box(0), to_box(1), to_box((l + h) / 2)});
    if (gap > 0) {
      worst = std::max(worst, r - gap);
      continue;
    }
    double inside = 0;
    for (int i = 0; i <= 400; ++i) {
      const Eigen::Vector3d x = p + (i / 400.0) * (q - p);
      if ((x.array() < b0.array()).any() || (x.array() > b1.array()).any()) continue;
      inside = std::max(inside, (x - b0).cwiseMin(b1 - x).minCoeff());
    }
    worst = std::max(worst, r + inside);
  }
  return worst;
}

inline double fcl_penetration(std::shared_ptr<fcl::CollisionGeometryd> a,
                              const Eigen::Isometry3d& X_Wa,
                              std::shared_ptr<fcl::CollisionGeometryd> b,
                              const Eigen::Isometry3d& X_Wb) {
  // Spheres and capsules exactly: r1 + r2 less the distance of their segments, found by a
  // ternary search over the first segment (the distance to the second is convex along it),
  // not through FCL: libccd's penetration depth of crossing capsules is not exact.
  Eigen::Vector3d p1, q1, p2, q2;
  double r1 = 0, r2 = 0;
  if (as_swept_ball(*a, X_Wa, p1, q1, r1) && as_swept_ball(*b, X_Wb, p2, q2, r2)) {
    auto to_second = [&](double t) {
      Eigen::Vector3d x = p1 + t * (q1 - p1), d = q2 - p2;
      double u = d.squaredNorm() > 0 ? std::clamp((x - p2).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0;
      return (x - (p2 + u * d)).norm();
    };
    double lo = 0, hi = 1;
    for (int i = 0; i < 200; ++i) {
      double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      if (to_second(m1) < to_second(m2)) {
        hi = m2;
      } else {
        lo = m1;
      }
    }
    double gap = std::min({to_second(0), to_second(1), to_second((lo + hi) / 2)});
    return std::max(0.0, r1 + r2 - gap);
  }
  fcl::CollisionObjectd oa(std::move(a), X_Wa), ob(std::move(b), X_Wb);
  fcl::CollisionRequestd req(16, true);
  fcl::CollisionResultd res;
  fcl::collide(&oa, &ob, req, res);
  double worst = 0;
  for (size_t k = 0; k < res.numContacts(); ++k)
    worst = std::max(worst, res.getContact(k).penetration_depth);
  return worst;
}

// Every non-exempt pair of pieces, by FCL directly (not through Collider): the deepest overlap.
// `skip`, where given, exempts more pairs (e.g. the beak and a body it takes in a motion).
// The deepest overlap of a state: every pair of pieces, but a holder and what it holds and the
// pairs `skip` names, by FCL directly. An arm's pieces are its link shapes where s.q puts them
// (link_poses), exempt with shapes of their own or a neighbouring link, the base link with the
// environment; its gripper link's shapes hold what the actor holds, and `skip` sees them as the
// beak (the piece that grips).
inline double deepest_overlap(const Scene& scene, const WorldState& s,
                              const std::function<bool(Piece, Piece)>& skip = {}) {
  const Arm* arm = scene.arm.get();
  std::vector<Eigen::Isometry3d> X_WL;
  if (arm) X_WL = link_poses(*arm, s.q);
  auto link_of = [&](Piece p) { return p.kind == Piece::kLink ? arm->shapes[p.shape].link : -1; };
  auto in_hand = [&](Piece p) {
    return p.kind == Piece::kLink ? link_of(p) == arm->gripper.link : p.moves_with_actor();
  };
  auto geometry =
      [&](Piece p) -> std::pair<std::shared_ptr<fcl::CollisionGeometryd>, Eigen::Isometry3d> {
    const Crow& c = scene.actor;
    if (p.kind == Piece::kEnvironment)
      return {fcl_environment(scene), Eigen::Isometry3d::Identity()};
    if (p.kind == Piece::kLink) {
      const LinkShape& l = arm->shapes[p.shape];
      return fcl_shape(l.shape, X_WL[l.link] * l.X_LS);
    }
    if (p.kind == Piece::kHead) return {std::make_shared<fcl::Sphered>(c.head_radius), s.X_WA};
    if (p.kind == Piece::kBeak) {
      double seg = c.head_radius + c.beak_length - 2 * c.beak_radius;
      Eigen::Isometry3d X_AB = Eigen::Isometry3d::Identity();
      X_AB.translation() = Eigen::Vector3d(c.beak_radius + seg / 2, 0, 0);
      return fcl_shape(Capsule{c.beak_radius, seg}, s.X_WA * X_AB);
    }
    return fcl_shape(scene.bodies[p.body].shape_in(s.bodies[p.body].form), s.bodies[p.body].X_WB);
  };
  std::vector<Piece> pieces;
  if (arm) {
    for (size_t k = 0; k < arm->shapes.size(); ++k)
      pieces.push_back(Piece::link_shape(static_cast<int>(k)));
  } else {
    pieces = {Piece::head(), Piece::beak()};
  }
  if (scene.environment->tree) pieces.insert(pieces.begin(), Piece::environment());
  for (size_t b = 0; b < scene.bodies.size(); ++b)
    pieces.push_back(Piece::of_body(static_cast<int>(b)));
  double worst = 0;
  for (size_t i = 0; i < pieces.size(); ++i) {
    for (size_t j = i + 1; j < pieces.size(); ++j) {
      Piece a = pieces[i], b = pieces[j];
      if (a.moves_with_actor() && b.moves_with_actor()) continue;
      if (arm && link_of(a) >= 0 && link_of(b) >= 0 && std::abs(link_of(a) - link_of(b)) <= 1)
        continue;
      if (arm && ((link_of(a) == 0 && b.kind == Piece::kEnvironment) ||
                  (link_of(b) == 0 && a.kind == Piece::kEnvironment)))
        continue;
      auto held = [&](Piece h, Piece x) {
        return x.kind == Piece::kBody &&
               (in_hand(h) ? s.bodies[x.body].holder == BodyState::kActor
                           : h.kind == Piece::kBody && s.bodies[x.body].holder == h.body);
      };
      if (held(a, b) || held(b, a)) continue;
      const Piece sa = arm && in_hand(a) ? Piece::beak() : a;
      const Piece sb = arm && in_hand(b) ? Piece::beak() : b;
      if (skip && (skip(sa, sb) || skip(sb, sa))) continue;
      auto [ga, Ta] = geometry(a);
      auto [gb, Tb] = geometry(b);
      Eigen::Vector3d p, q;
      double r = 0;
      if (a.kind == Piece::kEnvironment && as_swept_ball(*gb, Tb, p, q, r)) {
        worst = std::max(worst, swept_ball_into_tree(*scene.environment->tree, p, q, r));
        continue;
      }
      worst = std::max(worst, fcl_penetration(ga, Ta, gb, Tb));
    }
  }
  return worst;
}

}  // namespace betty::geometry
