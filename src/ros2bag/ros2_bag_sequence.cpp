#include "ros2bag/ros2_bag_sequence.hpp"

#include <utility>

#include "core/log.hpp"
#include "io/stereo_pairing.hpp"
#include "ros2bag/imu_merge.hpp"
#include "ros2bag/ros2_image.hpp"

namespace dsvio::ros2 {
namespace {

std::string stampText(TimeNs t_ns) { return formatNsAsSeconds(t_ns) + " s"; }

}  // namespace

std::string imuSource(const Ros2Topics& topics) {
  return topics.splitImu() ? topics.gyro + " + " + topics.accel : topics.imu;
}

struct Ros2BagSequence::Impl {
  std::shared_ptr<const Ros2Bag> bag;
  Ros2Topics topics;
  const Ros2Topic* cam[2] = {nullptr, nullptr};
  struct Frame {
    TimeNs t_ns;
    std::size_t left, right;  // into cam[0]->images / cam[1]->images; right kNoRight: absent
  };
  static constexpr std::size_t kNoRight = static_cast<std::size_t>(-1);
  std::vector<Frame> frames;
  std::vector<ImuSample> imu;
  std::vector<GroundTruthState> ground_truth;
  StereoRigCalibration calibration;
  std::string calibration_source;
  std::vector<std::string> warnings;

  Expected<const Ros2Topic*> checkTopic(const std::string& name, bool image) const {
    const Ros2Topic* t = bag->find(name);
    if (t == nullptr) {
      return makeError(bag->path().string(),
                       "no topic " + name + " (the bag has " + bag->describeTopics() + ")");
    }
    if (image ? !t->isImage() : !t->isImu()) {
      return makeError(bag->where(name),
                       "is " + t->type + ", expected " +
                           (image ? std::string(kImageType) + " or " + kCompressedImageType
                                  : std::string(kImuType)));
    }
    if (!t->problem.empty()) return Error{t->problem};
    if (t->messages == 0) return makeError(bag->where(name), "has no messages");
    return t;
  }

  Status checkImages(const Ros2Topic& t, const CameraIntrinsics& K) const {
    for (std::size_t k = 0; k < t.images.size(); ++k) {
      const ImageHead& h = t.images[k].head;
      if (h.kind == ImageKind::kRaw &&
          (static_cast<int>(h.width) != K.width || static_cast<int>(h.height) != K.height)) {
        return makeError(bag->where(t.name),
                         "image at " + stampText(h.t_ns) + " is " + std::to_string(h.width) + "x" +
                             std::to_string(h.height) + " but the calibration says " +
                             std::to_string(K.width) + "x" + std::to_string(K.height));
      }
      if (k > 0 && h.t_ns <= t.images[k - 1].head.t_ns) {
        return makeError(bag->where(t.name), "header stamp " + stampText(h.t_ns) +
                                                 " is not after the previous one (" +
                                                 stampText(t.images[k - 1].head.t_ns) + ")");
      }
    }
    return Status::ok();
  }

  // The samples of an Imu topic, checked to be strictly increasing.
  Expected<std::vector<ImuSample>> readImu(const std::string& name) const {
    auto t = checkTopic(name, false);
    if (!t) return t.error();
    const std::vector<ImuSample>& samples = (*t)->imu;
    for (std::size_t k = 1; k < samples.size(); ++k) {
      if (samples[k].t_ns <= samples[k - 1].t_ns) {
        return makeError(bag->where(name), "header stamp " + stampText(samples[k].t_ns) +
                                               " is not after the previous one (" +
                                               stampText(samples[k - 1].t_ns) + ")");
      }
    }
    return samples;
  }

  void pair() {
    std::vector<TimeNs> t_ns[2];
    for (int k = 0; k < 2; ++k) {
      t_ns[k].reserve(cam[k]->images.size());
      for (const Ros2ImageEntry& e : cam[k]->images) t_ns[k].push_back(e.head.t_ns);
    }
    const io::StereoPairing pairing = io::pairByStamp(t_ns[0], t_ns[1]);
    for (const io::StereoPairing::Frame& f : pairing.frames) {
      frames.push_back(
          {f.t_ns, f.left, f.right == io::StereoPairing::kAbsent ? kNoRight : f.right});
    }
    if (!pairing.left_only.empty()) {
      warnings.push_back(io::unpairedImagesWarning(
          bag->where(topics.cam0), pairing.left_only.size(), t_ns[0][pairing.left_only.front()],
          "cam1", "run on cam0 alone"));
    }
    if (!pairing.right_only.empty()) {
      warnings.push_back(
          io::unpairedImagesWarning(bag->where(topics.cam1), pairing.right_only.size(),
                                    t_ns[1][pairing.right_only.front()], "cam0", "left out"));
    }
  }
};

Ros2BagSequence::Ros2BagSequence(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Ros2BagSequence::~Ros2BagSequence() = default;

Expected<std::unique_ptr<Ros2BagSequence>> Ros2BagSequence::open(const Ros2OpenOptions& options) {
  if (options.calibration.camchain.empty()) {
    return makeError(options.bag.string(),
                     "a bag carries no calibration: pass a Kalibr camchain-imucam.yaml (--calib)");
  }
  auto bag = Ros2Bag::open(options.bag);
  if (!bag) return bag.error();
  return open(std::shared_ptr<const Ros2Bag>(std::move(*bag)), options);
}

Expected<std::unique_ptr<Ros2BagSequence>> Ros2BagSequence::open(std::shared_ptr<const Ros2Bag> bag,
                                                                 const Ros2OpenOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->bag = std::move(bag);
  const Ros2Bag& b = *impl->bag;
  if (options.calibration.camchain.empty()) {
    return makeError(b.path().string(),
                     "a bag carries no calibration: pass a Kalibr camchain-imucam.yaml (--calib)");
  }
  auto topics = chooseTopics(b, options.topics);
  if (!topics) return topics.error();
  impl->topics = *topics;
  auto calib = io::loadCalibration(std::filesystem::path(), options.calibration);
  if (!calib) return calib.error();
  impl->calibration = calib->rig;
  impl->calibration_source = calib->source;
  const std::string* names[2] = {&impl->topics.cam0, &impl->topics.cam1};
  const CameraIntrinsics* K[2] = {&impl->calibration.cam0, &impl->calibration.cam1};
  for (int k = 0; k < 2; ++k) {
    auto t = impl->checkTopic(*names[k], true);
    if (!t) return t.error();
    impl->cam[k] = *t;
    DSVIO_RETURN_IF_ERROR(impl->checkImages(**t, *K[k]));
  }
  if (impl->topics.splitImu()) {
    auto gyro = impl->readImu(impl->topics.gyro);
    if (!gyro) return gyro.error();
    auto accel = impl->readImu(impl->topics.accel);
    if (!accel) return accel.error();
    impl->imu = mergeGyroAccel(*gyro, *accel);
    if (impl->imu.empty()) {
      return makeError(b.path().string(), "no sample of " + impl->topics.gyro +
                                              " lies within the span of " + impl->topics.accel);
    }
    logger()->debug(
        "{} gyroscope samples, {} accelerometer samples: {} merged, {} outside the "
        "accelerometer's span dropped",
        gyro->size(), accel->size(), impl->imu.size(), gyro->size() - impl->imu.size());
  } else {
    auto imu = impl->readImu(impl->topics.imu);
    if (!imu) return imu.error();
    impl->imu = std::move(*imu);
  }
  impl->pair();
  if (impl->frames.empty()) {
    return makeError(b.path().string(), impl->topics.cam0 + " and " + impl->topics.cam1 +
                                            " share no stamp: no stereo frames");
  }
  for (const std::string& w : impl->warnings) logger()->warn("{}", w);
  logger()->debug("opened {}: {} stereo frames from {} and {}, {} IMU samples from {}",
                  b.path().string(), impl->frames.size(), impl->topics.cam0, impl->topics.cam1,
                  impl->imu.size(), imuSource(impl->topics));
  return std::unique_ptr<Ros2BagSequence>(new Ros2BagSequence(std::move(impl)));
}

Expected<StereoImages> Ros2BagSequence::loadStereo(std::size_t index) const {
  if (index >= impl_->frames.size()) {
    return makeError(impl_->bag->path().string(),
                     "stereo frame " + std::to_string(index) + " out of range (" +
                         std::to_string(impl_->frames.size()) + " frames)");
  }
  const Impl::Frame& f = impl_->frames[index];
  StereoImages out;
  out.t_ns = f.t_ns;
  const std::size_t entry[2] = {f.left, f.right};
  const CameraIntrinsics* K[2] = {&impl_->calibration.cam0, &impl_->calibration.cam1};
  ImageU8* dest[2] = {&out.left, &out.right};
  for (int k = 0; k < 2; ++k) {
    if (k == 1 && f.right == Impl::kNoRight) break;  // cam1 absent
    const Ros2Topic& t = *impl_->cam[k];
    const Ros2ImageEntry& e = t.images[entry[k]];
    const std::string where = impl_->bag->where(t.name) + ": image at " + stampText(f.t_ns);
    auto image = [&]() -> Expected<ImageU8> {
      auto bytes = impl_->bag->read(e.ref);
      if (!bytes) return bytes.error();
      auto decoded = imageToGray(e.head, bytes->data(), bytes->size(), where);
      if (!decoded) return decoded.error();
      if (decoded->width != K[k]->width || decoded->height != K[k]->height) {
        return makeError(where, "is " + std::to_string(decoded->width) + "x" +
                                    std::to_string(decoded->height) + " but the calibration says " +
                                    std::to_string(K[k]->width) + "x" +
                                    std::to_string(K[k]->height));
      }
      return decoded;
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

std::string Ros2BagSequence::sourceName() const { return impl_->bag->path().string(); }
const StereoRigCalibration& Ros2BagSequence::calibration() const { return impl_->calibration; }
const std::string& Ros2BagSequence::calibrationSource() const { return impl_->calibration_source; }
std::size_t Ros2BagSequence::size() const { return impl_->frames.size(); }
TimeNs Ros2BagSequence::frameTime(std::size_t index) const { return impl_->frames[index].t_ns; }
const std::vector<ImuSample>& Ros2BagSequence::imu() const { return impl_->imu; }
const std::vector<GroundTruthState>& Ros2BagSequence::groundTruth() const {
  return impl_->ground_truth;
}
const Ros2Topics& Ros2BagSequence::topics() const { return impl_->topics; }
std::size_t Ros2BagSequence::cam0Count() const { return impl_->cam[0]->messages; }
std::size_t Ros2BagSequence::cam1Count() const { return impl_->cam[1]->messages; }
const std::vector<std::string>& Ros2BagSequence::warnings() const { return impl_->warnings; }

}  // namespace dsvio::ros2
