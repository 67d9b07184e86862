#include "geometry/physics.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>

#include "common/convex_hull.h"
#include "geometry/mjcf.h"

namespace betty::geometry {

namespace {

using mjcf::shape_box;
using mjcf::Writer;

}  // namespace

std::vector<int> body_group(const WorldState& s, int x) {
  std::vector<int> group{x};
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    if (static_cast<int>(b) != x && root_holder(s, static_cast<int>(b)) == x)
      group.push_back(static_cast<int>(b));
  }
  return group;
}

struct Physics::Impl {
  const Scene& scene;

  explicit Impl(const Scene& sc) : scene(sc) {}
};

Physics::Physics(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Physics::~Physics() = default;

const std::vector<Eigen::AlignedBox3d>& Physics::environment_boxes() const {
  static const std::vector<Eigen::AlignedBox3d> none;
  const Environment* env = impl_->scene.environment.get();
  return env ? env->merged_boxes() : none;
}

namespace {

// Where the falling groups may go: around them by Physics::kReach, down to below everything.
Eigen::AlignedBox3d reach_of(const Scene& scene, const WorldState& s,
                             const std::vector<std::vector<int>>& groups) {
  Eigen::AlignedBox3d reach;
  for (const auto& g : groups) {
    for (int b : g) {
      const double r = bounding_radius(scene.bodies[b].shape_in(s.bodies[b].form));
      const Eigen::Vector3d c = s.bodies[b].X_WB.translation();
      reach.extend(c - Eigen::Vector3d::Constant(r));
      reach.extend(c + Eigen::Vector3d::Constant(r));
    }
  }
  reach.min() -= Eigen::Vector3d(Physics::kReach, Physics::kReach, Physics::kReach);
  reach.max() += Eigen::Vector3d(Physics::kReach, Physics::kReach, 0.05);
  return reach;
}

}  // namespace

std::string Physics::model_text(const WorldState& s, const std::vector<int>& roots,
                                bool chain_fixed, int max_contacts) const {
  const Scene& scene = impl_->scene;
  std::vector<std::vector<int>> groups;
  std::vector<char> falling(s.bodies.size(), 0);
  for (int r : roots) {
    groups.push_back(body_group(s, r));
    for (int b : groups.back()) falling[b] = 1;
  }
  const Eigen::AlignedBox3d reach = reach_of(scene, s, groups);
  Writer w;
  for (const Eigen::AlignedBox3d& box : environment_boxes()) {
    if (!reach.intersects(box)) continue;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = box.center();
    w.geom(w.world, Box{box.sizes()}, X, scene.physics.friction, 0, "", mjcf::kRolling);
  }
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    if (falling[b] || (!chain_fixed && held_by_actor(s, static_cast<int>(b)))) continue;
    const Shape& shape = scene.bodies[b].shape_in(s.bodies[b].form);
    const double r = bounding_radius(shape);
    Eigen::AlignedBox3d ball(s.bodies[b].X_WB.translation() - Eigen::Vector3d::Constant(r),
                             s.bodies[b].X_WB.translation() + Eigen::Vector3d::Constant(r));
    if (!reach.intersects(ball)) continue;
    w.geom(w.world, shape, s.bodies[b].X_WB, scene.bodies[b].friction, 0);
  }
  for (size_t g = 0; g < groups.size(); ++g)
    w.free_body(scene, s, "fall" + std::to_string(g), groups[g]);
  int falling_geoms = 0;
  for (const auto& g : groups) falling_geoms += static_cast<int>(g.size());
  // What falls together must be a few bodies (the initial world is simulated per cluster of
  // touching ones): the engine's constraint matrix is dense.
  std::string xml = mjcf::header(kTimestep, std::min(max_contacts, 60 + 30 * falling_geoms),
                                 6 * static_cast<int>(groups.size()));
  if (!w.assets.empty()) xml += "<asset>\n" + w.assets + "</asset>\n";
  xml += "<worldbody>\n" + w.world + "</worldbody>\n</mujoco>\n";
  return xml;
}

namespace {

using mjcf::free_pose;
using mjcf::Model;

// Whether the falling body `body` lies still where it is, so that no simulation is needed: it
// touches only what is fixed, every contact pushes it up (normals within 15 degrees of the
// vertical: no slope it could slide down, where friction 0.6 holds 31), and its centre of mass
// lies over its support, at least Physics::kSupportMargin inside the convex hull of the contact
// points. A support along a line (a stick lying on the table) counts where the centre is within
// half a millimetre of it: it can roll there, but nothing pushes it. A support at a point (a
// stick across a ball) never does, but for a ball (`ball`) on the point below its centre. The
// engine's contacts of mj_forward are the ones its first step would use.
bool statically_at_rest(const mjModel* m, const mjData* d, int body, bool ball) {
  std::vector<Eigen::Vector2d> points;
  const double cos_limit = std::cos(15.0 * 3.14159265358979323846 / 180.0);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    if (b1 != body && b2 != body) continue;
    if ((b1 == body ? b2 : b1) != 0) return false;  // on another falling body
    if (std::abs(c.frame[2]) < cos_limit) return false;
    points.emplace_back(c.pos[0], c.pos[1]);
  }
  if (points.empty()) return false;
  const Eigen::Vector2d com(d->xipos[3 * body], d->xipos[3 * body + 1]);
  // A ball on a level surface rests on the point below its centre.
  if (ball) return points.size() == 1 && (points[0] - com).norm() <= 5e-4;
  if (points.size() < 2) return false;
  const std::vector<Eigen::Vector2d> h = convex_hull(points);
  // Its extent along its longest side, and across it.
  size_t a = 0, b = 1;
  double longest = 0;
  for (size_t i = 0; i < h.size(); ++i)
    for (size_t j = i + 1; j < h.size(); ++j)
      if ((h[j] - h[i]).norm() > longest) longest = (h[j] - h[i]).norm(), a = i, b = j;
  if (longest < 2 * Physics::kSupportMargin) return false;
  const Eigen::Vector2d u = (h[b] - h[a]) / longest;
  const Eigen::Vector2d n(-u.y(), u.x());
  double across = 0;
  for (const Eigen::Vector2d& q : h) across = std::max(across, std::abs(n.dot(q - h[a])));
  if (across < 1e-3) {  // a line
    const double along = u.dot(com - h[a]);
    return std::abs(n.dot(com - h[a])) <= 5e-4 && along >= Physics::kSupportMargin &&
           along <= longest - Physics::kSupportMargin;
  }
  for (size_t i = 0; i < h.size(); ++i) {  // counter-clockwise: the inside is to the left
    const Eigen::Vector2d e = (h[(i + 1) % h.size()] - h[i]).normalized();
    if (e.x() * (com - h[i]).y() - e.y() * (com - h[i]).x() < Physics::kSupportMargin) return false;
  }
  return true;
}

}  // namespace

bool Physics::rests_statically(const WorldState& s, int x) const {
  const Scene& scene = impl_->scene;
  Model model;
  try {
    mjcf::load(model, model_text(s, {x}));
    mj_forward(model.m, model.d);
  } catch (const std::runtime_error&) {  // the engine refuses the model: not evidently at rest
    return false;
  }
  const std::vector<int> group = body_group(s, x);
  return model.d->ncon < model.m->nconmax &&
         statically_at_rest(model.m, model.d, mj_name2id(model.m, mjOBJ_BODY, "fall0"),
                            group.size() == 1 && std::holds_alternative<Sphere>(
                                                     scene.bodies[x].shape_in(s.bodies[x].form)));
}

std::optional<WorldState> Physics::settle(const WorldState& s, const std::vector<int>& roots,
                                          SettleReport* report, bool chain_fixed) const {
  SettleReport local;
  SettleReport& r = report ? *report : local;
  bool out_of_room = false;
  std::optional<WorldState> out =
      settle_within(s, roots, r, chain_fixed, kFirstContacts, out_of_room);
  if (out_of_room) out = settle_within(s, roots, r, chain_fixed, kMaxContacts, out_of_room);
  return out;
}

std::optional<WorldState> Physics::settle_within(const WorldState& s, const std::vector<int>& roots,
                                                 SettleReport& r, bool chain_fixed,
                                                 int max_contacts, bool& out_of_room) const {
  r = SettleReport{};
  out_of_room = false;
  const Scene& scene = impl_->scene;
  if (roots.empty()) {
    r.at_rest = true;
    return s;
  }
  std::vector<std::vector<int>> groups;
  for (int root : roots) groups.push_back(body_group(s, root));
  const Eigen::AlignedBox3d reach = reach_of(scene, s, groups);
  // The lowest of what is given to the engine (as model_text chooses it): a body wholly below
  // it has nothing left to land on.
  double bottom = std::numeric_limits<double>::infinity();
  for (const Eigen::AlignedBox3d& box : environment_boxes())
    if (reach.intersects(box)) bottom = std::min(bottom, box.min().z());
  {
    std::vector<char> falling(s.bodies.size(), 0);
    for (const auto& g : groups)
      for (int b : g) falling[b] = 1;
    for (size_t b = 0; b < s.bodies.size(); ++b) {
      if (falling[b] || (!chain_fixed && held_by_actor(s, static_cast<int>(b)))) continue;
      const double r = bounding_radius(scene.bodies[b].shape_in(s.bodies[b].form));
      const Eigen::Vector3d c = s.bodies[b].X_WB.translation();
      if (reach.intersects(Eigen::AlignedBox3d(c - Eigen::Vector3d::Constant(r),
                                               c + Eigen::Vector3d::Constant(r))))
        bottom = std::min(bottom, c.z() - r);
    }
  }
  Model model;
  mjcf::load(model, model_text(s, roots, chain_fixed, max_contacts));
  mjModel* m = model.m;
  mjData* d = model.d;
  // Each group's free joint, and the corners of boxes that hold its bodies, in its root's frame
  // (the fastest point of a turning body is a corner of such a box: the rest speed is the
  // fastest of them, and a stick spinning slowly about its own axis is not taken for tipping).
  std::vector<int> qadr, vadr;
  std::vector<std::vector<Eigen::Vector3d>> corners(groups.size());
  std::vector<double> radius(groups.size(), 0);  // of a ball about the root that holds the group
  for (size_t g = 0; g < groups.size(); ++g) {
    const int body = mj_name2id(m, mjOBJ_BODY, ("fall" + std::to_string(g)).c_str());
    const int joint = m->body_jntadr[body];
    qadr.push_back(m->jnt_qposadr[joint]);
    vadr.push_back(m->jnt_dofadr[joint]);
    const Eigen::Isometry3d X_RW = s.bodies[groups[g][0]].X_WB.inverse();
    for (int b : groups[g]) {
      const Eigen::AlignedBox3d box = shape_box(scene.bodies[b].shape_in(s.bodies[b].form));
      for (int k = 0; k < 8; ++k)
        corners[g].push_back(X_RW * s.bodies[b].X_WB *
                             box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)));
    }
    for (const Eigen::Vector3d& c : corners[g]) radius[g] = std::max(radius[g], c.norm());
    // The nudge, about the horizontal axis across the body (body frame for MuJoCo's free joint
    // angular velocity).
    const Eigen::Matrix3d R = s.bodies[groups[g][0]].X_WB.rotation();
    Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(R.col(0));
    if (across.norm() < 1e-6) across = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d w_B = R.transpose() * (kNudge * across.normalized());
    for (int k = 0; k < 3; ++k) d->qvel[vadr[g] + 3 + k] = w_B[k];
  }
  // One body on what is fixed, lying still: the engine would find it at rest where it is.
  if (groups.size() == 1) {
    mj_forward(m, d);
    if (d->ncon < m->nconmax &&
        statically_at_rest(m, d, mj_name2id(m, mjOBJ_BODY, "fall0"),
                           groups[0].size() == 1 &&
                               std::holds_alternative<Sphere>(scene.bodies[groups[0][0]].shape_in(
                                   s.bodies[groups[0][0]].form)))) {
      r.at_rest = true;
      r.statically = true;
      return s;
    }
  }
  const int max_steps = static_cast<int>(kMaxSeconds / kTimestep);
  const int rest_steps = static_cast<int>(kRestSeconds / kTimestep);
  int still = 0;
  for (r.steps = 0; r.steps < max_steps; ++r.steps) {
    mj_step(m, d);
    if (mjcf::in_trouble(d)) {
      // (Again with more room only where max_contacts cut the model's room short.)
      out_of_room =
          mjcf::out_of_room(d) && m->nconmax >= max_contacts && max_contacts < kMaxContacts;
      r.seconds = (r.steps + 1) * kTimestep;
      r.body = groups[0][0];
      r.why = "'" + scene.bodies[r.body].name +
              "' is not simulated: the engine ran out of room for contacts or diverged";
      return std::nullopt;
    }
    double speed = 0;
    for (size_t g = 0; g < groups.size(); ++g) {
      const Eigen::Vector3d p(d->qpos[qadr[g]], d->qpos[qadr[g] + 1], d->qpos[qadr[g] + 2]);
      if (!reach.contains(p) || !std::isfinite(p.squaredNorm()) || p.z() + radius[g] < bottom) {
        r.seconds = (r.steps + 1) * kTimestep;
        r.body = groups[g][0];
        r.why = "'" + scene.bodies[r.body].name + "' falls out of the world";
        return std::nullopt;
      }
      // MuJoCo's free joint: the origin's velocity in W, the turn in the body's frame.
      const Eigen::Vector3d v_W(d->qvel[vadr[g]], d->qvel[vadr[g] + 1], d->qvel[vadr[g] + 2]);
      const Eigen::Vector3d w_R(d->qvel[vadr[g] + 3], d->qvel[vadr[g] + 4], d->qvel[vadr[g] + 5]);
      const Eigen::Matrix3d R_WR = free_pose(d, qadr[g]).rotation();
      for (const Eigen::Vector3d& c : corners[g])
        speed = std::max(speed, (v_W + R_WR * w_R.cross(c)).norm());
    }
    still = speed < kRestSpeed ? still + 1 : 0;
    if (still >= rest_steps && r.steps * kTimestep >= 2 * kRestSeconds) {
      r.at_rest = true;
      ++r.steps;
      break;
    }
  }
  r.seconds = r.steps * kTimestep;
  if (!r.at_rest) {
    r.body = groups[0][0];
    r.why = "'" + scene.bodies[r.body].name + "' is still moving after " +
            std::to_string(static_cast<int>(kMaxSeconds)) + " s of simulation";
    return std::nullopt;
  }
  WorldState out = s;
  for (size_t g = 0; g < groups.size(); ++g) {
    const Eigen::Isometry3d X_new = free_pose(d, qadr[g]);
    const Eigen::Isometry3d delta = X_new * s.bodies[groups[g][0]].X_WB.inverse();
    for (int b : groups[g]) out.bodies[b].X_WB = delta * s.bodies[b].X_WB;
  }
  return out;
}

}  // namespace betty::geometry
