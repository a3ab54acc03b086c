#include "rosbag/bag_writer.hpp"

#include <rosbag/bag.h>

#include <system_error>

#include "rosbag/bag_messages.hpp"

namespace dsvio::bag {

Expected<BagWriteSummary> writeBag(const io::StereoSequence& sequence,
                                   const std::filesystem::path& file,
                                   const BagWriteOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(file, ec) && !options.overwrite) {
    return makeError(file.string(), "exists (pass overwrite to replace it)");
  }
  // ROS1 time is unsigned: a negative stamp has no bag representation.
  if ((!sequence.imu().empty() && sequence.imu().front().t_ns < 0) ||
      (sequence.size() > 0 && sequence.frameTime(0) < 0)) {
    return makeError(sequence.sourceName(), "negative stamps cannot be written to a ROS1 bag");
  }
  const fs::path partial = file.string() + ".partial";
  fs::remove(partial, ec);
  BagWriteSummary summary;
  const std::vector<ImuSample>& imu = sequence.imu();
  try {
    rosbag::Bag bag;
    bag.open(partial.string(), rosbag::bagmode::Write);
    bag.setCompression(options.lz4 ? rosbag::compression::LZ4 : rosbag::compression::Uncompressed);
    std::size_t next_imu = 0;
    const auto writeImuUpTo = [&](TimeNs t_ns, bool inclusive) {
      while (next_imu < imu.size() &&
             (imu[next_imu].t_ns < t_ns || (inclusive && imu[next_imu].t_ns == t_ns))) {
        const sensor_msgs::Imu msg = imuToMsg(imu[next_imu], "imu0");
        bag.write(options.topics.imu, msg.header.stamp, msg);
        ++next_imu;
      }
    };
    for (std::size_t k = 0; k < sequence.size(); ++k) {
      auto images = sequence.loadStereo(k);
      if (!images) {
        bag.close();
        fs::remove(partial, ec);
        return images.error();
      }
      writeImuUpTo(images->t_ns, true);
      const sensor_msgs::Image left = imageToMsg(images->left, images->t_ns, "cam0");
      bag.write(options.topics.cam0, left.header.stamp, left);
      const sensor_msgs::Image right = imageToMsg(images->right, images->t_ns, "cam1");
      bag.write(options.topics.cam1, right.header.stamp, right);
      ++summary.frames;
      if (options.progress) options.progress(k + 1, sequence.size());
    }
    writeImuUpTo(imu.empty() ? 0 : imu.back().t_ns, true);  // IMU after the last frame
    summary.imu_samples = next_imu;
    bag.close();
  } catch (const std::exception& e) {
    fs::remove(partial, ec);
    return makeError(partial.string(), std::string("cannot write the bag: ") + e.what());
  }
  fs::rename(partial, file, ec);
  if (ec)
    return makeError(file.string(), "cannot rename " + partial.string() + ": " + ec.message());
  return summary;
}

}  // namespace dsvio::bag
