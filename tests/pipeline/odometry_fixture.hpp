// Fixtures of the pipeline::Odometry tests: blank images (no features, so the estimator only
// propagates) and the IMU of a known motion (constant velocity, fixed tilt) with its ground truth.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "pipeline/odometry.hpp"
#include "sim/simulate.hpp"

namespace dsvio::pipeline::odometry_fixture {

inline constexpr TimeNs kT0 = 1'000'000'000'000;  // 1000 s
inline constexpr TimeNs kImuDt = 5'000'000;
inline constexpr TimeNs kFrameDt = 50'000'000;

inline StereoRigCalibration smallRig() { return sim::scaledRig(sim::eurocDefaultRig(), 0.25); }

// Constant velocity with a fixed tilted orientation; the IMU reads gravity plus the biases.
struct Motion {
  Eigen::Quaterniond q_ItoG =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0.5).normalized()));
  Eigen::Vector3d p0 = Eigen::Vector3d(1, -2, 0.5);
  Eigen::Vector3d v = Eigen::Vector3d(0.4, -0.2, 0.1);
  Eigen::Vector3d b_g = Eigen::Vector3d(0.01, -0.02, 0.005);
  Eigen::Vector3d b_a = Eigen::Vector3d(0.05, 0.02, -0.03);

  Eigen::Vector3d position(TimeNs t) const { return p0 + v * nsToSec(t - kT0); }
  ImuSample imu(TimeNs t) const {
    ImuSample s;
    s.t_ns = t;
    s.w_radps = b_g;
    s.a_mps2 = q_ItoG.conjugate() * Eigen::Vector3d(0, 0, kDefaultGravity_mps2) + b_a;
    return s;
  }
  std::vector<GroundTruthState> groundTruth(TimeNs t_end, bool with_velocity) const {
    std::vector<GroundTruthState> gt;
    for (TimeNs t = kT0 - 10 * kImuDt; t <= t_end; t += kImuDt) {
      GroundTruthState g;
      g.t_ns = t;
      g.pose.q_ItoG = q_ItoG;
      g.pose.p_IinG = position(t);
      if (with_velocity) {
        g.v_IinG = v;
        g.b_g = b_g;
        g.b_a = b_a;
      }
      gt.push_back(g);
    }
    return gt;
  }
};

inline StereoImages blankFrame(const StereoRigCalibration& rig, TimeNs t_cam) {
  StereoImages f;
  f.t_ns = t_cam;
  for (ImageU8* im : {&f.left, &f.right}) {
    im->width = rig.cam0.width;
    im->height = rig.cam0.height;
    im->pixels.assign(static_cast<size_t>(im->width) * im->height, 128);
  }
  return f;
}

inline OdometryConfig groundTruthConfig() {
  OdometryConfig c;
  c.init = InitMode::kGroundTruth;
  c.health.max_frames_without_update = 0;  // blank images never give updates
  c.health.max_position_std_m = 100.0;
  return c;
}

inline Odometry makeOdometry(const OdometryConfig& config, const Motion& m, TimeNs t_end) {
  auto odo = Odometry::create(smallRig(), config, m.groundTruth(t_end, true));
  EXPECT_TRUE(odo.isOk()) << odo.message();
  return std::move(*odo);
}

}  // namespace dsvio::pipeline::odometry_fixture
