// The measurement model with the cameras' calibration in the state (calib_measurement.hpp): the
// intrinsic columns against finite differences of the frontend's pipeline (the true lens's pixel
// undistorted through the written lens), the stereo columns against finite differences of the
// prediction, and the feature system with calibration states against the one without.
#include "estimator/filter/calib_measurement.hpp"

#include <gtest/gtest.h>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "estimator/filter/feature_update.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/state/msckf_state.hpp"
#include "euroc_rig.hpp"
#include "filter/sample_clone.hpp"

namespace dsvio::estimator {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec8 = Eigen::Matrix<double, 8, 1>;

CameraIntrinsics plus(const CameraIntrinsics& K, const Eigen::VectorXd& dk) {
  CameraIntrinsics out = K;
  out.fx += dk(0);
  out.fy += dk(1);
  out.cx += dk(2);
  out.cy += dk(3);
  for (int i = 4; i < dk.size(); ++i) out.coeffs[i - 4] += dk(i);
  return out;
}

// What the frontend reports for the point at normalized xy when the true lens is written + dk.
Eigen::Vector2d observed(const CameraIntrinsics& written, const Eigen::VectorXd& dk,
                         const Eigen::Vector2d& xy) {
  const Eigen::Vector2d uv = CameraModel(plus(written, dk)).normalizedToPixel(xy);
  return *CameraModel(written).pixelToNormalized(uv);
}

TEST(CalibMeasurement, IntrinsicColumnsMatchTheFrontendPipeline) {
  const CameraIntrinsics K = test::eurocCam0();
  const CameraModel lens(K);
  // Near the centre and near a corner, where distortion is strong.
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.05, -0.03), Eigen::Vector2d(-0.6, 0.45)}) {
    const auto f = [&](const Vec8& dk) -> Eigen::Vector2d { return observed(K, dk, xy); };
    const Eigen::Matrix<double, 2, 8> num =
        dsvio::test::numericJacobian<2, 8>(f, Vec8::Zero(), 1e-5);
    const Eigen::MatrixXd A8 = intrinsicJacobian(lens, xy, 8);
    const Eigen::MatrixXd A4 = intrinsicJacobian(lens, xy, 4);
    // Normalized units per pixel (~1/458) for the first four, per coefficient for the rest.
    EXPECT_MATRIX_NEAR(A8.leftCols<4>(), num.leftCols<4>(), 1e-9);
    EXPECT_MATRIX_NEAR(A8.rightCols<4>(), num.rightCols<4>(), 1e-6);
    EXPECT_MATRIX_NEAR(A4, A8.leftCols<4>(), 0.0);
    // A correction of a tenth of a pixel shifts the observation linearly to ~1e-4 px (the
    // undistortion's own convergence included).
    Vec8 dk;
    dk << 0.1, -0.08, 0.07, -0.05, 1e-4, -1e-4, 2e-5, -2e-5;
    EXPECT_MATRIX_NEAR(observed(K, dk, xy), xy + A8 * dk, 2e-7);
  }
}

TEST(CalibMeasurement, StereoColumnsMatchFiniteDifferences) {
  const Eigen::Isometry3d T01 = test::eurocT_C0toC1();
  const CloneState c = sampleClone();
  const Eigen::Vector3d p_F = pointInFront(c);
  const Eigen::Vector3d p_C0 = jplToRot(c.q_GtoC0) * (p_F - c.p_C0inG);
  MeasurementCalib calib;
  calib.stereo = true;
  calib.T_C0toC1 = T01;
  const CalibRows rows = calibRows(calib, p_C0, p_C0 / p_C0.z(), p_C0 / p_C0.z(), true);
  ASSERT_EQ(rows.H_c.rows(), 4);
  ASSERT_EQ(rows.H_c.cols(), 6);
  const auto f = [&](const Vec6& d) -> Eigen::Vector4d {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = jplToRot(test::perturbQuat(rotToJpl(T01.linear()), d.head<3>()));
    T.translation() = T01.translation() + d.tail<3>();
    return *predictStereo(c.q_GtoC0, c.p_C0inG, p_F, T);
  };
  const auto num = dsvio::test::numericJacobian<4, 6>(f, Vec6::Zero(), 1e-7);
  EXPECT_MATRIX_NEAR(rows.H_c, num, 1e-8);
  EXPECT_MATRIX_NEAR(rows.H_c.topRows<2>(), Eigen::MatrixXd::Zero(2, 6), 0.0);  // cam0 unmoved
}

TEST(CalibMeasurement, MonoObservationHasCam0ColumnsOnly) {
  const CameraModel lens(test::eurocCam0());
  MeasurementCalib calib;
  calib.cam0.emplace(test::eurocCam0());
  calib.cam1.emplace(test::eurocCam0());
  calib.dim0 = calib.dim1 = 4;
  calib.dk0 = Eigen::Vector4d(0.1, 0.1, -0.2, 0.05);
  calib.dk1 = Eigen::Vector4d(0.3, 0.0, 0.0, 0.0);
  calib.stereo = true;
  const Eigen::Vector2d xy0(0.2, -0.1);  // the projection of the point below
  const CalibRows rows = calibRows(calib, Eigen::Vector3d(0.8, -0.4, 4.0), xy0.homogeneous(),
                                   xy0.homogeneous(), false);
  ASSERT_EQ(rows.H_c.rows(), 2);
  ASSERT_EQ(rows.H_c.cols(), 14);
  EXPECT_MATRIX_NEAR(rows.H_c.leftCols<4>(), intrinsicJacobian(lens, xy0, 4), 0.0);
  EXPECT_MATRIX_NEAR(rows.H_c.rightCols<10>(), Eigen::MatrixXd::Zero(2, 10), 0.0);
  EXPECT_MATRIX_NEAR(rows.shift.head<2>(), intrinsicJacobian(lens, xy0, 4) * calib.dk0, 1e-15);
  EXPECT_EQ(rows.shift.tail<2>(), Eigen::Vector2d::Zero());
}

// Two clones of the initial IMU state and a stereo track seen by both, with and without the
// stereo extrinsic in the measurement model.
TEST(CalibMeasurement, FeatureSystemWithCalibrationKeepsTheCloneColumns) {
  MsckfState state;
  ASSERT_TRUE(state.initialize(ImuState{}, Mat15::Identity() * 1e-2).isOk());
  ASSERT_TRUE(state.augmentClone(1, test::eurocT_C0toI()).isOk());
  ASSERT_TRUE(state.augmentClone(2, test::eurocT_C0toI()).isOk());
  const CloneState c1 = *state.findClone(1);
  const Eigen::Vector3d p_F =
      c1.p_C0inG + jplToRot(c1.q_GtoC0).transpose() * Eigen::Vector3d(0.3, -0.2, 3.0);
  FeatureTrack track;
  track.id = 9;
  const Eigen::Isometry3d T01 = test::eurocT_C0toC1();
  for (CloneId id : {1, 2}) {
    const CloneState& c = *state.findClone(id);
    const Eigen::Vector4d z = *predictStereo(c.q_GtoC0, c.p_C0inG, p_F, T01);
    StereoObservation o;
    o.ray0 = (z.head<2>() + Eigen::Vector2d(1e-3, -2e-3)).homogeneous();
    o.ray1 = (z.tail<2>() + Eigen::Vector2d(-1e-3, 1e-3)).homogeneous();
    o.has_ray1 = true;
    track.observations[id] = o;
  }
  FeatureJacobianOptions plain;
  plain.T_C0toC1 = T01;
  FeatureSystem without;
  ASSERT_TRUE(featureSystem(state, track, {1, 2}, p_F, plain, &without));
  MeasurementCalib calib;
  calib.cam0.emplace(test::eurocCam0());
  calib.cam1.emplace(test::eurocCam0());
  calib.dim0 = calib.dim1 = 0;
  calib.stereo = true;
  calib.T_C0toC1 = T01;
  FeatureJacobianOptions with = plain;
  with.calib = &calib;
  FeatureSystem sys;
  ASSERT_TRUE(featureSystem(state, track, {1, 2}, p_F, with, &sys));
  // Zero corrections: the clone part and the residual are the model without calibration states.
  EXPECT_MATRIX_NEAR(sys.H_x, without.H_x, 1e-12);
  EXPECT_MATRIX_NEAR(sys.r, without.r, 1e-15);
  ASSERT_EQ(sys.H_c.rows(), 8);
  ASSERT_EQ(sys.H_c.cols(), 6);
  // The rows left after the feature's 3 keep information on the stereo extrinsic.
  EXPECT_GT(sys.H_c.bottomRows(5).norm(), 0.0);
}

}  // namespace
}  // namespace dsvio::estimator
