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
}

}  // namespace
}  // namespace dsvio::pipeline
