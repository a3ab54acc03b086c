#include "bag_input.hpp"

namespace dsvio::app {

Expected<std::unique_ptr<io::StereoSequence>> openBagSequence(const BagInputOptions& options) {
  return makeError(options.bag.string(),
                   "this dsvio was built without ROS bag support (librosbag-storage-dev)");
}

}  // namespace dsvio::app
