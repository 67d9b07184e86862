#include "geometry/replay.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "geometry/arm.h"
#include "geometry/mjcf.h"
#include "geometry/physics.h"

namespace betty::geometry {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Collision filters: the environment (1, 1) and what moves kinematically (2, 4) never meet (both
// are fixed for the engine); a dynamic body (5, 3) meets both and every other dynamic body.
const char* const kKinematic = " contype=\"2\" conaffinity=\"4\"";
const char* const kDynamic = " contype=\"5\" conaffinity=\"3\"";
// A body this far below everything it could land on has left the world.
constexpr double kBelow = 0.2;  // m

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = (1 - t) * a.translation() + t * b.translation();
  X.linear() = Eigen::Quaterniond(a.rotation())
                   .slerp(t, Eigen::Quaterniond(b.rotation()))
                   .normalized()
                   .toRotationMatrix();
  return X;
}

double turn(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

std::string body_name(int b) {
  return "b" + std::to_string(b);
}
std::string link_name(int l) {
  return "link" + std::to_string(l);
}

void set_mocap(mjData* d, int id, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * id + k] = X.translation()[k];
  d->mocap_quat[4 * id] = q.w();
  d->mocap_quat[4 * id + 1] = q.x();
  d->mocap_quat[4 * id + 2] = q.y();
  d->mocap_quat[4 * id + 3] = q.z();
}

class Replayer {
 public:
  Replayer(const Scene& scene, const Physics& physics, const ReplayOptions& o, ReplayReport& r)
      : scene_(scene), physics_(physics), o_(o), report_(r) {
    const size_t n = scene.bodies.size();
    vel_.assign(n, {});
    lost_.assign(n, 0);
    for (const Eigen::AlignedBox3d& box : physics.environment_boxes())
      bottom_ = std::min(bottom_, box.min().z());
    if (scene.arm)
      for (const LinkShape& l : scene.arm->shapes) arm_links_.insert(l.link);
  }

  void run(const std::vector<ReplayStep>& steps) {
    if (steps.empty()) return;
    sim_ = steps.front().worlds.front();
    for (size_t b = 0; b < sim_.bodies.size(); ++b)
      bottom_ =
          std::min(bottom_, sim_.bodies[b].X_WB.translation().z() -
                                bounding_radius(scene_.bodies[b].shape_in(sim_.bodies[b].form)));
    for (const ReplayStep& step : steps) {
      if (step.worlds.size() < 2) throw std::invalid_argument("a replayed step needs two worlds");
      report_.steps.emplace_back();
      if (!replay_step(step, report_.steps.back())) {
        report_.complete = false;
        break;
      }
    }
    // What the plan's last world has the actor hold, the simulation holds too.
    report_.holds = report_.complete;
    const WorldState& last = steps.back().worlds.back();
    for (size_t b = 0; b < last.bodies.size() && report_.holds; ++b)
      if (held_by_actor(last, static_cast<int>(b)) && !held_by_actor(sim_, static_cast<int>(b)))
        report_.holds = false;
  }

 private:
  // What holds what in the engine's model, and each body's form.
  struct Holds {
    std::vector<int> holder, form;
    std::set<std::pair<int, int>> excluded;  // (body, holder) pairs that do not collide
    bool operator==(const Holds&) const = default;
  };

  bool replay_step(const ReplayStep& step, ReplayedStep& out) {
    const std::vector<WorldState>& W = step.worlds;
    // The pairs the plan has touch on purpose in this step: each body and what holds it at
    // either end.
    std::set<std::pair<int, int>> excluded;
    for (const WorldState* w : {&W.front(), &W.back()})
      for (size_t b = 0; b < w->bodies.size(); ++b)
        if (w->bodies[b].holder != BodyState::kFree)
          excluded.emplace(static_cast<int>(b), w->bodies[b].holder);
    std::map<int, BodyError> taken;  // errors of the bodies taken at the step's end, before
                                     // they join the grip
    for (size_t k = 0; k + 1 < W.size(); ++k) {
      Holds h;
      h.excluded = excluded;
      for (size_t b = 0; b < sim_.bodies.size(); ++b) {
        const int planned = W[k].bodies[b].holder;
        h.holder.push_back(planned != BodyState::kFree && planned == W[k + 1].bodies[b].holder &&
                                   sim_.bodies[b].holder == planned && !lost_[b]
                               ? planned
                               : BodyState::kFree);
        h.form.push_back(W[k].bodies[b].form);
      }
      if (!model_ || !(h == holds_)) build(h);
      if (!drive(step, W[k], W[k + 1], out)) return false;
      const bool last = k + 2 == W.size();
      if (!last) {
        WorldState along = sim_;
        out.along.push_back(along);
        for (size_t b = 0; b < sim_.bodies.size(); ++b) {
          const BodyError e = body_error(scene_, static_cast<int>(b), sim_.bodies[b].form,
                                         sim_.bodies[b].X_WB, W[k + 1].bodies[b].X_WB);
          if (e.mm > out.worst_along.mm) out.worst_along = e;
        }
      }
      arrive(step, W[k], W[k + 1], out, last ? &taken : nullptr);
    }
    // The bodies come to rest with the actor where the step ends.
    const WorldState& to = W.back();
    if (!model_ || !(current_holds(to) == holds_)) build(current_holds(to));
    if (!settle(step, to, out)) return false;
    out.errors.clear();
    for (size_t b = 0; b < sim_.bodies.size(); ++b) {
      const int bi = static_cast<int>(b);
      auto t = taken.find(bi);
      BodyError e = t != taken.end() ? t->second
                                     : body_error(scene_, bi, sim_.bodies[b].form,
                                                  sim_.bodies[b].X_WB, to.bodies[b].X_WB);
      e.lost = lost_[b] != 0;
      out.errors.push_back(e);
      if (e.mm > out.worst.mm || (e.mm == out.worst.mm && e.deg > out.worst.deg)) out.worst = e;
    }
    out.end = sim_;
    return true;
  }

  // The holds at rest in world w (as the simulation has them), its forms.
  Holds current_holds(const WorldState& w) const {
    Holds h = holds_;
    h.holder.clear();
    h.form.clear();
    for (size_t b = 0; b < sim_.bodies.size(); ++b) {
      h.holder.push_back(sim_.bodies[b].holder);
      h.form.push_back(w.bodies[b].form);
    }
    return h;
  }

  // At waypoint w (after `prev`): what the plan lets go is free; what it takes is taken where
  // the point it is taken by (a grasp's handle, a hook's hook point) lies close to where the
  // plan takes it, and its turn is within take_angle: then the grip (or the hook) pulls it to
  // where the plan has it. Otherwise the take misses, and the body stays free until the plan
  // lets it go.
  void arrive(const ReplayStep& step, const WorldState& prev, const WorldState& w,
              ReplayedStep& out, std::map<int, BodyError>* taken) {
    for (size_t b = 0; b < sim_.bodies.size(); ++b) {
      const int bi = static_cast<int>(b);
      BodyState& s = sim_.bodies[b];
      s.form = w.bodies[b].form;
      if (lost_[b]) continue;
      const int planned = w.bodies[b].holder;
      if (planned == BodyState::kFree) {
        if (s.holder != BodyState::kFree) {
          // Let go: it starts with the small turn settling gives it (Physics::kNudge, about the
          // horizontal axis across it), so that what balances by accident tips here too.
          const Eigen::Matrix3d R = s.X_WB.rotation();
          Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(R.col(0));
          if (across.norm() < 1e-6) across = Eigen::Vector3d::UnitY();
          const Eigen::Vector3d w_B = R.transpose() * (Physics::kNudge * across.normalized());
          vel_[b] = {0, 0, 0, w_B.x(), w_B.y(), w_B.z()};
        }
        s.holder = BodyState::kFree;
        continue;
      }
      if (planned == s.holder || planned == prev.bodies[b].holder) continue;  // no take here
      // (A round body is taken wherever the beak meets it: by its centre.)
      const Eigen::Vector3d point =
          scene_.bodies[b].round
              ? Eigen::Vector3d::Zero()
              : scene_.bodies[b].frame(planned == BodyState::kActor ? "handle" : "hook", s.form);
      BodyError e = body_error(scene_, bi, s.form, s.X_WB, w.bodies[b].X_WB);
      e.mm = 1000 * (s.X_WB * point - w.bodies[b].X_WB * point).norm();
      if (taken) (*taken)[bi] = {bi, e.mm, 0};  // the grip's own turn is the plan's
      const double angle = planned == BodyState::kActor ? o_.take_angle : o_.hook_angle;
      if (e.mm <= 1000 * o_.take_distance && e.deg <= angle * 180 / kPi &&
          (planned < 0 || sim_.bodies[planned].holder == w.bodies[planned].holder)) {
        s.holder = planned;
        if (planned == BodyState::kActor) s.X_WB = w.bodies[b].X_WB;  // in the grip, as planned
        vel_[b] = {};
      } else {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "%s: '%s' is not taken: it lies %.1f mm and %.1f deg from "
                      "where the plan takes it",
                      step.name.c_str(), scene_.bodies[b].name.c_str(), e.mm, e.deg);
        out.events.push_back(buf);
      }
    }
  }

  // The engine's model for holds h, from the simulated world as it is now.
  void build(const Holds& h) {
    holds_ = h;
    WorldState w = sim_;
    for (size_t b = 0; b < w.bodies.size(); ++b) w.bodies[b].form = h.form[b];
    mjcf::Writer wr;
    for (const Eigen::AlignedBox3d& box : physics_.environment_boxes()) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = box.center();
      wr.geom(wr.world, Box{box.sizes()}, X, scene_.physics.friction, 0, "", mjcf::kRolling);
    }
    int mocap = 0;
    actor_mocap_.clear();
    // The actor: a crow's head and beak, or an arm's links with shapes.
    if (scene_.arm) {
      const std::vector<Eigen::Isometry3d> X_WL = link_poses(*scene_.arm, sim_.q);
      for (int l : arm_links_) {
        wr.world += "<body name=\"" + link_name(l) + "\" mocap=\"true\"";
        mjcf::placement(wr.world, X_WL[l]);
        wr.world += ">\n";
        for (const LinkShape& ls : scene_.arm->shapes)
          if (ls.link == l) wr.geom(wr.world, ls.shape, ls.X_LS, 0.6, 0, kKinematic);
        wr.world += "</body>\n";
        actor_mocap_.emplace_back(l, mocap++);
      }
    } else {
      const Crow& c = scene_.actor;
      wr.world += "<body name=\"actor\" mocap=\"true\"";
      mjcf::placement(wr.world, sim_.X_WA);
      wr.world += ">\n";
      wr.geom(wr.world, Sphere{c.head_radius}, Eigen::Isometry3d::Identity(), 0.6, 0, kKinematic);
      const double segment = std::max(1e-6, c.head_radius + c.beak_length - 2 * c.beak_radius);
      Eigen::Isometry3d X_AB = Eigen::Isometry3d::Identity();
      X_AB.translation() = Eigen::Vector3d(c.beak_radius + segment / 2, 0, 0);
      wr.geom(wr.world, Capsule{c.beak_radius, segment}, X_AB, 0.6, 0, kKinematic);
      wr.world += "</body>\n";
      actor_mocap_.emplace_back(-1, mocap++);
    }
    body_mocap_.assign(w.bodies.size(), -1);
    int dynamic = 0;
    for (size_t b = 0; b < w.bodies.size(); ++b) {
      const Body& body = scene_.bodies[b];
      if (lost_[b]) continue;
      if (h.holder[b] == BodyState::kActor) {
        wr.world += "<body name=\"" + body_name(static_cast<int>(b)) + "\" mocap=\"true\"";
        mjcf::placement(wr.world, w.bodies[b].X_WB);
        wr.world += ">\n";
        wr.geom(wr.world, body.shape_in(h.form[b]), Eigen::Isometry3d::Identity(), body.friction, 0,
                kKinematic);
        wr.world += "</body>\n";
        body_mocap_[b] = mocap++;
      } else {
        wr.free_body(scene_, w, body_name(static_cast<int>(b)), {static_cast<int>(b)}, "",
                     kDynamic);
        ++dynamic;
      }
    }
    std::string contact, equality;
    const std::string holder_of_actor = scene_.arm ? link_name(scene_.arm->gripper.link) : "actor";
    for (const auto& [b, holder] : h.excluded) {
      if (lost_[b] || (holder >= 0 && lost_[holder])) continue;
      const std::string other = holder == BodyState::kActor ? holder_of_actor : body_name(holder);
      if (holder == BodyState::kActor && scene_.arm && !arm_links_.count(scene_.arm->gripper.link))
        continue;
      contact += "<exclude body1=\"" + other + "\" body2=\"" + body_name(b) + "\"/>\n";
    }
    for (size_t b = 0; b < w.bodies.size(); ++b) {
      const int holder = h.holder[b];
      if (holder < 0 || lost_[b] || lost_[holder]) continue;
      if (o_.hook == ReplayOptions::Hook::kPin) {
        // Pinned at its hook point, where the tool holds it now.
        const Eigen::Vector3d p_W = w.bodies[b].X_WB * scene_.bodies[b].frame("hook", h.form[b]);
        equality += "<connect body1=\"" + body_name(holder) + "\" body2=\"" +
                    body_name(static_cast<int>(b)) + "\" anchor=\"";
        mjcf::vec(equality, w.bodies[holder].X_WB.inverse() * p_W);
        equality += "\" solref=\"0.004 1\"/>\n";
      } else {
        // Welded where the tool holds it now (the relative pose of the model's initial
        // configuration, which is the simulated world as it is).
        equality += "<weld body1=\"" + body_name(holder) + "\" body2=\"" +
                    body_name(static_cast<int>(b)) + "\" solref=\"0.004 1\"/>\n";
      }
    }
    // (The actor is kinematic: the dynamic bodies' free joints are all the freedoms.)
    std::string xml = mjcf::header(Physics::kTimestep,
                                   std::min(Physics::kMaxContacts, 60 + 30 * dynamic), 6 * dynamic);
    if (!wr.assets.empty()) xml += "<asset>\n" + wr.assets + "</asset>\n";
    xml += "<worldbody>\n" + wr.world + "</worldbody>\n";
    if (!contact.empty()) xml += "<contact>\n" + contact + "</contact>\n";
    if (!equality.empty()) xml += "<equality>\n" + equality + "</equality>\n";
    xml += "</mujoco>\n";
    model_ = std::make_unique<mjcf::Model>();
    mjcf::load(*model_, xml);
    ++report_.models;
    const mjModel* m = model_->m;
    mjData* d = model_->d;
    qadr_.assign(w.bodies.size(), -1);
    vadr_.assign(w.bodies.size(), -1);
    corners_.assign(w.bodies.size(), {});
    for (size_t b = 0; b < w.bodies.size(); ++b) {
      if (body_mocap_[b] >= 0 || lost_[b]) continue;
      const int id = mj_name2id(m, mjOBJ_BODY, body_name(static_cast<int>(b)).c_str());
      const int joint = m->body_jntadr[id];
      qadr_[b] = m->jnt_qposadr[joint];
      vadr_[b] = m->jnt_dofadr[joint];
      for (int k = 0; k < 6; ++k) d->qvel[vadr_[b] + k] = vel_[b][k];
      // Its fastest point is a corner of its box; a ball's spin does not count, only its centre.
      const Shape& shape = scene_.bodies[b].shape_in(h.form[b]);
      if (std::holds_alternative<Sphere>(shape)) {
        corners_[b].push_back(Eigen::Vector3d::Zero());
        continue;
      }
      const Eigen::AlignedBox3d box = mjcf::shape_box(shape);
      for (int c = 0; c < 8; ++c)
        corners_[b].push_back(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    }
  }

  // The kinematic things at waypoint a..b, fraction t.
  void place(const WorldState& a, const WorldState& b, double t) {
    mjData* d = model_->d;
    Eigen::Isometry3d X_WA = interpolate(a.X_WA, b.X_WA, t);
    if (scene_.arm) {
      Eigen::VectorXd q = a.q;
      if (a.q.size() == b.q.size() && b.q.size() == scene_.arm->dof()) q = (1 - t) * a.q + t * b.q;
      if (q.size() == scene_.arm->dof()) {
        const std::vector<Eigen::Isometry3d> X_WL = link_poses(*scene_.arm, q);
        for (const auto& [l, id] : actor_mocap_) set_mocap(d, id, X_WL[l]);
        sim_.q = q;
      }
    } else {
      set_mocap(d, actor_mocap_.front().second, X_WA);
    }
    for (size_t i = 0; i < body_mocap_.size(); ++i) {
      if (body_mocap_[i] < 0) continue;
      // Rigid with the head, as the plan carries it (a step that turns it in the grip turns it
      // on the way).
      const Eigen::Isometry3d X_WB = X_WA * interpolate(a.X_WA.inverse() * a.bodies[i].X_WB,
                                                        b.X_WA.inverse() * b.bodies[i].X_WB, t);
      set_mocap(d, body_mocap_[i], X_WB);
      sim_.bodies[i].X_WB = X_WB;
    }
    sim_.X_WA = X_WA;
  }

  // One engine step; false (and the report's failure) where the engine fails or a body leaves
  // the world.
  bool step_engine(const ReplayStep& step, ReplayedStep& out) {
    mj_step(model_->m, model_->d);
    ++out.engine_steps;
    out.seconds += Physics::kTimestep;
    if (mjcf::in_trouble(model_->d)) {
      report_.failure = step.name + ": the engine ran out of room for contacts or diverged";
      out.events.push_back(report_.failure);
      return false;
    }
    for (size_t b = 0; b < qadr_.size(); ++b) {
      if (qadr_[b] < 0) continue;
      const double z = model_->d->qpos[qadr_[b] + 2];
      if (!std::isfinite(z) || z < bottom_ - kBelow) {
        // Lost: left out of the models from now on, the replay goes on without it.
        out.events.push_back(step.name + ": '" + scene_.bodies[b].name +
                             "' falls out of the world");
        lost_[b] = 1;
        sim_.bodies[b].holder = BodyState::kFree;
        lost_now_ = true;
      }
    }
    if (lost_now_) {
      lost_now_ = false;
      read_back();
      build(holds_);
    }
    return true;
  }

  // The dynamic bodies' poses and velocities back from the engine.
  void read_back() {
    const mjData* d = model_->d;
    for (size_t b = 0; b < qadr_.size(); ++b) {
      if (qadr_[b] < 0) continue;
      sim_.bodies[b].X_WB = mjcf::free_pose(d, qadr_[b]);
      for (int k = 0; k < 6; ++k) vel_[b][k] = d->qvel[vadr_[b] + k];
    }
  }

  // The fastest point of any dynamic body (m/s), and which body it is on.
  double fastest(int* which = nullptr) const {
    const mjData* d = model_->d;
    double speed = 0;
    for (size_t b = 0; b < qadr_.size(); ++b) {
      if (qadr_[b] < 0) continue;
      const Eigen::Vector3d v_W(d->qvel[vadr_[b]], d->qvel[vadr_[b] + 1], d->qvel[vadr_[b] + 2]);
      const Eigen::Vector3d w_B(d->qvel[vadr_[b] + 3], d->qvel[vadr_[b] + 4],
                                d->qvel[vadr_[b] + 5]);
      const Eigen::Matrix3d R = mjcf::free_pose(d, qadr_[b]).rotation();
      for (const Eigen::Vector3d& c : corners_[b]) {
        const double v = (v_W + R * w_B.cross(c)).norm();
        if (v > speed) {
          speed = v;
          if (which) *which = static_cast<int>(b);
        }
      }
    }
    return speed;
  }

  // The stretch from waypoint a to b, at the options' speeds.
  bool drive(const ReplayStep& step, const WorldState& a, const WorldState& b, ReplayedStep& out) {
    double lever = scene_.arm ? kHandLever : scene_.actor.head_radius + scene_.actor.beak_length;
    for (size_t i = 0; i < body_mocap_.size(); ++i)
      if (body_mocap_[i] >= 0)
        lever = std::max(lever, (a.bodies[i].X_WB.translation() - a.X_WA.translation()).norm() +
                                    bounding_radius(scene_.bodies[i].shape_in(holds_.form[i])));
    double seconds = std::max((b.X_WA.translation() - a.X_WA.translation()).norm(),
                              lever * turn(a.X_WA, b.X_WA)) /
                     o_.speed;
    if (scene_.arm && a.q.size() == b.q.size() && a.q.size() > 0)
      seconds = std::max(seconds, (b.q - a.q).cwiseAbs().maxCoeff() / o_.joint_speed);
    const int n = std::max(1, static_cast<int>(std::ceil(seconds / Physics::kTimestep)));
    for (int t = 1; t <= n; ++t) {
      place(a, b, static_cast<double>(t) / n);
      if (!step_engine(step, out)) return false;
    }
    read_back();
    return true;
  }

  // The actor still at `to`: the bodies come to rest (or the options' time runs out).
  bool settle(const ReplayStep& step, const WorldState& to, ReplayedStep& out) {
    place(to, to, 1);
    const int max_steps = static_cast<int>(o_.settle_seconds / Physics::kTimestep);
    const int rest_steps = static_cast<int>(Physics::kRestSeconds / Physics::kTimestep);
    const int min_steps = static_cast<int>(2 * Physics::kRestSeconds / Physics::kTimestep);
    int still = 0;
    out.at_rest = false;
    for (int i = 0; i < max_steps; ++i) {
      if (!step_engine(step, out)) return false;
      still = fastest() < Physics::kRestSpeed ? still + 1 : 0;
      if (still >= rest_steps && i + 1 >= min_steps) {
        out.at_rest = true;
        break;
      }
    }
    read_back();
    if (!out.at_rest) {
      int which = -1;
      const double v = fastest(&which);
      char buf[240];
      std::snprintf(buf, sizeof buf, "%s: '%s' still moves (%.0f mm/s) %.1f s after the motion",
                    step.name.c_str(), which >= 0 ? scene_.bodies[which].name.c_str() : "?",
                    1000 * v, o_.settle_seconds);
      out.events.push_back(buf);
    }
    return true;
  }

  const Scene& scene_;
  const Physics& physics_;
  const ReplayOptions& o_;
  ReplayReport& report_;
  WorldState sim_;  // the simulated world (holders: what holds what in the simulation)
  std::vector<std::array<double, 6>> vel_;  // per body: the free joint's velocity
  double bottom_ = std::numeric_limits<double>::infinity();
  std::vector<char> lost_;  // per body: fallen out of the world, left out of the models
  bool lost_now_ = false;
  std::set<int> arm_links_;  // an arm's links with shapes

  std::unique_ptr<mjcf::Model> model_;
  Holds holds_;
  std::vector<std::pair<int, int>> actor_mocap_;  // (link or -1, mocap id)
  std::vector<int> body_mocap_;                   // per body: its mocap id, or -1
  std::vector<int> qadr_, vadr_;                  // per dynamic body: its free joint, else -1
  std::vector<std::vector<Eigen::Vector3d>> corners_;
};

}  // namespace

BodyError body_error(const Scene& scene, int body, int form, const Eigen::Isometry3d& simulated,
                     const Eigen::Isometry3d& planned) {
  BodyError e;
  e.body = body;
  e.mm = 1000 * (simulated.translation() - planned.translation()).norm();
  const Shape& shape = scene.bodies[body].shape_in(form);
  double angle = 0;
  if (std::holds_alternative<Sphere>(shape)) {
    angle = 0;
  } else if (std::holds_alternative<Cylinder>(shape) || std::holds_alternative<Capsule>(shape)) {
    const double c = simulated.rotation().col(0).dot(planned.rotation().col(0));
    angle = std::acos(std::clamp(c, -1.0, 1.0));
  } else {
    angle = turn(simulated, planned);
  }
  e.deg = angle * 180 / kPi;
  return e;
}

ReplayReport replay(const Scene& scene, const Physics& physics,
                    const std::vector<ReplayStep>& steps, const ReplayOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ReplayReport report;
  Replayer r(scene, physics, options, report);
  try {
    r.run(steps);
  } catch (const std::runtime_error& e) {  // the engine refused a model or failed
    report.complete = false;
    report.holds = false;
    report.failure = e.what();
  }
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace betty::geometry
