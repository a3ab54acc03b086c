// A ROS 2 bag as dsvio reads it: a rosbag2 folder (metadata.yaml and its .mcap or .db3 files), or
// a bare .mcap or .db3 file. open() scans every message once and keeps, per topic, its type, count
// and receive-time span; for sensor_msgs/msg/Image and CompressedImage topics the head of every
// image (header stamp, size, encoding, where the bytes are), for sensor_msgs/msg/Imu topics every
// sample. Pixels stay in the files: read() fetches one message's bytes again (ros2bag/mcap_reader,
// ros2bag/db3_reader). chooseTopics() picks the stereo and IMU topics a run reads.
//
// Messages must be CDR. A message that does not decode marks its topic with a problem (the first
// one, naming file and stamp) instead of failing the open, so that a bad topic nobody reads does
// not stop a run. Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "ros2bag/ros2_messages.hpp"

namespace dsvio::ros2 {

struct Ros2MessageRef {
  std::uint32_t file = 0;   // index into the bag's storage files
  std::uint32_t chunk = 0;  // MCAP: the chunk (or none), as McapMessageRef
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
  std::int64_t row_id = 0;  // db3
};

struct Ros2ImageEntry {
  ImageHead head;
  Ros2MessageRef ref;
};

struct Ros2Topic {
  std::string name;
  std::string type;  // e.g. "sensor_msgs/msg/Imu"
  std::size_t messages = 0;
  TimeNs first_ns = 0;  // receive (log) time of the first and last message
  TimeNs last_ns = 0;
  std::vector<Ros2ImageEntry> images;  // image topics, in storage order
  std::vector<ImuSample> imu;          // Imu topics, in storage order
  std::string problem;                 // the first message that did not decode; empty: none

  bool isImage() const { return type == kImageType || type == kCompressedImageType; }
  bool isImu() const { return type == kImuType; }
};

class Ros2Bag {
 public:
  static Expected<std::unique_ptr<Ros2Bag>> open(const std::filesystem::path& path);
  // Whether `path` is one open() takes (a folder, an .mcap or a .db3 file) rather than a ROS1 bag.
  static bool isRos2Path(const std::filesystem::path& path);
  ~Ros2Bag();
  Ros2Bag(const Ros2Bag&) = delete;
  Ros2Bag& operator=(const Ros2Bag&) = delete;

  const std::filesystem::path& path() const;
  const std::string& storage() const;  // "mcap" or "sqlite3"
  const std::vector<std::filesystem::path>& files() const;
  std::uintmax_t fileBytes() const;
  const std::vector<Ros2Topic>& topics() const;  // sorted by name
  const Ros2Topic* find(const std::string& name) const;
  // "/cam0 (sensor_msgs/msg/Image, 100), /imu (sensor_msgs/msg/Imu, 2000)", or "no topics".
  std::string describeTopics() const;
  // "FILE: topic NAME", for errors about one topic.
  std::string where(const std::string& topic) const;

  Expected<std::vector<std::uint8_t>> read(const Ros2MessageRef& ref) const;

 private:
  struct Impl;
  explicit Ros2Bag(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct Ros2Topics {
  std::string cam0, cam1, imu;  // empty: choose
  // A gyroscope and an accelerometer on two Imu topics (ros2bag/imu_merge.hpp), instead of `imu`:
  // both set or both empty.
  std::string gyro, accel;

  bool splitImu() const { return !gyro.empty() || !accel.empty(); }
};

// The topics a run reads: those given, and for the empty ones the bag's only choice: exactly two
// image topics (cam0 the one whose name says left/cam0/infra1, else the first by name) and exactly
// one Imu topic, or exactly two whose names say gyro and accel (taken as gyro + accel). An
// ambiguous or missing topic is an error listing what the bag has; so is --imu-topic with
// --gyro-topic/--accel-topic, or only one of these two.
Expected<Ros2Topics> chooseTopics(const Ros2Bag& bag, const Ros2Topics& requested);

}  // namespace dsvio::ros2
