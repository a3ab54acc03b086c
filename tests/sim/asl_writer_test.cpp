// ASL writer: nothing that looks like a dataset exists before finish(); an abandoned writer leaves
// no folder at all; finished files hold the values written (IMU and 17-column ground truth).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/test_data.hpp"
#include "io/euroc_dataset.hpp"
#include "io/trajectory_io.hpp"
#include "sim/asl_writer.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {
namespace fs = std::filesystem;

ImageU8 smallImage(int w, int h, std::uint8_t v) {
  ImageU8 img;
  img.width = w;
  img.height = h;
  img.pixels.assign(static_cast<size_t>(w) * h, v);
  for (size_t i = 0; i < img.pixels.size(); i += 7) img.pixels[i] = 255;
  return img;
}

TEST(AslWriter, AbandonedWriterLeavesNoFolder) {
  const fs::path dir = test::scratchDir("asl_abandon") / "seq";
  {
    auto w = AslWriter::create(dir, false);
    ASSERT_TRUE(w.isOk()) << w.message();
    ASSERT_TRUE(w->writeImage(0, 1000, smallImage(16, 8, 10)).isOk());
    EXPECT_TRUE(fs::exists(dir.string() + ".partial"));
    EXPECT_FALSE(fs::exists(dir));
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
}

TEST(AslWriter, FinishedFolderHoldsTheWrittenValues) {
  const fs::path dir = test::scratchDir("asl_values") / "seq";
  StereoRigCalibration rig = scaledRig(eurocDefaultRig(), 16.0 / 752.0);
  auto w = AslWriter::create(dir / "", false);  // a trailing separator names the same folder
  ASSERT_TRUE(w.isOk()) << w.message();
  EXPECT_EQ(w->finalDir(), dir);
  std::vector<ImuSample> imu;
  std::vector<GroundTruthState> truth;
  for (int k = 0; k < 20; ++k) {
    const TimeNs t = 1'600'000'000'000'000'000 + 5'000'000LL * k;
    ImuSample s;
    s.t_ns = t;
    s.w_radps = Eigen::Vector3d(0.1 * k, -0.2, 0.3 + 1e-9 * k);
    s.a_mps2 = Eigen::Vector3d(9.81, 0.01 * k, -0.5);
    imu.push_back(s);
    GroundTruthState g;
    g.t_ns = t;
    g.pose.p_IinG = Eigen::Vector3d(1.0 + 0.01 * k, -2.0, 0.5);
    g.pose.q_ItoG =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d(1, 2, 3).normalized()));
    g.v_IinG = Eigen::Vector3d(2.0, 0.0, -0.1 * k);
    g.b_g = Eigen::Vector3d(1e-3, -2e-3, 3e-3 * k);
    g.b_a = Eigen::Vector3d(0.05, 0.06, -0.07);
    truth.push_back(g);
    if (k % 10 == 0) {
      for (int c = 0; c < 2; ++c) ASSERT_TRUE(w->writeImage(c, t, smallImage(16, 10, 40)).isOk());
    }
  }
  ASSERT_TRUE(w->finish(rig, 20.0, imu, truth, "test\n").isOk());
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));

  auto ds = io::EurocDataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  EXPECT_EQ(ds->size(), 2u);
  ASSERT_EQ(ds->imu().size(), imu.size());
  ASSERT_EQ(ds->groundTruth().size(), truth.size());
  for (size_t k = 0; k < imu.size(); ++k) {
    EXPECT_EQ(ds->imu()[k].t_ns, imu[k].t_ns);
    EXPECT_TRUE(ds->imu()[k].w_radps.isApprox(imu[k].w_radps, 1e-11));
    EXPECT_TRUE(ds->imu()[k].a_mps2.isApprox(imu[k].a_mps2, 1e-11));
    const GroundTruthState& g = ds->groundTruth()[k];
    EXPECT_LT((g.pose.p_IinG - truth[k].pose.p_IinG).norm(), 1e-8);
    EXPECT_LT(g.pose.q_ItoG.angularDistance(truth[k].pose.q_ItoG), 1e-10);
    EXPECT_LT((*g.v_IinG - *truth[k].v_IinG).norm(), 1e-8);
    EXPECT_LT((*g.b_g - *truth[k].b_g).norm(), 1e-12);
    EXPECT_LT((*g.b_a - *truth[k].b_a).norm(), 1e-12);
  }
  auto pair = ds->loadStereo(1);
  ASSERT_TRUE(pair.isOk()) << pair.message();
  EXPECT_EQ(pair->left.pixels, smallImage(16, 10, 40).pixels);  // PNG is lossless
  // A second writer to the same folder refuses to start.
  EXPECT_FALSE(AslWriter::create(dir, false).isOk());
}

}  // namespace
}  // namespace dsvio::sim
