// Plain data shared by every layer: IMU samples, images, stereo frames, poses, IMU noise.
// Images are a minimal 8-bit grayscale buffer so that core stays free of OpenCV; layers that use
// OpenCV wrap the buffer in a cv::Mat header without copying.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/time.hpp"

namespace dsvio {

// One IMU reading, in the IMU frame I.
struct ImuSample {
  TimeNs t_ns = 0;
  Eigen::Vector3d w_radps = Eigen::Vector3d::Zero();  // gyroscope ω_m [rad/s]
  Eigen::Vector3d a_mps2 = Eigen::Vector3d::Zero();   // accelerometer specific force a_m [m/s²]
};

// Row-major 8-bit grayscale image without padding.
struct ImageU8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height bytes

  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  std::uint8_t at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

struct StereoImages {
  TimeNs t_ns = 0;
  ImageU8 left;   // cam0
  ImageU8 right;  // cam1
};

// Pose of the IMU/body frame I in G (Hamilton, the boundary convention of core/rotation.hpp).
struct Pose {
  Eigen::Quaterniond q_ItoG = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
};

struct StampedPose {
  TimeNs t_ns = 0;
  Pose pose;
};

// A ground-truth row: EuRoC's 17-column form fills every field, pose-only forms just the pose.
struct GroundTruthState {
  TimeNs t_ns = 0;
  Pose pose;
  std::optional<Eigen::Vector3d> v_IinG;  // [m/s]
  std::optional<Eigen::Vector3d> b_g;     // gyro bias [rad/s]
  std::optional<Eigen::Vector3d> b_a;     // accel bias [m/s²]
};

// Kalibr's continuous-time IMU noise densities (discretized by whoever uses them).
struct ImuNoise {
  double gyro_noise_density = 1.6968e-04;  // [rad/s/√Hz]
  double gyro_random_walk = 1.9393e-05;    // [rad/s²/√Hz]
  double accel_noise_density = 2.0e-3;     // [m/s²/√Hz]
  double accel_random_walk = 3.0e-3;       // [m/s³/√Hz]
};

constexpr double kDefaultGravity_mps2 = 9.81;

}  // namespace dsvio
