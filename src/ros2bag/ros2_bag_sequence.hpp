// A stereo-inertial sequence read from a ROS 2 bag (ros2bag/ros2_bag.hpp: a rosbag2 folder, an
// .mcap or a .db3), without ROS: the same io::StereoSequence the ASL reader gives, so
// `dsvio run --bag` feeds the odometry as `dsvio run --dataset` does.
//
// open() picks the topics (given, or the bag's only choice), checks them (types, raw images in a
// readable encoding at the calibration's resolution, stamps increasing) and pairs left and right
// images by identical header stamps; a left image without its right one is a frame with cam1
// absent (run on cam0 alone), as is one whose right image cannot be read. A gyroscope and an
// accelerometer on two topics are merged onto the gyroscope's stamps (ros2bag/imu_merge.hpp).
// Pixels are read lazily by loadStereo(): memory stays bounded by the index and one stereo pair
// (plus the MCAP chunk last read). Stamps are header stamps.
//
// Bags carry no calibration: a Kalibr camchain-imucam.yaml (+ imu.yaml) is required. Ground truth
// is not read from bags. Not thread-safe.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "io/calibration_yaml.hpp"
#include "io/stereo_sequence.hpp"
#include "ros2bag/ros2_bag.hpp"

namespace dsvio::ros2 {

struct Ros2OpenOptions {
  std::filesystem::path bag;
  Ros2Topics topics;                 // empty names: chosen by chooseTopics()
  io::CalibrationFiles calibration;  // camchain required; imu_yaml empty: look beside it
};

// "/imu0", or "/camera/gyro/sample + /camera/accel/sample" for a split IMU.
std::string imuSource(const Ros2Topics& topics);

class Ros2BagSequence : public io::StereoSequence {
 public:
  static Expected<std::unique_ptr<Ros2BagSequence>> open(const Ros2OpenOptions& options);
  // The same on a bag already opened (`dsvio info` lists its topics first).
  static Expected<std::unique_ptr<Ros2BagSequence>> open(std::shared_ptr<const Ros2Bag> bag,
                                                         const Ros2OpenOptions& options);
  ~Ros2BagSequence() override;
  Ros2BagSequence(const Ros2BagSequence&) = delete;
  Ros2BagSequence& operator=(const Ros2BagSequence&) = delete;

  std::string sourceName() const override;
  const StereoRigCalibration& calibration() const override;
  const std::string& calibrationSource() const override;
  std::size_t size() const override;
  TimeNs frameTime(std::size_t index) const override;
  Expected<StereoImages> loadStereo(std::size_t index) const override;
  const std::vector<ImuSample>& imu() const override;
  const std::vector<GroundTruthState>& groundTruth() const override;

  const Ros2Topics& topics() const;  // as chosen
  std::size_t cam0Count() const;
  std::size_t cam1Count() const;
  // Problems that do not stop a run (images in only one camera), one line each.
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  explicit Ros2BagSequence(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dsvio::ros2
