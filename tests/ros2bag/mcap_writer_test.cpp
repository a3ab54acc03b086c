// The ROS 2 writing side: CdrWriter read back by CdrReader, the output messages' layout and schema
// text, the covariance reordering in closed form, and McapWriter's files read back by our own
// McapReader (every message's channel, time and bytes, uncompressed and zstd, several chunks),
// with their summary and footer where the specification puts them; atomic writing.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>

#include "common/test_data.hpp"
#include "ros2bag/cdr.hpp"
#include "ros2bag/cdr_writer.hpp"
#include "ros2bag/mcap_format.hpp"
#include "ros2bag/mcap_reader.hpp"
#include "ros2bag/mcap_writer.hpp"
#include "ros2bag/ros2_bag.hpp"
#include "ros2bag/ros2_messages.hpp"
#include "ros2bag/ros2_output_messages.hpp"

namespace dsvio::ros2 {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(CdrWriter, ReadsBackWithTheReaderAlignmentIncluded) {
  CdrWriter w;
  const std::uint8_t blob[3] = {7, 8, 9};
  w.u8(1).f64(2.5).string("ab").u32(42).i32(-3).bytes(blob, 3).f64(-1.0);
  const Bytes& b = w.data();
  // header 4 | u8 1, pad 7 | f64 8 | string 4+3, pad 1 | u32 4 | i32 4 | bytes 4+3, pad 1 | f64 8
  EXPECT_EQ(b.size(), 4u + 8u + 8u + 8u + 4u + 4u + 8u + 8u);
  auto r = CdrReader::open(b.data(), b.size(), "x");
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(*r->readU8(), 1);
  EXPECT_EQ(*r->readF64(), 2.5);
  EXPECT_EQ(*r->readString(), "ab");
  EXPECT_EQ(*r->readU32(), 42u);
  EXPECT_EQ(*r->readI32(), -3);
  EXPECT_EQ(*r->readByteSequenceLength(), 3u);
  EXPECT_EQ(b[r->position()], 7);
  ASSERT_TRUE(r->skip(3));
  EXPECT_EQ(*r->readF64(), -1.0);
  EXPECT_EQ(r->position(), b.size());
}

TEST(Ros2OutputMessages, ImageDecodesWithTheReadersOwnDecoder) {
  const std::uint8_t pixels[2 * 4] = {1, 2, 3, 0xEE, 4, 5, 6, 0xEE};  // step 4 > width 3
  const Bytes cdr = encodeImage(1'500'000'001, "cam0", 3, 2, 1, pixels, 4);
  const auto head = decodeImageHead(cdr.data(), cdr.size(), "x");
  ASSERT_TRUE(head) << head.message();
  EXPECT_EQ(head->t_ns, 1'500'000'001);
  EXPECT_EQ(head->width, 3u);
  EXPECT_EQ(head->height, 2u);
  EXPECT_EQ(head->step, 3u);
  EXPECT_EQ(head->encoding, "mono8");
  ASSERT_EQ(head->data_bytes, 6u);
  EXPECT_EQ(Bytes(cdr.begin() + static_cast<long>(head->data_offset), cdr.end()),
            Bytes({1, 2, 3, 4, 5, 6}));
}

TEST(Ros2OutputMessages, OdometryFieldsInOrder) {
  OdometryMsg m;
  m.t_ns = 12'000'000'345;
  m.frame_id = "world";
  m.child_frame_id = "imu";
  m.pose.p_IinG = {1, 2, 3};
  m.pose.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  for (int k = 0; k < 36; ++k) m.pose_covariance(k / 6, k % 6) = k;
  m.v_IinI = {4, 5, 6};
  const Bytes b = encodeOdometry(m);
  auto r = CdrReader::open(b.data(), b.size(), "x");
  ASSERT_TRUE(r);
  EXPECT_EQ(*r->readI32(), 12);
  EXPECT_EQ(*r->readU32(), 345u);
  EXPECT_EQ(*r->readString(), "world");
  EXPECT_EQ(*r->readString(), "imu");
  for (double v : {1.0, 2.0, 3.0}) EXPECT_EQ(*r->readF64(), v);
  const Eigen::Quaterniond q = m.pose.q_ItoG;
  for (double v : {q.x(), q.y(), q.z(), q.w()}) EXPECT_EQ(*r->readF64(), v);
  for (int k = 0; k < 36; ++k) EXPECT_EQ(*r->readF64(), k) << k;  // row-major
  for (double v : {4.0, 5.0, 6.0, 0.0, 0.0, 0.0}) EXPECT_EQ(*r->readF64(), v);
  for (int k = 0; k < 36; ++k) EXPECT_EQ(*r->readF64(), 0.0);
  EXPECT_EQ(r->position(), b.size());
}

TEST(Ros2OutputMessages, PathAndTransformLayouts) {
  const std::vector<StampedPose> poses = {{1'000'000'000, {}}, {2'500'000'000, {}}};
  const Bytes path = encodePath("world", poses);
  auto r = CdrReader::open(path.data(), path.size(), "x");
  ASSERT_TRUE(r);
  EXPECT_EQ(*r->readI32(), 2);  // the last pose's stamp
  EXPECT_EQ(*r->readU32(), 500'000'000u);
  EXPECT_EQ(*r->readString(), "world");
  EXPECT_EQ(*r->readU32(), 2u);
  for (const StampedPose& p : poses) {
    EXPECT_EQ(*r->readI32(), p.t_ns / 1'000'000'000);
    EXPECT_EQ(*r->readU32(), static_cast<std::uint32_t>(p.t_ns % 1'000'000'000));
    EXPECT_EQ(*r->readString(), "world");
    for (double v : {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0}) EXPECT_EQ(*r->readF64(), v);
  }
  EXPECT_EQ(r->position(), path.size());
  Pose p;
  p.p_IinG = {7, 8, 9};
  const Bytes tf = encodeTransform(3, "world", "imu", p);
  auto t = CdrReader::open(tf.data(), tf.size(), "x");
  EXPECT_EQ(*t->readU32(), 1u);
  EXPECT_EQ(*t->readI32(), 0);
  EXPECT_EQ(*t->readU32(), 3u);
  EXPECT_EQ(*t->readString(), "world");
  EXPECT_EQ(*t->readString(), "imu");
  for (double v : {7.0, 8.0, 9.0, 0.0, 0.0, 0.0, 1.0}) EXPECT_EQ(*t->readF64(), v);
  EXPECT_EQ(t->position(), tf.size());
}

TEST(Ros2OutputMessages, SchemasHoldEachDependencyOnceAfterASeparator) {
  const std::string odom = ros2MessageDefinition(kOdometryType);
  EXPECT_EQ(odom.rfind("std_msgs/msg/Header header\nstring child_frame_id\n", 0), 0u) << odom;
  const std::string sep =
      "================================================================================\nMSG: ";
  for (const char* dep :
       {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose",
        "geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion",
        "geometry_msgs/msg/PoseWithCovariance", "geometry_msgs/msg/TwistWithCovariance",
        "geometry_msgs/msg/Twist", "geometry_msgs/msg/Vector3"}) {
    const std::string line = sep + dep + "\n";
    const auto at = odom.find(line);
    EXPECT_NE(at, std::string::npos) << dep;
    EXPECT_EQ(odom.find(line, at + 1), std::string::npos) << dep << " twice";
  }
  EXPECT_NE(ros2MessageDefinition(kTfMessageType).find(sep + "geometry_msgs/msg/Transform\n"),
            std::string::npos);
  EXPECT_NE(ros2MessageDefinition(kPathType).find(sep + "geometry_msgs/msg/PoseStamped\n"),
            std::string::npos);
  EXPECT_NE(ros2MessageDefinition(kImageType).find("uint8[] data\n"), std::string::npos);
  EXPECT_TRUE(ros2MessageDefinition("no_msgs/msg/Nothing").empty());
}

TEST(Ros2OutputMessages, PoseCovarianceInRosOrderAndWorldAxes) {
  Matrix6d P = Matrix6d::Zero();  // [δθ_I, p]
  P.diagonal() << 1, 2, 3, 10, 20, 30;
  P(0, 3) = P(3, 0) = 0.5;  // rotation about I's x with position x
  // Identity attitude: the blocks swap places.
  const Matrix6d C = rosPoseCovariance(Eigen::Quaterniond::Identity(), P);
  Eigen::Matrix<double, 6, 1> diagonal;
  diagonal << 10, 20, 30, 1, 2, 3;
  EXPECT_EQ(C.diagonal(), diagonal);
  EXPECT_EQ(C(3, 0), 0.5);
  EXPECT_EQ(C(0, 3), 0.5);
  // Yawed by 90 degrees: I's x is G's y, I's y is G's -x.
  const Matrix6d Y = rosPoseCovariance(
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())), P);
  EXPECT_NEAR(Y(3, 3), 2.0, 1e-12);
  EXPECT_NEAR(Y(4, 4), 1.0, 1e-12);
  EXPECT_NEAR(Y(5, 5), 3.0, 1e-12);
  EXPECT_NEAR(Y(4, 0), 0.5, 1e-12);  // rotation about G's y with position x
  EXPECT_NEAR(Y(3, 0), 0.0, 1e-12);
  EXPECT_NEAR((Y - Y.transpose()).norm(), 0.0, 1e-12);
}

struct Written {
  std::uint16_t channel;
  TimeNs t_ns;
  Bytes data;
};

// Writes `n` messages alternating between two channels, reads them back with McapReader.
void roundTrip(const std::string& compression, std::size_t chunk_bytes, int n) {
  const auto dir = test::scratchDir(test::perTest("mcap_writer"));
  const auto file = dir / "out.mcap";
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_bytes = chunk_bytes;
  auto w = McapWriter::open(file, options);
  ASSERT_TRUE(w) << w.message();
  EXPECT_TRUE(std::filesystem::exists(file.string() + ".tmp"));
  EXPECT_FALSE(std::filesystem::exists(file));
  const auto s1 = (*w)->addSchema(kOdometryType, "ros2msg", ros2MessageDefinition(kOdometryType));
  const auto s2 = (*w)->addSchema(kImageType, "ros2msg", ros2MessageDefinition(kImageType));
  ASSERT_TRUE(s1 && s2);
  const auto c1 = (*w)->addChannel("/odom", *s1, "cdr");
  const auto c2 = (*w)->addChannel("/image", *s2, "cdr", {{"offered_qos_profiles", ""}});
  ASSERT_TRUE(c1 && c2);
  std::vector<Written> written;
  for (int k = 0; k < n; ++k) {
    Written m{k % 2 == 0 ? *c1 : *c2, 1'000'000'000 + 50'000'000 * (k / 2),
              Bytes(static_cast<std::size_t>(100 + 37 * k), static_cast<std::uint8_t>(k))};
    ASSERT_TRUE((*w)->addMessage(m.channel, m.t_ns, m.t_ns, m.data));
    written.push_back(std::move(m));
  }
  EXPECT_FALSE((*w)->addMessage(*c1, 0, 0, {}));  // log time going back
  ASSERT_TRUE((*w)->close());
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));

  auto reader = McapReader::open(file);
  ASSERT_TRUE(reader) << reader.message();
  std::size_t k = 0;
  const Status st = (*reader)->scan([&](const McapMessage& m) {
    EXPECT_LT(k, written.size());
    if (k >= written.size()) return Status::ok();
    EXPECT_EQ(m.channel->id, written[k].channel) << k;
    EXPECT_EQ(m.log_time_ns, written[k].t_ns) << k;
    EXPECT_EQ(Bytes(m.data, m.data + m.size), written[k].data) << k;
    auto again = (*reader)->read(m.ref);
    EXPECT_TRUE(again && *again == written[k].data) << k;
    ++k;
    return Status::ok();
  });
  ASSERT_TRUE(st) << st.message();
  EXPECT_EQ(k, written.size());
  const auto& channels = (*reader)->channels();
  ASSERT_EQ(channels.size(), 2u);
  EXPECT_EQ(channels.at(*c1).topic, "/odom");
  EXPECT_EQ(channels.at(*c1).schema_name, kOdometryType);
  EXPECT_EQ(channels.at(*c2).schema_encoding, "ros2msg");
  EXPECT_EQ(channels.at(*c2).message_encoding, "cdr");

  // The footer: opcode 0x02, length 20, summary_start, summary_offset_start, CRC; then the magic.
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 8u + 29u);
  EXPECT_EQ(bytes.substr(bytes.size() - 8),
            std::string(reinterpret_cast<const char*>(kMcapMagic), 8));
  const std::size_t footer = bytes.size() - 8 - 29;
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[footer]), 0x02);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[footer + 1]), 20);
  std::uint64_t summary_start = 0;
  for (int i = 0; i < 8; ++i) {
    summary_start |= std::uint64_t{static_cast<std::uint8_t>(bytes[footer + 9 + i])} << (8 * i);
  }
  ASSERT_LT(summary_start, footer);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[summary_start]), 0x03);  // the schemas come first
  // Data End just before the summary: opcode 0x0F, length 4, a CRC set.
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[summary_start - 13]), 0x0F);
}

TEST(McapWriter, UncompressedChunksReadBack) { roundTrip("", 1000, 40); }
TEST(McapWriter, ZstdChunksReadBack) { roundTrip("zstd", 3000, 40); }
TEST(McapWriter, OneChunkReadsBack) { roundTrip("zstd", std::size_t{1} << 20, 7); }

TEST(McapWriter, AbandonedWriterLeavesNoFile) {
  const auto dir = test::scratchDir("mcap_writer_abandoned");
  const auto file = dir / "out.mcap";
  {
    auto w = McapWriter::open(file);
    ASSERT_TRUE(w);
    const auto s = (*w)->addSchema(kPathType, "ros2msg", ros2MessageDefinition(kPathType));
    const auto c = (*w)->addChannel("/path", *s, "cdr");
    ASSERT_TRUE((*w)->addMessage(*c, 1, 1, encodePath("world", {})));
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
}

TEST(McapWriter, UnwritablePathIsAnErrorNamingIt) {
  const auto dir = test::scratchDir("mcap_writer_unwritable");
  std::ofstream(dir / "a_file") << "x";
  const auto file = dir / "a_file" / "out.mcap";
  const auto w = McapWriter::open(file);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.message().rfind(file.string() + ": ", 0), 0u) << w.message();
  EXPECT_FALSE(McapWriter::open(dir / "x.mcap", {"ros2", "dsvio", "lz4", 1000}));
}

}  // namespace
}  // namespace dsvio::ros2
