#include "io/calibration_yaml.hpp"

#include <gtest/gtest.h>

#include "core/rotation.hpp"
#include "fixture.hpp"

namespace dsvio::io {
namespace {

using test::writeText;

// A scratch mav0 with EuRoC's published sensor.yaml files; `header` goes before each.
std::filesystem::path writeEurocYamls(const std::string& name, const std::string& header = "") {
  const auto mav0 = test::scratchDir(name) / "mav0";
  writeText(mav0 / "cam0" / "sensor.yaml", header + test::eurocCamYaml(0));
  writeText(mav0 / "cam1" / "sensor.yaml", header + test::eurocCamYaml(1));
  writeText(mav0 / "imu0" / "sensor.yaml", header + test::eurocImuYaml());
  return mav0;
}

void expectSameRig(const StereoRigCalibration& a, const StereoRigCalibration& b, double tol) {
  for (const auto& [ka, kb] : {std::pair{&a.cam0, &b.cam0}, std::pair{&a.cam1, &b.cam1}}) {
    EXPECT_EQ(ka->width, kb->width);
    EXPECT_EQ(ka->height, kb->height);
    EXPECT_EQ(ka->distortion, kb->distortion);
    EXPECT_NEAR(ka->fx, kb->fx, tol);
    EXPECT_NEAR(ka->fy, kb->fy, tol);
    EXPECT_NEAR(ka->cx, kb->cx, tol);
    EXPECT_NEAR(ka->cy, kb->cy, tol);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(ka->coeffs[i], kb->coeffs[i], tol);
  }
  EXPECT_LE((a.T_C0toI.matrix() - b.T_C0toI.matrix()).cwiseAbs().maxCoeff(), tol);
  EXPECT_LE((a.T_C1toI.matrix() - b.T_C1toI.matrix()).cwiseAbs().maxCoeff(), tol);
  EXPECT_EQ(a.timeshift_cam_imu_ns, b.timeshift_cam_imu_ns);
  EXPECT_NEAR(a.imu_noise.gyro_noise_density, b.imu_noise.gyro_noise_density, tol * 1e-6);
  EXPECT_NEAR(a.imu_noise.gyro_random_walk, b.imu_noise.gyro_random_walk, tol * 1e-6);
  EXPECT_NEAR(a.imu_noise.accel_noise_density, b.imu_noise.accel_noise_density, tol * 1e-6);
  EXPECT_NEAR(a.imu_noise.accel_random_walk, b.imu_noise.accel_random_walk, tol * 1e-6);
  EXPECT_NEAR(a.imu_rate_hz, b.imu_rate_hz, tol);
}

TEST(EurocSensorYaml, ReadsPublishedValues) {
  const auto mav0 = writeEurocYamls("calib_euroc");
  auto rig = readEurocCalibration(mav0);
  ASSERT_TRUE(rig.isOk()) << rig.message();
  EXPECT_EQ(rig->cam0.width, 752);
  EXPECT_EQ(rig->cam0.height, 480);
  EXPECT_EQ(rig->cam0.fx, 458.654);
  EXPECT_EQ(rig->cam0.cy, 248.375);
  EXPECT_EQ(rig->cam0.distortion, DistortionModel::kRadtan);
  EXPECT_EQ(rig->cam0.coeffs[3], 1.76187114e-05);
  EXPECT_EQ(rig->cam1.fx, 457.587);
  EXPECT_EQ(rig->cam1.coeffs[0], -0.28368365);
  // imu0 T_BS is identity, so T_C0toI is cam0's T_BS as printed.
  EXPECT_EQ(rig->T_C0toI.matrix()(1, 0), 0.999557249008);
  EXPECT_EQ(rig->T_C0toI.translation().y(), -0.064676986768);
  EXPECT_NEAR(rig->T_C0toC1().translation().norm(), 0.110078, 1e-6);
  EXPECT_EQ(rig->imu_noise.gyro_noise_density, 1.6968e-04);
  EXPECT_EQ(rig->imu_noise.accel_random_walk, 3.0e-3);
  EXPECT_EQ(rig->imu_rate_hz, 200.0);
}

TEST(EurocSensorYaml, AcceptsOpenCvYamlHeader) {
  const auto mav0 = writeEurocYamls("calib_opencv_header", "%YAML:1.0\n");
  auto rig = readEurocCalibration(mav0);
  ASSERT_TRUE(rig.isOk()) << rig.message();
  EXPECT_EQ(rig->cam0.fx, 458.654);
  const auto mav0b = writeEurocYamls("calib_opencv_header2", "%YAML:1.0\n---\n");
  EXPECT_TRUE(readEurocCalibration(mav0b).isOk());
}

TEST(EurocSensorYaml, ComposesWithNonIdentityImuTbs) {
  const auto mav0 = writeEurocYamls("calib_imu_tbs");
  // imu0 at a known pose in the body: T_BS(imu) = rotation 90 deg about z, translation (1, 2, 3).
  std::string imu = test::eurocImuYaml();
  const std::string identity =
      "  data: [1.0, 0.0, 0.0, 0.0,\n         0.0, 1.0, 0.0, 0.0,\n"
      "         0.0, 0.0, 1.0, 0.0,\n         0.0, 0.0, 0.0, 1.0]\n";
  imu.replace(
      imu.find(identity), identity.size(),
      "  data: [0.0, -1.0, 0.0, 1.0,  1.0, 0.0, 0.0, 2.0,  0.0, 0.0, 1.0, 3.0,  0, 0, 0, 1]\n");
  writeText(mav0 / "imu0" / "sensor.yaml", imu);
  auto rig = readEurocCalibration(mav0);
  ASSERT_TRUE(rig.isOk()) << rig.message();
  // A point at cam0's origin is at T_BS(cam0).t = (-0.0216, -0.0647, 0.0098) in B; in I that is
  // R^T (p_B - (1,2,3)) with R = Rz(90): (x, y) -> (y, -x).
  const Eigen::Vector3d p_B(-0.0216401454975, -0.064676986768, 0.00981073058949);
  const Eigen::Vector3d d = p_B - Eigen::Vector3d(1, 2, 3);
  EXPECT_LT((rig->T_C0toI.translation() - Eigen::Vector3d(d.y(), -d.x(), d.z())).norm(), 1e-12);
  // The stereo extrinsic does not depend on where the IMU is.
  auto plain = readEurocCalibration(writeEurocYamls("calib_imu_tbs_ref"));
  ASSERT_TRUE(plain.isOk());
  EXPECT_LT((rig->T_C0toC1().matrix() - plain->T_C0toC1().matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(KalibrYaml, KalibrFilesGiveTheSameRigAsEurocSensorYaml) {
  const auto dir = test::scratchDir("calib_kalibr");
  writeText(dir / "camchain-imucam.yaml", test::kalibrCamchainEuroc());
  writeText(dir / "imu.yaml", test::kalibrImuEuroc());
  auto kalibr = readKalibrCalibration(dir / "camchain-imucam.yaml", dir / "imu.yaml");
  ASSERT_TRUE(kalibr.isOk()) << kalibr.message();
  auto euroc = readEurocCalibration(writeEurocYamls("calib_kalibr_ref"));
  ASSERT_TRUE(euroc.isOk());
  expectSameRig(*kalibr, *euroc, 1e-12);
}

TEST(KalibrYaml, Cam1FromTcnCnm1AloneAndTimeshift) {
  std::string text = test::kalibrCamchainEuroc();
  // Drop cam1's T_cam_imu: the extrinsic then comes from cam0 and T_cn_cnm1.
  const size_t cam1 = text.find("cam1:\n");
  const size_t tcam = text.find("  T_cam_imu:\n", cam1);
  const size_t tcn = text.find("  T_cn_cnm1:\n", cam1);
  text.erase(tcam, tcn - tcam);
  const std::string shift0 = "timeshift_cam_imu: 0.0\ncam1";
  text.replace(text.find(shift0), shift0.size(), "timeshift_cam_imu: 0.0012345678\ncam1");
  const auto dir = test::scratchDir("calib_kalibr_chain");
  writeText(dir / "camchain.yaml", text);
  auto rig = readKalibrCamchain(dir / "camchain.yaml");
  ASSERT_TRUE(rig.isOk()) << rig.message();
  auto euroc = readEurocCalibration(writeEurocYamls("calib_kalibr_chain_ref"));
  ASSERT_TRUE(euroc.isOk());
  EXPECT_LT((rig->T_C1toI.matrix() - euroc->T_C1toI.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(rig->timeshift_cam_imu_ns, 1'234'568);  // 1.2345678 ms rounded to ns
}

TEST(KalibrYaml, InconsistentStereoExtrinsicsAreRejected) {
  const auto dir = test::scratchDir("calib_inconsistent");
  // T_cn_cnm1 x moved by 5 mm against the two T_cam_imu.
  writeText(dir / "camchain.yaml", test::kalibrCamchainEuroc("-0.115073808127139"));
  auto rig = readKalibrCamchain(dir / "camchain.yaml");
  ASSERT_FALSE(rig.isOk());
  EXPECT_EQ(rig.message().rfind((dir / "camchain.yaml").string() + ": inconsistent calibration", 0),
            0u)
      << rig.message();
  EXPECT_TRUE(test::isOneLine(rig.message()));
  // 0.5 mm is within the tolerance (printed files carry rounding).
  writeText(dir / "camchain_ok.yaml", test::kalibrCamchainEuroc("-0.110573808127139"));
  EXPECT_TRUE(readKalibrCamchain(dir / "camchain_ok.yaml").isOk());
}

TEST(KalibrYaml, WriteReadRoundTripIsExact) {
  StereoRigCalibration rig;
  rig.cam0 = CameraIntrinsics{640,
                              400,
                              401.25,
                              402.5,
                              319.75,
                              201.125,
                              DistortionModel::kEquidistant,
                              {0.01, -0.002, 3e-4, -4e-5}};
  rig.cam1 = rig.cam0;
  rig.cam1.fx = 399.1234567890123;
  rig.T_C0toI.linear() = expSO3(Eigen::Vector3d(0.1, -1.5, 0.3));
  rig.T_C0toI.translation() = Eigen::Vector3d(0.01, -0.02, 0.033);
  rig.T_C1toI.linear() = expSO3(Eigen::Vector3d(0.11, -1.49, 0.31));
  rig.T_C1toI.translation() = Eigen::Vector3d(0.01, 0.09, 0.03);
  rig.timeshift_cam_imu_ns = -1'234'567;
  rig.imu_noise = ImuNoise{1.1e-4, 2.2e-5, 3.3e-3, 4.4e-4};
  rig.imu_rate_hz = 400;
  const auto dir = test::scratchDir("calib_roundtrip");
  ASSERT_TRUE(writeKalibrCamchain(dir / "x-camchain-imucam.yaml", rig).isOk());
  ASSERT_TRUE(writeKalibrImu(dir / "x-imu.yaml", rig).isOk());
  auto back = readKalibrCalibration(dir / "x-camchain-imucam.yaml", dir / "x-imu.yaml");
  ASSERT_TRUE(back.isOk()) << back.message();
  expectSameRig(rig, *back, 1e-14);  // inverse of the written inverse: rounding only
  // loadCalibration finds "<prefix>imu.yaml" beside the camchain.
  auto loaded =
      loadCalibration(dir / "no_mav0", CalibrationFiles{dir / "x-camchain-imucam.yaml", {}});
  ASSERT_TRUE(loaded.isOk()) << loaded.message();
  EXPECT_NE(loaded->source.find("x-imu.yaml"), std::string::npos);
  EXPECT_EQ(loaded->rig.imu_rate_hz, 400.0);
  // Kalibr's layout: sorted keys, matrices as lists of rows, no %YAML header.
  const std::string text = test::readText(dir / "x-camchain-imucam.yaml");
  EXPECT_EQ(text.rfind("cam0:\n  T_cam_imu:\n  - [", 0), 0u);
  EXPECT_NE(text.find("  distortion_model: equidistant\n"), std::string::npos);
  EXPECT_NE(text.find("  timeshift_cam_imu: -0.001234567\n"), std::string::npos);
  EXPECT_NE(text.find("  T_cn_cnm1:\n"), std::string::npos);
}

TEST(EurocSensorYaml, WriteReadRoundTripIsExact) {
  StereoRigCalibration rig;
  rig.cam0 = CameraIntrinsics{320,
                              240,
                              250.5,
                              251.25,
                              160.125,
                              120.0625,
                              DistortionModel::kRadtan,
                              {-0.1, 0.02, 1e-4, -2e-5}};
  rig.cam1 = rig.cam0;
  rig.cam1.distortion = DistortionModel::kNone;
  rig.cam1.coeffs = {0, 0, 0, 0};
  rig.T_C0toI.linear() = expSO3(Eigen::Vector3d(0.0, 0.0, 1.57));
  rig.T_C1toI.linear() = rig.T_C0toI.linear();
  rig.T_C1toI.translation() = Eigen::Vector3d(0, 0.12, 0);
  rig.imu_noise = ImuNoise{1e-4, 2e-5, 3e-3, 4e-4};
  rig.imu_rate_hz = 250;
  const auto mav0 = test::scratchDir("calib_euroc_roundtrip") / "mav0";
  ASSERT_TRUE(writeEurocCalibration(mav0, rig, 30.0).isOk());
  auto back = readEurocCalibration(mav0);
  ASSERT_TRUE(back.isOk()) << back.message();
  expectSameRig(rig, *back, 0.0);  // written with round-trip digits, identity IMU T_BS
  auto cam = readEurocCameraSensor(mav0 / "cam0" / "sensor.yaml");
  ASSERT_TRUE(cam.isOk());
  EXPECT_EQ(cam->rate_hz, 30.0);
  EXPECT_NE(
      test::readText(mav0 / "cam0" / "sensor.yaml").find("distortion_model: radial-tangential"),
      std::string::npos);
}

TEST(CalibrationErrors, OneLineNamingFileKeyAndLine) {
  const auto dir = test::scratchDir("calib_errors");
  writeText(dir / "no_intrinsics.yaml", test::eurocCamYaml(0, "[752, 480]", "omit"));
  auto a = readEurocCameraSensor(dir / "no_intrinsics.yaml");
  ASSERT_FALSE(a.isOk());
  EXPECT_EQ(a.message(), (dir / "no_intrinsics.yaml").string() + ": missing key 'intrinsics'");

  writeText(dir / "syntax.yaml",
            "sensor_type: camera\nT_BS:\n  cols: 4\n  data: [1, 2\nrate_hz: 20\n");
  auto b = readEurocCameraSensor(dir / "syntax.yaml");
  ASSERT_FALSE(b.isOk());
  EXPECT_EQ(b.message().rfind((dir / "syntax.yaml").string() + ":", 0), 0u);
  EXPECT_NE(b.message().find("YAML syntax error"), std::string::npos) << b.message();
  EXPECT_TRUE(test::isOneLine(b.message()));
  // yaml-cpp's mark gives a line: a digit right after the file name.
  const std::string after = b.message().substr((dir / "syntax.yaml").string().size() + 1);
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(after[0]))) << b.message();

  writeText(dir / "kalibr_no_intr.yaml",
            "cam0:\n  camera_model: pinhole\n  resolution: [752, 480]\n");
  EXPECT_EQ(readKalibrCamchain(dir / "kalibr_no_intr.yaml").message(),
            (dir / "kalibr_no_intr.yaml").string() + ": missing key 'cam0.intrinsics'");

  writeText(dir / "short.yaml", test::eurocCamYaml(0, "[752, 480]", "[458.654, 457.296, 367.215]"));
  EXPECT_EQ(
      readEurocCameraSensor(dir / "short.yaml").message(),
      (dir / "short.yaml").string() +
          ":18: 'intrinsics' must have 4 values for camera_model pinhole (fx fy cx cy), has 3");

  std::string omni = test::kalibrCamchainEuroc();
  omni.replace(omni.find("camera_model: pinhole"), 21, "camera_model: omni");
  writeText(dir / "omni.yaml", omni);
  EXPECT_NE(
      readKalibrCamchain(dir / "omni.yaml")
          .message()
          .find("'cam0.intrinsics' must have 5 values for camera_model omni (xi fx fy cx cy)"),
      std::string::npos);

  writeText(dir / "imu.yaml", "imu0:\n  accelerometer_noise_density: 0.002\n");
  EXPECT_EQ(readKalibrImu(dir / "imu.yaml").message(),
            (dir / "imu.yaml").string() + ": missing key 'imu0.accelerometer_random_walk'");
  EXPECT_EQ(readKalibrImu(dir / "absent.yaml").message(),
            (dir / "absent.yaml").string() + ": cannot open file");
}

}  // namespace
}  // namespace dsvio::io
