// Test helper: exact images of a textured plane seen by a calibrated stereo rig, and the true
// projections of its points. Each pixel's ray is intersected with the plane and the (band-limited)
// texture sampled bicubically there, so the rendered geometry, distortion included, is exactly the
// camera model's and tracked points can be compared with true projections to sub-pixel level.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <vector>

#include "camera/camera_model.hpp"
#include "camera/rig_calibration.hpp"
#include "core/rotation.hpp"
#include "core/types.hpp"

namespace dsvio::test {

// EuRoC-like rig: 752x480, f = 458 px, 11 cm baseline along x, cameras looking along the body's
// +x axis (so that body and camera frames differ), optionally with EuRoC's radtan distortion.
inline StereoRigCalibration syntheticRig(bool distorted = false) {
  StereoRigCalibration rig;
  CameraIntrinsics K;
  K.width = 752;
  K.height = 480;
  K.fx = 458.0;
  K.fy = 457.0;
  K.cx = 367.0;
  K.cy = 248.0;
  if (distorted) {
    K.distortion = DistortionModel::kRadtan;
    K.coeffs = {-0.28, 0.074, 0.0002, 0.00002};
  }
  rig.cam0 = K;
  rig.cam1 = K;
  rig.cam1.cx = 378.0;
  rig.cam1.cy = 255.0;
  Eigen::Matrix3d R_CtoI;  // camera z -> body x, camera x -> body -y, camera y -> body -z
  R_CtoI << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  rig.T_C0toI.linear() = R_CtoI;
  rig.T_C0toI.translation() = Eigen::Vector3d(0.02, 0.05, 0.0);
  rig.T_C1toI.linear() = R_CtoI * expSO3(Eigen::Vector3d(0.002, -0.003, 0.001));
  rig.T_C1toI.translation() =
      rig.T_C0toI.translation() + R_CtoI * Eigen::Vector3d(0.11, 0.001, 0.0);
  return rig;
}

// Smooth random texture with structure at several scales, values in about [20, 235].
inline cv::Mat makeTexture(int size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  cv::Mat acc(size, size, CV_32F, cv::Scalar(0));
  for (int octave = 0; octave < 4; ++octave) {
    const int cells = std::max(2, size >> (5 - octave));
    cv::Mat coarse(cells, cells, CV_32F);
    for (int y = 0; y < cells; ++y) {
      for (int x = 0; x < cells; ++x) {
        coarse.at<float>(y, x) = static_cast<float>(rng() % 1000) / 1000.0f - 0.5f;
      }
    }
    cv::Mat up;
    cv::resize(coarse, up, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
    acc += up * (1.0f / static_cast<float>(1 << (3 - octave)) + 0.5f);
  }
  cv::GaussianBlur(acc, acc, cv::Size(0, 0), 1.2);
  double lo = 0, hi = 0;
  cv::minMaxLoc(acc, &lo, &hi);
  acc = (acc - lo) * (215.0 / (hi - lo)) + 20.0;
  return acc;  // CV_32F
}

// The plane {X : n·X = d} in the world frame W, texture axes e1, e2 in the plane, origin o, and
// texel size texel_m.
struct TexturedPlane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  double d = 4.0;
  Eigen::Vector3d o = Eigen::Vector3d(4.0, 0.0, 0.0);
  Eigen::Vector3d e1 = -Eigen::Vector3d::UnitY();
  Eigen::Vector3d e2 = -Eigen::Vector3d::UnitZ();
  double texel_m = 0.008;
  cv::Mat texture;  // CV_32F, texel (0,0) at o - half the texture size
};

// Camera pose in the world for a body pose (p_C = T_WtoC p_W).
inline Eigen::Isometry3d cameraToWorld(const Pose& body, const Eigen::Isometry3d& T_CtoI) {
  Eigen::Isometry3d T_ItoW = Eigen::Isometry3d::Identity();
  T_ItoW.linear() = body.q_ItoG.toRotationMatrix();
  T_ItoW.translation() = body.p_IinG;
  return T_ItoW * T_CtoI;
}

inline std::optional<Eigen::Vector3d> intersect(const TexturedPlane& plane,
                                                const Eigen::Vector3d& c,
                                                const Eigen::Vector3d& r) {
  const double nr = plane.n.dot(r);
  if (std::abs(nr) < 1e-9) return std::nullopt;
  const double lambda = (plane.d - plane.n.dot(c)) / nr;
  if (lambda <= 0) return std::nullopt;
  return c + lambda * r;
}

// Image of the plane seen by `camera` at T_CtoW, times `gain`, rounded and clipped to 8 bit.
inline ImageU8 renderPlane(const TexturedPlane& plane, const CameraModel& camera,
                           const Eigen::Isometry3d& T_CtoW, double gain = 1.0) {
  const auto& K = camera.intrinsics();
  cv::Mat map_x(K.height, K.width, CV_32F), map_y(K.height, K.width, CV_32F);
  const double half = 0.5 * plane.texture.cols;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const auto xy = camera.pixelToNormalized(Eigen::Vector2d(u, v));
      float mx = -1e6f, my = -1e6f;
      if (xy) {
        const auto X = intersect(plane, T_CtoW.translation(), T_CtoW.linear() * xy->homogeneous());
        if (X) {
          mx = static_cast<float>((*X - plane.o).dot(plane.e1) / plane.texel_m + half);
          my = static_cast<float>((*X - plane.o).dot(plane.e2) / plane.texel_m + half);
        }
      }
      map_x.at<float>(v, u) = mx;
      map_y.at<float>(v, u) = my;
    }
  }
  cv::Mat img;
  cv::remap(plane.texture, img, map_x, map_y, cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat out;
  img.convertTo(out, CV_8U, gain);
  ImageU8 image;
  image.width = K.width;
  image.height = K.height;
  image.pixels.assign(out.datastart, out.dataend);
  return image;
}

// Normalized coordinates in the camera at T_CtoW of the plane point seen at xy by the camera at
// T_CtoW_ref (nullopt when it misses the plane or falls behind).
inline std::optional<Eigen::Vector2d> transferThroughPlane(const TexturedPlane& plane,
                                                           const Eigen::Isometry3d& T_CtoW_ref,
                                                           const Eigen::Vector2d& xy,
                                                           const Eigen::Isometry3d& T_CtoW) {
  const auto X = intersect(plane, T_CtoW_ref.translation(), T_CtoW_ref.linear() * xy.homogeneous());
  if (!X) return std::nullopt;
  const Eigen::Vector3d p = T_CtoW.inverse() * *X;
  if (p.z() <= 1e-6) return std::nullopt;
  return p.hnormalized();
}

// Gyro samples (body rate in I, 200 Hz) of a body rotating at the constant rate w_IinI.
inline std::vector<ImuSample> constantRateImu(TimeNs t0_ns, TimeNs t1_ns,
                                              const Eigen::Vector3d& w) {
  std::vector<ImuSample> out;
  for (TimeNs t = t0_ns; t <= t1_ns; t += 5'000'000) {
    ImuSample s;
    s.t_ns = t;
    s.w_radps = w;
    s.a_mps2 = Eigen::Vector3d(0, 0, 9.81);
    out.push_back(s);
  }
  return out;
}

constexpr TimeNs kFramePeriodNs = 50'000'000;  // 20 Hz

// A stereo sequence of the plane 4 m ahead of the rig (cameras look along the body's +x axis),
// body moving with constant velocity v and body rate w from the origin.
struct PlaneSequence {
  StereoRigCalibration rig;
  TexturedPlane plane;
  std::vector<Pose> poses;
  std::vector<StereoImages> frames;
  Eigen::Vector3d w_IinI = Eigen::Vector3d::Zero();

  // Gyro samples since the previous frame (frame 0: the 50 ms before it).
  std::vector<ImuSample> imuFor(size_t k) const {
    const TimeNs t = static_cast<TimeNs>(k) * kFramePeriodNs;
    return constantRateImu(t - kFramePeriodNs + 5'000'000, t, w_IinI);
  }
  Eigen::Isometry3d T_C0toW(size_t k) const { return cameraToWorld(poses[k], rig.T_C0toI); }
  Eigen::Isometry3d T_C1toW(size_t k) const { return cameraToWorld(poses[k], rig.T_C1toI); }
};

inline PlaneSequence makePlaneSequence(int frames, const Eigen::Vector3d& v_mps,
                                       const Eigen::Vector3d& w_radps, bool distorted = false,
                                       double right_gain = 1.0) {
  PlaneSequence s;
  s.rig = syntheticRig(distorted);
  s.plane.texture = makeTexture(2048, 7);
  s.w_IinI = w_radps;
  const CameraModel cam0(s.rig.cam0), cam1(s.rig.cam1);
  for (int k = 0; k < frames; ++k) {
    const double t = k * nsToSec(kFramePeriodNs);
    Pose pose;
    pose.q_ItoG = Eigen::Quaterniond(expSO3(w_radps * t));
    pose.p_IinG = v_mps * t;
    s.poses.push_back(pose);
    StereoImages img;
    img.t_ns = k * kFramePeriodNs;
    img.left = renderPlane(s.plane, cam0, cameraToWorld(pose, s.rig.T_C0toI));
    img.right = renderPlane(s.plane, cam1, cameraToWorld(pose, s.rig.T_C1toI), right_gain);
    s.frames.push_back(std::move(img));
  }
  return s;
}

}  // namespace dsvio::test
