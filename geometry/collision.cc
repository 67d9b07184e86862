#include "geometry/collision.h"

#include <fcl/fcl.h>
#include <octomap/octomap.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "geometry/arm.h"
#include "geometry/overloaded.h"

namespace betty::geometry {

namespace {

using detail::Overloaded;

// Above this many pieces, collisions() takes its pairs from FCL's broadphase.
constexpr size_t kBroadphasePieces = 32;

// FCL's cylinders and capsules lie along z; ours along x.
Eigen::Isometry3d z_to_x() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return X;
}

struct Geom {
  std::shared_ptr<fcl::CollisionGeometryd> geometry, padded;
  Eigen::Isometry3d X_FG = Eigen::Isometry3d::Identity();  // geometry in the piece's frame
};

std::shared_ptr<fcl::CollisionGeometryd> make_fcl(const Shape& shape, double pad) {
  return std::visit(
      Overloaded{[pad](const Box& b) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   return std::make_shared<fcl::Boxd>(b.size + Eigen::Vector3d::Constant(2 * pad));
                 },
                 [pad](const Sphere& s) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   return std::make_shared<fcl::Sphered>(s.radius + pad);
                 },
                 [pad](const Cylinder& c) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   return std::make_shared<fcl::Cylinderd>(c.radius + pad, c.length + 2 * pad);
                 },
                 [pad](const Capsule& c) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   return std::make_shared<fcl::Capsuled>(c.radius + pad, c.length);
                 },
                 [pad](const Mesh& m) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   // Grown along the vertex directions from the origin: within pad of exact for
                   // the star-shaped meshes of tools.
                   auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
                   std::vector<fcl::Triangle> tris;
                   for (const auto& t : m.triangles) tris.emplace_back(t.x(), t.y(), t.z());
                   std::vector<Eigen::Vector3d> vs;
                   for (const auto& v : m.vertices)
                     vs.push_back(v.norm() > 1e-12 ? Eigen::Vector3d(v + pad * v.normalized()) : v);
                   model->beginModel();
                   model->addSubModel(vs, tris);
                   model->endModel();
                   model->computeLocalAABB();
                   return model;
                 }},
      shape);
}

Geom make_geom(const Shape& shape, double pad) {
  Eigen::Isometry3d X =
      std::holds_alternative<Cylinder>(shape) || std::holds_alternative<Capsule>(shape)
          ? z_to_x()
          : Eigen::Isometry3d::Identity();
  Geom g{make_fcl(shape, 0), make_fcl(shape, pad), X};
  // The bounding ball (aabb_center, aabb_radius) that the hulls read; FCL fills it in only when a
  // collision object is made of the geometry.
  g.geometry->computeLocalAABB();
  g.padded->computeLocalAABB();
  return g;
}

}  // namespace

// What contains a piece: the points within `radius` of a segment (a capsule's axis or a sphere's
// centre, exactly: the hull is the shape; a point, the centre of the bounding ball, for other
// shapes). Two pieces whose hulls are apart do not overlap, and need no narrow phase.
struct Hull {
  Eigen::Vector3d a, b;
  double radius;
  bool exact = false;  // the hull is the shape (a sphere or a capsule)
  double distance(const Eigen::Vector3d& p) const {
    Eigen::Vector3d d = b - a;
    double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0;
    return (p - (a + t * d)).norm();
  }
};

Hull hull_of(const fcl::CollisionGeometryd& g, const Eigen::Isometry3d& X_WG) {
  if (auto* cap = dynamic_cast<const fcl::Capsuled*>(&g))
    return {X_WG * Eigen::Vector3d(0, 0, -cap->lz / 2), X_WG * Eigen::Vector3d(0, 0, cap->lz / 2),
            cap->radius, true};
  if (auto* sphere = dynamic_cast<const fcl::Sphered*>(&g))
    return {X_WG.translation(), X_WG.translation(), sphere->radius, true};
  Eigen::Vector3d c = X_WG * g.aabb_center;
  return {c, c, g.aabb_radius, false};
}

// The closest points of segments pq and rs (Ericson, Real-Time Collision Detection, 5.1.9).
std::pair<Eigen::Vector3d, Eigen::Vector3d> closest_points(const Eigen::Vector3d& p,
                                                           const Eigen::Vector3d& q,
                                                           const Eigen::Vector3d& r,
                                                           const Eigen::Vector3d& s) {
  const Eigen::Vector3d d1 = q - p, d2 = s - r, w = p - r;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(w);
  double t1 = 0, t2 = 0;
  if (a <= 1e-18 && e <= 1e-18) return {p, r};
  if (a <= 1e-18) {
    t2 = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(w);
    if (e <= 1e-18) {
      t1 = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      t1 = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t2 = (b * t1 + f) / e;
      if (t2 < 0) {
        t2 = 0;
        t1 = std::clamp(-c / a, 0.0, 1.0);
      } else if (t2 > 1) {
        t2 = 1;
        t1 = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {p + t1 * d1, r + t2 * d2};
}

double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                        const Eigen::Vector3d& r, const Eigen::Vector3d& s) {
  auto [a, b] = closest_points(p, q, r, s);
  return (a - b).norm();
}

// The least distance of the segment a + t (b - a), t in [0, 1], from the axis-aligned box
// [lo, hi], exactly, and the t where it is least: the squared distance is a convex function of t,
// quadratic between the t where a coordinate crosses a face of the box.
double segment_box_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double& t_best) {
  const Eigen::Vector3d d = b - a;
  auto excess = [&](double t) {
    const Eigen::Vector3d p = a + t * d;
    return Eigen::Vector3d((lo - p).cwiseMax(p - hi).cwiseMax(0.0));
  };
  std::array<double, 8> ts;
  int n = 0;
  ts[n++] = 0;
  ts[n++] = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) continue;
    for (double bound : {lo[i], hi[i]}) {
      const double t = (bound - a[i]) / d[i];
      if (t > 0 && t < 1) ts[n++] = t;
    }
  }
  std::sort(ts.begin(), ts.begin() + n);
  double best = std::numeric_limits<double>::infinity();
  t_best = 0;
  auto consider = [&](double t) {
    const double f = excess(t).squaredNorm();
    if (f < best) {
      best = f;
      t_best = t;
    }
  };
  for (int k = 0; k < n; ++k) consider(ts[k]);
  for (int k = 0; k + 1 < n; ++k) {
    // Within the interval the same coordinates lie beyond the same faces: a quadratic.
    const double t0 = ts[k], t1 = ts[k + 1];
    const Eigen::Vector3d p = a + 0.5 * (t0 + t1) * d;
    double num = 0, den = 0;
    for (int i = 0; i < 3; ++i) {
      const double off = p[i] < lo[i] ? a[i] - lo[i] : p[i] > hi[i] ? a[i] - hi[i] : 0.0;
      if (p[i] < lo[i] || p[i] > hi[i]) {
        num += off * d[i];
        den += d[i] * d[i];
      }
    }
    if (den > 0) consider(std::clamp(-num / den, t0, t1));
  }
  return std::sqrt(best);
}

// The overlap of the points within `r` of segment ab (a sphere or a capsule) with the
// axis-aligned box [lo, hi], or none: its depth, the unit normal along which moving the segment's
// piece separates it from the box, and a contact point. Exact where the segment stays outside
// the box (r less the distance); where it enters it, the least move along an axis that clears
// the box grown by r (at least the exact depth, exact for a point; such a piece is r deep or
// more), or, where `outside_only`, nothing and `entered` set.
std::optional<fcl::Contactd> segment_box_contact(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                 double r, const Eigen::Vector3d& lo,
                                                 const Eigen::Vector3d& hi,
                                                 bool outside_only = false,
                                                 bool* entered = nullptr) {
  double t = 0;
  const double dist = segment_box_distance(a, b, lo, hi, t);
  if (dist >= r) return std::nullopt;
  if (dist <= 1e-12 && outside_only) {
    if (entered) *entered = true;
    return std::nullopt;
  }
  if (dist > 1e-12) {
    const Eigen::Vector3d p = a + t * (b - a), q = p.cwiseMax(lo).cwiseMin(hi);
    const Eigen::Vector3d n = (p - q) / dist;
    const double depth = r - dist;
    return fcl::Contactd(nullptr, nullptr, 0, 0, Eigen::Vector3d(q - n * (depth / 2)), n, depth);
  }
  // The segment enters the box: per axis and side, the least move along it that takes every
  // point of the segment that could still touch the box (within r of it in the other two
  // coordinates) r beyond that face; the least of the six.
  double depth = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ(), point = a;
  const Eigen::Vector3d d = b - a;
  for (int i = 0; i < 3; ++i) {
    double t0 = 0, t1 = 1;
    for (int j = 0; j < 3 && t0 <= t1; ++j) {
      if (j == i) continue;
      const double l = lo[j] - r, h = hi[j] + r;
      if (std::abs(d[j]) < 1e-15) {
        if (a[j] < l || a[j] > h) t1 = -1;
        continue;
      }
      double u0 = (l - a[j]) / d[j], u1 = (h - a[j]) / d[j];
      if (u0 > u1) std::swap(u0, u1);
      t0 = std::max(t0, u0);
      t1 = std::min(t1, u1);
    }
    if (t0 > t1) continue;
    const Eigen::Vector3d p0 = a + t0 * d, p1 = a + t1 * d;
    const Eigen::Vector3d& low = p0[i] < p1[i] ? p0 : p1;
    const Eigen::Vector3d& high = p0[i] < p1[i] ? p1 : p0;
    const double up = hi[i] + r - low[i], down = high[i] - (lo[i] - r);
    if (up < depth) {
      depth = up;
      n = Eigen::Vector3d::Unit(i);
      point = low;
      point[i] = hi[i];
    }
    if (down < depth) {
      depth = down;
      n = -Eigen::Vector3d::Unit(i);
      point = high;
      point[i] = lo[i];
    }
  }
  return fcl::Contactd(nullptr, nullptr, 0, 0, point, n, depth);
}

struct Collider::Impl {
  Geom environment;
  // The actor's pieces, each one or more shapes in the actor's frame: a crow's head sphere and
  // beak capsule; an arm's hand (the gripper link's shapes) and no beak.
  std::vector<Geom> head, beak;
  int gripper_link = -1;  // an arm's: its shapes are the head, the other links' are pieces
  bool has_environment = false;
  std::shared_ptr<const octomap::OcTree> tree;
  std::shared_ptr<const Environment> env;        // its merged boxes (Environment::merged_boxes)
  fcl::detail::GJKSolver_libccd<double> solver;  // FCL's default narrow phase

  // With no more merged boxes than this, a sphere or a capsule that stays outside them all meets
  // them, not the leaves: the same contact (its depth is the radius less the distance to the
  // union of the leaves, which is theirs), found without a descent through the tree (most of the
  // time of a solve along a 4 m table of 5 mm leaves).
  static constexpr size_t kMaxMergedBoxes = 512;

  // The deepest contact of geometry g at X_WG with an occupied leaf of the tree, if any.
  // `exact`: a sphere's or a capsule's with a leaf it enters as segment_box_contact has it, else
  // as FCL's narrow phase has it (a solve's padded pieces: its normal, not along an axis, leads
  // the solve out).
  std::optional<fcl::Contactd> deepest_leaf_contact(const fcl::CollisionGeometryd& g,
                                                    const Eigen::Isometry3d& X_WG,
                                                    bool exact) const {
    const Hull hull = hull_of(g, X_WG);
    const double radius = hull.radius;
    if (hull.exact && env && env->merged_boxes().size() <= kMaxMergedBoxes) {
      Eigen::AlignedBox3d reach(hull.a.cwiseMin(hull.b), hull.a.cwiseMax(hull.b));
      reach.min().array() -= radius;
      reach.max().array() += radius;
      std::optional<fcl::Contactd> nearest;
      bool entered = false;
      for (const Eigen::AlignedBox3d& box : env->merged_boxes()) {
        if (!reach.intersects(box)) continue;
        const std::optional<fcl::Contactd> k =
            segment_box_contact(hull.a, hull.b, radius, box.min(), box.max(), true, &entered);
        if (entered) break;
        if (k && (!nearest || k->penetration_depth > nearest->penetration_depth)) nearest = k;
      }
      if (!entered) return nearest;
    }
    auto distance_to_core = [&](const Eigen::Vector3d& p) { return hull.distance(p); };
    std::optional<fcl::Contactd> best;
    std::vector<fcl::ContactPoint<double>> contacts;  // reused for every leaf
    // A sphere's or a capsule's contact with the leaf cube at c, as segment_box_contact has it.
    auto exact_with = [&](const octomap::point3d& c, double size, bool outside_only,
                          bool* entered) {
      const Eigen::Vector3d centre(c.x(), c.y(), c.z()), half = Eigen::Vector3d::Constant(size / 2);
      const std::optional<fcl::Contactd> k = segment_box_contact(
          hull.a, hull.b, radius, centre - half, centre + half, outside_only, entered);
      if (k && (!best || k->penetration_depth > best->penetration_depth)) best = k;
    };
    auto leaf = [&](const octomap::point3d& c, double size) {
      if (hull.exact) {
        // A sphere or a capsule against a cube: exactly, without libccd's penetration search
        // (which took most of the time of a motion's dense check along the table, and, for the
        // padded pieces of a solve, which mostly stay outside the leaves they touch, 80% of the
        // solve: 30 ms a solve of bring in a chain of 11 sticks, 6 ms without).
        bool entered = false;
        exact_with(c, size, !exact, &entered);
        if (!entered) return;
      }
      fcl::Boxd box(size, size, size);
      Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
      X_WL.translation() = Eigen::Vector3d(c.x(), c.y(), c.z());
      contacts.clear();
      // (FCL's libccd path fills in a contact even when there is no overlap: only a hit counts.)
      const bool hit = intersect(box, X_WL, g, X_WG, contacts);
      if (hull.exact && (!hit || contacts.empty())) {
        exact_with(c, size, false, nullptr);  // it enters the leaf, whatever libccd found
        return;
      }
      if (!hit) return;
      if (contacts.empty()) {
        // An overlap FCL reports without a contact: of unknown depth (depth 0 here), a collision.
        if (!best) {
          const Eigen::Vector3d centre(c.x(), c.y(), c.z());
          const Eigen::Vector3d n = X_WG.translation() - centre;
          best = fcl::Contactd(
              nullptr, nullptr, 0, 0, centre,
              n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ(), 0.0);
        }
        return;
      }
      for (const auto& k : contacts) {
        if (!best || k.penetration_depth > best->penetration_depth)
          best = fcl::Contactd(nullptr, nullptr, 0, 0, k.pos, k.normal, k.penetration_depth);
      }
    };
    const octomap::OcTree& t = *tree;
    if (!t.getRoot()) return best;
    // Depth first; a child is kept when its cube's bounding ball meets the piece's. A node's
    // children lie at +-size/4 of its centre (child index bits: x, y, z), the root's centre is
    // the origin.
    struct Entry {
      const octomap::OcTreeNode* node;
      Eigen::Vector3d c;
      unsigned depth;
    };
    const unsigned max_depth = t.getTreeDepth();
    std::array<Entry, 8 * 17> stack;
    size_t top = 0;
    stack[top++] = {t.getRoot(), Eigen::Vector3d::Zero(), 0};
    while (top > 0) {
      const Entry e = stack[--top];
      const double size = t.getNodeSize(e.depth);
      if (!t.nodeHasChildren(e.node) || e.depth == max_depth) {
        if (t.isNodeOccupied(e.node)) leaf(octomap::point3d(e.c.x(), e.c.y(), e.c.z()), size);
        continue;
      }
      const double q = size / 4, reach = radius + q * 1.7320508 + 1e-9;
      for (unsigned i = 0; i < 8; ++i) {
        if (!t.nodeChildExists(e.node, i)) continue;
        Eigen::Vector3d c = e.c + Eigen::Vector3d(i & 1 ? q : -q, i & 2 ? q : -q, i & 4 ? q : -q);
        if (distance_to_core(c) > reach) continue;
        stack[top++] = {t.getNodeChild(e.node, i), c, e.depth + 1};
      }
    }
    return best;
  }

  // FCL's narrow phase between a box and g (whose shape it dispatches on; meshes through an
  // ordinary collide).
  bool intersect(const fcl::Boxd& box, const Eigen::Isometry3d& X_WL,
                 const fcl::CollisionGeometryd& g, const Eigen::Isometry3d& X_WG,
                 std::vector<fcl::ContactPoint<double>>& contacts) const {
    if (auto* s = dynamic_cast<const fcl::Sphered*>(&g))
      return solver.shapeIntersect(box, X_WL, *s, X_WG, &contacts);
    if (auto* s = dynamic_cast<const fcl::Capsuled*>(&g))
      return solver.shapeIntersect(box, X_WL, *s, X_WG, &contacts);
    if (auto* s = dynamic_cast<const fcl::Boxd*>(&g))
      return solver.shapeIntersect(box, X_WL, *s, X_WG, &contacts);
    if (auto* s = dynamic_cast<const fcl::Cylinderd*>(&g))
      return solver.shapeIntersect(box, X_WL, *s, X_WG, &contacts);
    auto shared_box = std::make_shared<fcl::Boxd>(box);
    fcl::CollisionObjectd o1(shared_box, X_WL);
    fcl::CollisionObjectd o2(std::shared_ptr<fcl::CollisionGeometryd>(
                                 const_cast<fcl::CollisionGeometryd*>(&g), [](auto*) {}),
                             X_WG);
    fcl::CollisionRequestd req(64, true);
    fcl::CollisionResultd res;
    fcl::collide(&o1, &o2, req, res);
    for (size_t i = 0; i < res.numContacts(); ++i) {
      const fcl::Contactd& c = res.getContact(i);
      contacts.emplace_back(c.normal, c.pos, c.penetration_depth);
    }
    return res.isCollision();
  }
  std::vector<Geom> bodies;       // per body, its first form
  std::vector<Geom> bent_bodies;  // per body, its bent form (empty where it does not bend)
  std::vector<std::string> names;
  std::vector<LinkShape> link_shapes;
  std::vector<Geom> links;  // link_shapes' geometry, placed in the link frame

  // The shapes of a piece (the actor's may be several, or none).
  std::vector<const Geom*> parts(Piece p) const {
    std::vector<const Geom*> out;
    if (p.kind == Piece::kHead || p.kind == Piece::kBeak) {
      for (const Geom& g : p.kind == Piece::kHead ? head : beak) out.push_back(&g);
    } else {
      out.push_back(&geom(p));
    }
    return out;
  }
  std::optional<Overlap> shape_overlap(const Geom& ga, bool a_is_environment,
                                       const Eigen::Isometry3d& X_Wa, const Geom& gb,
                                       bool b_is_environment, const Eigen::Isometry3d& X_Wb,
                                       bool padded) const;
  const Geom& geom(Piece p) const {
    switch (p.kind) {
      case Piece::kEnvironment:
        return environment;
      case Piece::kHead:
      case Piece::kBeak:
        throw GeometryError("the actor's pieces have several shapes (parts())");
      case Piece::kLink:
        return links.at(p.shape);
      case Piece::kBody:
        break;
    }
    if (p.form == Body::kBent && bent_bodies.at(p.body).geometry) return bent_bodies[p.body];
    return bodies.at(p.body);
  }
};

Collider::Collider(const Scene& scene, const std::vector<LinkShape>& links)
    : impl_(std::make_unique<Impl>()), padding_(scene.tolerances.contact / 2) {
  if (scene.environment && scene.environment->tree) {
    // FCL's OcTree wraps a mutable tree but only reads it. Only moving pieces are padded.
    auto tree = std::const_pointer_cast<octomap::OcTree>(scene.environment->tree);
    auto octree = std::make_shared<fcl::OcTreed>(tree);
    impl_->environment = Geom{octree, octree, Eigen::Isometry3d::Identity()};
    impl_->has_environment = true;
    impl_->tree = scene.environment->tree;
    impl_->env = scene.environment;
  }
  const Crow& c = scene.actor;
  if (scene.arm) {
    // The hand: the gripper link's shapes, placed in the grasp frame (the actor frame A = G).
    const Arm& arm = *scene.arm;
    if (!links.empty() && links.size() != arm.shapes.size())
      throw GeometryError("a collider for an arm actor is built with that arm's shapes");
    impl_->gripper_link = arm.gripper.link;
    const Eigen::Isometry3d X_GL = arm.gripper.X_LG.inverse();
    for (const LinkShape& l : arm.shapes) {
      if (l.link != arm.gripper.link) continue;
      Geom g = make_geom(l.shape, padding_);
      g.X_FG = X_GL * l.X_LS * g.X_FG;
      impl_->head.push_back(std::move(g));
    }
  } else {
    impl_->head.push_back(make_geom(Sphere{c.head_radius}, padding_));
    // The beak: a capsule from the head's centre whose rounded end reaches the grasp point.
    double segment = std::max(1e-6, c.head_radius + c.beak_length - 2 * c.beak_radius);
    Eigen::Isometry3d X_AB = z_to_x();
    X_AB.translation() = Eigen::Vector3d(c.beak_radius + segment / 2, 0, 0);
    impl_->beak.push_back(make_geom(Capsule{c.beak_radius, segment}, padding_));
    impl_->beak.back().X_FG = X_AB;
  }
  for (const Body& b : scene.bodies) {
    impl_->bodies.push_back(make_geom(b.shape, padding_));
    impl_->bent_bodies.push_back(b.bent ? make_geom(b.bent->shape, padding_) : Geom{});
  }
  impl_->link_shapes = scene.arm ? scene.arm->shapes : links;
  contacts_ = ContactRules(scene, &impl_->link_shapes);
  for (const LinkShape& l : impl_->link_shapes) {
    Geom g = make_geom(l.shape, padding_);
    g.X_FG = l.X_LS * g.X_FG;
    impl_->links.push_back(std::move(g));
  }
}

const std::vector<LinkShape>& Collider::link_shapes() const {
  return impl_->link_shapes;
}

Collider::~Collider() = default;

bool Collider::has_environment() const {
  return impl_->has_environment;
}

namespace {
Proximity shape_proximity(const Geom& ga, const Eigen::Isometry3d& X_Wa, const Geom& gb,
                          bool b_is_environment, const Eigen::Isometry3d& X_Wb) {
  Eigen::Isometry3d Ta = X_Wa * ga.X_FG, Tb = X_Wb * gb.X_FG;
  // FCL's first object is a, except that the environment always goes first (FCL swaps the
  // nearest points of shape-octree pairs).
  const bool first_is_a = !b_is_environment;
  const Geom& g1 = first_is_a ? ga : gb;
  const Geom& g2 = first_is_a ? gb : ga;
  const Eigen::Isometry3d& T1 = first_is_a ? Ta : Tb;
  const Eigen::Isometry3d& T2 = first_is_a ? Tb : Ta;
  fcl::CollisionObjectd o1(g1.geometry, T1), o2(g2.geometry, T2);

  fcl::DistanceRequestd req;
  req.enable_nearest_points = true;
  // Unsigned: FCL's signed distance asserts (and aborts) on some overlaps; an overlap is measured
  // below through the contacts of a collision query instead.
  // (libccd: FCL's own GJK gives capsules wrong, even negative, contact depths.)
  req.enable_signed_distance = false;
  fcl::DistanceResultd res;
  fcl::distance(&o1, &o2, req, res);
  Proximity out;
  Eigen::Vector3d p1 = res.nearest_points[0], p2 = res.nearest_points[1];
  double d = res.min_distance;
  if (!std::isfinite(d)) throw GeometryError("FCL gave no distance for " + std::string("a pair"));
  if (d > 0) {
    Eigen::Vector3d n = p2 - p1;  // from 1 toward 2
    double len = n.norm();
    n = len > 1e-12 ? Eigen::Vector3d(n / len)
                    : Eigen::Vector3d((T2.translation() - T1.translation()).normalized());
    // Moving a away from b increases the distance.
    out.distance = d;
    out.on_a = first_is_a ? p1 : p2;
    out.on_b = first_is_a ? p2 : p1;
    out.normal = first_is_a ? Eigen::Vector3d(-n) : n;
    return out;
  }
  // An overlap (or an exact touch) where FCL's distance has no sign: the deepest contact.
  fcl::CollisionRequestd creq(64, true);
  fcl::CollisionResultd cres;
  fcl::collide(&o1, &o2, creq, cres);
  if (!cres.isCollision()) {
    // Touching with zero distance and no overlap.
    out.distance = 0;
    out.on_a = first_is_a ? p1 : p2;
    out.on_b = first_is_a ? p2 : p1;
    Eigen::Vector3d n = (Ta.translation() - Tb.translation());
    out.normal = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
    return out;
  }
  const fcl::Contactd* deepest = nullptr;
  for (size_t i = 0; i < cres.numContacts(); ++i) {
    const fcl::Contactd& c = cres.getContact(i);
    if (!deepest || c.penetration_depth > deepest->penetration_depth) deepest = &c;
  }
  // An overlap FCL reports without a contact: of unknown depth, as below.
  const fcl::Contactd unknown(nullptr, nullptr, 0, 0,
                              Eigen::Vector3d((T1.translation() + T2.translation()) / 2),
                              Eigen::Vector3d(T2.translation() - T1.translation()), 0.0);
  if (!deepest) deepest = &unknown;
  // FCL's contact normal points from its first object to the second.
  Eigen::Vector3d n = deepest->normal;
  if (!(n.norm() > 1e-12)) n = (T2.translation() - T1.translation()).normalized();
  n.normalize();
  double depth = deepest->penetration_depth;
  // Mesh pairs report contacts without depth: an overlap of unknown depth is a collision.
  if (!(depth > 0)) depth = std::numeric_limits<double>::infinity();
  out.distance = -depth;
  out.on_a = out.on_b = deepest->pos;
  out.normal = first_is_a ? Eigen::Vector3d(-n) : n;
  return out;
}

}  // namespace

Proximity Collider::proximity(Piece a, const Eigen::Isometry3d& X_Wa, Piece b,
                              const Eigen::Isometry3d& X_Wb) const {
  ++queries_;
  if (a.kind == Piece::kEnvironment && b.kind == Piece::kEnvironment)
    throw GeometryError("no distance between the environment and itself");
  // A piece of several shapes is as near as its nearest (as deep as its deepest).
  std::optional<Proximity> best;
  for (const Geom* ga : impl_->parts(a))
    for (const Geom* gb : impl_->parts(b)) {
      Proximity p = shape_proximity(*ga, X_Wa, *gb, b.kind == Piece::kEnvironment, X_Wb);
      if (!best || p.distance < best->distance) best = p;
    }
  if (best) return *best;
  Proximity none;  // a piece without shapes (an arm's beak) is nowhere
  none.distance = std::numeric_limits<double>::infinity();
  none.on_a = X_Wa.translation();
  none.on_b = X_Wb.translation();
  none.normal = Eigen::Vector3d::UnitZ();
  return none;
}

std::optional<Overlap> Collider::overlap(Piece a, const Eigen::Isometry3d& X_Wa, Piece b,
                                         const Eigen::Isometry3d& X_Wb, bool padded) const {
  ++queries_;
  if (a.kind == Piece::kEnvironment && b.kind == Piece::kEnvironment)
    throw GeometryError("no overlap between the environment and itself");
  std::optional<Overlap> best;
  for (const Geom* ga : impl_->parts(a))
    for (const Geom* gb : impl_->parts(b)) {
      std::optional<Overlap> o = impl_->shape_overlap(*ga, a.kind == Piece::kEnvironment, X_Wa, *gb,
                                                      b.kind == Piece::kEnvironment, X_Wb, padded);
      if (o && (!best || o->depth > best->depth)) best = o;
    }
  return best;
}

std::optional<Overlap> Collider::Impl::shape_overlap(const Geom& ga, bool a_is_environment,
                                                     const Eigen::Isometry3d& X_Wa, const Geom& gb,
                                                     bool b_is_environment,
                                                     const Eigen::Isometry3d& X_Wb,
                                                     bool padded) const {
  // The environment goes first, as in proximity().
  const bool first_is_a = !b_is_environment;
  const Geom& g1 = first_is_a ? ga : gb;
  const Geom& g2 = first_is_a ? gb : ga;
  Eigen::Isometry3d T1 = (first_is_a ? X_Wa : X_Wb) * g1.X_FG;
  Eigen::Isometry3d T2 = (first_is_a ? X_Wb : X_Wa) * g2.X_FG;
  const auto& geometry1 = padded ? g1.padded : g1.geometry;
  const auto& geometry2 = padded ? g2.padded : g2.geometry;
  fcl::CollisionRequestd req(64, true);
  fcl::CollisionResultd res;
  std::optional<fcl::Contactd> leaf_contact;
  const fcl::Contactd* deepest = nullptr;
  if (a_is_environment || b_is_environment) {
    // The environment: the tree's occupied leaves that may touch the piece, each a box, as FCL's
    // octree query takes them (the same narrow-phase call on the same boxes); the leaves are found
    // by a descent that tests each node's cube against the piece's hull, where FCL tests oriented
    // boxes (most of the time of a solve, before).
    leaf_contact = deepest_leaf_contact(*geometry2, T2, !padded);
    if (!leaf_contact) return std::nullopt;
    deepest = &*leaf_contact;
  } else {
    // Hulls apart: no overlap, without FCL's narrow phase (libccd runs its penetration search on
    // every pair it is given).
    const Hull h1 = hull_of(*geometry1, T1), h2 = hull_of(*geometry2, T2);
    const auto [c1, c2] = closest_points(h1.a, h1.b, h2.a, h2.b);
    const double gap = (c2 - c1).norm();
    if (gap > h1.radius + h2.radius + 1e-9) return std::nullopt;
    // Two spheres or capsules: the overlap exactly, from their axes (libccd's penetration search
    // gave crossing capsules depths of 16 to 20 mm where r1 + r2 is 8 mm). Axes that meet leave
    // no direction: FCL's narrow phase then.
    if (h1.exact && h2.exact && gap > 1e-9) {
      const Eigen::Vector3d n = (c2 - c1) / gap;  // from the first toward the second
      Overlap out;
      out.depth = h1.radius + h2.radius - gap;
      if (!(out.depth > 0)) return std::nullopt;
      out.normal = first_is_a ? Eigen::Vector3d(-n) : n;
      out.point = c1 + n * (h1.radius - out.depth / 2);
      return out;
    }
    fcl::CollisionObjectd o1(geometry1, T1), o2(geometry2, T2);
    fcl::collide(&o1, &o2, req, res);
    if (!res.isCollision()) return std::nullopt;
    for (size_t i = 0; i < res.numContacts(); ++i) {
      const fcl::Contactd& c = res.getContact(i);
      if (!deepest || c.penetration_depth > deepest->penetration_depth) deepest = &c;
    }
  }
  // An overlap FCL reports without a contact: of unknown depth (a collision, below).
  const fcl::Contactd unknown(nullptr, nullptr, 0, 0,
                              Eigen::Vector3d((T1.translation() + T2.translation()) / 2),
                              Eigen::Vector3d(T2.translation() - T1.translation()), 0.0);
  if (!deepest) deepest = &unknown;
  Overlap out;
  Eigen::Vector3d n = deepest->normal;  // from FCL's first object toward the second
  if (!(n.norm() > 1e-12)) n = T2.translation() - T1.translation();
  if (!(n.norm() > 1e-12)) n = Eigen::Vector3d::UnitZ();
  n.normalize();
  out.normal = first_is_a ? Eigen::Vector3d(-n) : n;
  out.depth = deepest->penetration_depth > 0 ? deepest->penetration_depth
                                             : std::numeric_limits<double>::infinity();
  // Exact touches come back as overlaps of depth 0: FCL could not say how deep. Spheres and
  // capsules always give a depth, so only meshes and boxes land here.
  out.point = deepest->pos;
  return out;
}

Eigen::Isometry3d Collider::frame_of(Piece p, const Scene& scene, const WorldState& s) const {
  switch (p.kind) {
    case Piece::kEnvironment:
      return Eigen::Isometry3d::Identity();
    case Piece::kHead:
    case Piece::kBeak:
      return s.X_WA;
    case Piece::kLink:
      throw GeometryError("the frame of a link shape needs the arm's link poses");
    case Piece::kBody:
      break;
  }
  return world_pose(scene, s, p.body);
}

Eigen::Isometry3d Collider::frame_of(Piece p, const std::vector<Eigen::Isometry3d>& X_WL) const {
  if (p.kind != Piece::kLink) throw GeometryError("only a link shape's frame is a link pose");
  return X_WL.at(impl_->link_shapes.at(p.shape).link);
}

std::vector<Piece> Collider::pieces() const {
  std::vector<Piece> out;
  if (impl_->has_environment) out.push_back(Piece::environment());
  out.push_back(Piece::head());
  if (!impl_->beak.empty()) out.push_back(Piece::beak());
  for (size_t b = 0; b < impl_->bodies.size(); ++b)
    out.push_back(Piece::of_body(static_cast<int>(b)));
  return out;
}

std::string Collider::name(Piece p, const Scene& scene) const {
  switch (p.kind) {
    case Piece::kEnvironment:
      return "the environment";
    case Piece::kHead:
      return scene.actor.name + "'s " + scene.actor.head_word();
    case Piece::kBeak:
      return scene.actor.name + "'s beak";
    case Piece::kLink:
      if (scene.arm)
        return scene.actor.name + "'s link " +
               scene.arm->links.at(impl_->link_shapes.at(p.shape).link);
      return "link " + std::to_string(impl_->link_shapes.at(p.shape).link) + "'s shape " +
             std::to_string(p.shape);
    case Piece::kBody:
      break;
  }
  return scene.bodies.at(p.body).name;
}

std::vector<Collision> Collider::collisions(const Scene& scene, const WorldState& s,
                                            const std::vector<Piece>* moved) const {
  std::vector<Piece> all = pieces();
  for (Piece& p : all)
    if (p.kind == Piece::kBody) p.form = s.bodies[p.body].form;
  std::vector<Eigen::Isometry3d> frames;
  for (Piece p : all) frames.push_back(frame_of(p, scene, s));
  // An arm's links but the hand (the head), where the state holds its joints; they move when
  // the head does.
  const bool arm = scene.arm && s.q.size() == scene.arm->dof();
  if (arm) {
    const std::vector<Eigen::Isometry3d> X_WL = link_poses(*scene.arm, s.q);
    for (size_t k = 0; k < impl_->link_shapes.size(); ++k) {
      if (impl_->link_shapes[k].link == impl_->gripper_link) continue;
      all.push_back(Piece::link_shape(static_cast<int>(k)));
      frames.push_back(frame_of(all.back(), X_WL));
    }
  }
  auto is_moved = [&](Piece p) {
    if (!moved) return true;
    if (p.kind == Piece::kLink) p = Piece::head();
    return std::find(moved->begin(), moved->end(), p) != moved->end();
  };
  std::vector<Collision> out;
  const double tol = scene.tolerances.contact;
  auto check = [&](size_t i, size_t j) {
    if (!is_moved(all[i]) && !is_moved(all[j])) return;
    if (contacts_.may_touch(all[i], all[j], s)) return;
    std::optional<Overlap> o = overlap(all[i], frames[i], all[j], frames[j], false);
    if (o && o->depth > tol) out.push_back({all[i], all[j], -o->depth});
  };
  if (all.size() <= kBroadphasePieces) {
    for (size_t i = 0; i < all.size(); ++i)
      for (size_t j = i + 1; j < all.size(); ++j) check(i, j);
    return out;
  }
  // Many pieces (a world of many bodies): the pairs whose bounding boxes meet, from FCL's
  // broadphase (a dynamic AABB tree over every part of every piece but the environment, which
  // meets each piece its own way), in the order of the pairs above.
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  for (size_t i = 0; i < all.size(); ++i) {
    if (all[i].kind == Piece::kEnvironment) {
      for (size_t j = 0; j < all.size(); ++j)
        if (j != i) pairs.emplace_back(std::min(i, j), std::max(i, j));
      continue;
    }
    for (const Geom* g : impl_->parts(all[i])) {
      objects.push_back(std::make_unique<fcl::CollisionObjectd>(
          g->geometry, fcl::Transform3d(frames[i] * g->X_FG)));
      objects.back()->setUserData(reinterpret_cast<void*>(i));
      manager.registerObject(objects.back().get());
    }
  }
  manager.setup();
  manager.collide(&pairs, [](fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    const auto i = reinterpret_cast<size_t>(a->getUserData());
    const auto j = reinterpret_cast<size_t>(b->getUserData());
    if (i != j)
      static_cast<std::vector<std::pair<size_t, size_t>>*>(data)->emplace_back(std::min(i, j),
                                                                               std::max(i, j));
    return false;  // every pair
  });
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [i, j] : pairs) check(i, j);
  return out;
}

}  // namespace betty::geometry
