// What the steps' files share (geometry/steps.cc, steps_let_go.cc, steps_bring.cc): internal to
// geometry/.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <initializer_list>
#include <vector>

#include "geometry/solve.h"
#include "geometry/steps.h"

namespace betty::geometry {

// What moves with the actor in a state, and what it may hit.
struct Steps::Pieces {
  std::vector<MovingPiece> moving;  // head, beak, carried bodies (in the actor's frame)
  std::vector<Piece> moved;         // the same, for the exact check
  std::vector<Obstacle> obstacles;  // the environment and every body not carried
};

}  // namespace betty::geometry

namespace betty::geometry::steps_detail {

using namespace solve;

inline double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

// The pull toward pose `now` for parameters starting at quaternion q (q and -q are one rotation:
// pull toward the nearer sign).
inline StayCost stay_toward(const Eigen::Isometry3d& now, const double* q, double lever) {
  StayCost stay;
  to_params(now, stay.p0, stay.q0);
  double dot = 0;
  for (int i = 0; i < 4; ++i) dot += q[i] * stay.q0[i];
  if (dot < 0)
    for (double& v : stay.q0) v = -v;
  stay.lever = lever;
  return stay;
}

inline void bound_to(ceres::Problem& problem, double* p, const Eigen::AlignedBox3d& box) {
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(p, i, box.min()[i]);
    problem.SetParameterUpperBound(p, i, box.max()[i]);
  }
}

// Solves `problem`, whose position blocks `p` are bounded to `box`: a few iterations, then again
// from there with every coordinate that lies on its bound held there (ceres::SubsetManifold).
// Ceres projects each step onto the bounds, which leaves behind the turn of the head that the
// step coupled to the blocked motion; with a bound active (a tool used near its full reach puts
// the head against the region's edge) convergence then creeps, 60 iterations and more where the
// held problem takes a few. Returns whether the solution is usable; adds the iterations.
struct Bounded {
  double* p;
  const Eigen::AlignedBox3d* box;
};
inline bool solve_bounded(ceres::Problem& problem, std::initializer_list<Bounded> blocks,
                          int max_iterations, uint64_t& iterations) {
  constexpr int kFirst = 4;
  ceres::Solver::Summary first;
  ceres::Solve(solver_options(std::min(kFirst, max_iterations)), &problem, &first);
  iterations += first.iterations.size();
  if (first.termination_type == ceres::CONVERGENCE || first.termination_type == ceres::FAILURE ||
      first.termination_type == ceres::USER_FAILURE || max_iterations <= kFirst)
    return first.IsSolutionUsable();
  for (const Bounded& b : blocks) {
    std::vector<int> held;
    for (int i = 0; i < 3; ++i) {
      if (b.p[i] <= b.box->min()[i] + 1e-9 || b.p[i] >= b.box->max()[i] - 1e-9) held.push_back(i);
    }
    if (held.size() == 3) {
      problem.SetParameterBlockConstant(b.p);
    } else if (!held.empty()) {
      problem.SetManifold(b.p, new ceres::SubsetManifold(3, held));
    }
  }
  ceres::Solver::Summary second;
  ceres::Solve(solver_options(max_iterations - kFirst), &problem, &second);
  iterations += second.iterations.size();
  return second.IsSolutionUsable();
}

// Whether an outcome within 5 mm and 0.05 rad of the head at X_WA is in `found`.
inline bool near_one_of(const std::vector<StepOutcome>& found, const Eigen::Isometry3d& X_WA) {
  return std::any_of(found.begin(), found.end(), [&](const StepOutcome& o) {
    return (o.state.X_WA.translation() - X_WA.translation()).norm() < 0.005 &&
           angle_between(o.state.X_WA, X_WA) < 0.05;
  });
}

// Adds `next` to `found` unless an outcome within 5 mm and 0.05 rad of its head is there.
inline bool add_distinct(std::vector<StepOutcome>& found, const WorldState& next, double motion) {
  bool duplicate = near_one_of(found, next.X_WA);
  if (!duplicate) found.push_back({next, motion});
  return !duplicate;
}

// The cheapest `k` outcomes, cheapest first.
inline void keep_cheapest(std::vector<StepOutcome>& found, int k) {
  std::sort(found.begin(), found.end(),
            [](const StepOutcome& a, const StepOutcome& b) { return a.motion < b.motion; });
  if (found.size() > static_cast<size_t>(k)) found.resize(k);
}

}  // namespace betty::geometry::steps_detail
