// Stage 1 alone (AttitudeFilter) on EuRoC's real ADIS16448 streams (../shared/data/euroc_sensors:
// the whole V2_01_easy and V1_03_difficult IMU, 17-column ground truth) against the ground-truth
// tilt. The filter starts from the ground truth's orientation and gyro bias, and is given the
// ground truth's accelerometer bias (in the cascade stage 2 supplies its estimate). What must hold
// on a real, vibrating airframe: stage 1's covariance covers its tilt error (time-averaged tilt
// NEES, 2 dof, below 8), and the tilt stays within a few degrees. The paper's single-sample
// update at datasheet noise (window_s = 0) fails both: it trusts each sample of a vibrating IMU as
// if its noise were 25-50x smaller (gravity_window.hpp), which is what pulled the cascade off the
// track on the real MH_01 clip.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "common/test_data.hpp"
#include "core/rotation.hpp"
#include "estimator/attitude/attitude_filter.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::estimator {
namespace {

struct TiltStats {
  double anees = 0, rms_deg = 0, max_deg = 0;
  std::uint64_t updates = 0;
};

// Tilt error in the body frame: the components of δθ (R = (I - [δθ]×) R̂) perpendicular to the
// estimated up direction; yaw (about up) is unobservable and left out.
TiltStats runStageOne(const std::filesystem::path& seq, const GravityUpdateConfig& gravity) {
  TiltStats out;
  const auto imu = io::readEurocImu(seq / "mav0/imu0/data.csv");
  const auto gt = io::readEurocGroundTruth(seq / "mav0/state_groundtruth_estimate0/data.csv");
  EXPECT_TRUE(imu.isOk() && gt.isOk());
  if (!imu || !gt || gt->empty() || !gt->front().b_a || !gt->front().b_g) return out;
  AttitudeFilterConfig cfg;  // EuRoC's datasheet densities are ImuNoise's defaults
  cfg.gravity = gravity;
  AttitudeFilter f(cfg);
  const GroundTruthState& g0 = gt->front();
  Mat6 P = Mat6::Zero();
  P.topLeftCorner<3, 3>() = std::pow(1.0 * kDegToRad, 2) * Eigen::Matrix3d::Identity();
  P.bottomRightCorner<3, 3>() = std::pow(0.005, 2) * Eigen::Matrix3d::Identity();
  EXPECT_TRUE(f.initialize(g0.t_ns, hamiltonToJpl(g0.pose.q_ItoG), *g0.b_g, P).isOk());
  f.setAccelBias(*g0.b_a);
  size_t j = 0, n = 0;
  double nees = 0, se = 0;
  TimeNs next_check = g0.t_ns + secToNs(5.0);  // past the first noise history
  for (const ImuSample& s : *imu) {
    if (s.t_ns <= g0.t_ns) continue;
    const auto r = f.processImu(s);
    EXPECT_TRUE(r.isOk()) << r.message();
    if (!r) return out;
    if (s.t_ns < next_check) continue;
    next_check += secToNs(0.05);
    while (j + 1 < gt->size() && (*gt)[j + 1].t_ns <= s.t_ns) ++j;
    if (j + 1 >= gt->size()) break;
    const Eigen::Matrix3d R_true = jplToRot(hamiltonToJpl((*gt)[j].pose.q_ItoG));
    const Eigen::Matrix3d R_est = f.rGtoI();
    // R_true = (I - [δθ]×) R_est  =>  δθ = -vee(log(R_true R_estᵀ)).
    const Eigen::Vector3d dtheta = -logSO3(R_true * R_est.transpose());
    const Eigen::Vector3d up = R_est.col(2);
    Eigen::Matrix<double, 3, 2> B;  // basis perpendicular to up
    B.col(0) = up.unitOrthogonal();
    B.col(1) = up.cross(B.col(0));
    const Eigen::Vector2d e = B.transpose() * dtheta;
    const Eigen::Matrix2d Pt = B.transpose() * f.covariance().topLeftCorner<3, 3>() * B;
    nees += e.dot(Pt.ldlt().solve(e));
    const double tilt = std::acos(std::clamp(R_true.col(2).dot(up), -1.0, 1.0));
    se += tilt * tilt;
    out.max_deg = std::max(out.max_deg, tilt / kDegToRad);
    ++n;
  }
  out.anees = n ? nees / static_cast<double>(n) : 0.0;
  out.rms_deg = n ? std::sqrt(se / static_cast<double>(n)) / kDegToRad : 0.0;
  out.updates = f.stats().updates;
  return out;
}

TEST(AttitudeRealImu, StageOneCoversItsTiltErrorOnTheRealEurocImu) {
  const auto shared = test::sharedDataDir();
  if (!shared || !std::filesystem::exists(*shared / "euroc_sensors")) {
    GTEST_SKIP() << "../shared/data/euroc_sensors not available";
  }
  GravityUpdateConfig paper;  // every sample, datasheet noise (+ the gate and its inflation)
  paper.window_s = 0.0;
  for (const char* name : {"V2_01_easy", "V1_03_difficult"}) {
    const std::filesystem::path seq = *shared / "euroc_sensors" / name;
    if (!std::filesystem::exists(seq / "mav0/imu0/data.csv")) continue;
    const TiltStats windowed = runStageOne(seq, GravityUpdateConfig());
    const TiltStats single = runStageOne(seq, paper);
    std::cout << name << ": windowed: tilt NEES " << windowed.anees << ", RMS " << windowed.rms_deg
              << " deg, max " << windowed.max_deg << " deg, " << windowed.updates
              << " updates; single-sample: NEES " << single.anees << ", RMS " << single.rms_deg
              << " deg, max " << single.max_deg << " deg\n";
    EXPECT_GT(windowed.updates, 100u) << name;
    // Measured: windowed NEES 6.2 / 4.2, RMS 0.75 / 0.92 deg, max 1.4 / 2.0 deg (V2_01 / V1_03);
    // single-sample NEES 26 / 9.1, max 4.4 / 3.3 deg. Bounds with some margin: what is left of
    // the NEES is a tilt offset the accelerometer cannot see (the ground truth's b_a is itself
    // an estimate).
    EXPECT_LT(windowed.anees, 8.0) << name;
    EXPECT_LT(windowed.rms_deg, 1.2) << name;
    EXPECT_LT(windowed.max_deg, 3.0) << name;
  }
}

}  // namespace
}  // namespace dsvio::estimator
