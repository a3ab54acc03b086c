// The refined calibration written by `dsvio run --write-calib`: cam0's extrinsic and the time
// shift from the online estimate, cam1 moved rigidly with cam0, and a Kalibr camchain that reads
// back to the same rig. And the online-calibration config keys.
#include "pipeline/refined_calibration.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/rotation.hpp"
#include "io/calibration_yaml.hpp"
#include "pipeline/odometry_config.hpp"

namespace dsvio::pipeline {
namespace {

StereoRigCalibration sampleRig() {
  StereoRigCalibration rig;
  rig.cam0 = CameraIntrinsics{752,
                              480,
                              458.654,
                              457.296,
                              367.215,
                              248.375,
                              DistortionModel::kRadtan,
                              {-0.28, 0.07, 1.9e-4, 1.8e-5}};
  rig.cam1 = rig.cam0;
  rig.T_C0toI.linear() = expSO3(Eigen::Vector3d(0.02, -0.01, 1.55));
  rig.T_C0toI.translation() = Eigen::Vector3d(-0.0216, -0.0647, 0.0098);
  rig.T_C1toI.linear() = expSO3(Eigen::Vector3d(0.021, -0.012, 1.56));
  rig.T_C1toI.translation() = Eigen::Vector3d(-0.0198, 0.0454, 0.0079);
  rig.timeshift_cam_imu_ns = 1'000'000;
  return rig;
}

TEST(RefinedCalibration, KeepsTheStereoExtrinsicAndReadsBack) {
  const StereoRigCalibration rig = sampleRig();
  estimator::CalibEstimate e;
  e.T_C0toI = rig.T_C0toI;
  e.T_C0toI.linear() = expSO3(Eigen::Vector3d(0.003, -0.002, 0.004)) * rig.T_C0toI.linear();
  e.T_C0toI.translation() += Eigen::Vector3d(0.004, -0.003, 0.002);
  e.timeshift_cam_imu_s = 0.0087;
  const StereoRigCalibration out = refinedCalibration(rig, e);
  EXPECT_TRUE(out.T_C0toI.isApprox(e.T_C0toI, 1e-15));
  EXPECT_TRUE(out.T_C0toC1().isApprox(rig.T_C0toC1(), 1e-12));
  EXPECT_EQ(out.timeshift_cam_imu_ns, 8'700'000);

  const auto dir = std::filesystem::temp_directory_path() / "dsvio_refined_calibration_test";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(io::writeKalibrCamchain(dir / "camchain-imucam.yaml", out).isOk());
  const auto back = io::readKalibrCamchain(dir / "camchain-imucam.yaml");
  ASSERT_TRUE(back.isOk()) << back.message();
  EXPECT_TRUE(back->T_C0toI.isApprox(e.T_C0toI, 1e-12));
  EXPECT_TRUE(back->T_C1toI.isApprox(out.T_C1toI, 1e-12));
  EXPECT_EQ(back->timeshift_cam_imu_ns, 8'700'000);
  EXPECT_EQ(back->cam0.fx, rig.cam0.fx);
}

TEST(RefinedCalibration, TakesTheIntrinsicsAndStereoEstimates) {
  const StereoRigCalibration rig = sampleRig();
  estimator::CalibEstimate e;
  e.T_C0toI = rig.T_C0toI;
  e.timeshift_cam_imu_s = 0.001;
  estimator::CameraCalibEstimate& c = e.camera;
  c.intrinsics_estimated = c.stereo_estimated = true;
  c.dk0 = (Eigen::VectorXd(8) << 0.1, -0.2, 0.3, -0.4, 1e-4, -2e-4, 3e-5, -4e-5).finished();
  c.dk1 = (Eigen::VectorXd(4) << -0.1, 0.2, -0.3, 0.4).finished();
  c.T_C0toC1 = rig.T_C0toC1();
  c.T_C0toC1.linear() = expSO3(Eigen::Vector3d(1e-4, -2e-4, 3e-4)) * c.T_C0toC1.linear();
  c.T_C0toC1.translation() += Eigen::Vector3d(2e-4, 1e-4, -1e-4);
  const StereoRigCalibration out = refinedCalibration(rig, e);
  EXPECT_DOUBLE_EQ(out.cam0.fx, rig.cam0.fx + 0.1);
  EXPECT_DOUBLE_EQ(out.cam0.cy, rig.cam0.cy - 0.4);
  EXPECT_DOUBLE_EQ(out.cam0.coeffs[3], rig.cam0.coeffs[3] - 4e-5);
  EXPECT_DOUBLE_EQ(out.cam1.cx, rig.cam1.cx - 0.3);
  EXPECT_EQ(out.cam1.coeffs, rig.cam1.coeffs);
  EXPECT_TRUE(out.T_C0toC1().isApprox(c.T_C0toC1, 1e-12));
  EXPECT_TRUE(out.T_C0toI.isApprox(rig.T_C0toI, 1e-15));
}

TEST(RefinedCalibration, ConfigKeysSetThePrior) {
  OdometryConfig c;
  const Status st = io::readConfigText(
      "estimator:\n  online_calib: all\n  calib:\n    sigma_timeshift_s: 0.002\n"
      "    sigma_rotation_deg: 0.5\n    sigma_translation_m: 0.02\n",
      "test", configSchema(&c));
  ASSERT_TRUE(st.isOk()) << st.message();
  const estimator::CalibConfig& m = c.msckf.calib;
  EXPECT_EQ(m.mode, estimator::OnlineCalib::kAll);
  EXPECT_EQ(m.sigma_timeshift_s, 0.002);
  EXPECT_EQ(m.sigma_rotation_deg, 0.5);
  EXPECT_NEAR(m.sigmaRotationRad(), 0.5 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(m.sigma_translation_m, 0.02);
  // The prior shift and its bound come with the rig, not the settings.
  const estimator::RigModel rig = rigModelFor(sampleRig(), c);
  EXPECT_EQ(rig.prior_timeshift_s, 0.001);
  EXPECT_EQ(rig.max_abs_timeshift_s, c.buffer.max_imu_buffer_s);
  EXPECT_FALSE(
      io::readConfigText("estimator:\n  online_calib: sometimes\n", "test", configSchema(&c))
          .isOk());
  // The cameras' priors, and the lenses the intrinsic states are corrections to.
  ASSERT_TRUE(io::readConfigText(
                  "estimator:\n  online_calib: intrinsics\n  calib:\n    sigma_focal_px: 0.3\n"
                  "    sigma_center_px: 0.4\n    intrinsic_distortion: true\n"
                  "    stereo_extrinsic: true\n    sigma_stereo_rotation_deg: 0.02\n"
                  "    sigma_stereo_translation_m: 0.0005\n",
                  "test", configSchema(&c))
                  .isOk());
  EXPECT_EQ(m.mode, estimator::OnlineCalib::kIntrinsics);
  EXPECT_TRUE(estimator::estimatesIntrinsics(m.mode));
  EXPECT_FALSE(estimator::estimatesTime(m.mode));
  EXPECT_EQ(m.sigma_focal_px, 0.3);
  EXPECT_EQ(m.sigma_center_px, 0.4);
  EXPECT_TRUE(m.intrinsic_distortion);
  EXPECT_TRUE(m.stereo_extrinsic);
  EXPECT_EQ(m.sigma_stereo_rotation_deg, 0.02);
  EXPECT_EQ(m.sigma_stereo_translation_m, 0.0005);
  EXPECT_EQ(rigModelFor(sampleRig(), c).cam1->fx, sampleRig().cam1.fx);
}

}  // namespace
}  // namespace dsvio::pipeline
