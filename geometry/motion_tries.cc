// The tries of the motion pipeline (geometry/motion_pipeline.h), in the order they are walked.
#include <algorithm>
#include <array>
#include <cstdio>
#include <utility>

#include "geometry/arm.h"
#include "geometry/motion_pipeline.h"
#include "geometry/solve.h"

namespace betty::geometry {

namespace {

using namespace solve;

constexpr double kSmoothWeight = 1.0;

// Squared steps between consecutive waypoints: the head's travel, and its turn times the lever.
struct SmoothCost {
  double lever;
  template <typename T>
  bool operator()(const T* p0, const T* q0, const T* p1, const T* q1, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = T(kSmoothWeight) * (p1[i] - p0[i]);
    for (int i = 0; i < 4; ++i) r[3 + i] = T(kSmoothWeight * lever) * (q1[i] - q0[i]);
    return true;
  }
};

TryResult found(HeadPath path) {
  TryResult r;
  r.verdict = TryResult::kFound;
  r.path = std::move(path);
  return r;
}

// The judged path as the try's result: found, or blocked.
TryResult judged(MotionAttempt& a, const std::string& label, const HeadPath& path) {
  return a.judge(label, path) ? found(path) : TryResult{};
}

HeadPath straight_path(const MotionAttempt& a) {
  HeadPath path;
  const int k = a.waypoints();
  for (int i = 0; i < k; ++i)
    path.push_back(interpolate(a.from().X_WA, a.to().X_WA, double(i) / (k - 1)));
  return path;
}

}  // namespace

// `start` with its inner waypoints optimised by Ceres (its ends fixed, the inner ones within the
// region's bounding box): smoothness and the clearance of every moving piece from the obstacles
// near the start path, as the steps' solves have it.
HeadPath optimise(const MotionAttempt& a, const HeadPath& start) {
  std::vector<std::array<double, 7>> x(start.size());
  for (size_t i = 0; i < start.size(); ++i) {
    to_params(start[i], x[i].data(), x[i].data() + 3);
    if (i > 0) {
      double dot = 0;
      for (int j = 3; j < 7; ++j) dot += x[i][j] * x[i - 1][j];
      if (dot < 0)
        for (int j = 3; j < 7; ++j) x[i][j] = -x[i][j];
    }
  }
  const std::vector<Pair> near_pairs = a.pairs_near(start);
  const Eigen::AlignedBox3d& bounds = a.bounds();
  ceres::Problem problem;
  for (size_t i = 0; i < x.size(); ++i) {
    problem.AddParameterBlock(x[i].data(), 3);
    problem.AddParameterBlock(x[i].data() + 3, 4, new ceres::EigenQuaternionManifold);
    if (i == 0 || i + 1 == x.size()) {
      problem.SetParameterBlockConstant(x[i].data());
      problem.SetParameterBlockConstant(x[i].data() + 3);
      continue;
    }
    for (int j = 0; j < 3; ++j) {
      problem.SetParameterLowerBound(x[i].data(), j, bounds.min()[j]);
      problem.SetParameterUpperBound(x[i].data(), j, bounds.max()[j]);
    }
    problem.AddResidualBlock(new ClearanceCost(a.collider(), near_pairs), nullptr, x[i].data(),
                             x[i].data() + 3);
  }
  for (size_t i = 0; i + 1 < x.size(); ++i)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<SmoothCost, 7, 3, 4, 3, 4>(new SmoothCost{a.lever()}),
        nullptr, x[i].data(), x[i].data() + 3, x[i + 1].data(), x[i + 1].data() + 3);
  ceres::Solver::Summary summary;
  // The waypoints form a chain: a sparse solver, where Ceres has one (dense QR was most of the
  // time of a long motion).
  ceres::Solver::Options so = solver_options(a.options().max_iterations);
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  }
  ceres::Solve(so, &problem, &summary);
  HeadPath path;
  for (size_t i = 0; i < x.size(); ++i)
    path.push_back(i == 0              ? a.from().X_WA
                   : i + 1 == x.size() ? a.to().X_WA
                                       : pose_of(x[i].data(), x[i].data() + 3));
  return path;
}

namespace {

// The straight path: positions interpolated linearly, orientations by slerp.
class Straight : public MotionTry {
 public:
  TryResult run(MotionAttempt& a) const override { return judged(a, "straight", straight_path(a)); }
  std::string name() const override { return "straight"; }
};

// An arm's joints turned straight from the start's to the end's, the hand where they put it.
class JointsStraight : public MotionTry {
 public:
  TryResult run(MotionAttempt& a) const override {
    const Arm& arm = *a.scene().arm;
    const Eigen::VectorXd &q_from = a.from().q, &q_to = a.to().q;
    const int k = a.waypoints();
    std::vector<Eigen::VectorXd> qs;
    HeadPath path;
    for (int i = 0; i < k; ++i) {
      const double t = double(i) / (k - 1);
      qs.push_back(q_from + (q_to - q_from) * t);
      path.push_back(i == 0 ? a.from().X_WA : i + 1 == k ? a.to().X_WA : gripper_pose(arm, qs[i]));
    }
    if (!a.judge_joints("the joints turned straight", qs, path)) return {};
    return found(path);
  }
  std::string name() const override { return "joints straight"; }
};

// A proof, no path: the environment parts the head's free space between the step's ends
// (MotionPlanner::separated).
class Separation : public MotionTry {
 public:
  TryResult run(MotionAttempt& a) const override {
    if (!a.separated()) return {};
    char where[160];
    const Eigen::Vector3d p = a.from().X_WA.translation(), q = a.to().X_WA.translation();
    std::snprintf(where, sizeof where, " from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f)", p.x(),
                  p.y(), p.z(), q.x(), q.y(), q.z());
    TryResult r;
    r.verdict = TryResult::kImpossible;
    r.proof =
        "no collision-free motion can exist: the environment parts the head's region, and no "
        "path of the head alone leads" +
        std::string(where);
    return r;
  }
  std::string name() const override { return "separation"; }
};

// The straight path, optimised.
class Optimised : public MotionTry {
 public:
  TryResult run(MotionAttempt& a) const override {
    return judged(a, "optimised", optimise(a, straight_path(a)));
  }
  std::string name() const override { return "optimised"; }
};

// A path through two points: the first segment in the start's orientation, the middle one
// turning, the last in the end's; the points held in the region's bounding box. Judged as made,
// then optimised.
class Through : public MotionTry {
 public:
  using Points = std::pair<Eigen::Vector3d, Eigen::Vector3d>;
  // optimised: the path optimised (judged as made by the try before it), else as made.
  Through(std::string label, Points (*points)(const MotionAttempt&), bool optimised)
      : label_(std::move(label)), points_(points), optimised_(optimised) {}

  TryResult run(MotionAttempt& a) const override {
    const HeadPath path = through(a, points_(a));
    if (!optimised_) return judged(a, label_, path);
    return judged(a, label_ + ", optimised", optimise(a, path));
  }
  std::string name() const override { return label_ + (optimised_ ? ", optimised" : ""); }

 private:
  static HeadPath through(const MotionAttempt& a, Points points) {
    const Eigen::AlignedBox3d& bounds = a.bounds();
    const Eigen::Isometry3d &X_from = a.from().X_WA, &X_to = a.to().X_WA;
    const Eigen::Vector3d p = X_from.translation(), q = X_to.translation();
    const Eigen::Vector3d p1 = points.first.cwiseMax(bounds.min()).cwiseMin(bounds.max());
    const Eigen::Vector3d p2 = points.second.cwiseMax(bounds.min()).cwiseMin(bounds.max());
    const int k = a.waypoints();
    HeadPath path;
    for (int i = 0; i < k; ++i) {
      const double t = double(i) / (k - 1);
      Eigen::Isometry3d X;
      if (t <= 1.0 / 3) {
        X = X_from;
        X.translation() = p + (p1 - p) * (3 * t);
      } else if (t < 2.0 / 3) {
        X = interpolate(X_from, X_to, 3 * t - 1);
        X.translation() = p1 + (p2 - p1) * (3 * t - 1);
      } else {
        X = X_to;
        X.translation() = p2 + (q - p2) * (3 * t - 2);
      }
      path.push_back(X);
    }
    path.front() = X_from;
    path.back() = X_to;
    return path;
  }

  std::string label_;
  Points (*points_)(const MotionAttempt&);
  bool optimised_;
};

// A hop of a few centimetres (off the table; a drag's, as high as it may rise over its plane:
// over a stick in its way), the region's top, and a retreat and approach along the heading (a
// tool drawn back out of where it is, and pushed into where it goes, along its own axis: into a
// channel, out of a tube).
Through::Points hop(const MotionAttempt& a) {
  const Eigen::Vector3d p = a.from().X_WA.translation(), q = a.to().X_WA.translation();
  const double up = a.plane() ? 0.9 * kPlaneRise * a.scene().tolerances.contact : 0.03;
  const double z = std::min(a.bounds().max().z(), std::max(p.z(), q.z()) + up);
  return {{p.x(), p.y(), std::max(p.z(), z)}, {q.x(), q.y(), std::max(q.z(), z)}};
}
Through::Points top(const MotionAttempt& a) {
  const Eigen::Vector3d p = a.from().X_WA.translation(), q = a.to().X_WA.translation();
  const double z = a.bounds().max().z();
  return {{p.x(), p.y(), std::max(p.z(), z)}, {q.x(), q.y(), std::max(q.z(), z)}};
}
Through::Points drawn_back(const MotionAttempt& a) {
  constexpr double kBackOff = 0.06;
  const Eigen::Isometry3d &X_from = a.from().X_WA, &X_to = a.to().X_WA;
  // A drag keeps to its plane: back along the heading's horizontal part.
  auto back = [&](const Eigen::Isometry3d& X) -> Eigen::Vector3d {
    Eigen::Vector3d h = X.rotation().col(0);
    if (a.plane()) {
      h.z() = 0;
      if (h.norm() < 1e-9) return Eigen::Vector3d(X.translation());
      h.normalize();
    }
    return Eigen::Vector3d(X.translation() - kBackOff * h);
  };
  return {back(X_from), back(X_to)};
}

}  // namespace

std::vector<std::shared_ptr<const MotionTry>> default_motion_tries(bool arm, bool sampled) {
  std::vector<std::shared_ptr<const MotionTry>> tries;
  tries.push_back(std::make_shared<Straight>());
  if (arm) tries.push_back(std::make_shared<JointsStraight>());
  tries.push_back(std::make_shared<Separation>());
  // The paths as made first (a judgement each), then the sampled try (which optimises its own
  // path where the judge finds it blocked); without it, the optimisations. Over the shipped
  // plans and the chains, every step moves, 7.5 times faster than with the optimisations
  // second, for motions 7% longer; the optimisations after a failed sampled try found nothing
  // there and took 3 s a motion (bench/motion_bench).
  const std::pair<const char*, Through::Points (*)(const MotionAttempt&)> detours[] = {
      {"with a hop", hop},
      {"via the top", top},
      {"drawn back and pushed in along the heading", drawn_back}};
  for (const auto& [label, points] : detours)
    tries.push_back(std::make_shared<Through>(label, points, false));
  if (sampled) {
    tries.push_back(sampled_motion_try());
    return tries;
  }
  tries.push_back(std::make_shared<Optimised>());
  for (const auto& [label, points] : detours)
    tries.push_back(std::make_shared<Through>(label, points, true));
  return tries;
}

}  // namespace betty::geometry
