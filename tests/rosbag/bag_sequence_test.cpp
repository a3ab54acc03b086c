// The bag layer on its own: write a sequence, read it back exactly; bad bags give one clear error
// naming the bag and the topic.
#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include "bag_fixture.hpp"
#include "rosbag/bag_sequence.hpp"
#include "rosbag/bag_summary.hpp"
#include "rosbag/bag_writer.hpp"

namespace dsvio {
namespace {

using test::MemorySequence;

constexpr TimeNs kT0 = 1403636579763555584;  // a EuRoC-like epoch stamp

struct Files {
  std::filesystem::path dir, camchain, bag;
};

Files setUp(const std::string& name) {
  Files f;
  f.dir = test::scratchDir("rosbag_" + name);
  f.camchain = test::writeCalibration(f.dir, test::smallRig());
  f.bag = f.dir / "seq.bag";
  return f;
}

bag::BagOpenOptions openOptions(const Files& f) {
  bag::BagOpenOptions o;
  o.bag = f.bag;
  o.calibration.camchain = f.camchain;
  return o;
}

TEST(BagSequence, RoundTripIsExact) {
  const Files f = setUp("roundtrip");
  const MemorySequence seq(test::smallRig(), 12, kT0);
  auto written = bag::writeBag(seq, f.bag);
  ASSERT_TRUE(written.isOk()) << written.message();
  EXPECT_EQ(written->frames, 12u);
  EXPECT_EQ(written->imu_samples, seq.imu().size());
  EXPECT_FALSE(std::filesystem::exists(f.bag.string() + ".partial"));

  auto read = bag::BagSequence::open(openOptions(f));
  ASSERT_TRUE(read.isOk()) << read.message();
  const bag::BagSequence& b = **read;
  EXPECT_TRUE(b.warnings().empty());
  ASSERT_EQ(b.size(), seq.size());
  ASSERT_EQ(b.imu().size(), seq.imu().size());
  for (std::size_t i = 0; i < seq.imu().size(); ++i) {
    EXPECT_EQ(b.imu()[i].t_ns, seq.imu()[i].t_ns);
    EXPECT_EQ(b.imu()[i].w_radps, seq.imu()[i].w_radps);  // bit-exact doubles
    EXPECT_EQ(b.imu()[i].a_mps2, seq.imu()[i].a_mps2);
  }
  // Read out of order: the index, not a stream position, finds each pair.
  for (std::size_t k : {std::size_t{5}, std::size_t{0}, std::size_t{11}, std::size_t{5}}) {
    EXPECT_EQ(b.frameTime(k), seq.frameTime(k));
    auto got = b.loadStereo(k);
    ASSERT_TRUE(got.isOk()) << got.message();
    auto want = seq.loadStereo(k);
    EXPECT_EQ(got->t_ns, want->t_ns);
    EXPECT_EQ(got->left.width, 64);
    EXPECT_EQ(got->left.pixels, want->left.pixels);
    EXPECT_EQ(got->right.pixels, want->right.pixels);
  }
  EXPECT_FALSE(b.loadStereo(12).isOk());
  EXPECT_EQ(b.calibration().cam0.width, 64);
  EXPECT_NE(b.calibrationSource().find("camchain-imucam.yaml"), std::string::npos);
  EXPECT_TRUE(b.groundTruth().empty());

  auto summary = bag::summarizeBag(f.bag);
  ASSERT_TRUE(summary.isOk()) << summary.message();
  ASSERT_EQ(summary->topics.size(), 3u);
  EXPECT_EQ(summary->topics[0].topic, "/cam0/image_raw");
  EXPECT_EQ(summary->topics[0].datatype, "sensor_msgs/Image");
  EXPECT_EQ(summary->topics[0].messages, 12u);
  EXPECT_EQ(summary->topics[2].topic, "/imu0");
  EXPECT_EQ(summary->topics[2].messages, 120u);
  EXPECT_EQ(summary->first_ns, seq.imu().front().t_ns);
  EXPECT_EQ(summary->messages, 144u);
}

TEST(BagSequence, Lz4CompressedBagReadsTheSame) {
  const Files f = setUp("lz4");
  const MemorySequence seq(test::smallRig(), 4, kT0);
  bag::BagWriteOptions w;
  w.lz4 = true;
  ASSERT_TRUE(bag::writeBag(seq, f.bag, w).isOk());
  auto read = bag::BagSequence::open(openOptions(f));
  ASSERT_TRUE(read.isOk()) << read.message();
  EXPECT_EQ((*read)->loadStereo(3)->right.pixels, seq.loadStereo(3)->right.pixels);
}

TEST(BagSequence, WriterRefusesToOverwriteUnlessAsked) {
  const Files f = setUp("overwrite");
  const MemorySequence seq(test::smallRig(), 2, kT0);
  ASSERT_TRUE(bag::writeBag(seq, f.bag).isOk());
  auto again = bag::writeBag(seq, f.bag);
  ASSERT_FALSE(again.isOk());
  EXPECT_NE(again.message().find("exists"), std::string::npos);
  bag::BagWriteOptions w;
  w.overwrite = true;
  EXPECT_TRUE(bag::writeBag(seq, f.bag, w).isOk());
}

// Stamps are header stamps; a left image without a partner is a frame with cam1 absent, a right
// one is left out, each with a warning.
TEST(BagSequence, PairsByHeaderStampNotBagTime) {
  const Files f = setUp("pairing");
  {
    rosbag::Bag out(f.bag.string(), rosbag::bagmode::Write);
    const ros::Time late = bag::toRosTime(kT0 + 9'000'000'000);  // bag time ignored
    for (int k = 0; k < 4; ++k) {
      const TimeNs t = kT0 + 50'000'000 * k;
      out.write("/cam0/image_raw", late, test::rawImage(t, 64, 48, "mono8"));
      if (k != 2) out.write("/cam1/image_raw", late, test::rawImage(t, 64, 48, "mono8"));
    }
    out.write("/cam1/image_raw", late, test::rawImage(kT0 + 500'000'000, 64, 48, "mono8"));
    ImuSample s;
    s.t_ns = kT0;
    out.write("/imu0", late, bag::imuToMsg(s, "imu0"));
  }
  auto read = bag::BagSequence::open(openOptions(f));
  ASSERT_TRUE(read.isOk()) << read.message();
  ASSERT_EQ((*read)->size(), 4u);
  EXPECT_EQ((*read)->frameTime(3), kT0 + 150'000'000);
  const auto left_only = (*read)->loadStereo(2);
  ASSERT_TRUE(left_only.isOk()) << left_only.message();
  EXPECT_FALSE(left_only->left.empty());
  EXPECT_TRUE(left_only->right.empty());
  EXPECT_EQ((*read)->cam0Count(), 4u);
  EXPECT_EQ((*read)->cam1Count(), 4u);
  ASSERT_EQ((*read)->warnings().size(), 2u);
  EXPECT_NE((*read)->warnings()[0].find("/cam0/image_raw: 1 image(s) have no cam1"),
            std::string::npos)
      << (*read)->warnings()[0];
}

// Writes a bag where `mutate` decides the messages; returns the open() error message.
template <typename F>
std::string openError(const std::string& name, F mutate, bag::BagOpenOptions* options = nullptr) {
  const Files f = setUp(name);
  {
    rosbag::Bag out(f.bag.string(), rosbag::bagmode::Write);
    mutate(out);
  }
  bag::BagOpenOptions o = options ? *options : openOptions(f);
  o.bag = f.bag;
  if (o.calibration.camchain.empty()) o.calibration.camchain = f.camchain;
  auto read = bag::BagSequence::open(o);
  EXPECT_FALSE(read.isOk());
  const std::string message = read.isOk() ? std::string() : read.message();
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  EXPECT_EQ(message.rfind(f.bag.string(), 0), 0u) << "names the bag first: " << message;
  return message;
}

void writeGood(rosbag::Bag& out, int frames) {
  for (int k = 0; k < frames; ++k) {
    const TimeNs t = kT0 + 50'000'000 * k;
    out.write("/cam0/image_raw", bag::toRosTime(t), test::rawImage(t, 64, 48, "mono8"));
    out.write("/cam1/image_raw", bag::toRosTime(t), test::rawImage(t, 64, 48, "mono8"));
    ImuSample s;
    s.t_ns = t;
    out.write("/imu0", bag::toRosTime(t), bag::imuToMsg(s, "imu0"));
  }
}

TEST(BagSequenceErrors, MissingTopicNamesItAndListsWhatIsThere) {
  bag::BagOpenOptions o;
  o.topics.cam1 = "/cam1/image_rect";
  const std::string m = openError(
      "missing_topic", [](rosbag::Bag& out) { writeGood(out, 2); }, &o);
  EXPECT_NE(m.find("no topic /cam1/image_rect"), std::string::npos) << m;
  EXPECT_NE(m.find("/cam1/image_raw (sensor_msgs/Image, 2)"), std::string::npos) << m;
}

TEST(BagSequenceErrors, WrongEncodingNamesTopicAndEncoding) {
  const std::string m = openError("encoding", [](rosbag::Bag& out) {
    writeGood(out, 2);
    out.write("/cam1/image_raw", bag::toRosTime(kT0 + 100'000'000),
              test::rawImage(kT0 + 100'000'000, 64, 48, "rgb8", 3));
  });
  EXPECT_NE(m.find("topic /cam1/image_raw"), std::string::npos) << m;
  EXPECT_NE(m.find("encoding 'rgb8' is not mono8"), std::string::npos) << m;
}

TEST(BagSequenceErrors, ImageSizeOtherThanTheCalibrationIsRefused) {
  const std::string m = openError("size", [](rosbag::Bag& out) {
    writeGood(out, 2);
    out.write("/cam1/image_raw", bag::toRosTime(kT0 + 100'000'000),
              test::rawImage(kT0 + 100'000'000, 32, 24, "mono8"));
  });
  EXPECT_NE(m.find("topic /cam1/image_raw: image at 1403636579.863555584 s is 32x24 but the "
                   "calibration says 64x48"),
            std::string::npos)
      << m;
}

TEST(BagSequenceErrors, WrongMessageTypeOnTheImuTopic) {
  const std::string m = openError(
      "imu_type",
      [](rosbag::Bag& out) {
        writeGood(out, 1);
        out.write("/imu", bag::toRosTime(kT0), test::rawImage(kT0, 64, 48, "mono8"));
      },
      [] {
        static bag::BagOpenOptions o;
        o.topics.imu = "/imu";
        return &o;
      }());
  EXPECT_NE(m.find("topic /imu: is sensor_msgs/Image, expected sensor_msgs/Imu"), std::string::npos)
      << m;
}

TEST(BagSequenceErrors, ImuStampsMustIncrease) {
  const std::string m = openError("imu_order", [](rosbag::Bag& out) {
    writeGood(out, 3);
    ImuSample s;
    s.t_ns = kT0;
    out.write("/imu0", bag::toRosTime(kT0 + 200'000'000), bag::imuToMsg(s, "imu0"));
  });
  EXPECT_NE(m.find("topic /imu0: header stamp 1403636579.763555584 s is not after the previous"),
            std::string::npos)
      << m;
}

TEST(BagSequenceErrors, NoCalibrationNotABagNoFile) {
  const Files f = setUp("misc");
  {
    rosbag::Bag out(f.bag.string(), rosbag::bagmode::Write);
    writeGood(out, 1);
  }
  bag::BagOpenOptions o;
  o.bag = f.bag;
  auto no_calib = bag::BagSequence::open(o);
  ASSERT_FALSE(no_calib.isOk());
  EXPECT_NE(no_calib.message().find("carries no calibration"), std::string::npos);

  o.calibration.camchain = f.camchain;
  o.bag = f.camchain;  // a YAML file, not a bag
  auto not_bag = bag::BagSequence::open(o);
  ASSERT_FALSE(not_bag.isOk());
  EXPECT_NE(not_bag.message().find("cannot read as a ROS1 bag"), std::string::npos)
      << not_bag.message();

  o.bag = f.dir / "absent.bag";
  auto absent = bag::BagSequence::open(o);
  ASSERT_FALSE(absent.isOk());
  EXPECT_NE(absent.message().find("no such file"), std::string::npos);
}

}  // namespace
}  // namespace dsvio
