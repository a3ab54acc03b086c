#include "bag_input.hpp"

#ifdef DSVIO_HAVE_ROSBAG
#include "rosbag/bag_sequence.hpp"
#endif

namespace dsvio::app {

Expected<std::unique_ptr<io::StereoSequence>> openBagSequence(const BagInputOptions& options) {
#ifdef DSVIO_HAVE_ROSBAG
  bag::BagOpenOptions open;
  open.bag = options.bag;
  open.topics.cam0 = options.cam0_topic;
  open.topics.cam1 = options.cam1_topic;
  open.topics.imu = options.imu_topic;
  open.calibration.camchain = options.camchain;
  open.calibration.imu_yaml = options.imu_yaml;
  auto sequence = bag::BagSequence::open(open);
  if (!sequence) return sequence.error();
  return std::unique_ptr<io::StereoSequence>(std::move(*sequence));
#else
  return makeError(options.bag.string(),
                   "this dsvio was built without ROS bag support (librosbag-storage-dev)");
#endif
}

}  // namespace dsvio::app
