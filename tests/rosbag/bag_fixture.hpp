// Small synthetic stereo-inertial sequences and hand-made bags for the rosbag layer's tests: a
// 64x48 rig with a Kalibr calibration on disk, an in-memory io::StereoSequence with
// pixel patterns that differ per frame and camera, and raw rosbag writes for malformed input.
#pragma once

#include <rosbag/bag.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/test_data.hpp"
#include "io/calibration_yaml.hpp"
#include "io/stereo_sequence.hpp"
#include "rosbag/bag_messages.hpp"

namespace dsvio::test {

inline StereoRigCalibration smallRig() {
  StereoRigCalibration rig;
  for (CameraIntrinsics* K : {&rig.cam0, &rig.cam1}) {
    K->width = 64;
    K->height = 48;
    K->fx = K->fy = 50.0;
    K->cx = 32.0;
    K->cy = 24.0;
  }
  rig.T_C0toI.translation() = Eigen::Vector3d(0.0, -0.05, 0.0);
  rig.T_C1toI.translation() = Eigen::Vector3d(0.0, 0.06, 0.0);
  return rig;
}

// camchain-imucam.yaml + imu.yaml of `rig` in `dir`; returns the camchain path.
inline std::filesystem::path writeCalibration(const std::filesystem::path& dir,
                                              const StereoRigCalibration& rig) {
  std::filesystem::create_directories(dir);
  const auto camchain = dir / "camchain-imucam.yaml";
  EXPECT_TRUE(io::writeKalibrCamchain(camchain, rig).isOk());
  EXPECT_TRUE(io::writeKalibrImu(dir / "imu.yaml", rig).isOk());
  return camchain;
}

inline ImageU8 patternImage(int width, int height, int seed) {
  ImageU8 img;
  img.width = width;
  img.height = height;
  img.pixels.resize(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      img.pixels[static_cast<size_t>(y) * width + x] =
          static_cast<std::uint8_t>((x * 7 + y * 13 + seed * 31) & 0xff);
    }
  }
  return img;
}

// Frames every 50 ms from t0, IMU every 5 ms (stamps with nanosecond digits, values with bits a
// text round trip would lose).
class MemorySequence : public io::StereoSequence {
 public:
  MemorySequence(const StereoRigCalibration& rig, std::size_t frames, TimeNs t0_ns) : rig_(rig) {
    for (std::size_t k = 0; k < frames; ++k) times_.push_back(t0_ns + 50'000'000 * TimeNs(k) + 7);
    for (std::size_t i = 0; i < frames * 10; ++i) {
      ImuSample s;
      s.t_ns = t0_ns + 5'000'000 * TimeNs(i) + 3;
      s.w_radps = Eigen::Vector3d(0.1, -0.2, 0.3) * (1.0 + 1e-13 * double(i)) / 3.0;
      s.a_mps2 = Eigen::Vector3d(0.01 * double(i), 0.2, 9.81) / 7.0;
      imu_.push_back(s);
    }
  }
  std::string sourceName() const override { return "memory"; }
  const StereoRigCalibration& calibration() const override { return rig_; }
  const std::string& calibrationSource() const override { return source_; }
  std::size_t size() const override { return times_.size(); }
  TimeNs frameTime(std::size_t k) const override { return times_[k]; }
  Expected<StereoImages> loadStereo(std::size_t k) const override {
    StereoImages s;
    s.t_ns = times_[k];
    s.left = patternImage(rig_.cam0.width, rig_.cam0.height, int(2 * k));
    s.right = patternImage(rig_.cam1.width, rig_.cam1.height, int(2 * k + 1));
    return s;
  }
  const std::vector<ImuSample>& imu() const override { return imu_; }
  const std::vector<GroundTruthState>& groundTruth() const override { return gt_; }

 private:
  StereoRigCalibration rig_;
  std::string source_ = "memory";
  std::vector<TimeNs> times_;
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthState> gt_;
};

inline sensor_msgs::Image rawImage(TimeNs t_ns, int width, int height, const std::string& encoding,
                                   int bytes_per_pixel = 1) {
  sensor_msgs::Image msg;
  msg.header.stamp = bag::toRosTime(t_ns);
  msg.width = static_cast<std::uint32_t>(width);
  msg.height = static_cast<std::uint32_t>(height);
  msg.encoding = encoding;
  msg.step = static_cast<std::uint32_t>(width * bytes_per_pixel);
  msg.data.assign(static_cast<size_t>(msg.step) * msg.height, 128);
  return msg;
}

}  // namespace dsvio::test
