#include "io/trajectory_io.hpp"

#include <gtest/gtest.h>

#include "fixture.hpp"

namespace dsvio::io {
namespace {

using test::writeText;

std::vector<StampedPose> samplePoses() {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 20; ++i) {
    StampedPose p;
    p.t_ns = 1403636580838555392LL + i * 50'000'001LL;
    p.pose.p_IinG = Eigen::Vector3d(4.688319 + 0.1 * i, -1.786938 / (i + 1), 0.783338 * i);
    p.pose.q_ItoG =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i + 0.3, Eigen::Vector3d(1, 2, 3).normalized()));
    poses.push_back(p);
  }
  return poses;
}

void expectSamePoses(const std::vector<StampedPose>& a, const std::vector<StampedPose>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns);  // exact ns through 9-decimal seconds
    EXPECT_LT((a[i].pose.p_IinG - b[i].pose.p_IinG).cwiseAbs().maxCoeff(), 5e-10);
    EXPECT_LT((a[i].pose.q_ItoG.coeffs() - b[i].pose.q_ItoG.coeffs()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Tum, WriteReadRoundTripKeepsNanosecondsAndPrecision) {
  const auto dir = test::scratchDir("tum_roundtrip");
  const auto poses = samplePoses();
  ASSERT_TRUE(writeTum(dir / "est.txt", poses).isOk());
  EXPECT_FALSE(std::filesystem::exists(dir / "est.txt.tmp"));
  auto back = readTum(dir / "est.txt");
  ASSERT_TRUE(back.isOk()) << back.message();
  expectSamePoses(poses, *back);
  // The first data line, checked by hand: seconds with 9 decimals and qx qy qz qw order.
  const std::string text = test::readText(dir / "est.txt");
  EXPECT_NE(text.find("\n1403636580.838555392 4.688319000 -1.786938000 0.000000000 "),
            std::string::npos);
  const Eigen::Quaterniond q0 = poses[0].pose.q_ItoG;
  char qtext[128];
  std::snprintf(qtext, sizeof(qtext), "%.12f %.12f %.12f %.12f\n", q0.x(), q0.y(), q0.z(), q0.w());
  EXPECT_NE(text.find(qtext), std::string::npos);
}

TEST(Tum, ReadsCommentsExtraColumnsAndNormalizesQuaternions) {
  const auto path = test::scratchDir("tum_read") / "traj.txt";
  writeText(path,
            "# timestamp tx ty tz qx qy qz qw\n"
            "1.5 1 2 3 0 0 0 1 extra columns 7\n"
            "2.000000001 1 2 3 0 0 0.7071 0.7071\n");
  auto poses = readTum(path);
  ASSERT_TRUE(poses.isOk()) << poses.message();
  ASSERT_EQ(poses->size(), 2u);
  EXPECT_EQ((*poses)[0].t_ns, 1'500'000'000);
  EXPECT_EQ((*poses)[1].t_ns, 2'000'000'001);
  EXPECT_NEAR((*poses)[1].pose.q_ItoG.norm(), 1.0, 1e-15);
  EXPECT_NEAR((*poses)[1].pose.q_ItoG.z(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ((*poses)[0].pose.p_IinG, Eigen::Vector3d(1, 2, 3));
}

TEST(Tum, BadFilesGiveOneLineErrorsWithLine) {
  const auto dir = test::scratchDir("tum_bad");
  struct Case {
    const char* name;
    const char* text;
    const char* expected;  // after "<path>"
  };
  const Case cases[] = {
      {"empty.txt", "# only a comment\n\n", ": file holds no poses"},
      {"nan.txt", "1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n", ":2: column 2 (tx): 'nan' is not finite"},
      {"short.txt", "1 0 0 0 0 0 1\n", ":1: expected at least 8 columns"},
      {"text.txt", "1 0 0 zero 0 0 0 1\n", ":1: column 4 (tz): 'zero' is not a number"},
      {"back.txt", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", ":2: timestamp 1000000000 goes backwards"},
      {"dup.txt", "1 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n", ":2: timestamp 1000000000 is duplicated"},
      {"quat.txt", "1 0 0 0 0 0 0 0\n", ":1: quaternion is not unit"},
      {"time.txt", "1s 0 0 0 0 0 0 1\n", ":1: column 1 (timestamp [s])"},
  };
  for (const Case& c : cases) {
    writeText(dir / c.name, c.text);
    auto poses = readTum(dir / c.name);
    ASSERT_FALSE(poses.isOk()) << c.name;
    EXPECT_EQ(poses.message().rfind((dir / c.name).string() + c.expected, 0), 0u)
        << c.name << ": " << poses.message();
    EXPECT_TRUE(test::isOneLine(poses.message()));
  }
  EXPECT_FALSE(readTum(dir / "absent.txt").isOk());
}

TEST(TumWriter, StreamsAndFlushesEveryPose) {
  const auto path = test::scratchDir("tum_stream") / "live.txt";
  const auto poses = samplePoses();
  auto writer = TumWriter::open(path);
  ASSERT_TRUE(writer.isOk()) << writer.message();
  for (size_t i = 0; i < 5; ++i) ASSERT_TRUE(writer->append(poses[i]).isOk());
  // Before close, another reader already sees every appended pose (what a killed run leaves).
  auto partial = readTum(path);
  ASSERT_TRUE(partial.isOk()) << partial.message();
  expectSamePoses(std::vector<StampedPose>(poses.begin(), poses.begin() + 5), *partial);
  for (size_t i = 5; i < poses.size(); ++i) ASSERT_TRUE(writer->append(poses[i]).isOk());
  ASSERT_TRUE(writer->close().isOk());
  EXPECT_FALSE(writer->append(poses[0]).isOk());  // closed
  auto all = readTum(path);
  ASSERT_TRUE(all.isOk());
  expectSamePoses(poses, *all);
  EXPECT_FALSE(TumWriter::open(path.parent_path() / "no_dir" / "x.txt").isOk());
}

TEST(TumWriter, FailedWriteLeavesNoFile) {
  const auto dir = test::scratchDir("tum_fail");
  const Status s = writeTum(dir / "missing_dir" / "est.txt", samplePoses());
  EXPECT_FALSE(s.isOk());
  EXPECT_FALSE(std::filesystem::exists(dir / "missing_dir" / "est.txt"));
}

const char* const kGt17 =
    "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
    "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
    "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
    "b_a_RS_S_z [m s^-2]\n"
    "1403636580838555648,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,"
    "-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n"
    "1403636580843555328,4.688177,-1.786770,0.787923,0.534200,-0.153171,-0.827256,-0.082240,"
    "-0.029272,0.033992,0.804161,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n";

TEST(EurocGroundTruth, Reads17ColumnAndPoseOnlyForms) {
  const auto dir = test::scratchDir("gt_forms");
  writeText(dir / "gt17.csv", kGt17);
  auto full = readEurocGroundTruth(dir / "gt17.csv");
  ASSERT_TRUE(full.isOk()) << full.message();
  ASSERT_EQ(full->size(), 2u);
  const GroundTruthState& s = (*full)[0];
  EXPECT_EQ(s.t_ns, 1403636580838555648LL);
  EXPECT_EQ(s.pose.p_IinG, Eigen::Vector3d(4.688319, -1.786938, 0.783338));
  // q is w x y z in EuRoC: w = 0.534108 (normalized by its norm).
  const double n = std::sqrt(0.534108 * 0.534108 + 0.153029 * 0.153029 + 0.827383 * 0.827383 +
                             0.082152 * 0.082152);
  EXPECT_NEAR(s.pose.q_ItoG.w(), 0.534108 / n, 1e-15);
  EXPECT_NEAR(s.pose.q_ItoG.y(), -0.827383 / n, 1e-15);
  ASSERT_TRUE(s.v_IinG && s.b_g && s.b_a);
  EXPECT_EQ(*s.v_IinG, Eigen::Vector3d(-0.027876, 0.033207, 0.800006));
  EXPECT_EQ(*s.b_g, Eigen::Vector3d(-0.003172, 0.021267, 0.078502));
  EXPECT_EQ(*s.b_a, Eigen::Vector3d(-0.025266, 0.136696, 0.075593));

  writeText(dir / "gt8.csv", "#t,x,y,z,qw,qx,qy,qz\n10,1,2,3,1,0,0,0\n20,1,2,3,0,1,0,0\n");
  auto pose_only = readEurocGroundTruth(dir / "gt8.csv");
  ASSERT_TRUE(pose_only.isOk()) << pose_only.message();
  EXPECT_FALSE((*pose_only)[0].v_IinG.has_value());
  EXPECT_FALSE((*pose_only)[0].b_g.has_value());
  EXPECT_EQ((*pose_only)[1].pose.q_ItoG.x(), 1.0);

  writeText(dir / "mixed.csv", "10,1,2,3,1,0,0,0\n20,1,2,3,1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  auto mixed = readEurocGroundTruth(dir / "mixed.csv");
  ASSERT_FALSE(mixed.isOk());
  EXPECT_EQ(mixed.message(), (dir / "mixed.csv").string() + ":2: expected 8 columns, found 17");
  writeText(dir / "cols.csv", "10,1,2,3,1,0,0\n");
  EXPECT_EQ(readEurocGroundTruth(dir / "cols.csv").message(),
            (dir / "cols.csv").string() + ":1: expected 8 or 17 columns, found 7");
}

TEST(ReadTrajectory, DetectsEurocCsvAndTum) {
  const auto dir = test::scratchDir("traj_detect");
  writeText(dir / "gt.csv", kGt17);
  auto euroc = readTrajectory(dir / "gt.csv");
  ASSERT_TRUE(euroc.isOk()) << euroc.message();
  EXPECT_EQ((*euroc)[1].t_ns, 1403636580843555328LL);
  EXPECT_EQ((*euroc)[1].pose.p_IinG, Eigen::Vector3d(4.688177, -1.786770, 0.787923));
  const auto poses = samplePoses();
  ASSERT_TRUE(writeTum(dir / "est.tum", poses).isOk());
  auto tum = readTrajectory(dir / "est.tum");
  ASSERT_TRUE(tum.isOk()) << tum.message();
  expectSamePoses(poses, *tum);
  writeText(dir / "empty.txt", "");
  EXPECT_FALSE(readTrajectory(dir / "empty.txt").isOk());
}

TEST(EurocImu, ReadsAndRejectsBadRows) {
  const auto dir = test::scratchDir("imu_read");
  writeText(dir / "ok.csv", "#t,wx,wy,wz,ax,ay,az\n10,0.1,0.2,0.3,9.8,0.1,-0.2\n15,1,2,3,4,5,6\n");
  auto imu = readEurocImu(dir / "ok.csv");
  ASSERT_TRUE(imu.isOk()) << imu.message();
  ASSERT_EQ(imu->size(), 2u);
  EXPECT_EQ((*imu)[0].w_radps, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ((*imu)[0].a_mps2, Eigen::Vector3d(9.8, 0.1, -0.2));
  EXPECT_EQ((*imu)[1].t_ns, 15);
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"10,0,0,0,0,0,0\n5,0,0,0,0,0,0\n", ":2: timestamp 5 goes backwards"},
      {"10,0,0,0,0,0,0\n10,0,0,0,0,0,0\n", ":2: timestamp 10 is duplicated"},
      {"10,0,0,0,0,NaN,0\n", ":1: column 6 (a_y [m/s^2]): 'NaN' is not finite"},
      {"10,0,0,0,0,inf,0\n", ":1: column 6 (a_y [m/s^2]): 'inf' is not finite"},
      {"10,0,0,0,0,0\n", ":1: expected 7 columns, found 6"},
      {"10,0,x,0,0,0,0\n", ":1: column 3 (w_y [rad/s]): 'x' is not a number"},
      {"#header only\n", ": file holds no IMU samples"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const auto path = dir / ("bad" + std::to_string(k++) + ".csv");
    writeText(path, c.text);
    auto r = readEurocImu(path);
    ASSERT_FALSE(r.isOk()) << c.text;
    EXPECT_EQ(r.message().rfind(path.string() + c.expected, 0), 0u) << r.message();
  }
}

}  // namespace
}  // namespace dsvio::io
