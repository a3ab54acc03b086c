#include "rosbag/bag_sequence.hpp"

#include <ros/serialization.h>
#include <rosbag/view.h>

#include <utility>

#include "core/log.hpp"
#include "io/stereo_pairing.hpp"
#include "rosbag/bag_file.hpp"
#include "rosbag/bag_messages.hpp"

// The index pass deserializes only the head of each sensor_msgs/Image (header, size, encoding,
// step, data length), not its pixels: a message type of our own with Image's MD5 and a reader that
// stops before the pixel bytes.
namespace dsvio::bag::detail {
struct ImageHead {
  ros::Time stamp;
  std::uint32_t height = 0, width = 0, step = 0, data_bytes = 0;
  std::string encoding;
};
}  // namespace dsvio::bag::detail

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<dsvio::bag::detail::ImageHead> {
  static const char* value() { return MD5Sum<sensor_msgs::Image>::value(); }
  static const char* value(const dsvio::bag::detail::ImageHead&) { return value(); }
};
template <>
struct DataType<dsvio::bag::detail::ImageHead> {
  static const char* value() { return DataType<sensor_msgs::Image>::value(); }
  static const char* value(const dsvio::bag::detail::ImageHead&) { return value(); }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<dsvio::bag::detail::ImageHead> {
  template <typename Stream>
  static void read(Stream& stream, dsvio::bag::detail::ImageHead& m) {
    std::uint32_t seq = 0;
    std::string frame_id;
    std::uint8_t is_bigendian = 0;
    stream.next(seq);
    stream.next(m.stamp);
    stream.next(frame_id);
    stream.next(m.height);
    stream.next(m.width);
    stream.next(m.encoding);
    stream.next(is_bigendian);
    stream.next(m.step);
    stream.next(m.data_bytes);  // the length prefix of `data`; the pixels are not read
  }
};
}  // namespace serialization
}  // namespace ros

namespace dsvio::bag {
namespace {

constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kImuType = "sensor_msgs/Imu";

struct ImageEntry {
  TimeNs t_ns = 0;
  std::size_t message = 0;  // index into the topic's message list
};

std::string stampText(TimeNs t_ns) { return formatNsAsSeconds(t_ns) + " s"; }

}  // namespace

struct BagSequence::Impl {
  std::filesystem::path path;
  BagTopics topics;
  std::unique_ptr<rosbag::Bag> bag;
  // MessageInstance is a small handle (bag pointer + index entry); pixels stay in the file.
  std::vector<rosbag::MessageInstance> cam0_messages, cam1_messages;
  struct Frame {
    TimeNs t_ns;
    std::size_t left, right;  // into cam0_messages / cam1_messages; right kNoRight: absent
  };
  static constexpr std::size_t kNoRight = static_cast<std::size_t>(-1);
  std::vector<Frame> frames;
  std::vector<ImuSample> imu;
  std::vector<GroundTruthState> ground_truth;
  StereoRigCalibration calibration;
  std::string calibration_source;
  std::vector<std::string> warnings;

  std::string where(const std::string& topic) const { return path.string() + ": topic " + topic; }

  Status checkTopic(const std::vector<TopicSummary>& all, const std::string& topic,
                    const char* type) const {
    for (const TopicSummary& t : all) {
      if (t.topic != topic) continue;
      if (t.datatype != type) {
        return makeError(where(topic), "is " + t.datatype + ", expected " + type);
      }
      if (t.messages == 0) return makeError(where(topic), "has no messages");
      return Status::ok();
    }
    return makeError(path.string(),
                     "no topic " + topic + " (the bag has " + describeTopics(all) + ")");
  }

  // Heads of every image on `topic`: mono8, the calibration's size, increasing stamps.
  Expected<std::vector<ImageEntry>> indexImages(const std::string& topic, const CameraIntrinsics& K,
                                                std::vector<rosbag::MessageInstance>* messages) {
    std::vector<ImageEntry> entries;
    rosbag::View view(*bag, rosbag::TopicQuery(topic));
    messages->reserve(view.size());
    entries.reserve(view.size());
    for (const rosbag::MessageInstance& m : view) {
      auto head = m.instantiate<detail::ImageHead>();
      if (!head) return makeError(where(topic), "message is not a " + std::string(kImageType));
      const TimeNs t_ns = fromRosTime(head->stamp);
      const std::string problem =
          mono8Problem(head->encoding, head->width, head->height, head->step, head->data_bytes);
      if (!problem.empty())
        return makeError(where(topic), problem + " (at " + stampText(t_ns) + ")");
      if (static_cast<int>(head->width) != K.width || static_cast<int>(head->height) != K.height) {
        return makeError(where(topic),
                         "image at " + stampText(t_ns) + " is " + std::to_string(head->width) +
                             "x" + std::to_string(head->height) + " but the calibration says " +
                             std::to_string(K.width) + "x" + std::to_string(K.height));
      }
      if (!entries.empty() && t_ns <= entries.back().t_ns) {
        return makeError(where(topic), "header stamp " + stampText(t_ns) +
                                           " is not after the previous one (" +
                                           stampText(entries.back().t_ns) + ")");
      }
      entries.push_back({t_ns, messages->size()});
      messages->push_back(m);
    }
    return entries;
  }

  Status readImu() {
    rosbag::View view(*bag, rosbag::TopicQuery(topics.imu));
    imu.reserve(view.size());
    for (const rosbag::MessageInstance& m : view) {
      auto msg = m.instantiate<sensor_msgs::Imu>();
      if (!msg) return makeError(where(topics.imu), "message is not a " + std::string(kImuType));
      const ImuSample s = imuFromMsg(*msg);
      if (!imu.empty() && s.t_ns <= imu.back().t_ns) {
        return makeError(where(topics.imu), "header stamp " + stampText(s.t_ns) +
                                                " is not after the previous one (" +
                                                stampText(imu.back().t_ns) + ")");
      }
      imu.push_back(s);
    }
    return Status::ok();
  }

  void pair(const std::vector<ImageEntry>& left, const std::vector<ImageEntry>& right) {
    const auto stamps = [](const std::vector<ImageEntry>& entries) {
      std::vector<TimeNs> t_ns;
      t_ns.reserve(entries.size());
      for (const ImageEntry& e : entries) t_ns.push_back(e.t_ns);
      return t_ns;
    };
    const io::StereoPairing pairing = io::pairByStamp(stamps(left), stamps(right));
    for (const io::StereoPairing::Frame& f : pairing.frames) {
      const bool absent = f.right == io::StereoPairing::kAbsent;
      frames.push_back({f.t_ns, left[f.left].message, absent ? kNoRight : right[f.right].message});
    }
    if (!pairing.left_only.empty()) {
      warnings.push_back(io::unpairedImagesWarning(where(topics.cam0), pairing.left_only.size(),
                                                   left[pairing.left_only.front()].t_ns, "cam1",
                                                   "run on cam0 alone"));
    }
    if (!pairing.right_only.empty()) {
      warnings.push_back(io::unpairedImagesWarning(where(topics.cam1), pairing.right_only.size(),
                                                   right[pairing.right_only.front()].t_ns, "cam0",
                                                   "left out"));
    }
  }
};

BagSequence::BagSequence(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BagSequence::~BagSequence() = default;

Expected<std::unique_ptr<BagSequence>> BagSequence::open(const BagOpenOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->path = options.bag;
  impl->topics = options.topics;
  auto bag = openBagForReading(options.bag);
  if (!bag) return bag.error();
  impl->bag = std::move(*bag);
  if (options.calibration.camchain.empty()) {
    return makeError(options.bag.string(),
                     "a bag carries no calibration: pass a Kalibr camchain-imucam.yaml (--calib)");
  }
  // No ASL folder: the IMU noise comes from a Kalibr imu.yaml (given, or beside the camchain).
  auto calib = io::loadCalibration(std::filesystem::path(), options.calibration);
  if (!calib) return calib.error();
  impl->calibration = calib->rig;
  impl->calibration_source = calib->source;
  try {
    const std::vector<TopicSummary> all = listTopics(*impl->bag);
    DSVIO_RETURN_IF_ERROR(impl->checkTopic(all, impl->topics.cam0, kImageType));
    DSVIO_RETURN_IF_ERROR(impl->checkTopic(all, impl->topics.cam1, kImageType));
    DSVIO_RETURN_IF_ERROR(impl->checkTopic(all, impl->topics.imu, kImuType));
    auto left = impl->indexImages(impl->topics.cam0, impl->calibration.cam0, &impl->cam0_messages);
    if (!left) return left.error();
    auto right = impl->indexImages(impl->topics.cam1, impl->calibration.cam1, &impl->cam1_messages);
    if (!right) return right.error();
    impl->pair(*left, *right);
    DSVIO_RETURN_IF_ERROR(impl->readImu());
  } catch (const std::exception& e) {
    return makeError(options.bag.string(), std::string("corrupt ROS1 bag: ") + e.what());
  }
  if (impl->frames.empty()) {
    return makeError(options.bag.string(), impl->topics.cam0 + " and " + impl->topics.cam1 +
                                               " share no stamp: no stereo frames");
  }
  for (const std::string& w : impl->warnings) logger()->warn("{}", w);
  logger()->debug("opened {}: {} stereo frames, {} IMU samples", options.bag.string(),
                  impl->frames.size(), impl->imu.size());
  return std::unique_ptr<BagSequence>(new BagSequence(std::move(impl)));
}

Expected<StereoImages> BagSequence::loadStereo(std::size_t index) const {
  if (index >= impl_->frames.size()) {
    return makeError(impl_->path.string(), "stereo frame " + std::to_string(index) +
                                               " out of range (" +
                                               std::to_string(impl_->frames.size()) + " frames)");
  }
  const Impl::Frame& f = impl_->frames[index];
  StereoImages out;
  out.t_ns = f.t_ns;
  const rosbag::MessageInstance* messages[2] = {
      &impl_->cam0_messages[f.left],
      f.right == Impl::kNoRight ? nullptr : &impl_->cam1_messages[f.right]};
  const std::string* topics[2] = {&impl_->topics.cam0, &impl_->topics.cam1};
  ImageU8* dest[2] = {&out.left, &out.right};
  for (int k = 0; k < 2; ++k) {
    if (messages[k] == nullptr) break;  // cam1 absent
    auto image = [&]() -> Expected<ImageU8> {
      boost::shared_ptr<sensor_msgs::Image> msg;
      try {
        msg = messages[k]->instantiate<sensor_msgs::Image>();
      } catch (const std::exception& e) {
        return makeError(impl_->where(*topics[k]),
                         "cannot read the image at " + stampText(f.t_ns) + ": " + e.what());
      }
      if (!msg) return makeError(impl_->where(*topics[k]), "message is not a sensor_msgs/Image");
      return imageFromMsg(std::move(*msg), impl_->where(*topics[k]));
    }();
    if (!image) {
      if (k == 0) return image.error();
      // An unreadable right image: the frame goes on with cam1 absent.
      logger()->warn("{}: cam1 taken as absent", image.message());
      break;
    }
    *dest[k] = std::move(*image);
  }
  return out;
}

std::string BagSequence::sourceName() const { return impl_->path.string(); }
const StereoRigCalibration& BagSequence::calibration() const { return impl_->calibration; }
const std::string& BagSequence::calibrationSource() const { return impl_->calibration_source; }
std::size_t BagSequence::size() const { return impl_->frames.size(); }
TimeNs BagSequence::frameTime(std::size_t index) const { return impl_->frames[index].t_ns; }
const std::vector<ImuSample>& BagSequence::imu() const { return impl_->imu; }
const std::vector<GroundTruthState>& BagSequence::groundTruth() const {
  return impl_->ground_truth;
}
const BagTopics& BagSequence::topics() const { return impl_->topics; }
std::size_t BagSequence::cam0Count() const { return impl_->cam0_messages.size(); }
std::size_t BagSequence::cam1Count() const { return impl_->cam1_messages.size(); }
const std::vector<std::string>& BagSequence::warnings() const { return impl_->warnings; }

}  // namespace dsvio::bag
