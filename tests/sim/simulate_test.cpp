// The whole simulator run: output round-trips through the io reader (frame, IMU and 17-column
// ground-truth counts, timestamps on the camera/IMU grid, calibration as written); one seed gives
// identical bytes, another seed different ones; bad trajectories give one-line errors and leave no
// output folder that looks complete.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/file_tree.hpp"
#include "common/test_data.hpp"
#include "io/euroc_dataset.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {
namespace fs = std::filesystem;
using dsvio::test::readTree;

SimConfig shortConfig(std::uint64_t seed) {
  SimConfig c;
  c.profile = "handheld";
  c.duration_s = 1.5;
  c.seed = seed;
  c.rig = scaledRig(eurocDefaultRig(), 0.5);  // 376×240 keeps the test fast
  return c;
}

void expectNoOutput(const fs::path& out) {
  EXPECT_FALSE(fs::exists(out)) << out;
  EXPECT_FALSE(fs::exists(out.string() + ".partial")) << out;
}

TEST(Simulate, OutputRoundTripsThroughTheEurocReader) {
  const fs::path out = test::scratchDir("sim_roundtrip") / "seq";
  const SimConfig cfg = shortConfig(7);
  auto summary = simulate(cfg, out);
  ASSERT_TRUE(summary.isOk()) << summary.message();
  EXPECT_EQ(summary->frames, 30u);        // 1.5 s at 20 Hz
  EXPECT_EQ(summary->imu_samples, 300u);  // 1.5 s at 200 Hz
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));

  auto ds = io::EurocDataset::open(out);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  EXPECT_EQ(ds->size(), 30u);
  EXPECT_EQ(ds->cam0Count(), 30u);
  EXPECT_EQ(ds->cam1Count(), 30u);
  ASSERT_EQ(ds->imu().size(), 300u);
  ASSERT_EQ(ds->groundTruth().size(), 300u);
  EXPECT_EQ(ds->groundTruthForm(), io::GroundTruthForm::kFull);
  EXPECT_TRUE(ds->groundTruth()[0].b_a.has_value());

  // Stamps: cameras every 50 ms exactly, each on an IMU sample; IMU every 5 ms.
  std::set<TimeNs> imu_stamps;
  for (size_t i = 0; i < ds->imu().size(); ++i) {
    imu_stamps.insert(ds->imu()[i].t_ns);
    if (i > 0) {
      EXPECT_EQ(ds->imu()[i].t_ns - ds->imu()[i - 1].t_ns, 5'000'000);
    }
  }
  for (size_t j = 0; j < ds->size(); ++j) {
    EXPECT_EQ(ds->frames()[j].t_ns, ds->frames()[0].t_ns + static_cast<TimeNs>(j) * 50'000'000);
    EXPECT_EQ(imu_stamps.count(ds->frames()[j].t_ns), 1u);
  }
  EXPECT_EQ(ds->frames()[0].t_ns, ds->imu()[0].t_ns);
  EXPECT_EQ(ds->groundTruth()[0].t_ns, ds->imu()[0].t_ns);

  // The ground-truth file has EuRoC's 17 columns.
  std::ifstream gt(out / "mav0/state_groundtruth_estimate0/data.csv");
  std::string header, row;
  std::getline(gt, header);
  std::getline(gt, row);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 16);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 16);

  // Calibration read back equals the rig simulated (both file families).
  for (const StereoRigCalibration& rig :
       {ds->calibration(),
        *io::readKalibrCalibration(out / "camchain-imucam.yaml", out / "imu.yaml")}) {
    for (int c = 0; c < 2; ++c) {
      const CameraIntrinsics& a = c == 0 ? rig.cam0 : rig.cam1;
      const CameraIntrinsics& b = c == 0 ? cfg.rig.cam0 : cfg.rig.cam1;
      EXPECT_EQ(a.width, b.width);
      EXPECT_EQ(a.height, b.height);
      EXPECT_NEAR(a.fx, b.fx, 1e-9);
      EXPECT_NEAR(a.cy, b.cy, 1e-9);
      EXPECT_EQ(a.distortion, b.distortion);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(a.coeffs[k], b.coeffs[k], 1e-12);
    }
    EXPECT_TRUE(rig.T_C0toI.isApprox(cfg.rig.T_C0toI, 1e-9));
    EXPECT_TRUE(rig.T_C1toI.isApprox(cfg.rig.T_C1toI, 1e-9));
    EXPECT_NEAR(rig.imu_noise.gyro_noise_density, cfg.rig.imu_noise.gyro_noise_density, 1e-15);
  }
  auto pair = ds->loadStereo(5);
  ASSERT_TRUE(pair.isOk()) << pair.message();
  EXPECT_EQ(pair->left.width, 376);
  EXPECT_EQ(pair->right.height, 240);
}

TEST(Simulate, OneSeedGivesIdenticalBytesAnotherSeedDifferent) {
  const fs::path dir = test::scratchDir("sim_determinism");
  SimConfig cfg = shortConfig(3);
  cfg.duration_s = 1.0;
  cfg.photometric.blur_exposure_s = 0.004;  // the blur path too
  cfg.photometric.blur_samples = 2;
  ASSERT_TRUE(simulate(cfg, dir / "a").isOk());
  ASSERT_TRUE(simulate(cfg, dir / "b").isOk());
  cfg.seed = 4;
  ASSERT_TRUE(simulate(cfg, dir / "c").isOk());
  const auto a = readTree(dir / "a"), b = readTree(dir / "b"), c = readTree(dir / "c");
  ASSERT_GT(a.size(), 40u);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(a.at("mav0/imu0/data.csv"), c.at("mav0/imu0/data.csv"));
  size_t differing_png = 0;
  for (const auto& [name, bytes] : a) {
    if (name.size() > 4 && name.substr(name.size() - 4) == ".png" && c.count(name) &&
        c.at(name) != bytes) {
      ++differing_png;
    }
  }
  EXPECT_EQ(differing_png, 40u) << "every image differs with another seed (scene, motion, noise)";
}

TEST(Simulate, RefusesAnExistingOutputUnlessOverwriting) {
  const fs::path dir = test::scratchDir("sim_existing");
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "keep.txt") << "mine";
  SimConfig cfg = shortConfig(1);
  cfg.duration_s = 0.5;
  const auto r = simulate(cfg, dir / "out");
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("already exists"), std::string::npos) << r.message();
  EXPECT_TRUE(fs::exists(dir / "out" / "keep.txt"));
  EXPECT_FALSE(fs::exists(dir / "out.partial"));
  cfg.overwrite = true;
  ASSERT_TRUE(simulate(cfg, dir / "out").isOk());
  EXPECT_FALSE(fs::exists(dir / "out" / "keep.txt"));
  EXPECT_TRUE(fs::exists(dir / "out" / "mav0" / "imu0" / "data.csv"));
}

double meanGrey(const ImageU8& img) {
  double sum = 0.0;
  for (std::uint8_t p : img.pixels) sum += p;
  return sum / static_cast<double>(img.pixels.size());
}

TEST(Simulate, PhotometricOptionsShowInTheImages) {
  // static-start holds the rig still, so the images differ only by the photometric options:
  // brightness ramps from 1 to 0.5 over the sequence, and cam1 gets 1.3x the gain of cam0.
  const fs::path out = test::scratchDir("sim_photometric") / "seq";
  SimConfig cfg = shortConfig(2);
  cfg.profile = "static-start";
  cfg.duration_s = 1.0;
  cfg.clean = true;  // fixed exposure: the realistic look's automatic exposure would compensate
  cfg.photometric = *parsePhotometric("gain1=1.3,brightness=ramp:0.5,noise=1");
  ASSERT_TRUE(simulate(cfg, out).isOk());
  auto ds = io::EurocDataset::open(out);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  const auto first = ds->loadStereo(0), last = ds->loadStereo(ds->size() - 1);
  ASSERT_TRUE(first.isOk() && last.isOk());
  // Last frame at 0.95 s: factor 1 - 0.5 * 0.95 (means scale linearly away from saturation).
  EXPECT_NEAR(meanGrey(last->left) / meanGrey(first->left), 1.0 - 0.5 * 0.95, 0.01);
  // cam1 sees nearly the same view: its mean is about 1.3x (some bright pixels saturate).
  const double ratio = meanGrey(first->right) / meanGrey(first->left);
  EXPECT_GT(ratio, 1.15);
  EXPECT_LT(ratio, 1.4);
}

// A TUM file with `n` poses at 200 Hz moving along x (optionally corrupted by `edit`).
fs::path writeTum(const fs::path& path, int n, int bad_line = -1, const std::string& bad = "") {
  std::ofstream f(path);
  f << "# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < n; ++i) {
    if (i == bad_line) {
      f << bad << "\n";
      continue;
    }
    char line[160];
    std::snprintf(line, sizeof line, "%.6f %.6f 0.5 1.0 0 0 0 1\n", 1000.0 + 0.005 * i, 0.002 * i);
    f << line;
  }
  return path;
}

TEST(Simulate, BadTrajectoriesGiveClearErrorsAndNoOutput) {
  const fs::path dir = test::scratchDir("sim_bad_input");
  struct Case {
    std::string name;
    fs::path file;
    double duration_s;
    std::string expect;  // part of the message
  };
  const std::vector<Case> cases = {
      {"empty", writeTum(dir / "empty.txt", 0), 0.0, "empty.txt"},
      {"too short", writeTum(dir / "short.txt", 5), 0.0, "short.txt"},
      {"nan", writeTum(dir / "nan.txt", 600, 100, "1000.5 nan 0.5 1.0 0 0 0 1"), 0.0, "nan.txt:"},
      {"non-increasing", writeTum(dir / "order.txt", 600, 100, "1000.1 0.2 0.5 1.0 0 0 0 1"), 0.0,
       "order.txt:"},
      {"duration beyond span", writeTum(dir / "span.txt", 600), 10.0, "outside the trajectory"},
      {"missing file", dir / "missing.txt", 0.0, "missing.txt"},
  };
  for (const Case& c : cases) {
    SimConfig cfg = shortConfig(1);
    cfg.trajectory_file = c.file;
    cfg.duration_s = c.duration_s;
    const fs::path out = dir / ("out_" + std::to_string(&c - cases.data()));
    const auto r = simulate(cfg, out);
    ASSERT_FALSE(r.isOk()) << c.name;
    std::printf("%s -> %s\n", c.name.c_str(), r.message().c_str());
    EXPECT_NE(r.message().find(c.expect), std::string::npos) << c.name << ": " << r.message();
    EXPECT_EQ(r.message().find('\n'), std::string::npos) << c.name;
    expectNoOutput(out);
  }
  // A start beyond the end is outside too.
  SimConfig cfg = shortConfig(1);
  cfg.trajectory_file = writeTum(dir / "ok.txt", 600);
  cfg.start_s = 5.0;
  ASSERT_FALSE(simulate(cfg, dir / "out_start").isOk());
  expectNoOutput(dir / "out_start");
  // ...while the same file with a fitting duration works.
  cfg.start_s = 0.5;
  cfg.duration_s = 1.0;
  auto ok = simulate(cfg, dir / "out_ok");
  ASSERT_TRUE(ok.isOk()) << ok.message();
  EXPECT_EQ(ok->frames, 20u);
}

}  // namespace
}  // namespace dsvio::sim
