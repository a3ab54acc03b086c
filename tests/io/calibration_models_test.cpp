// Kalibr camchains of every camera model: camera_model pinhole|omni|ds|eucm with `intrinsics` of
// the model's length, distortion_model radtan|equidistant|fov|none; exact write/read round trips,
// one-line errors for wrong lengths and unknown names, and the shipped config/rigs camchains.
#include <gtest/gtest.h>

#include <string>

#include "camera/camera_model.hpp"
#include "fixture.hpp"
#include "io/calibration_yaml.hpp"

namespace dsvio::io {
namespace {

using test::writeText;

StereoRigCalibration rigWith(const CameraIntrinsics& K) {
  auto base = readKalibrCamchain([] {
    const auto dir = test::scratchDir(test::perTest("calib_models_base"));
    writeText(dir / "camchain.yaml", test::kalibrCamchainEuroc());
    return dir / "camchain.yaml";
  }());
  EXPECT_TRUE(base.isOk()) << base.message();
  StereoRigCalibration rig = *base;
  rig.cam0 = rig.cam1 = K;
  rig.cam1.cx += 1.25;
  return rig;
}

CameraIntrinsics camera(ProjectionModel proj, DistortionModel dist) {
  CameraIntrinsics K;
  K.width = 512, K.height = 512;
  K.fx = 190.1234567890123, K.fy = 190.5, K.cx = 254.93, K.cy = 256.9;
  K.projection = proj;
  K.distortion = dist;
  return K;
}

void expectSameCamera(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  EXPECT_EQ(a.projection, b.projection);
  EXPECT_EQ(a.distortion, b.distortion);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (const auto& [x, y] :
       {std::pair{a.fx, b.fx}, std::pair{a.fy, b.fy}, std::pair{a.cx, b.cx}, std::pair{a.cy, b.cy},
        std::pair{a.xi, b.xi}, std::pair{a.alpha, b.alpha}, std::pair{a.beta, b.beta}}) {
    EXPECT_EQ(x, y);
  }
  for (int i = 0; i < distortionCoeffCount(a.distortion); ++i) EXPECT_EQ(a.coeffs[i], b.coeffs[i]);
}

TEST(KalibrCameraModels, WriteReadRoundTripIsExactForEveryModel) {
  std::vector<CameraIntrinsics> cams;
  CameraIntrinsics K = camera(ProjectionModel::kPinhole, DistortionModel::kFov);
  K.coeffs = {0.9213, 0, 0, 0};
  cams.push_back(K);
  K = camera(ProjectionModel::kPinhole, DistortionModel::kEquidistant);
  K.coeffs = {0.0034823894022493434, 0.0007150348452162257, -0.00205323614187062, 2.0293e-4};
  cams.push_back(K);
  K = camera(ProjectionModel::kOmni, DistortionModel::kRadtan);
  K.xi = 0.9123456789;
  K.coeffs = {-0.05, 0.012, 2e-4, -1e-4};
  cams.push_back(K);
  K = camera(ProjectionModel::kOmni, DistortionModel::kNone);
  K.xi = 1.05;
  cams.push_back(K);
  K = camera(ProjectionModel::kDoubleSphere, DistortionModel::kNone);
  K.xi = -0.1712345, K.alpha = 0.5923456;
  cams.push_back(K);
  K = camera(ProjectionModel::kEucm, DistortionModel::kNone);
  K.alpha = 0.5812345, K.beta = 1.1023456;
  cams.push_back(K);
  for (const CameraIntrinsics& cam : cams) {
    const std::string name = toString(cam.projection) + "-" + toString(cam.distortion);
    SCOPED_TRACE(name);
    const StereoRigCalibration rig = rigWith(cam);
    const auto dir = test::scratchDir(test::perTest("calib_models"));
    ASSERT_TRUE(writeKalibrCamchain(dir / "camchain.yaml", rig).isOk());
    const std::string text = test::readText(dir / "camchain.yaml");
    EXPECT_NE(text.find("  camera_model: " + toString(cam.projection) + "\n"), std::string::npos);
    auto back = readKalibrCamchain(dir / "camchain.yaml");
    ASSERT_TRUE(back.isOk()) << back.message();
    expectSameCamera(rig.cam0, back->cam0);
    expectSameCamera(rig.cam1, back->cam1);
    // EuRoC's sensor.yaml carries the same models (the simulator writes both).
    EurocCameraSensor sensor;
    sensor.intrinsics = cam;
    ASSERT_TRUE(writeEurocSensorYaml(dir / "sensor.yaml", sensor).isOk());
    auto euroc = readEurocCameraSensor(dir / "sensor.yaml");
    ASSERT_TRUE(euroc.isOk()) << euroc.message();
    expectSameCamera(cam, euroc->intrinsics);
  }
}

TEST(KalibrCameraModels, KalibrLayoutOfTheIntrinsics) {
  CameraIntrinsics K = camera(ProjectionModel::kDoubleSphere, DistortionModel::kNone);
  K.xi = -0.25, K.alpha = 0.5;
  K.fx = 150, K.fy = 151, K.cx = 250, K.cy = 251;
  const auto dir = test::scratchDir("calib_models_layout");
  ASSERT_TRUE(writeKalibrCamchain(dir / "camchain.yaml", rigWith(K)).isOk());
  const std::string text = test::readText(dir / "camchain.yaml");
  EXPECT_NE(text.find("  intrinsics: [-0.25, 0.5, 150.0, 151.0, 250.0, 251.0]\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  distortion_coeffs: []\n  distortion_model: none\n"), std::string::npos);
}

// The EuRoC camchain with cam0's lines replaced.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = test::kalibrCamchainEuroc();
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(KalibrCameraModels, WrongLengthsAndUnknownNamesGiveOneLine) {
  const auto dir = test::scratchDir("calib_models_errors");
  const std::string model = "camera_model: pinhole";
  const std::string intr = "intrinsics: [458.654, 457.296, 367.215, 248.375]";
  const std::string dist = "distortion_model: radtan";
  const std::string coeffs =
      "distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]";
  const std::pair<std::string, std::string> cases[] = {
      {edited(model, "camera_model: kb4"),
       ":8: unsupported camera_model 'kb4' (pinhole, omni, ds or eucm)"},
      {edited(model, "camera_model: ds"),
       ":11: 'cam0.intrinsics' must have 6 values for camera_model ds (xi alpha fx fy cx cy), "
       "has 4"},
      {edited(model, "camera_model: eucm"),
       ":11: 'cam0.intrinsics' must have 6 values for camera_model eucm (alpha beta fx fy cx "
       "cy), has 4"},
      {edited(model, "camera_model: omni"),
       ":11: 'cam0.intrinsics' must have 5 values for camera_model omni (xi fx fy cx cy), has 4"},
      {edited(intr, "intrinsics: [0.5, 458.654, 457.296, 367.215, 248.375]"),
       ":11: 'cam0.intrinsics' must have 4 values for camera_model pinhole (fx fy cx cy), has 5"},
      {edited(dist, "distortion_model: fov"),
       ":9: 'cam0.distortion_coeffs' must have 1 values for distortion_model fov, has 4"},
      {edited(dist, "distortion_model: kannala"),
       ":10: unsupported distortion_model 'kannala' (radtan/radial-tangential, equidistant, fov "
       "or none)"},
      {edited(coeffs, "distortion_coeffs: [0.1, 0.2]"),
       ":9: 'cam0.distortion_coeffs' must have 4 values for distortion_model radtan, has 2"},
  };
  int k = 0;
  for (const auto& [text, want] : cases) {
    const auto path = dir / ("case" + std::to_string(k++) + ".yaml");
    writeText(path, text);
    const auto rig = readKalibrCamchain(path);
    ASSERT_FALSE(rig.isOk()) << want;
    EXPECT_EQ(rig.message(), path.string() + want);
    EXPECT_TRUE(test::isOneLine(rig.message()));
  }
  // A family that takes no distortion: named by validate().
  std::string ds = edited(model, "camera_model: ds");
  ds.replace(ds.find(intr), intr.size(),
             "intrinsics: [-0.2, 0.6, 458.654, 457.296, 367.215, 248.375]");
  writeText(dir / "ds_radtan.yaml", ds);
  const auto rig = readKalibrCamchain(dir / "ds_radtan.yaml");
  EXPECT_EQ(rig.message(),
            (dir / "ds_radtan.yaml").string() + ": ds camera takes distortion none, not radtan");
}

TEST(KalibrCameraModels, ShippedRigsLoadAndEveryPixelUnprojects) {
  for (const char* name :
       {"fisheye_equidistant_camchain.yaml", "double_sphere_camchain.yaml", "eucm_camchain.yaml"}) {
    SCOPED_TRACE(name);
    const auto rig =
        readKalibrCamchain(std::string(DSVIO_TEST_SOURCE_DIR) + "/config/rigs/" + name);
    ASSERT_TRUE(rig.isOk()) << rig.message();
    for (const CameraIntrinsics* K : {&rig->cam0, &rig->cam1}) {
      const CameraModel cam(*K);
      EXPECT_GT(cam.maxAngleFromAxis(), 95.0 * M_PI / 180.0);
      int beyond_90 = 0;
      for (int v = 0; v < K->height; v += 3) {
        for (int u = 0; u < K->width; u += 3) {
          const auto b = cam.unproject(Eigen::Vector2d(u, v));
          ASSERT_TRUE(b.has_value()) << u << " " << v;  // the simulator renders every pixel
          beyond_90 += b->z() < 0.0;
        }
      }
      EXPECT_GT(beyond_90, 0);  // the corners see behind the image plane
    }
  }
}

}  // namespace
}  // namespace dsvio::io
