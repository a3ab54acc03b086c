// The true rig against the written calibration: exact when clean; Kalibr-sized errors inside
// their documented ranges (measured between the two rigs, not read back from the draw); an
// --extrinsic-error fault of exactly the asked size that moves both cameras together (stereo
// unchanged); one seed one rig. And --timeshift-ms: an image at stamp t shows the pose at t + shift
// (the shifted sequence's images equal those of the unshifted sequence started one frame later).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/test_data.hpp"
#include "core/rotation.hpp"
#include "io/calibration_yaml.hpp"
#include "io/trajectory_io.hpp"
#include "sim/calibration_error.hpp"
#include "sim/profiles.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {
namespace fs = std::filesystem;

double angleDeg(const Eigen::Isometry3d& T) { return logSO3(T.linear()).norm() * 180.0 / M_PI; }
double mm(const Eigen::Isometry3d& T) { return 1e3 * T.translation().norm(); }

TEST(CalibrationError, CleanIsExactApartFromTheTimeShift) {
  CalibrationErrorConfig c;
  c.kalibr_errors = false;
  c.timeshift_ns = 3'000'000;
  auto r = drawRigTruth(eurocDefaultRig(), c);
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_TRUE(r->truth.T_C0toI.isApprox(r->written.T_C0toI, 1e-15));
  EXPECT_TRUE(r->truth.T_C1toI.isApprox(r->written.T_C1toI, 1e-15));
  EXPECT_EQ(r->truth.cam0.fx, r->written.cam0.fx);
  EXPECT_EQ(r->truth.cam1.coeffs, r->written.cam1.coeffs);
  EXPECT_EQ(r->written.timeshift_cam_imu_ns, 0);
  EXPECT_EQ(r->truth.timeshift_cam_imu_ns, 3'000'000);
}

TEST(CalibrationError, DefaultErrorsHaveKalibrSizes) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    CalibrationErrorConfig c;
    c.seed = seed;
    auto r = drawRigTruth(eurocDefaultRig(), c);
    ASSERT_TRUE(r.isOk()) << r.message();
    const StereoRigCalibration &w = r->written, &t = r->truth;
    for (const auto& [Kw, Kt] : {std::pair{w.cam0, t.cam0}, std::pair{w.cam1, t.cam1}}) {
      for (double d : {Kw.fx - Kt.fx, Kw.fy - Kt.fy, Kw.cx - Kt.cx, Kw.cy - Kt.cy}) {
        EXPECT_GE(std::abs(d), 0.04 - 1e-9);
        EXPECT_LE(std::abs(d), 0.1 + 1e-9);
      }
      EXPECT_LE(std::abs(Kw.coeffs[0] - Kt.coeffs[0]), 2e-4 + 1e-12);
      EXPECT_LE(std::abs(Kw.coeffs[2] - Kt.coeffs[2]), 2e-5 + 1e-12);
    }
    const Eigen::Isometry3d stereo = w.T_C0toC1() * t.T_C0toC1().inverse();
    EXPECT_GE(angleDeg(stereo), 0.008 - 1e-9);
    EXPECT_LE(angleDeg(stereo), 0.018 + 1e-9);
    EXPECT_GE(mm(stereo), 0.05 - 1e-9);
    EXPECT_LE(mm(stereo), 0.15 + 1e-9);
    const Eigen::Isometry3d cam_imu = t.T_C0toI.inverse() * w.T_C0toI;
    EXPECT_GE(angleDeg(cam_imu), 0.05 - 1e-9);
    EXPECT_LE(angleDeg(cam_imu), 0.1 + 1e-9);
    EXPECT_GE(mm(cam_imu), 0.5 - 1e-9);
    EXPECT_LE(mm(cam_imu), 1.0 + 1e-9);
  }
  CalibrationErrorConfig a, b;
  a.seed = b.seed = 4;
  EXPECT_EQ(drawRigTruth(eurocDefaultRig(), a)->notes, drawRigTruth(eurocDefaultRig(), b)->notes);
  b.seed = 5;
  EXPECT_NE(drawRigTruth(eurocDefaultRig(), a)->notes, drawRigTruth(eurocDefaultRig(), b)->notes);
}

TEST(CalibrationError, ExtrinsicFaultHasTheAskedSizeAndKeepsStereo) {
  CalibrationErrorConfig c;
  c.kalibr_errors = false;
  c.extrinsic_error_set = true;
  c.extrinsic_error_deg = 0.5;
  c.extrinsic_error_mm = 2.0;
  for (std::uint64_t seed : {1u, 2u}) {
    c.seed = seed;
    auto r = drawRigTruth(eurocDefaultRig(), c);
    ASSERT_TRUE(r.isOk()) << r.message();
    const Eigen::Isometry3d e0 = r->truth.T_C0toI.inverse() * r->written.T_C0toI;
    const Eigen::Isometry3d e1 = r->truth.T_C1toI.inverse() * r->written.T_C1toI;
    EXPECT_NEAR(angleDeg(e0), 0.5, 1e-9);
    EXPECT_NEAR(mm(e0), 2.0, 1e-9);
    EXPECT_NEAR(angleDeg(e1), 0.5, 1e-9);  // both cameras turn together
    EXPECT_TRUE(r->truth.T_C0toC1().isApprox(r->written.T_C0toC1(), 1e-12));
    EXPECT_EQ(r->truth.cam0.fx, r->written.cam0.fx);
  }
  double deg = 0, mm_ = 0;
  EXPECT_TRUE(parseExtrinsicError("0.5,2", &deg, &mm_).isOk());
  EXPECT_EQ(deg, 0.5);
  EXPECT_EQ(mm_, 2.0);
  EXPECT_FALSE(parseExtrinsicError("0.5", &deg, &mm_).isOk());
  EXPECT_FALSE(parseExtrinsicError("-1,2", &deg, &mm_).isOk());
  EXPECT_FALSE(parseExtrinsicError("1,2x", &deg, &mm_).isOk());
}

std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(CalibrationError, TimeShiftRendersThePoseAtStampPlusShift) {
  const fs::path root = test::scratchDir("calib_timeshift");
  auto poses = makeProfile("handheld", 4.0, 3);
  ASSERT_TRUE(poses.isOk());
  for (StampedPose& p : *poses) p.t_ns += kProfileEpochNs;
  ASSERT_TRUE(io::writeTum(root / "traj.txt", *poses).isOk());
  SimConfig c;
  c.trajectory_file = root / "traj.txt";
  c.duration_s = 0.5;
  c.start_s = 0.5;
  c.resolution_scale = 0.25;
  c.seed = 9;
  c.timeshift_ms = 50.0;  // one frame period
  auto shifted = simulate(c, root / "shifted");
  ASSERT_TRUE(shifted.isOk()) << shifted.message();
  c.timeshift_ms = 0.0;
  c.start_s = 0.55;
  auto later = simulate(c, root / "later");
  ASSERT_TRUE(later.isOk()) << later.message();
  ASSERT_EQ(shifted->frames, later->frames);
  const TimeNs period = 50'000'000;
  for (std::size_t j = 0; j < shifted->frames; ++j) {
    const TimeNs t = shifted->t0_ns + static_cast<TimeNs>(j) * period;
    for (const char* cam : {"cam0", "cam1"}) {
      const std::string a =
          readFile(root / "shifted/mav0" / cam / "data" / (std::to_string(t) + ".png"));
      const std::string b =
          readFile(root / "later/mav0" / cam / "data" / (std::to_string(t + period) + ".png"));
      ASSERT_FALSE(a.empty());
      EXPECT_EQ(a, b) << cam << " frame " << j;
    }
  }
  EXPECT_NE(readFile(root / "shifted/simulation.txt").find("timeshift_cam_imu_true_ms: 50"),
            std::string::npos);
  // The true rig is written beside the calibration, with its time shift.
  auto truth = io::readKalibrCamchain(root / "shifted/simulation_true_camchain-imucam.yaml");
  ASSERT_TRUE(truth.isOk()) << truth.message();
  EXPECT_EQ(truth->timeshift_cam_imu_ns, 50'000'000);
  auto written = io::readKalibrCamchain(root / "shifted/camchain-imucam.yaml");
  ASSERT_TRUE(written.isOk()) << written.message();
  EXPECT_EQ(written->timeshift_cam_imu_ns, 0);
  EXPECT_NE(truth->cam0.fx, written->cam0.fx);  // default: not an exact calibration
}

}  // namespace
}  // namespace dsvio::sim
