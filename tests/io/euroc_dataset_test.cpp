#include "io/euroc_dataset.hpp"

#include <gtest/gtest.h>

#include "fixture.hpp"

namespace dsvio::io {
namespace {

using test::FixtureSpec;
using test::writeFixtureDataset;
using test::writeText;

std::string mustFail(const std::filesystem::path& dir) {
  auto ds = EurocDataset::open(dir);
  EXPECT_FALSE(ds.isOk());
  if (ds.isOk()) return "";
  EXPECT_TRUE(test::isOneLine(ds.message())) << ds.message();
  return ds.message();
}

TEST(EurocDataset, OpensFixtureFromEitherFolder) {
  FixtureSpec spec;
  const auto root = writeFixtureDataset("ds_ok", spec);
  for (const auto& dir : {root, root / "mav0"}) {
    auto ds = EurocDataset::open(dir);
    ASSERT_TRUE(ds.isOk()) << ds.message();
    EXPECT_EQ(ds->mav0Dir(), root / "mav0");
    ASSERT_EQ(ds->size(), 6u);
    EXPECT_EQ(ds->frames()[1].t_ns, spec.t0_ns + spec.frame_period_ns);
    EXPECT_EQ(ds->frames()[1].left.filename(), std::to_string(ds->frames()[1].t_ns) + ".png");
    EXPECT_EQ(ds->frames()[1].right.parent_path().parent_path().filename(), "cam1");
    // IMU from 100 ms before the first image to 100 ms after the last, every 5 ms.
    EXPECT_EQ(ds->imu().size(), static_cast<size_t>((250 + 200) / 5 + 1));
    EXPECT_EQ(ds->imu().front().t_ns, spec.t0_ns - spec.imu_lead_ns);
    EXPECT_EQ(ds->imu().front().a_mps2.x(), 9.81);
    EXPECT_EQ(ds->groundTruth().size(), ds->imu().size());
    EXPECT_EQ(ds->groundTruthForm(), GroundTruthForm::kPoseOnly);
    EXPECT_EQ(ds->calibration().cam0.width, 40);
    EXPECT_TRUE(ds->warnings().empty());
  }
}

TEST(EurocDataset, LoadsStereoPairsLazily) {
  const auto root = writeFixtureDataset("ds_load");
  auto ds = EurocDataset::open(root);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  auto pair = ds->loadStereo(2);
  ASSERT_TRUE(pair.isOk()) << pair.message();
  EXPECT_EQ(pair->t_ns, ds->frames()[2].t_ns);
  EXPECT_EQ(pair->left.width, 40);
  EXPECT_EQ(pair->left.height, 30);
  // Pixel values as written by the fixture: (x*5 + y*3 + i*7 + cam) % 256.
  EXPECT_EQ(pair->left.at(3, 4), (3 * 5 + 4 * 3 + 2 * 7 + 0) % 256);
  EXPECT_EQ(pair->right.at(39, 29), (39 * 5 + 29 * 3 + 2 * 7 + 1) % 256);
  EXPECT_FALSE(ds->loadStereo(6).isOk());
}

TEST(EurocDataset, LeftOnlyFramesHaveCam1Absent) {
  const auto root = writeFixtureDataset("ds_unpaired");
  // Drop cam1's third image row (line 4 of its data.csv).
  const auto csv = root / "mav0" / "cam1" / "data.csv";
  std::string text = test::readText(csv);
  const size_t a = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);
  const size_t b = text.find('\n', a + 1);
  const std::string dropped = text.substr(a + 1, b - a);
  text.erase(a + 1, b - a);
  writeText(csv, text);
  auto ds = EurocDataset::open(root);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  EXPECT_EQ(ds->size(), 6u);  // the left-only frame is kept, with cam1 absent
  EXPECT_EQ(ds->cam0Count(), 6u);
  EXPECT_EQ(ds->cam1Count(), 5u);
  EXPECT_EQ(ds->cam0OnlyCount(), 1u);
  ASSERT_EQ(ds->warnings().size(), 1u);
  EXPECT_NE(ds->warnings()[0].find("cam0/data.csv: 1 frame(s) have no cam1 frame"),
            std::string::npos)
      << ds->warnings()[0];
  EXPECT_NE(ds->warnings()[0].find("line 4"), std::string::npos);
  EXPECT_NE(ds->warnings()[0].find("run on cam0 alone"), std::string::npos);
  for (size_t k = 0; k < ds->frames().size(); ++k) {
    const StereoFrame& f = ds->frames()[k];
    const bool left_only = dropped.find(std::to_string(f.t_ns)) == 0u;
    EXPECT_EQ(f.right.empty(), left_only) << k;
    auto images = ds->loadStereo(k);
    ASSERT_TRUE(images.isOk()) << images.message();
    EXPECT_FALSE(images->left.empty());
    EXPECT_EQ(images->right.empty(), left_only) << k;
  }
}

TEST(EurocDataset, MissingGroundTruthIsANoteAndMocapIsFound) {
  FixtureSpec spec;
  spec.ground_truth = false;
  const auto root = writeFixtureDataset("ds_no_gt", spec);
  auto ds = EurocDataset::open(root);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  EXPECT_TRUE(ds->groundTruth().empty());
  EXPECT_EQ(ds->groundTruthForm(), GroundTruthForm::kNone);
  ASSERT_EQ(ds->warnings().size(), 1u);
  EXPECT_NE(ds->warnings()[0].find("no ground truth"), std::string::npos);

  // vicon0 with a marker offset: body pose = marker pose * T_BS^-1.
  writeText(root / "mav0" / "vicon0" / "data.csv",
            "#t,x,y,z,qw,qx,qy,qz\n1000000000000,1,2,3,1,0,0,0\n");
  writeText(
      root / "mav0" / "vicon0" / "sensor.yaml",
      "%YAML:1.0\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1,0,0,0.5, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n");
  auto with_vicon = EurocDataset::open(root);
  ASSERT_TRUE(with_vicon.isOk()) << with_vicon.message();
  ASSERT_EQ(with_vicon->groundTruth().size(), 1u);
  EXPECT_EQ(with_vicon->groundTruthFile().parent_path().filename(), "vicon0");
  EXPECT_LT((with_vicon->groundTruth()[0].pose.p_IinG - Eigen::Vector3d(0.5, 2, 3)).norm(), 1e-15);
}

TEST(EurocDataset, KalibrCalibrationOverridesSensorYaml) {
  const auto root = writeFixtureDataset("ds_kalibr");
  // Kalibr files for the fixture's 40x30 cameras, written by dsvio's own Kalibr writer.
  auto ds = EurocDataset::open(root);
  ASSERT_TRUE(ds.isOk());
  StereoRigCalibration rig = ds->calibration();
  rig.imu_rate_hz = 100;
  rig.cam0.fx = 41.5;
  std::filesystem::create_directories(root / "calib");
  ASSERT_TRUE(writeKalibrCamchain(root / "calib" / "camchain-imucam.yaml", rig).isOk());
  ASSERT_TRUE(writeKalibrImu(root / "calib" / "imu.yaml", rig).isOk());
  EurocOpenOptions options;
  options.calibration.camchain = root / "calib" / "camchain-imucam.yaml";
  auto with_kalibr = EurocDataset::open(root, options);
  ASSERT_TRUE(with_kalibr.isOk()) << with_kalibr.message();
  EXPECT_EQ(with_kalibr->calibration().cam0.fx, 41.5);
  EXPECT_EQ(with_kalibr->calibration().imu_rate_hz, 100.0);
  EXPECT_NE(with_kalibr->calibrationSource().find("imu.yaml"), std::string::npos);
}

TEST(EurocDatasetErrors, MissingFolder) {
  const auto dir = test::scratchDir("ds_missing") / "does_not_exist";
  EXPECT_EQ(mustFail(dir), dir.string() + ": no such folder");
  const auto empty = test::scratchDir("ds_empty");
  EXPECT_NE(mustFail(empty).find("not a EuRoC ASL folder"), std::string::npos);
  writeText(empty / "file.txt", "x");
  EXPECT_EQ(mustFail(empty / "file.txt"), (empty / "file.txt").string() + ": is not a folder");
}

TEST(EurocDatasetErrors, BadImuRows) {
  struct Case {
    const char* row;  // replaces line 5 of imu0/data.csv
    const char* expected;
  };
  const TimeNs t3 = FixtureSpec{}.t0_ns - FixtureSpec{}.imu_lead_ns + 3 * 5'000'000;
  const std::string back = std::to_string(t3 - 10'000'000) + ",0,0,0,0,0,0";
  const std::string dup = std::to_string(t3 - 5'000'000) + ",0,0,0,0,0,0";
  const std::string nan = std::to_string(t3) + ",0,0,0,nan,0,0";
  const std::string cols = std::to_string(t3) + ",0,0,0,0,0";
  const std::string text = std::to_string(t3) + ",0,0,zero,0,0,0";
  const std::pair<std::string, std::string> cases[] = {
      {back, ":5: timestamp " + std::to_string(t3 - 10'000'000) + " goes backwards"},
      {dup, ":5: timestamp " + std::to_string(t3 - 5'000'000) + " is duplicated"},
      {nan, ":5: column 5 (a_x [m/s^2]): 'nan' is not finite"},
      {cols, ":5: expected 7 columns, found 6"},
      {text, ":5: column 4 (w_z [rad/s]): 'zero' is not a number"},
  };
  int k = 0;
  for (const auto& [row, expected] : cases) {
    const auto root = writeFixtureDataset("ds_bad_imu" + std::to_string(k++));
    const auto csv = root / "mav0" / "imu0" / "data.csv";
    test::replaceLine(csv, 5, row);
    const std::string message = mustFail(root);
    EXPECT_EQ(message.rfind(csv.string() + expected, 0), 0u) << message;
  }
}

TEST(EurocDatasetErrors, ImageListProblems) {
  const auto root = writeFixtureDataset("ds_missing_image");
  const auto cam1 = root / "mav0" / "cam1";
  const std::string name =
      std::to_string(FixtureSpec{}.t0_ns + 2 * FixtureSpec{}.frame_period_ns) + ".png";
  std::filesystem::remove(cam1 / "data" / name);
  EXPECT_EQ(mustFail(root), (cam1 / "data.csv").string() + ":4: image " +
                                (cam1 / "data" / name).string() + " does not exist");

  const auto root2 = writeFixtureDataset("ds_bad_csv");
  test::replaceLine(root2 / "mav0" / "cam0" / "data.csv", 3, "123,a.png,extra");
  EXPECT_EQ(mustFail(root2),
            (root2 / "mav0" / "cam0" / "data.csv").string() + ":3: expected 2 columns, found 3");
  test::replaceLine(root2 / "mav0" / "cam0" / "data.csv", 3, "12x3,a.png");
  EXPECT_NE(mustFail(root2).find("data.csv:3: column 1 (timestamp [ns]): '12x3'"),
            std::string::npos);
}

TEST(EurocDatasetErrors, CorruptAndWrongSizeImages) {
  const auto root = writeFixtureDataset("ds_corrupt");
  auto ds = EurocDataset::open(root);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  const auto corrupt = ds->frames()[1].right;
  writeText(corrupt, "\x89PNG\r\n\x1a\n this is not really a png file, just garbage bytes");
  // A corrupt right image is cam1 absent in that frame, not an error.
  auto pair = ds->loadStereo(1);
  ASSERT_TRUE(pair.isOk()) << pair.message();
  EXPECT_TRUE(pair->right.empty());
  EXPECT_FALSE(pair->left.empty());
  const auto corrupt_left = ds->frames()[1].left;
  writeText(corrupt_left, "\x89PNG\r\n\x1a\n this is not really a png file, just garbage bytes");
  pair = ds->loadStereo(1);
  ASSERT_FALSE(pair.isOk());
  EXPECT_EQ(pair.message().rfind(corrupt_left.string() + ": cannot decode image", 0), 0u)
      << pair.message();
  EXPECT_TRUE(test::isOneLine(pair.message()));
  EXPECT_TRUE(ds->loadStereo(0).isOk());  // the others still load

  // A real PNG cut short, and one with a flipped byte inside its image data.
  const auto cut = ds->frames()[2].left;
  std::string png = test::readText(cut);
  writeText(cut, png.substr(0, png.size() / 2));
  EXPECT_EQ(ds->loadStereo(2).message(),
            cut.string() + ": cannot decode image: PNG file is truncated");
  png[png.size() / 2] = static_cast<char>(png[png.size() / 2] ^ 0x55);
  writeText(cut, png);
  EXPECT_EQ(
      ds->loadStereo(2).message().rfind(cut.string() + ": cannot decode image: PNG chunk ", 0), 0u);
  EXPECT_NE(ds->loadStereo(2).message().find("bad CRC"), std::string::npos);
  writeText(cut, "no image at all");
  EXPECT_EQ(ds->loadStereo(2).message(),
            cut.string() + ": cannot decode image (corrupt or not an image)");

  const auto wrong = ds->frames()[3].left;
  test::writePngImage(wrong, cv::Mat(20, 40, CV_8UC1, cv::Scalar(128)));
  auto small = ds->loadStereo(3);
  ASSERT_FALSE(small.isOk());
  EXPECT_EQ(small.message(), wrong.string() + ": image is 40x20 but the calibration says 40x30");

  std::filesystem::remove(ds->frames()[4].left);  // removed after open()
  EXPECT_EQ(ds->loadStereo(4).message(),
            ds->frames()[4].left.string() + ": image file does not exist");
}

TEST(EurocDatasetErrors, CalibrationProblemsNameTheFile) {
  const auto root = writeFixtureDataset("ds_bad_yaml");
  const auto yaml = root / "mav0" / "cam1" / "sensor.yaml";
  writeText(yaml, test::eurocCamYaml(1, "[40, 30]", "omit"));
  EXPECT_EQ(mustFail(root), yaml.string() + ": missing key 'intrinsics'");
  writeText(yaml, test::eurocCamYaml(1, "[64, 30]", "[40.0, 40.0, 20.0, 15.0]"));
  EXPECT_NE(mustFail(root).find("resolutions differ"), std::string::npos);
  std::filesystem::remove(yaml);
  EXPECT_EQ(mustFail(root), yaml.string() + ": cannot open file");
}

}  // namespace
}  // namespace dsvio::io
