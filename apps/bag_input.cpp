#include "bag_input.hpp"

#include "ros2bag/ros2_bag_sequence.hpp"
#ifdef DSVIO_HAVE_ROSBAG
#include "rosbag/bag_sequence.hpp"
#endif

namespace dsvio::app {

bool isRos2Bag(const std::filesystem::path& bag) { return ros2::Ros2Bag::isRos2Path(bag); }

Expected<std::unique_ptr<io::StereoSequence>> openBagSequence(const BagInputOptions& options) {
  if (isRos2Bag(options.bag)) {
    ros2::Ros2OpenOptions open;
    open.bag = options.bag;
    open.topics = {options.cam0_topic, options.cam1_topic, options.imu_topic, options.gyro_topic,
                   options.accel_topic};
    open.calibration.camchain = options.camchain;
    open.calibration.imu_yaml = options.imu_yaml;
    auto sequence = ros2::Ros2BagSequence::open(open);
    if (!sequence) return sequence.error();
    return std::unique_ptr<io::StereoSequence>(std::move(*sequence));
  }
  if (!options.gyro_topic.empty() || !options.accel_topic.empty()) {
    return makeError(options.bag.string(),
                     "--gyro-topic and --accel-topic are for ROS 2 bags; a ROS1 bag takes "
                     "--imu-topic");
  }
#ifdef DSVIO_HAVE_ROSBAG
  bag::BagOpenOptions open;
  open.bag = options.bag;
  if (!options.cam0_topic.empty()) open.topics.cam0 = options.cam0_topic;
  if (!options.cam1_topic.empty()) open.topics.cam1 = options.cam1_topic;
  if (!options.imu_topic.empty()) open.topics.imu = options.imu_topic;
  open.calibration.camchain = options.camchain;
  open.calibration.imu_yaml = options.imu_yaml;
  auto sequence = bag::BagSequence::open(open);
  if (!sequence) return sequence.error();
  return std::unique_ptr<io::StereoSequence>(std::move(*sequence));
#else
  return makeError(options.bag.string(),
                   "this dsvio was built without ROS1 bag support (librosbag-storage-dev); ROS 2 "
                   "bags (a folder, .mcap or .db3) are read without it");
#endif
}

}  // namespace dsvio::app
