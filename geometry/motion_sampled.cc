// The motion pipeline's sampling-based try (geometry/motion_pipeline.h): OMPL's RRT-Connect over
// the crow's head poses (SE(3) within the region's bounding box) or an arm's joints (within their
// limits), every state judged as the dense check judges its samples (MotionAttempt::clear).
//
// Deterministic: the planner draws its samples from a std::mt19937 seeded by the step's ends
// (the same step, the same path), keeps its trees in a linear nearest-neighbour structure (OMPL's
// default one draws pivots from a generator of its own), and the path is shortened here, in
// order, not by OMPL's randomised simplifier. The budget is a number of samples, with a time
// limit behind it so that a loaded machine cannot stall a plan.
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <random>

#include "geometry/arm.h"
#include "geometry/motion_pipeline.h"

namespace betty::geometry {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// Uniform states of the space (a compound SE(3): position within its bounds, a uniform rotation;
// or a box of joints), from our generator.
class SeededSampler : public ob::StateSampler {
 public:
  // plane: a drag's (MotionPlanner::Setup::plane): states at its height and tilt, turned about
  // the vertical from it by [turn_low, turn_high].
  SeededSampler(const ob::StateSpace* space, std::mt19937* rng, int* drawn,
                const std::optional<Eigen::Isometry3d>& plane, double turn_low, double turn_high)
      : ob::StateSampler(space),
        rng_(rng),
        drawn_(drawn),
        plane_(plane),
        turn_low_(turn_low),
        turn_high_(turn_high) {}

  void sampleUniform(ob::State* state) override {
    ++*drawn_;
    if (auto* se3 = dynamic_cast<const ob::SE3StateSpace*>(space_)) {
      auto* s = state->as<ob::SE3StateSpace::StateType>();
      const ob::RealVectorBounds& b = se3->getBounds();
      std::uniform_real_distribution<double> u(0, 1);
      if (plane_) {
        s->setXYZ(b.low[0] + u(*rng_) * (b.high[0] - b.low[0]),
                  b.low[1] + u(*rng_) * (b.high[1] - b.low[1]), plane_->translation().z());
        const Eigen::Quaterniond q(
            Eigen::AngleAxisd(turn_low_ + (turn_high_ - turn_low_) * u(*rng_),
                              Eigen::Vector3d::UnitZ()) *
            plane_->rotation());
        s->rotation().w = q.w();
        s->rotation().x = q.x();
        s->rotation().y = q.y();
        s->rotation().z = q.z();
        return;
      }
      s->setXYZ(b.low[0] + u(*rng_) * (b.high[0] - b.low[0]),
                b.low[1] + u(*rng_) * (b.high[1] - b.low[1]),
                b.low[2] + u(*rng_) * (b.high[2] - b.low[2]));
      // A uniform rotation: a normalised 4-D Gaussian.
      std::normal_distribution<double> g(0, 1);
      Eigen::Quaterniond q(g(*rng_), g(*rng_), g(*rng_), g(*rng_));
      q.normalize();
      s->rotation().w = q.w();
      s->rotation().x = q.x();
      s->rotation().y = q.y();
      s->rotation().z = q.z();
      return;
    }
    const auto* rv = space_->as<ob::RealVectorStateSpace>();
    const ob::RealVectorBounds& b = rv->getBounds();
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    std::uniform_real_distribution<double> u(0, 1);
    for (unsigned i = 0; i < rv->getDimension(); ++i)
      s->values[i] = b.low[i] + u(*rng_) * (b.high[i] - b.low[i]);
  }
  // RRT-Connect draws uniform states only; the others stay near `near` within our generator.
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    sampleUniform(state);
    space_->interpolate(near, state,
                        std::min(1.0, distance / std::max(1e-12, space_->distance(near, state))),
                        state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    sampleUniformNear(state, mean, stdDev);
  }

 private:
  std::mt19937* rng_;
  int* drawn_;
  std::optional<Eigen::Isometry3d> plane_;
  double turn_low_ = 0, turn_high_ = 0;
};

Eigen::Isometry3d pose_of(const ob::State* state) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(s->getX(), s->getY(), s->getZ());
  const ob::SO3StateSpace::StateType& r = s->rotation();
  X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  return X;
}

void set_pose(ob::State* state, const Eigen::Isometry3d& X) {
  auto* s = state->as<ob::SE3StateSpace::StateType>();
  s->setXYZ(X.translation().x(), X.translation().y(), X.translation().z());
  const Eigen::Quaterniond q(X.rotation());
  s->rotation().w = q.w();
  s->rotation().x = q.x();
  s->rotation().y = q.y();
  s->rotation().z = q.z();
}

Eigen::VectorXd joints_of(const ob::State* state, int dof) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  Eigen::VectorXd q(dof);
  for (int i = 0; i < dof; ++i) q[i] = s->values[i];
  return q;
}

// A seed from the step's ends: the same ends, the same samples.
uint32_t seed_of(const MotionAttempt& a) {
  size_t h = 0x9e3779b9u;
  auto mix = [&h](double v) {
    h ^= std::hash<long long>{}(std::llround(v * 1e6)) + 0x9e3779b9u + (h << 6) + (h >> 2);
  };
  for (const WorldState* w : {&a.from(), &a.to()}) {
    const Eigen::Quaterniond q(w->X_WA.rotation());
    for (int i = 0; i < 3; ++i) mix(w->X_WA.translation()[i]);
    mix(q.w()), mix(q.x()), mix(q.y()), mix(q.z());
    for (int i = 0; i < w->q.size(); ++i) mix(w->q[i]);
  }
  return static_cast<uint32_t>(h ^ (h >> 32));
}

class Sampled : public MotionTry {
 public:
  Sampled() {
    static std::once_flag quiet;
    std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  }

  TryResult run(MotionAttempt& a) const override {
    const Arm* arm = a.scene().arm.get();
    const int dof = arm ? arm->dof() : 0;
    ob::StateSpacePtr space;
    if (arm) {
      auto rv = std::make_shared<ob::RealVectorStateSpace>(dof);
      ob::RealVectorBounds b(dof);
      for (int i = 0; i < dof; ++i) {
        const ArmJoint& j = arm->joints[i];
        // A continuous joint: a turn either way from where it starts and ends.
        const double mid = 0.5 * (a.from().q[i] + a.to().q[i]);
        b.setLow(i, has_limits(j) ? j.lower : mid - M_PI);
        b.setHigh(i, has_limits(j) ? j.upper : mid + M_PI);
      }
      rv->setBounds(b);
      space = rv;
    } else {
      auto se3 = std::make_shared<ob::SE3StateSpace>();
      ob::RealVectorBounds b(3);
      const double out = kOutsideAllowance;
      for (int i = 0; i < 3; ++i) {
        b.setLow(i, a.bounds().min()[i] - out);
        b.setHigh(i, a.bounds().max()[i] + out);
      }
      se3->setBounds(b);
      // A turn moves the carried chain's far end by the lever times the angle.
      se3->setSubspaceWeight(1, std::max(0.05, a.lever()));
      space = se3;
    }
    std::mt19937 rng(seed_of(a));
    int drawn = 0;
    // A drag's states turn about the vertical from its start by as much as its end does, and
    // half a radian either way beyond (a stick pulled out of a channel turns little).
    const std::optional<Eigen::Isometry3d> plane = a.plane();
    double turn_low = 0, turn_high = 0;
    if (plane) {
      const Eigen::Matrix3d R = a.to().X_WA.rotation() * plane->rotation().transpose();
      const double turn = std::atan2(R(1, 0), R(0, 0));
      turn_low = std::min(0.0, turn) - 0.5;
      turn_high = std::max(0.0, turn) + 0.5;
    }
    space->setStateSamplerAllocator(
        [&rng, &drawn, plane, turn_low, turn_high](const ob::StateSpace* s) {
          return std::make_shared<SeededSampler>(s, &rng, &drawn, plane, turn_low, turn_high);
        });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([&](const ob::State* state) {
      if (arm) {
        const Eigen::VectorXd q = joints_of(state, dof);
        return a.clear(gripper_pose(*arm, q), &q);
      }
      return a.clear(pose_of(state));
    });
    // Between two judged states no carried point moves more than a few check steps (the path
    // found is judged densely after).
    const double resolution = 4 * a.options().check_step;
    if (arm) {
      // A joint turned by d moves no point of the chain farther than reach x d; the arm's reach
      // is not at hand here: a fixed small joint step.
      si->setStateValidityCheckingResolution(0.01 / space->getMaximumExtent());
    } else {
      si->setStateValidityCheckingResolution(resolution / space->getMaximumExtent());
    }
    si->setup();

    ob::ScopedState<> start(space), goal(space);
    if (arm) {
      for (int i = 0; i < dof; ++i) {
        start[i] = a.from().q[i];
        goal[i] = a.to().q[i];
      }
    } else {
      set_pose(start.get(), a.from().X_WA);
      set_pose(goal.get(), a.to().X_WA);
    }
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);
    auto planner = std::make_shared<og::RRTConnect>(si);
    planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
    // Extensions of a tenth of a metre of the chain's motion (a twentieth of the space's extent
    // where that is more): a fifth of the extent, OMPL's default, measured 1.4 x the samples on
    // the chains' crowded perches.
    planner->setRange(std::max(0.1, 0.05 * space->getMaximumExtent()));
    planner->setProblemDefinition(pdef);
    planner->setup();
    const auto t0 = std::chrono::steady_clock::now();
    const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(a.options().sampled_seconds));
    // (A drag's states have three freedoms, not six, and a drag with no path on its plane is
    // lifted instead: a fifth of the samples.)
    const int budget = a.options().sampled_samples > 0 ? a.options().sampled_samples
                       : arm                           ? 30000
                       : plane                         ? 2000
                                                       : 10000;
    const ob::PlannerTerminationCondition stop(
        [&] { return drawn >= budget || std::chrono::steady_clock::now() > deadline; });
    const ob::PlannerStatus status = planner->solve(stop);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "no path within its budget (%d samples in %.2g s), which proves nothing", drawn,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      a.gave_up("sampled (RRT-Connect)", why);
      return {};
    }
    auto* found = pdef->getSolutionPath()->as<og::PathGeometric>();
    // The length of the path as RRT-Connect found it, measured as Motion::length is.
    auto pose_at = [&](const ob::State* st) {
      return arm ? gripper_pose(*arm, joints_of(st, dof)) : pose_of(st);
    };
    double first_length = 0;
    for (size_t i = 0; i + 1 < found->getStateCount(); ++i) {
      const Eigen::Isometry3d A = pose_at(found->getState(i)), B = pose_at(found->getState(i + 1));
      first_length += (B.translation() - A.translation()).norm() + a.lever() * turn_between(A, B);
    }
    // Shortened: from each state straight on to the farthest later one the motion check passes;
    // then twice more with states every 5 cm (of the space's distance) put between, at most 60,
    // so that corners are cut where the first pass could not reach past them.
    og::PathGeometric path_found(*found);
    auto shorten = [&](og::PathGeometric& p) {
      const std::vector<ob::State*>& states = p.getStates();
      og::PathGeometric out(si, states.front());
      for (size_t i = 0; i + 1 < states.size();) {
        size_t j = states.size() - 1;
        while (j > i + 1 && !si->checkMotion(states[i], states[j])) --j;
        out.append(states[j]);
        i = j;
      }
      p = out;
    };
    shorten(path_found);
    for (int round = 0; round < 2; ++round) {
      const size_t n =
          std::min<size_t>(60, static_cast<size_t>(std::ceil(path_found.length() / 0.05)) + 1);
      if (n <= path_found.getStateCount()) break;
      path_found.interpolate(static_cast<unsigned>(n));
      shorten(path_found);
    }
    const std::vector<ob::State*>& kept = path_found.getStates();
    HeadPath path;
    std::vector<Eigen::VectorXd> qs;
    for (size_t i = 0; i < kept.size(); ++i) {
      if (arm) {
        qs.push_back(joints_of(kept[i], dof));
        path.push_back(i == 0                 ? a.from().X_WA
                       : i + 1 == kept.size() ? a.to().X_WA
                                              : gripper_pose(*arm, qs.back()));
      } else {
        path.push_back(i == 0                 ? a.from().X_WA
                       : i + 1 == kept.size() ? a.to().X_WA
                                              : pose_of(kept[i]));
      }
    }
    TryResult r;
    r.first_length = first_length;
    if (arm) {
      qs.front() = a.from().q;
      qs.back() = a.to().q;
      if (!a.judge_joints("sampled (RRT-Connect)", qs, path)) return {};
      r.verdict = TryResult::kFound;
      r.path = path;
      return r;
    }
    // Denser for the judge and the optimiser: the waypoints a straight path of this length has.
    HeadPath dense = densify(path, a.waypoints());
    // Not smoothed by the optimiser where it passes: that shortened the paths by 2% for 40% more
    // time (bench/motion_bench); it repairs a path the judge finds blocked.
    if (!a.judge("sampled (RRT-Connect)", dense)) {
      dense = optimise(a, dense);
      if (!a.judge("sampled (RRT-Connect), optimised", dense)) return {};
    }
    r.verdict = TryResult::kFound;
    r.path = dense;
    return r;
  }

 private:
  // At least n poses, spread over the segments by their length.
  static HeadPath densify(const HeadPath& path, int n) {
    if (path.size() >= static_cast<size_t>(n) || path.size() < 2) return path;
    double total = 0;
    std::vector<double> len;
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      len.push_back((path[i + 1].translation() - path[i].translation()).norm() + 1e-9);
      total += len.back();
    }
    HeadPath out = {path.front()};
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const int k = std::max(1, static_cast<int>(std::lround((n - 1) * len[i] / total)));
      for (int j = 1; j <= k; ++j) out.push_back(interpolate(path[i], path[i + 1], double(j) / k));
    }
    out.back() = path.back();
    return out;
  }

 public:
  std::string name() const override { return "sampled"; }
};

}  // namespace

std::shared_ptr<const MotionTry> sampled_motion_try() {
  return std::make_shared<Sampled>();
}

}  // namespace betty::geometry
