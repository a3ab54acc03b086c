// The measurement models and the triangulation on rays off the normalized plane: features seen
// more than 60° (and more than 90°) off the optical axis, as a fisheye or double-sphere lens sees
// them (core/feature_ray.hpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "common/numeric_jacobian.hpp"
#include "core/feature_ray.hpp"
#include "error_state.hpp"
#include "estimator/filter/mono_measurement.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/filter/triangulation.hpp"
#include "euroc_rig.hpp"
#include "filter/sample_clone.hpp"

namespace dsvio::estimator {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

TEST(WideRayMeasurement, StereoJacobiansMatchFiniteDifferencesBeyondNinetyDegrees) {
  const Eigen::Isometry3d T01 = test::eurocT_C0toC1();
  const CloneState c = sampleClone();
  const Eigen::Matrix3d R_GtoC0 = jplToRot(c.q_GtoC0);
  for (const double theta_deg : {70.0, 100.0, 130.0}) {
    const Eigen::Vector3d p_C0 = 4.0 * direction(theta_deg * kDeg, 0.6);
    const Eigen::Vector3d p_F = R_GtoC0.transpose() * p_C0 + c.p_C0inG;
    // Observations a little off the true rays, as noisy ones are.
    const Eigen::Vector3d ray0 = rayFromDirection(p_C0 + Eigen::Vector3d(0.01, -0.02, 0.0));
    const Eigen::Vector3d ray1 = rayFromDirection(T01 * p_C0 + Eigen::Vector3d(0.0, 0.01, 0.02));
    ASSERT_FALSE(isPlaneRay(ray0));
    StereoJacobians J;
    ASSERT_TRUE(stereoJacobians(c, p_F, ray0, ray1, T01, &J)) << theta_deg;
    const auto minus_r_x = [&](const Vec6& d) -> Eigen::Vector4d {
      CloneState p = c;
      p.q_GtoC0 = test::perturbQuat(c.q_GtoC0, d.head<3>());
      p.p_C0inG = c.p_C0inG + d.tail<3>();
      StereoJacobians Jp;
      EXPECT_TRUE(stereoJacobians(p, p_F, ray0, ray1, T01, &Jp));
      return -Jp.residual;
    };
    EXPECT_MATRIX_NEAR(J.H_x, (dsvio::test::numericJacobian<4, 6>(minus_r_x, Vec6::Zero(), 1e-7)),
                       1e-8);
    const auto minus_r_f = [&](const Eigen::Vector3d& q) -> Eigen::Vector4d {
      StereoJacobians Jp;
      EXPECT_TRUE(stereoJacobians(c, q, ray0, ray1, T01, &Jp));
      return -Jp.residual;
    };
    EXPECT_MATRIX_NEAR(J.H_f, (dsvio::test::numericJacobian<4, 3>(minus_r_f, p_F, 1e-7)), 1e-8);
    // The left rows are the monocular model's.
    MonoJacobians M;
    ASSERT_TRUE(monoJacobians(c, p_F, ray0, &M));
    EXPECT_MATRIX_NEAR(M.H_x, J.H_x.topRows<2>(), 1e-15);
    EXPECT_MATRIX_NEAR(M.residual, J.residual.head<2>(), 1e-15);
  }
}

TEST(WideRayMeasurement, PointBehindTheRayIsRejected) {
  const CloneState c = sampleClone();
  const Eigen::Vector3d ray0 = direction(120.0 * kDeg, 0.0);
  const Eigen::Vector3d p_F = jplToRot(c.q_GtoC0).transpose() * (-3.0 * ray0) + c.p_C0inG;
  MonoJacobians M;
  EXPECT_FALSE(monoJacobians(c, p_F, ray0, &M));
}

// Clones along G's x axis, all looking along G's +z (R_GtoC0 = I), the point beside and behind
// them: about 100° off every camera's axis.
std::vector<TrackObservation> sidewaysObservations(const Eigen::Vector3d& p_F, int n) {
  const Eigen::Isometry3d T01 = test::eurocT_C0toC1();
  std::vector<TrackObservation> obs;
  for (int i = 0; i < n; ++i) {
    TrackObservation o;
    o.q_GtoC0 = QuatJpl(0, 0, 0, 1);
    o.p_C0inG = Eigen::Vector3d(0.0, 0.3 * i, 0.0);
    const Eigen::Vector3d p_C0 = p_F - o.p_C0inG;
    o.ray0 = rayFromDirection(p_C0);
    o.ray1 = rayFromDirection(T01 * p_C0);
    obs.push_back(o);
  }
  return obs;
}

TEST(WideRayTriangulation, RecoversAPointBehindTheImagePlane) {
  const Eigen::Vector3d p_F(3.0, 0.5, -0.6);
  const auto obs = sidewaysObservations(p_F, 5);
  ASSERT_LT(obs.front().ray0.z(), 0.0);  // beyond 90° in the anchor
  const TriangulationResult r = triangulateTrack(obs, test::eurocT_C0toC1(), {}, 458.0);
  ASSERT_TRUE(r.ok()) << toString(r.status);
  EXPECT_NEAR((r.p_FinG - p_F).norm(), 0.0, 1e-8);
  // From a poor guess the refinement gets there too.
  const Eigen::Vector3d guess = p_F + Eigen::Vector3d(0.4, -0.3, 0.2);
  const TriangulationResult g = triangulateTrack(obs, test::eurocT_C0toC1(), {}, 458.0, &guess);
  ASSERT_TRUE(g.ok()) << toString(g.status);
  EXPECT_NEAR((g.p_FinG - p_F).norm(), 0.0, 1e-6);
}

TEST(WideRayTriangulation, RejectsAWrongObservation) {
  const Eigen::Vector3d p_F(3.0, 0.5, -0.6);
  auto obs = sidewaysObservations(p_F, 5);
  // 0.05 rad off in one view: far beyond the 4.58 px (0.01 rad) limit.
  obs[2].ray0 = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) * obs[2].ray0;
  EXPECT_EQ(triangulateTrack(obs, test::eurocT_C0toC1(), {}, 458.0).status,
            TriangulationStatus::kLargeReprojectionError);
}

}  // namespace
}  // namespace dsvio::estimator
