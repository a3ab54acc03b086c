// The ROS 2 bag readers on bytes built here from the specifications (mcap_bytes.hpp): CDR layout
// and alignment, the three message types, image conversions, MCAP records and chunks (none, zstd,
// lz4), CRC failures, truncation at every length, .db3 files and the choice of topics.
#include <gtest/gtest.h>

#include <fstream>

#include "common/test_data.hpp"
#include "db3_writer.hpp"
#include "mcap_bytes.hpp"
#include "ros2bag/cdr.hpp"
#include "ros2bag/mcap_reader.hpp"
#include "ros2bag/ros2_bag.hpp"
#include "ros2bag/ros2_image.hpp"
#include "ros2bag/ros2_messages.hpp"

namespace dsvio {
namespace {

using test::Bytes;
using test::CdrBytes;
using test::McapBytes;

// Into a folder of the running test's own (ctest runs the tests as parallel processes), kept
// across the test's files.
std::filesystem::path writeFile(const std::string& name, const Bytes& bytes) {
  const auto path = test::scratchFolder(test::perTest("ros2bag_unit")) / name;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return path;
}

TEST(Cdr, ImageHeadOffsetsFollowTheAlignmentRules) {
  const Bytes pixels = {1, 2, 3, 4, 5, 6};
  const Bytes cdr = test::mono8ImageCdr(12, 345, 3, 2, pixels);
  // header 4 + stamp 8 + "cam" (4 + 4) = 20; height, width to 28; "mono8" (4 + 6) to 38;
  // is_bigendian to 39; step aligned to 40, to 44; data length to 48; pixels at 48.
  ASSERT_EQ(cdr.size(), 48u + 6u);
  const auto head = ros2::decodeImageHead(cdr.data(), cdr.size(), "x");
  ASSERT_TRUE(head) << head.message();
  EXPECT_EQ(head->t_ns, 12000000345);
  EXPECT_EQ(head->width, 3u);
  EXPECT_EQ(head->height, 2u);
  EXPECT_EQ(head->encoding, "mono8");
  EXPECT_EQ(head->step, 3u);
  EXPECT_EQ(head->data_offset, 48u);
  EXPECT_EQ(head->data_bytes, 6u);
  const auto image = ros2::imageToGray(*head, cdr.data(), cdr.size(), "x");
  ASSERT_TRUE(image) << image.message();
  EXPECT_EQ(image->pixels, pixels);
}

TEST(Cdr, ImuDoublesAreAlignedToEight) {
  const double w[3] = {0.1, -0.2, 0.3}, a[3] = {1.5, 2.5, 9.81};
  const Bytes cdr = test::imuCdr(-1, 999999999, w, a);
  // Header ends at payload offset 16: the doubles start there without padding.
  EXPECT_EQ(cdr.size(), 4u + 16u + (4 + 9 + 3 + 9 + 3 + 9) * 8u);
  const auto s = ros2::decodeImu(cdr.data(), cdr.size(), "x");
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(s->t_ns, -1);
  EXPECT_EQ(s->w_radps, Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(s->a_mps2, Eigen::Vector3d(1.5, 2.5, 9.81));
  // A frame_id of 1 character moves the header's end to 13: 3 padding bytes before the doubles.
  CdrBytes odd;
  odd.header(0, 7, "");
  EXPECT_EQ(odd.get().size(), 4u + 12u + 1u);
}

TEST(Cdr, EveryTruncationIsAnErrorNamingThePlace) {
  const double w[3] = {0, 0, 0}, a[3] = {0, 0, 9.81};
  const Bytes cdr = test::imuCdr(1, 2, w, a);
  for (std::size_t n = 0; n < cdr.size(); ++n) {
    const auto s = ros2::decodeImu(cdr.data(), n, "bag.mcap: topic /imu");
    ASSERT_FALSE(s) << n;
    EXPECT_EQ(s.message().rfind("bag.mcap: topic /imu: ", 0), 0u) << s.message();
  }
  const Bytes image = test::mono8ImageCdr(1, 2, 2, 2, {1, 2, 3, 4});
  for (std::size_t n = 0; n < image.size(); ++n) {
    EXPECT_FALSE(ros2::decodeImageHead(image.data(), n, "x")) << n;
  }
}

TEST(Cdr, RefusesUnknownEncapsulationAndUnterminatedStrings) {
  Bytes cdr = test::mono8ImageCdr(1, 2, 1, 1, {7});
  Bytes xcdr2 = cdr;
  xcdr2[1] = 0x07;
  const auto bad = ros2::decodeImageHead(xcdr2.data(), xcdr2.size(), "x");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("unknown CDR encapsulation"), std::string::npos);
  cdr[4 + 8 + 4 + 3] = 'X';  // frame_id's NUL
  const auto unterminated = ros2::decodeImageHead(cdr.data(), cdr.size(), "x");
  ASSERT_FALSE(unterminated);
  EXPECT_NE(unterminated.message().find("NUL"), std::string::npos);
}

ros2::ImageHead rawHead(const std::string& encoding, std::uint32_t width, std::uint32_t step,
                        std::size_t bytes) {
  ros2::ImageHead h;
  h.encoding = encoding;
  h.width = width;
  h.height = 1;
  h.step = step;
  h.data_bytes = bytes;
  return h;
}

TEST(Ros2Image, ColourAndSixteenBitsToGray) {
  // rgb8: (R 4899 + G 9617 + B 1868 + 8192) >> 14, OpenCV's fixed point.
  const Bytes rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30};
  const auto gray = ros2::imageToGray(rawHead("rgb8", 4, 12, 12), rgb.data(), rgb.size(), "x");
  ASSERT_TRUE(gray) << gray.message();
  EXPECT_EQ(gray->pixels, (Bytes{76, 150, 29, 18}));
  const auto bgr = ros2::imageToGray(rawHead("bgr8", 4, 12, 12), rgb.data(), rgb.size(), "x");
  ASSERT_TRUE(bgr);
  EXPECT_EQ(bgr->pixels, (Bytes{29, 150, 76, 22}));  // (30, 20, 10) as RGB
  // mono16 little-endian: the high byte; a padded row drops its padding.
  const Bytes mono16 = {0x34, 0x12, 0xFF, 0xAB, 0, 0};
  const auto m = ros2::imageToGray(rawHead("mono16", 2, 6, 6), mono16.data(), 6, "x");
  ASSERT_TRUE(m) << m.message();
  EXPECT_EQ(m->pixels, (Bytes{0x12, 0xAB}));
  const auto unknown = ros2::imageToGray(rawHead("bayer_rggb8", 1, 1, 1), rgb.data(), 1, "x");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.message().find("'bayer_rggb8' is not supported"), std::string::npos);
  EXPECT_FALSE(ros2::rawImageProblem(rawHead("mono8", 4, 3, 3)).empty());  // step < width
  EXPECT_FALSE(ros2::rawImageProblem(rawHead("mono8", 4, 4, 5)).empty());  // size
}

// Two image channels and an IMU channel, `n` messages each, in one chunk or at the top level.
Bytes stereoInertialRecords(int n) {
  Bytes r;
  McapBytes::append(r, McapBytes::schema(1, "sensor_msgs/msg/Image"));
  McapBytes::append(r, McapBytes::schema(2, "sensor_msgs/msg/Imu"));
  McapBytes::append(r, McapBytes::channel(1, 1, "/stereo/right/image"));
  McapBytes::append(r, McapBytes::channel(2, 1, "/stereo/left/image"));
  McapBytes::append(r, McapBytes::channel(3, 2, "/imu"));
  const double w[3] = {0.01, 0.02, 0.03}, a[3] = {0, 0, 9.81};
  for (int k = 0; k < n; ++k) {
    const auto sec = 100 + k;
    McapBytes::append(r, McapBytes::message(3, sec * 1000000000ull, test::imuCdr(sec, 0, w, a)));
    for (std::uint16_t c = 1; c <= 2; ++c) {
      const Bytes pixels(4 * 3, static_cast<std::uint8_t>(10 * k + c));
      McapBytes::append(
          r, McapBytes::message(c, sec * 1000000000ull, test::mono8ImageCdr(sec, 0, 4, 3, pixels)));
    }
  }
  return r;
}

void expectReadsBack(const Bytes& file_bytes, const std::string& name, std::size_t messages = 9) {
  const auto path = writeFile(name, file_bytes);
  auto reader = ros2::McapReader::open(path);
  ASSERT_TRUE(reader) << reader.message();
  std::vector<std::pair<ros2::McapMessageRef, Bytes>> seen;
  const Status st = (*reader)->scan([&](const ros2::McapMessage& m) {
    seen.push_back({m.ref, Bytes(m.data, m.data + m.size)});
    return Status::ok();
  });
  ASSERT_TRUE(st) << st.message();
  ASSERT_EQ(seen.size(), messages);
  EXPECT_EQ((*reader)->channels().at(2).topic, "/stereo/left/image");
  EXPECT_EQ((*reader)->channels().at(3).schema_name, "sensor_msgs/msg/Imu");
  for (auto it = seen.rbegin(); it != seen.rend(); ++it) {  // backwards: chunk cache misses too
    const auto bytes = (*reader)->read(it->first);
    ASSERT_TRUE(bytes) << bytes.message();
    EXPECT_EQ(*bytes, it->second);
  }
}

TEST(McapReader, ReadsMessagesInChunksOfEachCompressionAndAtTopLevel) {
  const Bytes records = stereoInertialRecords(3);
  for (const std::string c : {"", "zstd", "lz4"}) {
    expectReadsBack(McapBytes::file(McapBytes::chunk(records, c)), "chunk_" + c + ".mcap");
  }
  expectReadsBack(McapBytes::file(records), "unchunked.mcap");
  // Two chunks (the second repeats the channels, as writers may): reads alternate between them.
  Bytes two;
  McapBytes::append(two, McapBytes::chunk(records, "zstd"));
  McapBytes::append(two, McapBytes::chunk(records, "lz4"));
  expectReadsBack(McapBytes::file(two), "two_chunks.mcap", 18);
}

TEST(McapReader, ChunkCrcMismatchIsAnErrorNamingTheFile) {
  const auto path = writeFile(
      "bad_crc.mcap", McapBytes::file(McapBytes::chunk(stereoInertialRecords(2), "zstd", 1)));
  auto reader = ros2::McapReader::open(path);
  ASSERT_TRUE(reader) << reader.message();
  const Status st = (*reader)->scan([](const ros2::McapMessage&) { return Status::ok(); });
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message().rfind(path.string() + ": MCAP byte ", 0), 0u) << st.message();
  EXPECT_NE(st.message().find("CRC mismatch"), std::string::npos) << st.message();
}

TEST(McapReader, UnknownCompressionAndCorruptZstdAreErrors) {
  Bytes bz2 = McapBytes::chunk(stereoInertialRecords(1), "bz2");
  auto reader = ros2::McapReader::open(writeFile("bz2.mcap", McapBytes::file(bz2)));
  ASSERT_TRUE(reader);
  Status st = (*reader)->scan([](const ros2::McapMessage&) { return Status::ok(); });
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("compression 'bz2' is not supported"), std::string::npos);
  Bytes zstd = McapBytes::chunk(stereoInertialRecords(1), "zstd");
  zstd[zstd.size() - 5] ^= 0xFF;
  reader = ros2::McapReader::open(writeFile("bad_zstd.mcap", McapBytes::file(zstd)));
  ASSERT_TRUE(reader);
  st = (*reader)->scan([](const ros2::McapMessage&) { return Status::ok(); });
  EXPECT_FALSE(st);
}

TEST(McapReader, EveryTruncationIsAnError) {
  const Bytes full = McapBytes::file(McapBytes::chunk(stereoInertialRecords(2), "lz4"));
  for (std::size_t n = 0; n < full.size(); n += 7) {
    const auto path = writeFile("truncated.mcap", Bytes(full.begin(), full.begin() + n));
    auto reader = ros2::McapReader::open(path);
    if (!reader) {
      EXPECT_EQ(reader.message().rfind(path.string() + ": ", 0), 0u) << reader.message();
      continue;
    }
    EXPECT_FALSE((*reader)->scan([](const ros2::McapMessage&) { return Status::ok(); })) << n;
  }
  // Cut in the middle but ending with the magic (a broken copy): the records do not fit.
  Bytes cut(full.begin(), full.begin() + full.size() / 2);
  cut.insert(cut.end(), full.end() - 8, full.end());
  auto reader = ros2::McapReader::open(writeFile("cut.mcap", cut));
  ASSERT_TRUE(reader);
  EXPECT_FALSE((*reader)->scan([](const ros2::McapMessage&) { return Status::ok(); }));
}

TEST(Ros2Bag, ChoosesLeftAndRightByNameAndTheOnlyImu) {
  const auto path =
      writeFile("stereo.mcap", McapBytes::file(McapBytes::chunk(stereoInertialRecords(4), "zstd")));
  auto bag = ros2::Ros2Bag::open(path);
  ASSERT_TRUE(bag) << bag.message();
  ASSERT_EQ((*bag)->topics().size(), 3u);
  const ros2::Ros2Topic* left = (*bag)->find("/stereo/left/image");
  ASSERT_NE(left, nullptr);
  EXPECT_EQ(left->messages, 4u);
  EXPECT_EQ(left->images.size(), 4u);
  EXPECT_EQ(left->images[1].head.t_ns, 101000000000);
  EXPECT_EQ((*bag)->find("/imu")->imu.size(), 4u);
  const auto chosen = ros2::chooseTopics(**bag, {});
  ASSERT_TRUE(chosen) << chosen.message();
  EXPECT_EQ(chosen->cam0, "/stereo/left/image");  // "left" first, though it sorts after "right"
  EXPECT_EQ(chosen->cam1, "/stereo/right/image");
  EXPECT_EQ(chosen->imu, "/imu");
  const auto bytes = (*bag)->read(left->images[2].ref);
  ASSERT_TRUE(bytes);
  const auto image = ros2::imageToGray(left->images[2].head, bytes->data(), bytes->size(), "x");
  ASSERT_TRUE(image);
  EXPECT_EQ(image->pixels, Bytes(12, 22));
}

TEST(Ros2Bag, NoImuOrTooManyImagesIsAnErrorListingTheTopics) {
  Bytes r;
  McapBytes::append(r, McapBytes::schema(1, "sensor_msgs/msg/Image"));
  for (std::uint16_t c = 1; c <= 3; ++c) {
    McapBytes::append(r, McapBytes::channel(c, 1, "/cam" + std::to_string(c)));
    McapBytes::append(r, McapBytes::message(c, 1, test::mono8ImageCdr(1, 0, 1, 1, {0})));
  }
  const auto path = writeFile("three_cams.mcap", McapBytes::file(r));
  auto bag = ros2::Ros2Bag::open(path);
  ASSERT_TRUE(bag) << bag.message();
  const auto ambiguous = ros2::chooseTopics(**bag, {});
  ASSERT_FALSE(ambiguous);
  EXPECT_NE(ambiguous.message().find("3 image topics"), std::string::npos) << ambiguous.message();
  const auto no_imu = ros2::chooseTopics(**bag, {"/cam1", "/cam2", "", "", ""});
  ASSERT_FALSE(no_imu);
  EXPECT_EQ(no_imu.message().rfind(path.string() + ": 0 sensor_msgs/msg/Imu topics", 0), 0u)
      << no_imu.message();
}

// Two Imu topics, one named gyro and one accel (RealSense), are taken as a split IMU; any other
// pair needs the topics given.
TEST(Ros2Bag, TwoImuTopicsNamedGyroAndAccelAreASplitImu) {
  const auto bagWith = [](const std::string& name, const std::string& a, const std::string& b) {
    Bytes r;
    McapBytes::append(r, McapBytes::schema(1, "sensor_msgs/msg/Imu"));
    const double w[3] = {0, 0, 0}, f[3] = {0, 0, 9.81};
    McapBytes::append(r, McapBytes::channel(1, 1, a));
    McapBytes::append(r, McapBytes::channel(2, 1, b));
    McapBytes::append(r, McapBytes::message(1, 1, test::imuCdr(1, 0, w, f)));
    McapBytes::append(r, McapBytes::message(2, 1, test::imuCdr(1, 0, w, f)));
    return writeFile(name, McapBytes::file(r));
  };
  auto bag =
      ros2::Ros2Bag::open(bagWith("split.mcap", "/camera/accel/sample", "/camera/gyro/sample"));
  ASSERT_TRUE(bag) << bag.message();
  const auto chosen = ros2::chooseTopics(**bag, {"/l", "/r", "", "", ""});
  ASSERT_TRUE(chosen) << chosen.message();
  EXPECT_EQ(chosen->gyro, "/camera/gyro/sample");
  EXPECT_EQ(chosen->accel, "/camera/accel/sample");
  EXPECT_TRUE(chosen->imu.empty());
  const auto half = ros2::chooseTopics(**bag, {"/l", "/r", "", "/camera/gyro/sample", ""});
  ASSERT_FALSE(half);
  EXPECT_NE(half.message().find("go together"), std::string::npos) << half.message();
  const auto both = ros2::chooseTopics(**bag, {"/l", "/r", "/x", "/camera/gyro/sample", "/y"});
  ASSERT_FALSE(both);
  EXPECT_NE(both.message().find("not both"), std::string::npos) << both.message();
  auto other = ros2::Ros2Bag::open(bagWith("two_imus.mcap", "/imu_a", "/imu_b"));
  ASSERT_TRUE(other);
  const auto ambiguous = ros2::chooseTopics(**other, {"/l", "/r", "", "", ""});
  ASSERT_FALSE(ambiguous);
  EXPECT_NE(ambiguous.message().find("2 sensor_msgs/msg/Imu topics"), std::string::npos)
      << ambiguous.message();
}

TEST(Ros2Bag, ReadsADb3FolderWithMetadata) {
  const auto dir = test::scratchDir("ros2bag_unit_db3");
  {
    test::Db3Writer db(dir / "bag_0.db3");
    db.topic({1, "/cam0/image_raw", "sensor_msgs/msg/Image"});
    db.topic({2, "/cam1/image_raw", "sensor_msgs/msg/Image"});
    db.topic({3, "/imu0", "sensor_msgs/msg/Imu"});
    db.topic({4, "/rosout", "rcl_interfaces/msg/Log"});
    const double w[3] = {0, 0, 0}, a[3] = {0, 0, 9.81};
    for (int k = 0; k < 3; ++k) {
      db.message(3, k, test::imuCdr(k, 0, w, a));
      db.message(1, k, test::mono8ImageCdr(k, 0, 2, 1, {1, 2}));
      db.message(2, k, test::mono8ImageCdr(k, 0, 2, 1, {3, 4}));
    }
  }
  test::writeMetadata(dir, "bag_0.db3", "sqlite3");
  auto bag = ros2::Ros2Bag::open(dir);
  ASSERT_TRUE(bag) << bag.message();
  EXPECT_EQ((*bag)->storage(), "sqlite3");
  ASSERT_EQ((*bag)->topics().size(), 4u);
  EXPECT_EQ((*bag)->find("/rosout")->messages, 0u);
  const auto chosen = ros2::chooseTopics(**bag, {});
  ASSERT_TRUE(chosen) << chosen.message();
  EXPECT_EQ(chosen->cam0, "/cam0/image_raw");
  const ros2::Ros2Topic* cam1 = (*bag)->find("/cam1/image_raw");
  const auto bytes = (*bag)->read(cam1->images[2].ref);
  ASSERT_TRUE(bytes);
  const auto image = ros2::imageToGray(cam1->images[2].head, bytes->data(), bytes->size(), "x");
  ASSERT_TRUE(image);
  EXPECT_EQ(image->pixels, (Bytes{3, 4}));
  const auto not_sqlite = ros2::Ros2Bag::open(writeFile("junk.db3", Bytes(100, 'x')));
  ASSERT_FALSE(not_sqlite);
  EXPECT_EQ(not_sqlite.message().rfind(test::scratchDir(test::perTest("ros2bag_unit")).string(), 0),
            0u);
}

}  // namespace
}  // namespace dsvio
