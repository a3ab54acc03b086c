#include "estimator/filter/triangulation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "estimator/filter/stereo_measurement.hpp"
#include "euroc_rig.hpp"

namespace dsvio::estimator {
namespace {

constexpr double kFocal_px = 458.0;  // EuRoC's cam0: the default 4.58 px limit is 0.01 normalized

// Left-camera poses moving sideways (x of the camera) while looking along +z of G... with a small
// rotation each step.
std::vector<CloneState> cameraPath(int n, double step_m) {
  std::vector<CloneState> out;
  for (int i = 0; i < n; ++i) {
    CloneState c;
    c.id = static_cast<CloneId>(i);
    // R_GtoC: camera z along G x, camera x along G -y, camera y along G -z, plus a small yaw.
    Eigen::Matrix3d R_CtoG;
    R_CtoG << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    R_CtoG = Eigen::AngleAxisd(0.02 * i, Eigen::Vector3d::UnitZ()).matrix() * R_CtoG;
    c.q_GtoC0 = rotToJpl(R_CtoG.transpose());
    c.p_C0inG = Eigen::Vector3d(0.05 * i, -step_m * i, 1.5);
    out.push_back(c);
  }
  return out;
}

std::vector<TrackObservation> observe(const std::vector<CloneState>& clones,
                                      const Eigen::Vector3d& p_F, double sigma,
                                      std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<TrackObservation> obs;
  for (const CloneState& c : clones) {
    const auto z = predictStereo(c.q_GtoC0, c.p_C0inG, p_F, test::eurocT_C0toC1());
    EXPECT_TRUE(z.has_value());
    TrackObservation o;
    o.q_GtoC0 = c.q_GtoC0;
    o.p_C0inG = c.p_C0inG;
    o.ray0 = (z->head<2>() + sigma * Eigen::Vector2d(n(*rng), n(*rng))).homogeneous();
    o.ray1 = (z->tail<2>() + sigma * Eigen::Vector2d(n(*rng), n(*rng))).homogeneous();
    obs.push_back(o);
  }
  return obs;
}

TEST(Triangulation, ExactWithoutNoise) {
  std::mt19937_64 rng(1);
  const auto clones = cameraPath(6, 0.1);
  const Eigen::Vector3d p_F(6.0, 0.5, 2.2);
  const auto obs = observe(clones, p_F, 0.0, &rng);
  const TriangulationResult r = triangulateTrack(obs, test::eurocT_C0toC1(), {}, kFocal_px);
  ASSERT_TRUE(r.ok()) << toString(r.status);
  EXPECT_LT((r.p_FinG - p_F).norm(), 1e-9);
  EXPECT_LT(r.max_reprojection, 1e-12);
}

TEST(Triangulation, ErrorsAreConsistentWithTheMeasurementNoise) {
  // NEES of the triangulated point against its Fisher-information covariance σ² (Σ H_fᵀ H_f)⁻¹
  // (H_f from the measurement model, checked by finite differences elsewhere) averages 3.
  std::mt19937_64 rng(2);
  const double sigma = 0.5 / test::kEurocFocalPx;
  const auto clones = cameraPath(8, 0.08);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int trials = 300;
  double nees_sum = 0.0, err_sum = 0.0;
  for (int t = 0; t < trials; ++t) {
    const Eigen::Vector3d p_F(4.0 + 3.0 * (u(rng) + 1.0), 1.5 * u(rng), 1.5 + 1.0 * u(rng));
    const auto obs = observe(clones, p_F, sigma, &rng);
    const TriangulationResult r = triangulateTrack(obs, test::eurocT_C0toC1(), {}, kFocal_px);
    ASSERT_TRUE(r.ok()) << toString(r.status);
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
    for (const CloneState& c : clones) {
      StereoJacobians J;
      ASSERT_TRUE(stereoJacobians(c, p_F, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                  test::eurocT_C0toC1(), &J));
      info += J.H_f.transpose() * J.H_f / (sigma * sigma);
    }
    const Eigen::Vector3d e = r.p_FinG - p_F;
    nees_sum += e.dot(info * e);
    err_sum += e.norm();
  }
  const double nees = nees_sum / trials;
  EXPECT_GT(nees, 2.4);
  EXPECT_LT(nees, 3.6);
  EXPECT_LT(err_sum / trials, 0.1);  // a few cm at 4-10 m with 0.5 px
}

TEST(Triangulation, RejectsLowParallax) {
  std::mt19937_64 rng(3);
  auto clones = cameraPath(3, 0.002);
  for (CloneState& c : clones) c.q_GtoC0 = clones[0].q_GtoC0;
  const auto obs = observe(clones, Eigen::Vector3d(90.0, 1.0, 3.0), 0.0, &rng);
  const TriangulationResult r = triangulateTrack(obs, test::eurocT_C0toC1(), {}, kFocal_px);
  EXPECT_EQ(r.status, TriangulationStatus::kLowParallax);
  EXPECT_LT(r.parallax_rad, 0.01);
}

TEST(Triangulation, RejectsPointsBehindTheCameras) {
  std::mt19937_64 rng(4);
  const auto clones = cameraPath(4, 0.1);
  // Observations of a point behind: its rays run away from every camera's viewing direction.
  std::vector<TrackObservation> obs;
  const Eigen::Vector3d p_behind(-5.0, 0.3, 1.8);
  for (const CloneState& c : clones) {
    const Eigen::Vector3d p0 = jplToRot(c.q_GtoC0) * (p_behind - c.p_C0inG);
    const Eigen::Vector3d p1 = test::eurocT_C0toC1() * p0;
    ASSERT_LT(p0.z(), 0);
    TrackObservation o;
    o.q_GtoC0 = c.q_GtoC0;
    o.p_C0inG = c.p_C0inG;
    o.ray0 = Eigen::Vector2d(p0.head<2>() / p0.z()).homogeneous();
    o.ray1 = Eigen::Vector2d(p1.head<2>() / p1.z()).homogeneous();
    obs.push_back(o);
  }
  const TriangulationResult r = triangulateTrack(obs, test::eurocT_C0toC1(), {}, kFocal_px);
  EXPECT_EQ(r.status, TriangulationStatus::kBehindCamera);
}

TEST(Triangulation, RejectsOutliersAndShortTracks) {
  std::mt19937_64 rng(5);
  const auto clones = cameraPath(5, 0.1);
  auto obs = observe(clones, Eigen::Vector3d(5.0, 0.2, 1.0), 0.0, &rng);
  auto bad = obs;
  bad[2].ray0.x() += 20.0 / test::kEurocFocalPx;
  EXPECT_EQ(triangulateTrack(bad, test::eurocT_C0toC1(), {}, kFocal_px).status,
            TriangulationStatus::kLargeReprojectionError);
  const std::vector<TrackObservation> one(obs.begin(), obs.begin() + 1);
  EXPECT_EQ(triangulateTrack(one, test::eurocT_C0toC1(), {}, kFocal_px).status,
            TriangulationStatus::kTooFewObservations);
  TriangulationConfig near;
  near.max_depth_m = 3.0;
  EXPECT_EQ(triangulateTrack(obs, test::eurocT_C0toC1(), near, kFocal_px).status,
            TriangulationStatus::kTooFar);
}

TEST(Triangulation, UsesAnInitialGuess) {
  std::mt19937_64 rng(6);
  const auto clones = cameraPath(5, 0.1);
  const Eigen::Vector3d p_F(7.0, -0.4, 2.0);
  const auto obs = observe(clones, p_F, 0.0, &rng);
  const Eigen::Vector3d guess = p_F + Eigen::Vector3d(0.5, -0.2, 0.1);
  const TriangulationResult r = triangulateTrack(obs, test::eurocT_C0toC1(), {}, kFocal_px, &guess);
  ASSERT_TRUE(r.ok());
  EXPECT_LT((r.p_FinG - p_F).norm(), 1e-9);
}

}  // namespace
}  // namespace dsvio::estimator
