// A stereo-inertial sequence read from a ROS1 bag (EuRoC's own bags, or `dsvio sim --bag`),
// without a ROS master: the same io::StereoSequence the ASL reader gives, so `dsvio run --bag` and
// `dsvio run --dataset` feed the odometry identically.
//
// open() checks the three topics (sensor_msgs/Image, sensor_msgs/Image, sensor_msgs/Imu), reads
// every IMU message and, for the images, only each message's header, size and encoding (mono8 and
// the calibration's resolution are required, so bad input fails before the first frame). Left and
// right are paired by identical header stamps, as the ASL reader pairs by identical file stamps; a
// left image without its right one, or with an unreadable one, is a frame with cam1 absent.
// Pixels are read lazily by loadStereo() through the bag's index: memory stays bounded by one
// stereo pair whatever the bag's length. Stamps are the messages' header stamps (not bag time).
//
// Bags carry no calibration: a Kalibr camchain-imucam.yaml (+ imu.yaml) is required. Ground truth
// is not read from bags (groundTruth() is empty).
//
// Not thread-safe (the bag's read buffers are shared): one thread per BagSequence.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "io/calibration_yaml.hpp"
#include "io/stereo_sequence.hpp"

namespace dsvio::bag {

struct BagTopics {
  std::string cam0 = "/cam0/image_raw";  // EuRoC's names
  std::string cam1 = "/cam1/image_raw";
  std::string imu = "/imu0";
};

struct BagOpenOptions {
  std::filesystem::path bag;
  BagTopics topics;
  io::CalibrationFiles calibration;  // camchain required; imu_yaml empty: look beside it
};

class BagSequence : public io::StereoSequence {
 public:
  static Expected<std::unique_ptr<BagSequence>> open(const BagOpenOptions& options);
  ~BagSequence() override;
  BagSequence(const BagSequence&) = delete;
  BagSequence& operator=(const BagSequence&) = delete;

  std::string sourceName() const override;
  const StereoRigCalibration& calibration() const override;
  const std::string& calibrationSource() const override;
  std::size_t size() const override;
  TimeNs frameTime(std::size_t index) const override;
  Expected<StereoImages> loadStereo(std::size_t index) const override;
  const std::vector<ImuSample>& imu() const override;
  const std::vector<GroundTruthState>& groundTruth() const override;

  const BagTopics& topics() const;
  std::size_t cam0Count() const;  // messages on the cam0 topic
  std::size_t cam1Count() const;
  // Problems that do not stop a run (images in only one camera), one line each.
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  explicit BagSequence(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dsvio::bag
