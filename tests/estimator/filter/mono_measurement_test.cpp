#include "estimator/filter/mono_measurement.hpp"

#include <gtest/gtest.h>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "estimator/filter/feature_update.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/filter/triangulation.hpp"
#include "estimator/state/msckf_state.hpp"
#include "euroc_rig.hpp"
#include "filter/sample_clone.hpp"

namespace dsvio::estimator {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

// h(x) of the left camera: the first two rows of the stereo prediction.
Eigen::Vector2d monoPredictLeft(const QuatJpl& q, const Eigen::Vector3d& p,
                                const Eigen::Vector3d& f) {
  return predictStereo(q, p, f, test::eurocT_C0toC1())->head<2>();
}

TEST(MonoMeasurement, JacobiansMatchFiniteDifferences) {
  const CloneState c = sampleClone();
  const Eigen::Vector3d p_F = pointInFront(c);
  const Eigen::Vector2d xy0(0.1, -0.05);
  MonoJacobians J;
  ASSERT_TRUE(monoJacobians(c, p_F, xy0.homogeneous(), &J));
  EXPECT_MATRIX_NEAR(J.residual, xy0 - monoPredictLeft(c.q_GtoC0, c.p_C0inG, p_F), 1e-15);
  const auto f_x = [&](const Vec6& d) -> Eigen::Vector2d {
    return monoPredictLeft(test::perturbQuat(c.q_GtoC0, d.head<3>()), c.p_C0inG + d.tail<3>(), p_F);
  };
  EXPECT_MATRIX_NEAR(J.H_x, (dsvio::test::numericJacobian<2, 6>(f_x, Vec6::Zero(), 1e-7)), 1e-8);
  const auto f_f = [&](const Eigen::Vector3d& p) -> Eigen::Vector2d {
    return monoPredictLeft(c.q_GtoC0, c.p_C0inG, p);
  };
  EXPECT_MATRIX_NEAR(J.H_f, (dsvio::test::numericJacobian<2, 3>(f_f, p_F, 1e-7)), 1e-8);
  // The same rows as the stereo model's left half.
  StereoJacobians S;
  ASSERT_TRUE(stereoJacobians(c, p_F, xy0.homogeneous(), Eigen::Vector3d::UnitZ(),
                              test::eurocT_C0toC1(), &S));
  EXPECT_MATRIX_NEAR(J.H_x, S.H_x.topRows<2>(), 1e-15);
}

TEST(MonoMeasurement, PointBehindIsRejected) {
  const CloneState c = sampleClone();
  const Eigen::Vector3d p_behind =
      jplToRot(c.q_GtoC0).transpose() * Eigen::Vector3d(0.1, 0.1, -3.0) + c.p_C0inG;
  MonoJacobians J;
  EXPECT_FALSE(monoJacobians(c, p_behind, Eigen::Vector3d::UnitZ(), &J));
}

TEST(MonoMeasurement, ObservabilityConstraintZeroesTheNullspace) {
  const Eigen::Vector3d g(0, 0, -9.81);
  CloneState c = sampleClone();
  c.q_GtoC0 = test::perturbQuat(c.q_GtoC0, Eigen::Vector3d(0.02, -0.03, 0.01));
  c.p_C0inG += Eigen::Vector3d(0.05, 0.02, -0.04);
  const Eigen::Vector3d p_F = pointInFront(c);
  MonoJacobians J;
  ASSERT_TRUE(monoJacobians(c, p_F, Eigen::Vector3d::UnitZ(), &J));
  Eigen::Matrix<double, 9, 4> N = Eigen::Matrix<double, 9, 4>::Zero();
  N.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
  N.block<3, 3>(6, 0) = Eigen::Matrix3d::Identity();
  N.block<3, 1>(0, 3) = jplToRot(c.q_GtoC0_null) * g;
  N.block<3, 1>(3, 3) = -skew(c.p_C0inG_null) * g;
  N.block<3, 1>(6, 3) = -skew(p_F) * g;
  Eigen::Matrix<double, 2, 9> H;
  H << J.H_x, J.H_f;
  EXPECT_GT((H * N).cwiseAbs().maxCoeff(), 1e-3);
  constrainMonoJacobian(c, p_F, g, &J);
  H << J.H_x, J.H_f;
  EXPECT_LT((H * N).cwiseAbs().maxCoeff(), 1e-14);
}

// A track seen in stereo, then by cam0 alone: 4 + 2 + 2 rows, 5 after the nullspace projection;
// triangulated from the mixed rays, its residual vanishes at the true point.
TEST(MonoMeasurement, MixedTrackTriangulatesAndProjects) {
  const Eigen::Isometry3d T01 = test::eurocT_C0toC1();
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), 1e-4 * Mat15::Identity()).isOk());
  for (CloneId id = 1; id <= 3; ++id) {
    ImuState next = s.imu();
    next.p_IinG += Eigen::Vector3d(0.2, 0.1 * static_cast<double>(id), 0.0);
    s.propagate(next, Mat15::Identity(), 1e-4 * Mat15::Identity());
    ASSERT_TRUE(s.augmentClone(id, test::eurocT_C0toI()).isOk());
  }
  const Eigen::Vector3d p_F = pointInFront(s.clones()[0]);
  FeatureTrack track;
  track.id = 3;
  std::vector<CloneId> ids;
  std::vector<TrackObservation> obs;
  for (const CloneState& c : s.clones()) {
    const auto z = *predictStereo(c.q_GtoC0, c.p_C0inG, p_F, T01);
    const bool stereo = c.id == 1;
    track.observations[c.id] =
        StereoObservation{z.head<2>().homogeneous(), z.tail<2>().homogeneous(), stereo};
    obs.push_back({c.q_GtoC0, c.p_C0inG, z.head<2>().homogeneous(),
                   stereo ? Eigen::Vector3d(z.tail<2>().homogeneous()) : Eigen::Vector3d(9, 9, 1),
                   stereo});
    ids.push_back(c.id);
  }
  // A wrong xy1 on the monocular observations is never used.
  const TriangulationResult tri = triangulateTrack(obs, T01, TriangulationConfig{}, 458.0, nullptr);
  ASSERT_TRUE(tri.ok());
  EXPECT_MATRIX_NEAR(tri.p_FinG, p_F, 1e-6);
  FeatureJacobianOptions options;
  options.T_C0toC1 = T01;
  ProjectedFeature f;
  ASSERT_TRUE(projectFeature(s, track, ids, tri.p_FinG, options, &f));
  EXPECT_EQ(f.r.size(), 4 + 2 + 2 - 3);
  EXPECT_EQ(f.H_x.rows(), 5);
  EXPECT_LT(f.r.norm(), 1e-6);
}

}  // namespace
}  // namespace dsvio::estimator
