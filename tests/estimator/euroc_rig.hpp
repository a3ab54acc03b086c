// EuRoC's stereo extrinsics (mav0/cam*/sensor.yaml, T_BS with the body frame = IMU frame) and
// camera geometry for visibility, for the synthetic estimator tests.
#pragma once

#include <Eigen/Geometry>

#include "camera/camera_intrinsics.hpp"

namespace dsvio::estimator::test {

inline Eigen::Isometry3d isometryFromRowMajor(const double (&m)[12]) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = m[4 * r + c];
    T.translation()(r) = m[4 * r + 3];
  }
  // The YAML matrices are rounded: re-orthonormalize the rotation.
  Eigen::Quaterniond q(T.linear());
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

inline Eigen::Isometry3d eurocT_C0toI() {
  static constexpr double m[12] = {0.0148655429818,  -0.999880929698, 0.00414029679422,
                                   -0.0216401454975, 0.999557249008,  0.0149672133247,
                                   0.025715529948,   -0.064676986768, -0.0257744366974,
                                   0.00375618835797, 0.999660727178,  0.00981073058949};
  return isometryFromRowMajor(m);
}

inline Eigen::Isometry3d eurocT_C1toI() {
  static constexpr double m[12] = {0.0125552670891,  -0.999755099723, 0.0182237714554,
                                   -0.0198435579556, 0.999598781151,  0.0130119051815,
                                   0.0251588363115,  0.0453689425024, -0.0253898008918,
                                   0.0179005838253,  0.999517347078,  0.00786212447038};
  return isometryFromRowMajor(m);
}

inline Eigen::Isometry3d eurocT_C0toC1() { return eurocT_C1toI().inverse() * eurocT_C0toI(); }

// EuRoC's cam0 lens (mav0/cam0/sensor.yaml): pinhole with radtan distortion.
inline CameraIntrinsics eurocCam0() {
  CameraIntrinsics K;
  K.width = 752;
  K.height = 480;
  K.fx = 458.654;
  K.fy = 457.296;
  K.cx = 367.215;
  K.cy = 248.375;
  K.distortion = DistortionModel::kRadtan;
  K.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  return K;
}

inline constexpr double kEurocFocalPx = 458.0;
inline constexpr int kEurocWidth = 752;
inline constexpr int kEurocHeight = 480;

}  // namespace dsvio::estimator::test
