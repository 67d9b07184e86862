// Proves the geometric tool chain links and works on this machine: Eigen, FCL (with libccd and
// its OctoMap support), OctoMap and Ceres, each used for one real computation whose answer is
// known. The geometry layer will build on exactly these calls.
#include <ceres/ceres.h>
#include <fcl/fcl.h>
#include <gtest/gtest.h>
#include <octomap/octomap.h>

#include <Eigen/Geometry>
#include <memory>

namespace {

TEST(Toolchain, FclBoxDistanceAndCollision) {
  auto a = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  auto b = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
  tb.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
  fcl::CollisionObjectd oa(a, ta), ob(b, tb);
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;
  fcl::distance(&oa, &ob, dreq, dres);
  EXPECT_NEAR(dres.min_distance, 2.0, 1e-6);  // faces at x = 0.5 and x = 2.5

  tb.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  ob.setTransform(tb);
  fcl::CollisionRequestd creq;
  fcl::CollisionResultd cres;
  fcl::collide(&oa, &ob, creq, cres);
  EXPECT_TRUE(cres.isCollision());
}

TEST(Toolchain, OctomapThroughFcl) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  for (double x = -0.5; x <= 0.5; x += 0.05) {
    for (double y = -0.5; y <= 0.5; y += 0.05) tree->updateNode(octomap::point3d(x, y, 0.0), true);
  }
  tree->updateInnerOccupancy();
  ASSERT_NE(tree->search(0.0, 0.0, 0.0), nullptr);
  EXPECT_TRUE(tree->isNodeOccupied(tree->search(0.0, 0.0, 0.0)));

  auto octree = std::make_shared<fcl::OcTreed>(tree);
  auto ball = std::make_shared<fcl::Sphered>(0.1);
  fcl::CollisionObjectd env(octree, fcl::Transform3d::Identity());
  fcl::Transform3d above = fcl::Transform3d::Identity(), inside = fcl::Transform3d::Identity();
  above.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  fcl::CollisionObjectd far_ball(ball, above), near_ball(ball, inside);
  fcl::CollisionRequestd req;
  fcl::CollisionResultd far_res, near_res;
  fcl::collide(&env, &far_ball, req, far_res);
  fcl::collide(&env, &near_ball, req, near_res);
  EXPECT_FALSE(far_res.isCollision());
  EXPECT_TRUE(near_res.isCollision());
}

struct DistanceToTarget {
  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    residual[0] = p[0] - T(1.5);
    residual[1] = p[1] + T(0.5);
    return true;
  }
};

TEST(Toolchain, CeresSolvesALeastSquaresProblem) {
  double p[2] = {0.0, 0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<DistanceToTarget, 2, 2>(new DistanceToTarget), nullptr, p);
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_NEAR(p[0], 1.5, 1e-8);
  EXPECT_NEAR(p[1], -0.5, 1e-8);
}

TEST(Toolchain, EigenRotations) {
  Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Eigen::Vector3d v = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(v.y(), 1.0, 1e-12);
}

}  // namespace
