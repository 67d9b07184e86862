// Inverse kinematics (geometry/arm.h: solve_ik): a small nonlinear least-squares problem over the
// joints, with Ceres, from several deterministic starts.
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "geometry/arm.h"

namespace betty::geometry {

bool IkOptions::valid(std::string* error) const {
  auto no = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(position_tolerance > 0)) return no("position_tolerance must be > 0");
  if (!(angle_tolerance > 0)) return no("angle_tolerance must be > 0");
  if (!(orientation_weight > 0)) return no("orientation_weight must be > 0");
  if (starts < 1) return no("starts must be at least 1");
  if (max_iterations < 1) return no("max_iterations must be at least 1");
  if (max_solutions < 0) return no("max_solutions must be >= 0 (0: all)");
  if (!(distinct > 0)) return no("distinct must be > 0");
  return true;
}

namespace {

// One cost functor per constraint, on q as one parameter block (ceres::DynamicAutoDiffCostFunction,
// as the arm's joint count is known only at run time).
constexpr int kJetStride = 8;

// The grasp point at its target: 3 residuals, m.
struct PositionResidual {
  const Arm& arm;
  Eigen::Vector3d p_WG;
  template <typename T>
  bool operator()(T const* const* q, T* r) const {
    const Isometry3<T> X_WG = gripper_pose(arm, q[0]);
    for (int k = 0; k < 3; ++k) r[k] = X_WG.translation()[k] - T(p_WG[k]);
    return true;
  }
};

// Axes of G along target directions in W: 3 residuals per axis, R_WG(q) axis_G - target_W,
// times `scale`. For one axis (the approach) their norm is 2 sin(angle / 2); for G's three unit
// axes against the columns of a target R_WG they are the entries of R_WG(q) - R_WG*, whose norm is
// 2 sqrt(2) sin(angle / 2) for a turn by the angle about any axis (the scale takes 1 / sqrt(2)).
// Either way the residuals read as the angle times the weight (m per rad) for small errors; the
// skew part of R*^T R alone would vanish at a half turn.
struct DirectionResidual {
  const Arm& arm;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> axes;  // (axis in G, target in W)
  double scale;
  template <typename T>
  bool operator()(T const* const* q, T* r) const {
    const Isometry3<T> X_WG = gripper_pose(arm, q[0]);
    for (const auto& [axis_G, target_W] : axes) {
      const Eigen::Matrix<T, 3, 1> a = X_WG.linear() * axis_G.template cast<T>();
      for (int k = 0; k < 3; ++k) *r++ = T(scale) * (a[k] - T(target_W[k]));
    }
    return true;
  }
};

template <typename Functor>
ceres::CostFunction* cost(Functor* f, int dof, int residuals) {
  auto* c = new ceres::DynamicAutoDiffCostFunction<Functor, kJetStride>(f);
  c->AddParameterBlock(dof);
  c->SetNumResiduals(residuals);
  return c;
}

// Stops a solve as soon as the target is met far within the tolerances.
class ReachedCallback : public ceres::IterationCallback {
 public:
  explicit ReachedCallback(double cost) : cost_(cost) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return s.cost <= cost_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  double cost_;
};

// The radical inverse of n in base b: the Halton sequence's coordinate (deterministic, spread).
double radical_inverse(int b, int n) {
  double f = 1, r = 0;
  for (; n > 0; n /= b) {
    f /= b;
    r += f * (n % b);
  }
  return r;
}

int nth_prime(int n) {
  int found = 0;
  for (int p = 2;; ++p) {
    bool prime = true;
    for (int d = 2; d * d <= p; ++d) prime = prime && p % d != 0;
    if (prime && found++ == n) return p;
  }
}

double joint_difference(const ArmJoint& j, double a, double b) {
  return has_limits(j) ? a - b : std::remainder(a - b, 2 * M_PI);
}

double max_difference(const Arm& arm, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double m = 0;
  for (int i = 0; i < arm.dof(); ++i)
    m = std::max(m, std::abs(joint_difference(arm.joints[i], a[i], b[i])));
  return m;
}

// The starts: the seed (held within the limits), the middle of the limits, then points of a
// Halton sequence over the limits (continuous joints over [-pi, pi]); none twice.
std::vector<Eigen::VectorXd> ik_starts(const Arm& arm, const Eigen::VectorXd& seed,
                                       const IkOptions& options) {
  std::vector<Eigen::VectorXd> out;
  auto add = [&](const Eigen::VectorXd& q) {
    for (const Eigen::VectorXd& o : out)
      if (max_difference(arm, o, q) < options.distinct) return;
    out.push_back(q);
  };
  Eigen::VectorXd held = seed;
  for (int i = 0; i < arm.dof(); ++i)
    if (has_limits(arm.joints[i]))
      held[i] = std::clamp(seed[i], arm.joints[i].lower, arm.joints[i].upper);
  add(held);
  // The seed with a continuous joint half a turn round: a target whose roll about such a joint
  // is half a turn from the seed's leaves the seed at a saddle of the orientation residuals
  // (their gradient along the joint is zero there), where the solve stops.
  for (int i = 0; i < arm.dof() && static_cast<int>(out.size()) < options.starts; ++i) {
    if (arm.joints[i].type != JointType::kContinuous) continue;
    Eigen::VectorXd turned = held;
    turned[i] += M_PI;
    add(turned);
  }
  if (static_cast<int>(out.size()) < options.starts) add(middle_configuration(arm));
  for (int n = 1; static_cast<int>(out.size()) < options.starts && n < 64 * options.starts; ++n) {
    Eigen::VectorXd u(arm.dof());
    for (int i = 0; i < arm.dof(); ++i) u[i] = radical_inverse(nth_prime(i), n);
    add(configuration_at(arm, u));
  }
  return out;
}

}  // namespace

namespace {

// Throws ArmError for what solve_ik refuses (arm.h).
void check_request(const Arm& arm, const IkTarget& target, const Eigen::VectorXd& seed,
                   const IkOptions& options) {
  std::string why;
  if (!options.valid(&why)) throw ArmError("solve_ik: invalid options: " + why);
  if (seed.size() != arm.dof())
    throw ArmError("solve_ik: a seed of " + std::to_string(seed.size()) +
                   " joint values for an arm of " + std::to_string(arm.dof()));
  if (target.approach_W && target.R_WG)
    throw ArmError("solve_ik: give the approach axis or the whole orientation, not both");
  if (target.approach_W && std::abs(target.approach_W->norm() - 1) > 1e-6)
    throw ArmError("solve_ik: the approach axis is not a unit vector");
  if (target.R_WG && !(target.R_WG->transpose() * *target.R_WG).isIdentity(1e-6))
    throw ArmError("solve_ik: R_WG is not a rotation");
  if (target.R_WG && !(target.R_WG->determinant() > 0))
    throw ArmError("solve_ik: R_WG is not a rotation");
}

// One solve from q (changed in place): the position residual, the direction residuals the target
// asks for, the joint limits as bounds. Returns Ceres' iterations.
int solve_from(const Arm& arm, const IkTarget& target, double w, const ceres::Solver::Options& so,
               Eigen::VectorXd& q) {
  const int n = arm.dof();
  ceres::Problem problem;
  problem.AddResidualBlock(cost(new PositionResidual{arm, target.p_WG}, n, 3), nullptr, q.data());
  if (target.approach_W) {
    auto* f = new DirectionResidual{arm, {{arm.gripper.approach_G, *target.approach_W}}, w};
    problem.AddResidualBlock(cost(f, n, 3), nullptr, q.data());
  }
  if (target.R_WG) {
    auto* f = new DirectionResidual{arm, {}, w / std::sqrt(2.0)};
    for (int k = 0; k < 3; ++k) f->axes.emplace_back(Eigen::Vector3d::Unit(k), target.R_WG->col(k));
    problem.AddResidualBlock(cost(f, n, 9), nullptr, q.data());
  }
  for (int i = 0; i < n; ++i) {
    if (!has_limits(arm.joints[i])) continue;
    problem.SetParameterLowerBound(q.data(), i, arm.joints[i].lower);
    problem.SetParameterUpperBound(q.data(), i, arm.joints[i].upper);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return summary.num_successful_steps + summary.num_unsuccessful_steps;
}

// The position and angle errors forward kinematics gives at q.
std::pair<double, double> ik_errors(const Arm& arm, const IkTarget& target,
                                    const Eigen::VectorXd& q) {
  const Eigen::Isometry3d X_WG = gripper_pose(arm, q);
  const double position = (X_WG.translation() - target.p_WG).norm();
  double angle = 0;
  if (target.approach_W) {
    const Eigen::Vector3d a = X_WG.linear() * arm.gripper.approach_G;
    angle = std::acos(std::clamp(a.dot(*target.approach_W), -1.0, 1.0));
  } else if (target.R_WG) {
    angle = Eigen::AngleAxisd(target.R_WG->transpose() * X_WG.linear()).angle();
  }
  return {position, angle};
}

}  // namespace

IkResult solve_ik(const Arm& arm, const IkTarget& target, const Eigen::VectorXd& seed,
                  const IkOptions& options) {
  check_request(arm, target, seed, options);
  const int n = arm.dof();
  const double w = options.orientation_weight;
  const bool oriented = target.approach_W || target.R_WG;
  // Stop a solve once every residual is a hundredth of its tolerance.
  const double good =
      0.01 * std::min(options.position_tolerance, oriented ? w * options.angle_tolerance : 1e9);
  ReachedCallback reached(0.5 * good * good);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  so.callbacks.push_back(&reached);

  IkResult result;
  for (const Eigen::VectorXd& start : ik_starts(arm, seed, options)) {
    Eigen::VectorXd q = start;
    const int iterations = solve_from(arm, target, w, so, q);
    ++result.solves;
    result.iterations += iterations;
    for (int i = 0; i < n; ++i)
      if (!has_limits(arm.joints[i])) q[i] = seed[i] + std::remainder(q[i] - seed[i], 2 * M_PI);
    const auto [position, angle] = ik_errors(arm, target, q);
    if (!(position <= options.position_tolerance) || !(angle <= options.angle_tolerance) ||
        !within_limits(arm, q))
      continue;
    bool known = false;
    for (const IkSolution& s : result.solutions)
      known = known || max_difference(arm, s.q, q) < options.distinct;
    if (known) continue;
    IkSolution s;
    s.q = q;
    s.position_error = position;
    s.angle_error = oriented ? angle : 0;
    s.residual = std::hypot(position, w * s.angle_error);
    s.distance = (q - seed).norm();
    s.iterations = iterations;
    result.solutions.push_back(std::move(s));
    if (options.max_solutions > 0 &&
        static_cast<int>(result.solutions.size()) >= options.max_solutions)
      break;
  }
  const double step = 0.1 * options.position_tolerance;
  std::stable_sort(result.solutions.begin(), result.solutions.end(),
                   [step](const IkSolution& a, const IkSolution& b) {
                     const double ra = std::floor(a.residual / step);
                     const double rb = std::floor(b.residual / step);
                     return ra != rb ? ra < rb : a.distance < b.distance;
                   });
  return result;
}

}  // namespace betty::geometry
