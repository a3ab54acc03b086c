#include "io/dataset_summary.hpp"

#include <gtest/gtest.h>

#include "fixture.hpp"

namespace dsvio::io {
namespace {

using test::FixtureSpec;
using test::writeFixtureDataset;

bool anyContains(const std::vector<std::string>& list, const std::string& needle) {
  for (const auto& s : list) {
    if (s.find(needle) != std::string::npos) return true;
  }
  return false;
}

TEST(SummarizeStream, RatesSpansAndGapsFromTimestamps) {
  // 0, 10, 20, 30, 60 ms: span 60 ms, 4 intervals, median 10 ms, largest gap 30 ms before 60 ms.
  const StreamSummary s = summarizeStream({0, 10'000'000, 20'000'000, 30'000'000, 60'000'000});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.span_s, 0.06);
  EXPECT_DOUBLE_EQ(s.rate_hz, 4 / 0.06);
  EXPECT_DOUBLE_EQ(s.median_period_s, 0.01);
  EXPECT_DOUBLE_EQ(s.max_gap_s, 0.03);
  EXPECT_EQ(s.max_gap_at_ns, 60'000'000);
  EXPECT_EQ(summarizeStream({}).count, 0u);
  EXPECT_EQ(summarizeStream({5}).rate_hz, 0.0);
}

TEST(DatasetSummary, CleanFixtureHasNoProblems) {
  FixtureSpec spec;
  auto ds = EurocDataset::open(writeFixtureDataset("sum_clean", spec));
  ASSERT_TRUE(ds.isOk()) << ds.message();
  const DatasetSummary s = summarizeDataset(*ds);
  EXPECT_EQ(s.stereo.count, 6u);
  EXPECT_DOUBLE_EQ(s.stereo.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(s.stereo.span_s, 0.25);
  EXPECT_EQ(s.imu.count, 91u);
  EXPECT_DOUBLE_EQ(s.imu.rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(s.imu.span_s, 0.45);
  EXPECT_TRUE(s.imu_covers_frames);
  EXPECT_TRUE(s.ground_truth_covers_frames);
  EXPECT_EQ(s.ground_truth.count, 91u);
  EXPECT_EQ(s.cam0.width, 40);
  EXPECT_EQ(s.cam0.distortion, "radtan");
  EXPECT_NEAR(s.baseline_m, 0.110078, 1e-6);  // EuRoC's T_BS in the fixture yaml
  EXPECT_TRUE(s.problems.empty()) << s.problems.front();
}

TEST(DatasetSummary, FindsImuAndFrameProblems) {
  FixtureSpec spec;
  spec.frames = 10;
  spec.imu_lead_ns = -20'000'000;  // IMU starts 20 ms after the first image, ends 20 ms early
  const auto root = writeFixtureDataset("sum_problems", spec);
  const auto mav0 = root / "mav0";
  // An IMU gap of 25 ms (5 periods): remove 4 rows in the middle (lines 20..23).
  std::string imu = test::readText(mav0 / "imu0" / "data.csv");
  size_t pos = 0;
  for (int line = 1; line < 20; ++line) pos = imu.find('\n', pos) + 1;
  size_t end = pos;
  for (int k = 0; k < 4; ++k) end = imu.find('\n', end) + 1;
  imu.erase(pos, end - pos);
  test::writeText(mav0 / "imu0" / "data.csv", imu);
  // Frames 4 and 5 missing from both cameras (a 150 ms stereo gap), frame 7 only in cam0.
  for (const char* cam : {"cam0", "cam1"}) {
    std::string csv = test::readText(mav0 / cam / "data.csv");
    for (int i : {4, 5, 7}) {
      if (i == 7 && std::string(cam) == "cam0") continue;
      const std::string row = std::to_string(spec.t0_ns + i * spec.frame_period_ns);
      const size_t at = csv.find(row);
      csv.erase(at, csv.find('\n', at) + 1 - at);
    }
    test::writeText(mav0 / cam / "data.csv", csv);
  }
  std::filesystem::remove_all(mav0 / "state_groundtruth_estimate0");
  auto ds = EurocDataset::open(root);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  const DatasetSummary s = summarizeDataset(*ds);
  EXPECT_EQ(s.stereo.count, 8u);  // 7 is a left-only frame
  EXPECT_EQ(s.cam0_frames, 8u);
  EXPECT_EQ(s.cam1_frames, 7u);
  EXPECT_EQ(s.dropped_frames, 2u);  // 4 and 5 (a 150 ms gap); 7 is kept with cam1 absent
  EXPECT_EQ(s.imu_gaps, 1u);
  EXPECT_DOUBLE_EQ(s.imu.max_gap_s, 0.025);
  EXPECT_FALSE(s.imu_covers_frames);
  EXPECT_TRUE(anyContains(s.problems, "IMU starts 0.020 s after the first image"));
  EXPECT_TRUE(anyContains(s.problems, "IMU ends 0.020 s before the last image"));
  EXPECT_TRUE(
      anyContains(s.problems, "1 IMU gap(s) longer than 3 sample periods (largest 0.0250 s"));
  EXPECT_TRUE(anyContains(s.problems, "have no cam1 frame"));
  EXPECT_TRUE(anyContains(s.problems, "no ground truth"));
  EXPECT_TRUE(anyContains(s.problems, "stereo frame(s) missing"));
}

TEST(DatasetSummary, GroundTruthNotCoveringAndBadFirstImage) {
  const auto root = writeFixtureDataset("sum_gt");
  const auto mav0 = root / "mav0";
  // Ground truth only over the first 100 ms of a 250 ms image span.
  test::writeText(
      mav0 / "state_groundtruth_estimate0" / "data.csv",
      "#t,x,y,z,qw,qx,qy,qz\n1000000000000,0,0,0,1,0,0,0\n1000100000000,0,0,0,1,0,0,0\n");
  auto ds = EurocDataset::open(root);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  test::writePngImage(ds->frames()[0].left, cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
  const DatasetSummary s = summarizeDataset(*ds);
  EXPECT_FALSE(s.ground_truth_covers_frames);
  EXPECT_TRUE(anyContains(s.problems, "ground truth ends 0.150 s before the last image"));
  EXPECT_TRUE(anyContains(s.problems, "first stereo pair: "));
  EXPECT_TRUE(anyContains(s.problems, "image is 10x10"));
}

}  // namespace
}  // namespace dsvio::io
