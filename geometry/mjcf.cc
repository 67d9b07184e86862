#include "geometry/mjcf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>

namespace betty::geometry::mjcf {

namespace {

// MuJoCo calls its error callback where it cannot go on (out of memory, a bad model at run
// time); the default one ends the process. Set once, before the first model: it throws.
[[noreturn]] void throw_mujoco_error(const char* message) {
  throw std::runtime_error(std::string("MuJoCo: ") + message);
}
void ignore_mujoco_warning(const char*) {}
void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = ignore_mujoco_warning;
  });
}

// MuJoCo's cylinders and capsules lie along z, the scene's along x: turned about y.
Eigen::Isometry3d along_x() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return X;
}

}  // namespace

void num(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  out += buf;
}

void vec(std::string& out, const Eigen::Vector3d& v) {
  num(out, v.x());
  out += ' ';
  num(out, v.y());
  out += ' ';
  num(out, v.z());
}

void placement(std::string& out, const Eigen::Isometry3d& X) {
  out += " pos=\"";
  vec(out, X.translation());
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  out += "\" quat=\"";
  num(out, q.w());
  out += ' ';
  num(out, q.x());
  out += ' ';
  num(out, q.y());
  out += ' ';
  num(out, q.z());
  out += '"';
}

Eigen::AlignedBox3d shape_box(const Shape& shape) {
  if (const Mesh* m = std::get_if<Mesh>(&shape)) {
    Eigen::AlignedBox3d b;
    for (const Eigen::Vector3d& v : m->vertices) b.extend(v);
    return b;
  }
  Eigen::Vector3d h;
  if (const Box* b = std::get_if<Box>(&shape)) {
    h = b->size / 2;
  } else {
    h = Eigen::Vector3d(half_length_x(shape), half_height_z(shape), half_height_z(shape));
  }
  return {-h, h};
}

double rolling_of(const Shape& shape) {
  return std::holds_alternative<Sphere>(shape) ? kRolling : kStickRolling;
}

void Writer::geom(std::string& out, const Shape& shape, const Eigen::Isometry3d& X, double friction,
                  double density, const std::string& extra, double rolling) {
  out += "<geom" + extra;
  std::visit(
      [&](const auto& sh) {
        using T = std::decay_t<decltype(sh)>;
        if constexpr (std::is_same_v<T, Box>) {
          out += " type=\"box\" size=\"";
          vec(out, sh.size / 2);
          out += '"';
          placement(out, X);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          out += " type=\"sphere\" size=\"";
          num(out, sh.radius);
          out += '"';
          placement(out, X);
        } else if constexpr (std::is_same_v<T, Cylinder> || std::is_same_v<T, Capsule>) {
          out += std::is_same_v<T, Cylinder> ? " type=\"cylinder\" size=\""
                                             : " type=\"capsule\" size=\"";
          num(out, sh.radius);
          out += ' ';
          num(out, sh.length / 2);
          out += '"';
          placement(out, X * along_x());
        } else {
          const std::string name = "mesh" + std::to_string(meshes++);
          assets += "<mesh name=\"" + name + "\" vertex=\"";
          for (const Eigen::Vector3d& v : sh.vertices) {
            vec(assets, v);
            assets += ' ';
          }
          assets += "\"/>\n";
          out += " type=\"mesh\" mesh=\"" + name + "\"";
          placement(out, X);
        }
      },
      shape);
  out += " friction=\"";
  num(out, friction);
  out += " 0.01 ";
  num(out, rolling < 0 ? rolling_of(shape) : rolling);
  out += '"';
  if (density > 0) {
    out += " density=\"";
    num(out, density);
    out += '"';
  }
  out += "/>\n";
}

void Writer::free_body(const Scene& scene, const WorldState& s, const std::string& name,
                       const std::vector<int>& group, const std::string& inside,
                       const std::string& geom_extra) {
  const Eigen::Isometry3d& X_WR = s.bodies[group[0]].X_WB;
  world += "<body name=\"" + name + "\"";
  placement(world, X_WR);
  world += ">\n<freejoint/>\n" + inside;
  bool mesh = false;
  Eigen::AlignedBox3d box_R;
  double mass = 0;
  for (int b : group) {
    const Shape& shape = scene.bodies[b].shape_in(s.bodies[b].form);
    mesh = mesh || std::holds_alternative<Mesh>(shape);
    const Eigen::Isometry3d X_RB = X_WR.inverse() * s.bodies[b].X_WB;
    const Eigen::AlignedBox3d sb = shape_box(shape);
    for (int c = 0; c < 8; ++c)
      box_R.extend(X_RB * sb.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    mass += 0.5 * scene.bodies[b].density * sb.volume();
  }
  if (mesh) {
    const Eigen::Vector3d e = box_R.sizes();
    mass = std::max(mass, 1e-6);
    world += "<inertial pos=\"";
    vec(world, box_R.center());
    world += "\" mass=\"";
    num(world, mass);
    world += "\" diaginertia=\"";
    vec(world, mass / 12 *
                   Eigen::Vector3d(e.y() * e.y() + e.z() * e.z(), e.x() * e.x() + e.z() * e.z(),
                                   e.x() * e.x() + e.y() * e.y()));
    world += "\"/>\n";
  }
  for (int b : group) {
    const Shape& shape = scene.bodies[b].shape_in(s.bodies[b].form);
    geom(world, shape, X_WR.inverse() * s.bodies[b].X_WB, scene.bodies[b].friction,
         mesh ? 0 : scene.bodies[b].density, geom_extra);
  }
  world += "</body>\n";
}

std::string header(double timestep, int contacts, int dofs) {
  std::string xml;
  xml +=
      "<mujoco model=\"betty\">\n<compiler angle=\"radian\" boundmass=\"1e-7\" "
      "boundinertia=\"1e-12\"/>\n<option timestep=\"";
  num(xml, timestep);
  xml +=
      "\" gravity=\"0 0 -9.81\" cone=\"elliptic\"><flag multiccd=\"enable\"/></option>\n"
      "<default><geom condim=\"6\" solref=\"0.004 1\" solimp=\"0.95 0.99 0.001\"/></default>\n";
  // Room for every contact: MuJoCo 2.2's buffers have a fixed size (100 contacts by default),
  // and where they are full, contacts are dropped and bodies fall through what holds them. Its
  // data holds a dense constraint matrix (njmax squared: 39 MB for 300 contacts, which the
  // allocator maps fresh and the engine clears on every load, 90 ms a model), so a few hundred
  // contacts at most; its stack, by default 5 njmax^2 numbers (137 MB for 300 contacts, 130 ms
  // more), holds what the Newton solver needs, about 3 nefc nv numbers (measured: at most 27,720
  // for 24 contacts of 12 bodies): room for 10 njmax (nv + 6) and 50,000 more.
  const int njmax = 6 * contacts;
  xml += "<size nconmax=\"" + std::to_string(contacts) + "\" njmax=\"" + std::to_string(njmax) +
         "\" nstack=\"" + std::to_string(10 * njmax * (dofs + 6) + 50000) + "\"/>\n";
  return xml;
}

Model::~Model() {
  if (d) mj_deleteData(d);
  if (m) mj_deleteModel(m);
}

void load(Model& out, const std::string& xml) {
  install_mujoco_handlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "betty.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot make its in-memory file");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  out.m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!out.m) throw std::runtime_error(std::string("MuJoCo refuses betty's model: ") + error);
  out.d = mj_makeData(out.m);
  if (!out.d) throw std::bad_alloc();
}

Eigen::Isometry3d free_pose(const mjData* d, int qadr) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(d->qpos[qadr], d->qpos[qadr + 1], d->qpos[qadr + 2]);
  X.linear() =
      Eigen::Quaterniond(d->qpos[qadr + 3], d->qpos[qadr + 4], d->qpos[qadr + 5], d->qpos[qadr + 6])
          .normalized()
          .toRotationMatrix();
  return X;
}

bool out_of_room(const mjData* d) {
  return d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0;
}

bool in_trouble(const mjData* d) {
  return out_of_room(d) || d->warning[mjWARN_BADQACC].number > 0;
}

}  // namespace betty::geometry::mjcf
