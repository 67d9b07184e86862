// The pieces of betty's Ceres problems over the actor's pose, shared by the steps (steps.cc) and
// the motion between them (motion.cc): the pose parameters, the residuals, the solver options.
// Internal to geometry/: it includes Ceres, so no public header includes it.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "geometry/collision.h"

namespace betty::geometry::solve {

// Residual weights. Contact and clearance are in metres, the contact ten times heavier (where the
// padded clearance of the body touched fights the contact, the contact wins: it settles within
// about 5 micrometres); the pull toward the current pose is weak so that it only chooses among
// poses that satisfy the others.
constexpr double kContactWeight = 10.0;
constexpr double kPlanarWeight = 100.0;  // PlanarCost: a drag keeps to its plane
constexpr double kClearanceWeight = 1.0;
constexpr double kStayWeight = 1e-2;

// The actor's pose from Ceres' parameters: position p, unit quaternion q in Eigen's order
// (x, y, z, w).
inline Eigen::Isometry3d pose_of(const double* p, const double* q) {
  Eigen::Quaterniond r(q[3], q[0], q[1], q[2]);
  r.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = r.toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

inline void to_params(const Eigen::Isometry3d& X, double* p, double* q) {
  Eigen::Quaterniond r(X.rotation());
  r.normalize();
  for (int i = 0; i < 3; ++i) p[i] = X.translation()[i];
  q[0] = r.x();
  q[1] = r.y();
  q[2] = r.z();
  q[3] = r.w();
}

// point_A of the actor at target_W.
struct ContactCost {
  Eigen::Vector3d point_A, target_W;
  template <typename T>
  bool operator()(const T* p, const T* q, T* r) const {
    Eigen::Map<const Eigen::Quaternion<T>> rot(q);
    Eigen::Matrix<T, 3, 1> w = rot * point_A.cast<T>();
    for (int i = 0; i < 3; ++i) r[i] = T(kContactWeight) * (p[i] + w[i] - T(target_W[i]));
    return true;
  }
};

// point_A of the actor on the sphere of `radius` about centre_W, anywhere (a ball taken from any
// side): one residual, (|d|^2 - radius^2) / (2 radius) for d = point - centre, which is |d| -
// radius near the surface and smooth at the centre, where the starts aim.
struct SurfaceCost {
  Eigen::Vector3d point_A, centre_W;
  double radius;
  template <typename T>
  bool operator()(const T* p, const T* q, T* r) const {
    Eigen::Map<const Eigen::Quaternion<T>> rot(q);
    Eigen::Matrix<T, 3, 1> w = rot * point_A.cast<T>();
    T d2 = T(0);
    for (int i = 0; i < 3; ++i) {
      const T d = p[i] + w[i] - T(centre_W[i]);
      d2 += d * d;
    }
    r[0] = T(kContactWeight) * (d2 - T(radius * radius)) / T(2 * radius);
    return true;
  }
};

// The grasp point of actor pose B at point h_A of actor pose A (bring: where the empty beak
// would take the dragged body).
struct HandOverCost {
  Eigen::Vector3d grasp_A, handle_A;
  template <typename T>
  bool operator()(const T* p, const T* q, const T* pb, const T* qb, T* r) const {
    Eigen::Map<const Eigen::Quaternion<T>> ra(q), rb(qb);
    Eigen::Matrix<T, 3, 1> h = ra * handle_A.cast<T>();
    Eigen::Matrix<T, 3, 1> g = rb * grasp_A.cast<T>();
    for (int i = 0; i < 3; ++i) r[i] = T(kContactWeight) * (pb[i] + g[i] - p[i] - h[i]);
    return true;
  }
};

struct StayCost {
  double p0[3], q0[4], lever;
  template <typename T>
  bool operator()(const T* p, const T* q, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = T(kStayWeight) * (p[i] - T(p0[i]));
    for (int i = 0; i < 4; ++i) r[3 + i] = T(kStayWeight * lever) * (q[i] - T(q0[i]));
    return true;
  }
};

// A drag along a level support: the chain, rigid, moves only by a horizontal shift and a turn
// about the vertical, so the head keeps its height z0 and its up axis up0 (in W); the lever
// weighs the tilt by how far it moves what is carried.
struct PlanarCost {
  double z0, up0[3], lever;
  template <typename T>
  bool operator()(const T* p, const T* q, T* r) const {
    Eigen::Map<const Eigen::Quaternion<T>> ra(q);
    const Eigen::Matrix<T, 3, 1> up = ra * Eigen::Matrix<T, 3, 1>(T(0), T(0), T(1));
    r[0] = T(kPlanarWeight) * (p[2] - T(z0));
    for (int i = 0; i < 3; ++i) r[1 + i] = T(kPlanarWeight * lever) * (up[i] - T(up0[i]));
    return true;
  }
};

using geometry::MovingPiece;
using geometry::Obstacle;
using geometry::Pair;

// The hinge max(0, margin - d) per (moving piece, obstacle) pair, with the derivative from FCL's
// nearest points: d grows by n . (dp + dR(q) a_A) where a_A is the nearest point in the actor's
// frame.
class ClearanceCost : public ceres::CostFunction {
 public:
  ClearanceCost(const Collider& collider, std::vector<Pair> pairs)
      : collider_(collider), pairs_(std::move(pairs)) {
    set_num_residuals(static_cast<int>(pairs_.size()));
    mutable_parameter_block_sizes()->push_back(3);
    mutable_parameter_block_sizes()->push_back(4);
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double* p = params[0];
    const double* q = params[1];
    Eigen::Isometry3d X_WA = pose_of(p, q);
    using J4 = ceres::Jet<double, 4>;
    Eigen::Quaternion<J4> qj(J4(q[3], 3), J4(q[0], 0), J4(q[1], 1), J4(q[2], 2));
    for (size_t k = 0; k < pairs_.size(); ++k) {
      const MovingPiece& m = pairs_[k].m;
      const Obstacle& o = pairs_[k].o;
      const bool padded = pairs_[k].padded;
      // max(0, padding - distance) is the overlap of the padded pieces.
      std::optional<Overlap> d = collider_.overlap(m.piece, X_WA * m.X_AP, o.piece, o.X_WO, padded);
      if (!d) {
        residuals[k] = 0;
        if (jacobians && jacobians[0])
          std::fill(jacobians[0] + 3 * k, jacobians[0] + 3 * k + 3, 0.0);
        if (jacobians && jacobians[1])
          std::fill(jacobians[1] + 4 * k, jacobians[1] + 4 * k + 4, 0.0);
        continue;
      }
      // An overlap of unknown depth counts as a deep one, pushing along the normal.
      double depth = std::isfinite(d->depth) ? d->depth : 0.01;
      residuals[k] = kClearanceWeight * depth;
      if (!jacobians) continue;
      const Eigen::Vector3d& n = d->normal;
      if (jacobians[0]) {
        for (int i = 0; i < 3; ++i) jacobians[0][3 * k + i] = -kClearanceWeight * n[i];
      }
      if (jacobians[1]) {
        Eigen::Vector3d a_A = X_WA.inverse() * d->point;
        Eigen::Matrix<J4, 3, 1> rotated = qj * a_A.cast<J4>();
        for (int j = 0; j < 4; ++j) {
          double g = 0;
          for (int i = 0; i < 3; ++i) g += n[i] * rotated[i].v[j];
          jacobians[1][4 * k + j] = -kClearanceWeight * g;
        }
      }
    }
    return true;
  }

 private:
  const Collider& collider_;
  std::vector<Pair> pairs_;
};

inline ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.logging_type = ceres::SILENT;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  return options;
}

}  // namespace betty::geometry::solve
