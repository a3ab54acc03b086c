// The warning bounds of the online calibration: 3σ per intrinsic, 3.76σ for the stereo
// rotation's and translation's norms, nothing for parts not estimated.
#include "pipeline/calibration_warnings.hpp"

#include <gtest/gtest.h>

#include "core/rotation.hpp"

namespace dsvio::pipeline {
namespace {

StereoRigCalibration rig() {
  StereoRigCalibration r;
  r.T_C1toI.translation() = Eigen::Vector3d(0.11, 0.0, 0.0);
  return r;
}

// Intrinsics and stereo estimated, every correction zero, priors 0.5 px and 0.01° / 0.1 mm.
estimator::CameraCalibEstimate exact(const StereoRigCalibration& r) {
  estimator::CameraCalibEstimate e;
  e.intrinsics_estimated = e.stereo_estimated = true;
  e.intrinsic_dim = 4;
  e.dk0 = e.dk1 = Eigen::VectorXd::Zero(4);
  e.prior_sigma_dk = Eigen::VectorXd::Constant(4, 0.5);
  e.T_C0toC1 = r.T_C0toC1();
  e.prior_sigma_stereo_rotation_rad = 0.01 * kDegToRad;
  e.prior_sigma_stereo_translation_m = 1e-4;
  return e;
}

TEST(CalibrationWarnings, IntrinsicsWarnBeyondThreeSigmaOnly) {
  const StereoRigCalibration r = rig();
  estimator::CameraCalibEstimate e = exact(r);
  EXPECT_TRUE(cameraCalibrationWarnings(r, e).empty());
  e.dk0(2) = 1.4;   // 2.8σ: a correct calibration does this
  e.dk1(0) = -1.6;  // 3.2σ
  const auto w = cameraCalibrationWarnings(r, e);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("cam1 fx corrected by -1.6", 0), 0u) << w[0];
  e.intrinsics_estimated = false;
  EXPECT_TRUE(cameraCalibrationWarnings(r, e).empty());
}

TEST(CalibrationWarnings, StereoWarnsBeyondTheNormsBound) {
  const StereoRigCalibration r = rig();
  estimator::CameraCalibEstimate e = exact(r);
  // 2σ on every axis: a norm of 3.46σ, inside 3.76σ.
  const Eigen::Vector3d inside = Eigen::Vector3d::Constant(2.0);
  Eigen::Isometry3d moved = r.T_C0toC1();
  moved.linear() = expSO3(inside * e.prior_sigma_stereo_rotation_rad) * moved.linear();
  moved.translation() += inside * e.prior_sigma_stereo_translation_m;
  e.T_C0toC1 = moved;
  const StereoChange change = stereoChange(r, e);
  EXPECT_NEAR(change.rotation_deg, 0.01 * inside.norm(), 1e-9);
  EXPECT_NEAR(change.translation_m, 1e-4 * inside.norm(), 1e-12);
  EXPECT_TRUE(cameraCalibrationWarnings(r, e).empty());
  // 4σ about one axis and along one: both warn.
  moved = r.T_C0toC1();
  moved.linear() =
      expSO3(Eigen::Vector3d(0, 4.0 * e.prior_sigma_stereo_rotation_rad, 0)) * moved.linear();
  moved.translation().x() += 4.0 * e.prior_sigma_stereo_translation_m;
  e.T_C0toC1 = moved;
  const auto w = cameraCalibrationWarnings(r, e);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].rfind("stereo rotation", 0), 0u);
  EXPECT_EQ(w[1].rfind("stereo translation", 0), 0u);
  e.stereo_estimated = false;
  EXPECT_TRUE(cameraCalibrationWarnings(r, e).empty());
}

}  // namespace
}  // namespace dsvio::pipeline
