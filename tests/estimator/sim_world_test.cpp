// Checks of the synthetic world itself: exact derivatives, IMU consistent with the trajectory,
// measurements consistent with the geometry.
#include "sim_world.hpp"

#include <gtest/gtest.h>

#include "core/feature_ray.hpp"
#include "core/rotation.hpp"
#include "estimator/filter/propagator.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {
namespace {

TEST(SimWorld, DerivativesAreExact) {
  const double h = 1e-5;
  for (double t : {0.0, 3.3, 11.7}) {
    const test::TruthState x = test::lissajousTruth(t);
    const test::TruthState xp = test::lissajousTruth(t + h), xm = test::lissajousTruth(t - h);
    EXPECT_LT(((xp.p_IinG - xm.p_IinG) / (2 * h) - x.v_IinG).norm(), 1e-8);
    EXPECT_LT(((xp.v_IinG - xm.v_IinG) / (2 * h) - x.a_IinG).norm(), 1e-8);
    // Ṙ_ItoG = R_ItoG [ω]×.
    const Eigen::Vector3d w_num = logSO3(xm.R_ItoG.transpose() * xp.R_ItoG) / (2 * h);
    EXPECT_LT((w_num - x.w_IinI).norm(), 1e-8);
    // Cameras look horizontally: the IMU x axis is up (within the roll/pitch oscillation).
    EXPECT_GT(x.R_ItoG.col(0).z(), 0.95);
  }
}

TEST(SimWorld, NoiseFreeImuIntegratesToTheTrajectory) {
  test::SimConfig cfg;
  cfg.duration_s = 10.0;
  cfg.imu_noise_on = false;
  cfg.num_landmarks = 10;
  const test::SimData sim = test::simulate(cfg);
  const ImuPropagator prop(cfg.imu_noise, cfg.gravity_mps2);
  ImuState x = test::truthImuState(sim, 0);
  for (size_t k = 1; k < sim.imu.size(); ++k)
    x = prop.propagate(x, sim.imu[k - 1], sim.imu[k]).state;
  const ImuState truth = test::truthImuState(sim, sim.imu.size() - 1);
  // Measured: 1.4e-5 m, 4.9e-6 m/s, 2.2e-7 rad after 10 s (inputs linear between samples).
  EXPECT_LT((x.p_IinG - truth.p_IinG).norm(), 1e-4);
  EXPECT_LT((x.v_IinG - truth.v_IinG).norm(), 5e-5);
  EXPECT_LT(logSO3(jplToRot(x.q_GtoI) * jplToRot(truth.q_GtoI).transpose()).norm(), 2e-6);
  double path_m = 0.0;
  for (size_t k = 1; k < sim.imu_truth.size(); ++k) {
    path_m += (sim.imu_truth[k].p_IinG - sim.imu_truth[k - 1].p_IinG).norm();
  }
  EXPECT_GT(path_m, 6.0);  // about 1 m/s
}

TEST(SimWorld, MeasurementsMatchTheGeometry) {
  test::SimConfig cfg;
  cfg.duration_s = 5.0;
  cfg.pixel_sigma_px = 0.0;
  const test::SimData sim = test::simulate(cfg);
  ASSERT_EQ(sim.frames.size(), 101u);
  std::map<std::uint64_t, int> lengths;
  size_t total = 0;
  for (size_t f = 0; f < sim.frames.size(); ++f) {
    const FeatureMeasurements& fm = sim.frames[f];
    const size_t k = f * 10;
    EXPECT_EQ(fm.t_ns, sim.imu[k].t_ns);
    EXPECT_GE(fm.features.size(), 100u);
    EXPECT_LE(fm.features.size(), 150u);
    total += fm.features.size();
    // Every observation is the projection of some landmark through the true clone pose.
    ImuState x = test::truthImuState(sim, k);
    QuatJpl q_GtoC0;
    Eigen::Vector3d p_C0inG;
    cameraPoseFromImu(x, sim.T_C0toI, &q_GtoC0, &p_C0inG);
    for (size_t i = 0; i < fm.features.size(); i += 37) {
      double best = 1e9;
      for (const Eigen::Vector3d& L : sim.landmarks_G) {
        const auto z = predictStereo(q_GtoC0, p_C0inG, L, sim.T_C0toC1);
        if (!z) continue;
        best = std::min(best, (z->head<2>() - *planeCoordinates(fm.features[i].ray0)).norm() +
                                  (z->tail<2>() - *planeCoordinates(fm.features[i].ray1)).norm());
      }
      EXPECT_LT(best, 1e-12);
    }
    for (const FeatureObservation& o : fm.features) ++lengths[o.id];
  }
  int longest = 0;
  for (const auto& [id, n] : lengths) longest = std::max(longest, n);
  EXPECT_LE(longest, cfg.max_track_frames);
  EXPECT_GT(static_cast<double>(total) / lengths.size(), 5.0);  // tracks span several frames
}

}  // namespace
}  // namespace dsvio::estimator
