#include "estimator/msckf/msckf_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "estimator/filter/health.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

test::SimData shortSim(double seconds, std::uint64_t seed) {
  test::SimConfig sc;
  sc.duration_s = seconds;
  sc.seed = seed;
  return test::simulate(sc);
}

MsckfEstimator initializedAtTruth(const test::SimData& sim, const MsckfConfig& config,
                                  const RigModel& rig) {
  MsckfEstimator est(config, rig);
  const ImuState x = test::truthImuState(sim, 0);
  EXPECT_TRUE(est.initialize(x.t_ns, x.q_GtoI, x.b_g, x.v_IinG, x.b_a, x.p_IinG,
                             test::smallInitialCovariance())
                  .isOk());
  return est;
}

MsckfEstimator initializedAtTruth(const test::SimData& sim) {
  return initializedAtTruth(sim, test::configFor(sim), test::rigFor(sim));
}

bool finiteState(const MsckfEstimator& est) {
  const ImuState& x = est.imuState();
  return x.q_GtoI.allFinite() && x.v_IinG.allFinite() && x.p_IinG.allFinite() &&
         x.b_g.allFinite() && x.b_a.allFinite() && est.state().covariance().allFinite();
}

TEST(MsckfEstimator, TracksTheTrajectoryWithABoundedWindow) {
  const test::SimData sim = shortSim(15.0, 11);
  MsckfEstimator est = initializedAtTruth(sim);
  size_t f = 0;
  double se = 0;
  int n = 0;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    ASSERT_TRUE(est.propagate(sim.imu[k]).isOk());
    if (f < sim.frames.size() && sim.frames[f].t_ns == sim.imu[k].t_ns) {
      ASSERT_TRUE(est.processFrame(sim.frames[f++]).isOk());
      EXPECT_LE(static_cast<int>(est.state().clones().size()), est.config().max_clones);
      EXPECT_EQ(est.stats().clones, static_cast<int>(est.state().clones().size()));
      EXPECT_EQ(est.state().dim(), 15 + 6 * static_cast<int>(est.state().clones().size()));
      const HealthReport h = checkHealth(est.state(), {}, est.stats().frames_without_update);
      EXPECT_TRUE(h.healthy()) << h.message;
      se += (est.imuState().p_IinG - sim.imu_truth[k].p_IinG).squaredNorm();
      ++n;
    }
  }
  EXPECT_EQ(f, sim.frames.size());
  EXPECT_LT(std::sqrt(se / n), 0.05);
  const EstimatorStats& s = est.stats();
  EXPECT_EQ(s.frames, sim.frames.size());
  EXPECT_GT(s.features_used, 10000u);
  EXPECT_EQ(s.updates_failed, 0u);
  EXPECT_GE(static_cast<int>(est.state().clones().size()), est.config().max_clones - 1);
  // With consistent residuals the 95 % gate rejects about 5 % of good features.
  const double rejected = static_cast<double>(s.features_rejected_gating) /
                          (s.features_rejected_gating + s.features_used);
  EXPECT_GT(rejected, 0.02);
  EXPECT_LT(rejected, 0.09);
  // Pose output is the Hamilton boundary form of the JPL state.
  const Pose p = est.pose();
  EXPECT_LT((p.q_ItoG.toRotationMatrix() - jplToRot(est.imuState().q_GtoI).transpose()).norm(),
            1e-12);
}

// Copies of real tracks under new ids with a 20 px jump on one observation.
int plantOutliers(test::SimData* sim, int count) {
  std::map<std::uint64_t, std::vector<size_t>> frames_of;
  for (size_t f = 0; f < sim->frames.size(); ++f) {
    for (const FeatureObservation& o : sim->frames[f].features) frames_of[o.id].push_back(f);
  }
  const double jump = 20.0 / sim->config.focal_px;
  int planted = 0;
  for (const auto& [id, frames] : frames_of) {
    if (planted == count) break;
    if (frames.size() < 8 || frames.size() > 15 || frames.front() < 40) continue;
    const std::uint64_t new_id = 1'000'000'000 + id;
    for (size_t i = 0; i < frames.size(); ++i) {
      for (FeatureObservation o : sim->frames[frames[i]].features) {
        if (o.id != id) continue;
        o.id = new_id;
        if (i == frames.size() / 2) {
          o.ray0.x() += jump;
          o.ray1.x() += jump;
        }
        sim->frames[frames[i]].features.push_back(o);
        break;
      }
    }
    ++planted;
  }
  return planted;
}

TEST(MsckfEstimator, GatingRejectsPlantedOutliersAndKeepsGoodTracks) {
  const test::SimData clean = shortSim(15.0, 21);
  test::SimData dirty = clean;
  const int planted = plantOutliers(&dirty, 30);
  ASSERT_EQ(planted, 30);
  MsckfConfig cfg = test::configFor(clean);
  // Let only the χ² gate catch the outliers: a limit of one normalized unit.
  cfg.triangulation.max_reprojection_px = clean.config.focal_px;
  const test::RunResult a = test::runOnSim(clean, cfg, test::smallInitialCovariance(), 0);
  const test::RunResult b = test::runOnSim(dirty, cfg, test::smallInitialCovariance(), 0);
  const double extra_rejected = static_cast<double>(b.stats.features_rejected_gating) -
                                static_cast<double>(a.stats.features_rejected_gating);
  EXPECT_GE(extra_rejected, 0.9 * planted);
  EXPECT_LE(extra_rejected, planted + 0.05 * 2 * planted);
  EXPECT_LT(b.ate_rmse_m, 1.5 * a.ate_rmse_m + 0.005);
}

TEST(MsckfEstimator, RefusesBadInputWithoutCorruptingTheState) {
  const test::SimData sim = shortSim(3.0, 31);
  MsckfEstimator fresh(test::configFor(sim), test::rigFor(sim));
  EXPECT_FALSE(fresh.propagate(sim.imu[0]).isOk());
  EXPECT_FALSE(fresh.processFrame(sim.frames[0]).isOk());

  MsckfEstimator est = initializedAtTruth(sim);
  for (size_t k = 0; k <= 20; ++k) ASSERT_TRUE(est.propagate(sim.imu[k]).isOk());
  const TimeNs t = est.timeNs();
  ImuSample nan_sample = sim.imu[21];
  nan_sample.a_mps2.y() = std::nan("");
  EXPECT_FALSE(est.propagate(nan_sample).isOk());
  EXPECT_FALSE(est.propagate(sim.imu[20]).isOk());  // duplicate time
  EXPECT_FALSE(est.propagate(sim.imu[5]).isOk());   // out of order
  EXPECT_EQ(est.timeNs(), t);
  EXPECT_EQ(est.stats().imu_rejected, 3u);
  EXPECT_TRUE(finiteState(est));

  EXPECT_FALSE(est.processFrame(sim.frames[1]).isOk());  // older than the state
  FeatureMeasurements ahead = sim.frames[6];             // 0.2 s past the last IMU sample
  EXPECT_FALSE(est.processFrame(ahead).isOk());
  EXPECT_EQ(est.stats().frames_rejected, 2u);

  FeatureMeasurements frame = sim.frames[2];
  ASSERT_EQ(frame.t_ns, sim.imu[20].t_ns);
  frame.features[3].ray1.x() = std::numeric_limits<double>::infinity();
  frame.features.push_back(frame.features[0]);  // duplicate id
  EXPECT_TRUE(est.processFrame(frame).isOk());
  EXPECT_EQ(est.stats().observations_rejected, 2u);

  // A 0.2 s IMU gap is bridged (and counted); a frame 3 ms after the last sample is reached by
  // holding it.
  ASSERT_TRUE(est.propagate(sim.imu[60]).isOk());
  EXPECT_EQ(est.stats().imu_gaps, 1u);
  FeatureMeasurements late = sim.frames[6];
  late.t_ns += 3'000'000;
  EXPECT_TRUE(est.processFrame(late).isOk());
  EXPECT_EQ(est.timeNs(), late.t_ns);
  ASSERT_TRUE(est.propagate(sim.imu[61]).isOk());
  EXPECT_TRUE(finiteState(est));
  EXPECT_LT((est.imuState().p_IinG - sim.imu_truth[61].p_IinG).norm(), 0.05);
}

TEST(MsckfEstimator, RejectsInvalidConfigAndInitialState) {
  const test::SimData sim = shortSim(1.0, 41);
  MsckfConfig bad = test::configFor(sim);
  bad.feature_sigma_px = -1.0;
  MsckfEstimator est(bad, test::rigFor(sim));
  EXPECT_FALSE(est.configStatus().isOk());
  const ImuState x = test::truthImuState(sim, 0);
  EXPECT_FALSE(est.initialize(x.t_ns, x.q_GtoI, x.b_g, x.v_IinG, x.b_a, x.p_IinG,
                              test::smallInitialCovariance())
                   .isOk());
  RigModel bad_rig = test::rigFor(sim);
  bad_rig.focal_px = 0.0;
  EXPECT_FALSE(MsckfEstimator(test::configFor(sim), bad_rig).configStatus().isOk());
  bad_rig = test::rigFor(sim);
  bad_rig.imu_noise.gyro_noise_density = 0.0;
  EXPECT_FALSE(MsckfEstimator(test::configFor(sim), bad_rig).configStatus().isOk());
  MsckfEstimator good(test::configFor(sim), test::rigFor(sim));
  Eigen::Vector3d p_nan = x.p_IinG;
  p_nan.x() = std::nan("");
  EXPECT_FALSE(good.initialize(x.t_ns, x.q_GtoI, x.b_g, x.v_IinG, x.b_a, p_nan,
                               test::smallInitialCovariance())
                   .isOk());
  EXPECT_FALSE(good.initialized());
}

// The settings are kept as given; the image noise in pixels becomes normalized units with the
// rig's focal length (not the simulation's: the two differ here on purpose).
TEST(MsckfEstimator, PixelSettingsAreConvertedWithTheRigsFocalLength) {
  const test::SimData sim = shortSim(1.0, 51);
  MsckfConfig cfg = test::configFor(sim);
  cfg.feature_sigma_px = 2.0;
  RigModel rig = test::rigFor(sim);
  rig.focal_px = 400.0;
  MsckfEstimator est = initializedAtTruth(sim, cfg, rig);
  for (size_t k = 0; k <= 20; ++k) ASSERT_TRUE(est.propagate(sim.imu[k]).isOk());
  ASSERT_EQ(sim.frames[2].t_ns, sim.imu[20].t_ns);
  ASSERT_TRUE(est.processFrame(sim.frames[2]).isOk());
  EXPECT_EQ(est.stats().feature_sigma, 2.0 / 400.0);
  EXPECT_EQ(est.config().feature_sigma_px, 2.0);
  EXPECT_EQ(est.rig().focal_px, 400.0);
}

}  // namespace
}  // namespace dsvio::estimator

namespace dsvio::estimator {
namespace {

TEST(MsckfEstimator, NullspaceIsKeptOnARealRun) {
  // After 5 s of real updates (estimates far from their first estimates in relative terms), the
  // next propagation step and the projected Jacobian of a live track respect the 4 unobservable
  // directions at the filter's null points; without OC they do not.
  const test::SimData sim = shortSim(6.0, 51);
  MsckfEstimator est = initializedAtTruth(sim);
  size_t f = 0, k = 0;
  for (; k < sim.imu.size() && f < 100; ++k) {  // stop right after the 100th frame's update
    ASSERT_TRUE(est.propagate(sim.imu[k]).isOk());
    if (sim.frames[f].t_ns == sim.imu[k].t_ns) {
      ASSERT_TRUE(est.processFrame(sim.frames[f++]).isOk());
    }
  }
  const MsckfState& s = est.state();
  const Eigen::Vector3d g(0, 0, -sim.config.gravity_mps2);
  // The last frame's update moved the IMU estimate away from its null point.
  EXPECT_GT((s.imu().p_IinG - s.imuNull().p_IinG).norm(), 1e-6);

  const ImuPropagator prop(sim.config.imu_noise, sim.config.gravity_mps2);
  const ImuSample u0 = sim.imu[k - 1], u1 = sim.imu[k];
  PropagationResult res = prop.propagate(s.imu(), u0, u1);
  const ImuNullState& nl = s.imuNull();
  const auto N_k = imuNullspace(nl.q_GtoI, nl.v_IinG, nl.p_IinG, g);
  const auto N_k1 = imuNullspace(res.state.q_GtoI, res.state.v_IinG, res.state.p_IinG, g);
  const double plain = (res.Phi * N_k - N_k1).cwiseAbs().maxCoeff();
  applyObservabilityConstraint(nl, res.state, nsToSec(u1.t_ns - u0.t_ns), g, &res.Phi);
  EXPECT_LT((res.Phi * N_k - N_k1).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT(plain, 1e-7);

  // A live track observed in several clones.
  const FeatureTrack* track = nullptr;
  for (const auto& [id, t] : est.features().tracks()) {
    if (t.observations.size() >= 4 && t.p_FinG) track = &t;
  }
  ASSERT_NE(track, nullptr);
  std::vector<CloneId> ids;
  for (const auto& [cid, o] : track->observations) ids.push_back(cid);
  Eigen::MatrixXd N(6 * ids.size(), 4);
  for (size_t i = 0; i < ids.size(); ++i) {
    const CloneState& c = *s.findClone(ids[i]);
    N.block(6 * i, 0, 3, 3).setZero();
    N.block(6 * i + 3, 0, 3, 3).setIdentity();
    N.block(6 * i, 3, 3, 1) = jplToRot(c.q_GtoC0_null) * g;
    N.block(6 * i + 3, 3, 3, 1) = -skew(c.p_C0inG_null) * g;
  }
  FeatureJacobianOptions opt;
  opt.T_C0toC1 = sim.T_C0toC1;
  opt.g_G = g;
  ProjectedFeature with_oc, without_oc;
  ASSERT_TRUE(projectFeature(s, *track, ids, *track->p_FinG, opt, &with_oc));
  opt.observability_constraint = false;
  ASSERT_TRUE(projectFeature(s, *track, ids, *track->p_FinG, opt, &without_oc));
  const double scale = with_oc.H_x.cwiseAbs().maxCoeff();
  EXPECT_LT((with_oc.H_x * N).cwiseAbs().maxCoeff(), 1e-12 * scale * 100);
  EXPECT_GT((without_oc.H_x * N).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

}  // namespace
}  // namespace dsvio::estimator
