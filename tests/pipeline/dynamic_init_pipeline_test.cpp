// Initialization in motion through the whole pipeline: rendered sequences (a moving start, where
// `auto` must choose dynamic and recover gravity and velocity; a still start, where `auto` must
// choose static and `dynamic` alone starts too) and the real MH_01_easy_0to10s, which moves from
// its first sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "common/test_data.hpp"
#include "core/rotation.hpp"
#include "dataset_runner.hpp"
#include "eval/evaluate.hpp"
#include "pipeline/groundtruth_init.hpp"
#include "sim/simulate.hpp"

namespace dsvio::pipeline {
namespace {

OdometryConfig config(InitMode init) {
  OdometryConfig c;
  c.init = init;
  return c;
}

struct InitError {
  double tilt_deg = 0.0;
  // The tilt an accelerometer bias perpendicular to gravity is indistinguishable from (over a
  // short window it is barely observable; 0 when the ground truth has no biases).
  double bias_tilt_deg = 0.0;
  double velocity_mps = 0.0;  // in the IMU frame (free of the arbitrary yaw)
};

// The first initialized output against the dataset's ground truth at its time.
Expected<InitError> initError(const std::filesystem::path& dir, const OdometryOutput& o) {
  const auto dataset = io::EurocDataset::open(dir);
  if (!dataset) return dataset.error();
  const auto gt = groundTruthInitialState(dataset->groundTruth(), o.t_ns, GroundTruthInitConfig());
  if (!gt) return gt.error();
  const Eigen::Matrix3d R_GtoI_true = jplToRot(gt->q_GtoI);
  const Eigen::Matrix3d R_GtoI_est = o.pose.q_ItoG.conjugate().toRotationMatrix();
  const Eigen::Vector3d up_true = R_GtoI_true.col(2), up_est = R_GtoI_est.col(2);
  InitError e;
  e.tilt_deg = std::acos(std::min(1.0, up_true.dot(up_est))) * 180.0 / M_PI;
  e.velocity_mps = (R_GtoI_est * o.v_IinG - R_GtoI_true * gt->v_IinG).norm();
  if (gt->biases_known) {
    const Eigen::Vector3d b_perp = gt->b_a - gt->b_a.dot(up_true) * up_true;
    e.bias_tilt_deg = std::atan(b_perp.norm() / kDefaultGravity_mps2) * 180.0 / M_PI;
  }
  return e;
}

const OdometryOutput* firstInitialized(const test::DatasetRun& run) {
  for (const OdometryOutput& o : run.outputs) {
    if (o.initialized) return &o;
  }
  return nullptr;
}

Expected<std::filesystem::path> rendered(const std::string& name, const std::string& profile,
                                         std::uint64_t seed) {
  const auto dir = dsvio::test::scratchDir(name);
  sim::SimConfig sim;
  sim.profile = profile;
  sim.duration_s = 4.0;
  sim.seed = seed;
  sim.overwrite = true;
  const auto summary = sim::simulate(sim, dir / "seq");
  if (!summary) return summary.error();
  return dir / "seq";
}

TEST(DynamicInitPipeline, AutoStartsInMotionWithGravityAndVelocityOfTheGroundTruth) {
  for (std::uint64_t seed : {1u, 2u}) {
    const auto seq = rendered("dynamic_init_mav_" + std::to_string(seed), "mav", seed);
    ASSERT_TRUE(seq.isOk()) << seq.message();
    const auto run = test::runOnDataset(*seq, config(InitMode::kAuto));
    ASSERT_TRUE(run.isOk()) << run.message();
    const OdometryOutput* o = firstInitialized(*run);
    ASSERT_NE(o, nullptr) << run->stats.last_init_message;
    EXPECT_EQ(o->init, InitMode::kDynamic) << run->stats.last_init_message;
    const double t_init = nsToSec(o->t_ns - *run->stats.first_frame_ns);
    EXPECT_LE(t_init, 1.1);

    const auto e = initError(*seq, *o);
    ASSERT_TRUE(e.isOk()) << e.message();
    const double tilt_deg = e->tilt_deg, dv = e->velocity_mps;
    // The rendered IMU's accelerometer bias is drawn with σ 0.05 m/s² per axis.
    std::printf(
        "mav seed %llu: auto -> dynamic after %.2f s, tilt error %.3f deg, velocity error "
        "%.4f m/s, accel-bias tilt %.3f deg (%s)\n",
        static_cast<unsigned long long>(seed), t_init, tilt_deg, dv, e->bias_tilt_deg,
        run->stats.last_init_message.c_str());
    EXPECT_LT(tilt_deg, 1.0 + e->bias_tilt_deg);
    EXPECT_LT(dv, 0.05);
  }
}

TEST(DynamicInitPipeline, AutoPicksStaticOnAStillStart) {
  const auto seq = rendered("dynamic_init_still", "static-start", 3);
  ASSERT_TRUE(seq.isOk()) << seq.message();
  const auto run = test::runOnDataset(*seq, config(InitMode::kAuto));
  ASSERT_TRUE(run.isOk()) << run.message();
  const OdometryOutput* o = firstInitialized(*run);
  ASSERT_NE(o, nullptr) << run->stats.last_init_message;
  EXPECT_EQ(o->init, InitMode::kStatic) << run->stats.last_init_message;
  // During the still hold (2.5 s): the static initializer needs 1 s of it.
  EXPECT_LT(nsToSec(o->t_ns - *run->stats.first_frame_ns), 2.5);
  // And `dynamic` alone starts during the still part too (it no longer waits for
  // motion; stereo gives the velocity at rest), within 1 s, at rest.
  const auto dyn = test::runOnDataset(*seq, config(InitMode::kDynamic));
  ASSERT_TRUE(dyn.isOk()) << dyn.message();
  const OdometryOutput* d = firstInitialized(*dyn);
  ASSERT_NE(d, nullptr) << dyn->stats.last_init_message;
  EXPECT_LE(nsToSec(d->t_ns - *dyn->stats.first_frame_ns), 1.0 + 1e-6);
  const auto e = initError(*seq, *d);
  ASSERT_TRUE(e.isOk()) << e.message();
  EXPECT_LT(e->tilt_deg, 1.0 + e->bias_tilt_deg);
  EXPECT_LT(e->velocity_mps, 0.01);
}

TEST(DynamicInitPipeline, RealMh01StartsInMotion) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  OdometryConfig c = config(InitMode::kDynamic);
  // Experiments: DSVIO_DYN_WINDOW_S etc. override (not used by CTest).
  if (const char* w = std::getenv("DSVIO_DYN_WINDOW_S")) c.dynamic_init.window_s = std::atof(w);
  if (const char* w = std::getenv("DSVIO_DYN_BA_PRIOR"))
    c.dynamic_init.sigma_accel_bias_prior_mps2 = std::atof(w);
  if (const char* w = std::getenv("DSVIO_DYN_INFLATION"))
    c.dynamic_init.covariance_inflation = std::atof(w);
  const auto run = test::runOnDataset(dir, c);
  ASSERT_TRUE(run.isOk()) << run.message();
  ASSERT_TRUE(run->stats.initialized_at_ns.has_value()) << run->stats.last_init_message;
  const double t_init = nsToSec(*run->stats.initialized_at_ns - *run->stats.first_frame_ns);
  eval::EvalOptions options;
  options.alignment.mode = eval::AlignMode::kSe3;
  const auto ev = eval::evaluate(run->poses, run->ground_truth, options);
  ASSERT_TRUE(ev.isOk()) << ev.message();
  const OdometryOutput* o = firstInitialized(*run);
  ASSERT_NE(o, nullptr);
  const auto e = initError(dir, *o);  // ground-truth velocity from its positions
  ASSERT_TRUE(e.isOk()) << e.message();
  std::printf(
      "MH_01_easy_0to10s --init dynamic: initialized after %.2f s (tilt error %.3f deg, "
      "velocity error %.4f m/s), %zu poses, ATE RMSE se3 %.4f m, resets %llu (%s)\n",
      t_init, e->tilt_deg, e->velocity_mps, run->poses.size(), ev->report.ate_rmse_m,
      static_cast<unsigned long long>(run->stats.resets), run->stats.last_init_message.c_str());
  EXPECT_LE(t_init, 1.5);
  EXPECT_LT(e->tilt_deg, 1.0);
  EXPECT_LT(e->velocity_mps, 0.05);
  EXPECT_EQ(run->stats.resets, 0u);
  EXPECT_LE(ev->report.ate_rmse_m, 0.006);
}

// The real V1_01 clip: the MAV on the ground, motors running. Once `auto` picked static
// there, but only after 2.05 s: the image-stillness veto sees 1.65 px of vibration jitter in the
// first second (limit 1.5 px), and `dynamic` refused a still start. Now `dynamic` starts at rest
// too, so `auto` starts at 1 s (dynamic, as the images move); `static` alone still starts later.
TEST(DynamicInitPipeline, RealV101StillStartAutoStartsWithinOneSecond) {
  DSVIO_REQUIRE_EUROC(dir, "V1_01_easy_2s5");
  const auto run = test::runOnDataset(dir, config(InitMode::kAuto));
  ASSERT_TRUE(run.isOk()) << run.message();
  const OdometryOutput* o = firstInitialized(*run);
  ASSERT_NE(o, nullptr) << run->stats.last_init_message;
  const double t_auto = nsToSec(o->t_ns - *run->stats.first_frame_ns);
  const auto e = initError(dir, *o);
  ASSERT_TRUE(e.isOk()) << e.message();
  std::printf(
      "V1_01_easy_2s5 --init auto: %s after %.2f s, tilt error %.3f deg, velocity error "
      "%.4f m/s (%s)\n",
      toString(o->init).c_str(), t_auto, e->tilt_deg, e->velocity_mps,
      run->stats.last_init_message.c_str());
  EXPECT_LE(t_auto, 1.0 + 1e-6);
  EXPECT_LT(e->tilt_deg, 1.0);
  EXPECT_LT(e->velocity_mps, 0.02);
  EXPECT_EQ(run->stats.resets, 0u);
  const auto st = test::runOnDataset(dir, config(InitMode::kStatic));
  ASSERT_TRUE(st.isOk()) << st.message();
  const OdometryOutput* so = firstInitialized(*st);
  ASSERT_NE(so, nullptr) << st->stats.last_init_message;
  EXPECT_EQ(so->init, InitMode::kStatic);
  EXPECT_LT(nsToSec(so->t_ns - *st->stats.first_frame_ns), 2.5);
}

}  // namespace
}  // namespace dsvio::pipeline
