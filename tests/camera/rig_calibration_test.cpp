#include "camera/rig_calibration.hpp"

#include <gtest/gtest.h>

#include "core/rotation.hpp"

namespace dsvio {
namespace {

StereoRigCalibration rig() {
  StereoRigCalibration r;
  for (CameraIntrinsics* K : {&r.cam0, &r.cam1}) {
    K->width = 752, K->height = 480, K->fx = K->fy = 458, K->cx = 376, K->cy = 240;
  }
  r.T_C1toI.translation() = Eigen::Vector3d(0.11, 0, 0);
  return r;
}

TEST(RigCalibration, StereoExtrinsicIsDerivedFromBothCameras) {
  StereoRigCalibration r = rig();
  r.T_C0toI.linear() = expSO3(Eigen::Vector3d(0.01, -0.02, 1.57));
  r.T_C0toI.translation() = Eigen::Vector3d(-0.02, -0.06, 0.01);
  r.T_C1toI.linear() = expSO3(Eigen::Vector3d(0.012, -0.018, 1.571));
  r.T_C1toI.translation() = Eigen::Vector3d(-0.02, 0.045, 0.008);
  const Eigen::Vector3d p_C0(0.3, -0.1, 2.0);
  const Eigen::Vector3d p_C1 = r.T_C0toC1() * p_C0;
  EXPECT_LT((r.T_C1toI * p_C1 - r.T_C0toI * p_C0).norm(), 1e-12);
  EXPECT_TRUE(validate(r, "camchain.yaml").isOk());
}

TEST(RigCalibration, RejectsInconsistentRigs) {
  StereoRigCalibration r = rig();
  r.T_C1toI = r.T_C0toI;  // zero baseline
  EXPECT_NE(validate(r, "camchain.yaml").message().find("baseline"), std::string::npos);
  r = rig();
  r.T_C0toI.linear()(0, 1) = 0.1;  // not a rotation
  EXPECT_NE(validate(r, "camchain.yaml").message().find("orthonormal"), std::string::npos);
  r = rig();
  r.cam1.width = 640;
  EXPECT_NE(validate(r, "camchain.yaml").message().find("resolutions"), std::string::npos);
  r = rig();
  r.imu_noise.gyro_noise_density = 0;
  EXPECT_FALSE(validate(r, "imu.yaml").isOk());
}

}  // namespace
}  // namespace dsvio
