// The real EuRoC subsets of ../shared/data (skipped with a message when absent).
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "io/dataset_summary.hpp"
#include "io/euroc_dataset.hpp"

namespace dsvio::io {
namespace {

TEST(EurocRealData, Mh01CountsRatesAndGroundTruthForm) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  auto ds = EurocDataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  EXPECT_EQ(ds->size(), 200u);
  EXPECT_EQ(ds->frames().front().t_ns, 1403636584763555584LL);
  ASSERT_EQ(ds->imu().size(), 2490u);
  EXPECT_EQ(ds->imu().front().t_ns, 1403636582768555392LL);  // ~2 s before the first image
  EXPECT_EQ(ds->imu().back().t_ns, 1403636595213555392LL);
  for (size_t i = 1; i < ds->imu().size(); ++i) {
    ASSERT_EQ(ds->imu()[i].t_ns - ds->imu()[i - 1].t_ns, 5'000'000) << i;  // EuRoC's 200 Hz clock
  }
  EXPECT_EQ(ds->groundTruthForm(), GroundTruthForm::kPoseOnly);
  EXPECT_EQ(ds->groundTruth().size(), 2490u);
  EXPECT_FALSE(ds->groundTruth().front().v_IinG.has_value());
  EXPECT_TRUE(ds->warnings().empty());
}

TEST(EurocRealData, Mh01CalibrationMatchesPublishedValues) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  auto ds = EurocDataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  const StereoRigCalibration& rig = ds->calibration();
  EXPECT_EQ(rig.cam0.width, 752);
  EXPECT_EQ(rig.cam0.height, 480);
  EXPECT_EQ(rig.cam0.fx, 458.654);
  EXPECT_EQ(rig.cam0.fy, 457.296);
  EXPECT_EQ(rig.cam0.cx, 367.215);
  EXPECT_EQ(rig.cam0.cy, 248.375);
  EXPECT_EQ(rig.cam0.distortion, DistortionModel::kRadtan);
  const std::array<double, 4> d0{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  EXPECT_EQ(rig.cam0.coeffs, d0);
  EXPECT_EQ(rig.cam1.fx, 457.587);
  EXPECT_EQ(rig.cam1.fy, 456.134);
  EXPECT_EQ(rig.cam1.cx, 379.999);
  EXPECT_EQ(rig.cam1.cy, 255.238);
  const std::array<double, 4> d1{-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05};
  EXPECT_EQ(rig.cam1.coeffs, d1);
  EXPECT_NEAR(rig.T_C0toC1().translation().norm(), 0.110, 0.001);
  // cam1 sits along cam0's +x: the right camera.
  EXPECT_LT(rig.T_C0toC1().translation().x(), -0.109);
  EXPECT_EQ(rig.imu_noise.gyro_noise_density, 1.6968e-04);
  EXPECT_EQ(rig.imu_noise.gyro_random_walk, 1.9393e-05);
  EXPECT_EQ(rig.imu_noise.accel_noise_density, 2.0e-3);
  EXPECT_EQ(rig.imu_noise.accel_random_walk, 3.0e-3);
  EXPECT_EQ(rig.imu_rate_hz, 200.0);
}

TEST(EurocRealData, Mh01LoadsAStereoPair) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  auto ds = EurocDataset::open(dir / "mav0");
  ASSERT_TRUE(ds.isOk()) << ds.message();
  auto pair = ds->loadStereo(100);
  ASSERT_TRUE(pair.isOk()) << pair.message();
  EXPECT_EQ(pair->t_ns, ds->frames()[100].t_ns);
  for (const ImageU8* img : {&pair->left, &pair->right}) {
    EXPECT_EQ(img->width, 752);
    EXPECT_EQ(img->height, 480);
    ASSERT_EQ(img->pixels.size(), 752u * 480u);
    // Not blank: a real machine-hall image has a wide spread of grey levels.
    double sum = 0, sum2 = 0;
    for (std::uint8_t p : img->pixels) sum += p, sum2 += double(p) * p;
    const double n = static_cast<double>(img->pixels.size());
    const double stddev = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    EXPECT_GT(stddev, 10.0);
  }
}

TEST(EurocRealData, Mh01SummaryHasNoProblems) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  auto ds = EurocDataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  const DatasetSummary s = summarizeDataset(*ds);
  EXPECT_EQ(s.stereo.count, 200u);
  EXPECT_NEAR(s.stereo.rate_hz, 20.0, 0.01);
  EXPECT_NEAR(s.imu.rate_hz, 200.0, 1e-9);
  EXPECT_EQ(s.imu_gaps, 0u);
  EXPECT_TRUE(s.imu_covers_frames);
  EXPECT_TRUE(s.ground_truth_covers_frames);
  EXPECT_EQ(s.ground_truth_form, GroundTruthForm::kPoseOnly);
  EXPECT_NEAR(s.baseline_m, 0.110, 0.001);
  EXPECT_TRUE(s.problems.empty()) << s.problems.front();
}

TEST(EurocRealData, V101WithOpenCvYamlHeadersLoads) {
  DSVIO_REQUIRE_EUROC(dir, "V1_01_easy_2s5");
  auto ds = EurocDataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  EXPECT_EQ(ds->size(), 50u);
  EXPECT_EQ(ds->imu().size(), 591u);
  EXPECT_EQ(ds->calibration().cam0.fx, 458.654);
  EXPECT_EQ(ds->calibration().imu_noise.gyro_noise_density, 1.6968e-04);
  EXPECT_EQ(ds->groundTruth().size(), 60u);
  auto pair = ds->loadStereo(0);
  ASSERT_TRUE(pair.isOk()) << pair.message();
  EXPECT_EQ(pair->left.width, 752);
}

}  // namespace
}  // namespace dsvio::io
