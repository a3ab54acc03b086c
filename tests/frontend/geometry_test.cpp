// Stereo geometry (epipolar error, depth, seeding) and the 3D-2D motion refinement, against
// closed forms and finite differences.
#include <gtest/gtest.h>

#include <random>

#include "common/numeric_jacobian.hpp"
#include "core/feature_ray.hpp"
#include "core/rotation.hpp"
#include "frontend/motion_refinement.hpp"
#include "frontend/stereo_geometry.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

TEST(StereoGeometry, EpipolarErrorIsZeroForTrueMatchesAndMeasuresOffsets) {
  const auto rig = test::syntheticRig();
  const StereoGeometry g(rig);
  const Eigen::Isometry3d T = rig.T_C0toC1();
  const Eigen::Vector3d p_C0(0.4, -0.3, 3.0);
  const Eigen::Vector3d xy0 = p_C0 / p_C0.z();
  const Eigen::Vector3d xy1 = (T * p_C0).hnormalized().homogeneous();
  EXPECT_LT(g.epipolarErrorPx(xy0, xy1), 1e-9);
  // Moving the right point along the line normal by 2 px gives 2 px.
  const Eigen::Vector3d line = g.essential() * xy0;
  const Eigen::Vector2d n2 = line.head<2>().normalized();
  const Eigen::Vector3d n(n2.x(), n2.y(), 0.0);
  const double f1 = 0.5 * (rig.cam1.fx + rig.cam1.fy);
  EXPECT_NEAR(g.epipolarErrorPx(xy0, xy1 + n * (2.0 / f1)), 2.0, 1e-6);
  // Along the line: no error.
  const Eigen::Vector3d along(-n.y(), n.x(), 0.0);
  EXPECT_NEAR(g.epipolarErrorPx(xy0, xy1 + along * 0.05), 0.0, 1e-9);
}

TEST(StereoGeometry, DepthAndRightPredictionInvertEachOther) {
  const auto rig = test::syntheticRig();
  const StereoGeometry g(rig);
  for (const double z : {0.5, 2.0, 10.0, 40.0}) {
    const Eigen::Vector3d xy0(0.1, -0.2, 1.0);
    const Eigen::Vector3d xy1 = rayFromDirection(g.rightPoint(xy0, z));
    const auto depth = g.depthInC0(xy0, xy1);
    ASSERT_TRUE(depth);
    EXPECT_NEAR(*depth, z, 1e-9 * z * z);
  }
  // Rays that diverge (right point on the wrong side): no positive depth.
  const Eigen::Vector3d xy0(0.0, 0.0, 1.0);
  const Eigen::Vector3d far = rayFromDirection(g.rightPoint(xy0, 1e6));
  EXPECT_FALSE(g.depthInC0(xy0, far + Eigen::Vector3d(0.05, 0.0, 0.0)));
}

TEST(MotionRefinement, ResidualJacobianMatchesFiniteDifferences) {
  const auto rig = test::syntheticRig();
  const Eigen::Isometry3d T = rig.T_C0toC1();
  StereoPointMatch m{Eigen::Vector3d(0.5, -0.4, 3.0), Eigen::Vector2d(0.1, -0.1),
                     Eigen::Vector2d(0.05, -0.1)};
  const Eigen::Matrix3d R = expSO3(Eigen::Vector3d(0.05, -0.02, 0.1));
  const Eigen::Vector3d t(0.1, 0.05, -0.2);
  Eigen::Matrix<double, 4, 6> J;
  ASSERT_TRUE(stereoMotionResidual(m, R, t, T.linear(), T.translation(), &J));
  const std::function<Eigen::Vector4d(const Eigen::Matrix<double, 6, 1>&)> f =
      [&](const Eigen::Matrix<double, 6, 1>& d) {
        return *stereoMotionResidual(m, expSO3(d.head<3>()) * R, t + d.tail<3>(), T.linear(),
                                     T.translation());
      };
  const Eigen::Matrix<double, 4, 6> J_num =
      test::numericJacobian<4, 6>(f, Eigen::Matrix<double, 6, 1>::Zero());
  EXPECT_MATRIX_NEAR(J, J_num, 1e-7);
}

TEST(MotionRefinement, RecoversRotationBiasDespiteOutliers) {
  const auto rig = test::syntheticRig();
  const Eigen::Isometry3d T = rig.T_C0toC1();
  const Eigen::Matrix3d R_true = expSO3(Eigen::Vector3d(0.01, -0.03, 0.02));
  const Eigen::Vector3d t_true(0.02, -0.01, 0.03);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.6, 0.6), depth(1.0, 15.0);
  std::normal_distribution<double> noise(0.0, 0.2 / 458.0);
  std::vector<StereoPointMatch> matches;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(u(rng), u(rng), 1.0) * depth(rng);
    const Eigen::Vector3d q0 = R_true * p + t_true;
    StereoPointMatch m{p, q0.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng)),
                       (T * q0).hnormalized() + Eigen::Vector2d(noise(rng), noise(rng))};
    if (i % 10 == 0) m.xy0_cur += Eigen::Vector2d(0.03, -0.02);  // 10 % gross outliers (~15 px)
    matches.push_back(m);
  }
  // The prior is off by 0.004 rad (a gyro bias of 0.08 rad/s over 50 ms).
  const Eigen::Matrix3d R_prior = expSO3(Eigen::Vector3d(0.0, 0.0, 0.004)) * R_true;
  const auto motion = refineMotion(matches, T.linear(), T.translation(), R_prior);
  ASSERT_TRUE(motion);
  EXPECT_LT(logSO3(motion->R_C0prevToC0cur * R_true.transpose()).norm(), 2e-4);
  EXPECT_LT((motion->p_C0previnC0cur - t_true).norm(), 5e-3);
  // Too few points: no estimate.
  matches.resize(5);
  EXPECT_FALSE(refineMotion(matches, T.linear(), T.translation(), R_prior));
}

}  // namespace
}  // namespace dsvio::frontend
