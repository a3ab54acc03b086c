#include <gtest/gtest.h>

#include <functional>

#include "core/rotation.hpp"
#include "frontend/gyro_prediction.hpp"

namespace dsvio::frontend {
namespace {

std::vector<ImuSample> samples(TimeNs t0, TimeNs t1, TimeNs step,
                               const std::function<Eigen::Vector3d(double)>& w_of_t) {
  std::vector<ImuSample> out;
  for (TimeNs t = t0; t <= t1; t += step) {
    ImuSample s;
    s.t_ns = t;
    s.w_radps = w_of_t(nsToSec(t));
    out.push_back(s);
  }
  return out;
}

TEST(GyroPrediction, ConstantRateIntegratesToExp) {
  const Eigen::Vector3d w(0.3, -1.2, 0.7);
  const auto imu = samples(0, 100'000'000, 5'000'000, [&](double) { return w; });
  // Interval not aligned with the samples, and a bias subtracted.
  const Eigen::Vector3d b(0.01, 0.02, -0.03);
  const Eigen::Matrix3d R = integrateGyro(imu, 12'000'000, 63'000'000, b);
  EXPECT_LT(logSO3(R.transpose() * expSO3((w - b) * 0.051)).norm(), 1e-12);
  EXPECT_TRUE(integrateGyro({}, 0, 1000).isIdentity());
}

TEST(GyroPrediction, LinearRateAboutAFixedAxisIsExact) {
  // Rotation about one axis commutes: the angle is the integral of the (piecewise-linear) rate.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2).normalized();
  const auto imu =
      samples(0, 100'000'000, 5'000'000, [&](double t) { return axis * (1.0 + 20.0 * t); });
  const Eigen::Matrix3d R = integrateGyro(imu, 0, 50'000'000);
  const double angle = 1.0 * 0.05 + 10.0 * 0.05 * 0.05;
  EXPECT_LT(logSO3(R.transpose() * expSO3(axis * angle)).norm(), 1e-12);
}

TEST(GyroPrediction, PredictedPixelIsTheProjectionOfAFarPointAfterRotation) {
  CameraIntrinsics K;
  K.width = 752;
  K.height = 480;
  K.fx = 458;
  K.fy = 457;
  K.cx = 367;
  K.cy = 248;
  K.distortion = DistortionModel::kRadtan;
  K.coeffs = {-0.28, 0.074, 0.0002, 0.00002};
  const CameraModel cam(K);
  Eigen::Matrix3d R_CtoI;
  R_CtoI << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d R_IcurToIprev = expSO3(Eigen::Vector3d(0.02, 0.05, -0.08));
  const Eigen::Matrix3d R_C = cameraRotation(R_IcurToIprev, R_CtoI);
  // Truth: a point 1 km away, expressed in the current camera through the body rotation.
  const Eigen::Vector3d p_Cprev = Eigen::Vector3d(0.2, -0.1, 1.0) * 1000.0;
  const Eigen::Vector3d p_Iprev = R_CtoI * p_Cprev;
  const Eigen::Vector3d p_Icur = R_IcurToIprev.transpose() * p_Iprev;
  const Eigen::Vector2d truth = *cam.project(R_CtoI.transpose() * p_Icur);
  const auto predicted =
      predictPixel(cam, R_C, Eigen::Vector3d(p_Cprev.hnormalized().homogeneous()));
  ASSERT_TRUE(predicted);
  EXPECT_LT((*predicted - truth).norm(), 1e-6);
  // A point rotated behind the camera has no prediction.
  EXPECT_FALSE(predictPixel(cam, expSO3(Eigen::Vector3d(0, 3.0, 0)), Eigen::Vector3d(0, 0, 1)));
}

}  // namespace
}  // namespace dsvio::frontend
