// Every kind of start: `--init auto` (what `--mode dsvio` uses) must start
// within 1 s of the first frame whether the rig stands still on the ground, is held still by hand
// (jitter), hovers (small oscillations, propeller vibration on the IMU), moves, or turns in place
// fast, with the tilt and velocity of the first state inside the covariance it claims. Rendered
// built-in profiles, short and at half resolution, so that each case takes a few seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/test_data.hpp"
#include "core/rotation.hpp"
#include "dataset_runner.hpp"
#include "eval/evaluate.hpp"
#include "pipeline/groundtruth_init.hpp"
#include "sim/simulate.hpp"

namespace dsvio::pipeline {
namespace {

struct StartCase {
  const char* profile;
  std::uint64_t seed;
  InitMode expected;  // the method auto should choose; kAuto: either (both are honest there)
};

// Tilt and velocity error of the first initialized output, and the σ it claims for them.
struct FirstState {
  double t_init_s = 0.0;  // from the first frame
  InitMode init = InitMode::kAuto;
  double tilt_deg = 0.0, tilt_sigma_deg = 0.0;
  double velocity_mps = 0.0;
  double speed_true_mps = 0.0;
  std::string message;
};

Expected<FirstState> firstState(const std::filesystem::path& dir, const test::DatasetRun& run) {
  const OdometryOutput* o = nullptr;
  for (const OdometryOutput& out : run.outputs) {
    if (out.initialized) {
      o = &out;
      break;
    }
  }
  if (o == nullptr) return makeError("test", "never initialized: " + run.stats.last_init_message);
  const auto dataset = io::EurocDataset::open(dir);
  if (!dataset) return dataset.error();
  const auto gt = groundTruthInitialState(dataset->groundTruth(), o->t_ns, GroundTruthInitConfig());
  if (!gt) return gt.error();
  FirstState f;
  f.t_init_s = nsToSec(o->t_ns - *run.stats.first_frame_ns);
  f.init = o->init;
  f.message = run.stats.last_init_message;
  const Eigen::Matrix3d R_GtoI_true = jplToRot(gt->q_GtoI);
  const Eigen::Matrix3d R_ItoG_est = o->pose.q_ItoG.toRotationMatrix();
  const Eigen::Vector3d up_true = R_GtoI_true.col(2);
  const Eigen::Vector3d up_est = R_ItoG_est.transpose().col(2);
  f.tilt_deg = std::acos(std::min(1.0, up_true.dot(up_est))) * 180.0 / M_PI;
  // The pose covariance is [δθ (in I), p]: tilt σ is its part perpendicular to up.
  const Eigen::Matrix3d Ptt = o->pose_covariance.topLeftCorner<3, 3>();
  f.tilt_sigma_deg =
      std::sqrt(std::max(0.0, Ptt.trace() - up_est.dot(Ptt * up_est))) * 180.0 / M_PI;
  // Velocity compared in I (free of the arbitrary yaw).
  f.velocity_mps = (R_ItoG_est.transpose() * o->v_IinG - R_GtoI_true * gt->v_IinG).norm();
  f.speed_true_mps = gt->v_IinG.norm();
  return f;
}

Expected<std::filesystem::path> render(const StartCase& c, double duration_s) {
  const auto dir = dsvio::test::scratchDir(std::string("start_kinds_") + c.profile);
  sim::SimConfig sim;
  sim.profile = c.profile;
  sim.duration_s = duration_s;
  sim.seed = c.seed;
  sim.rig = sim::scaledRig(sim::eurocDefaultRig(), 0.5);  // 376×240 keeps each case fast
  sim.overwrite = true;
  const auto summary = sim::simulate(sim, dir / "seq");
  if (!summary) return summary.error();
  return dir / "seq";
}

class StartKinds : public testing::TestWithParam<StartCase> {};

TEST_P(StartKinds, AutoStartsWithinOneSecondInsideItsCovariance) {
  const StartCase& c = GetParam();
  // Measurements (not used by CTest): DSVIO_START_KINDS_DURATION_S=10 for a longer run's ATE,
  // DSVIO_START_KINDS_SEED to change the seed.
  const char* dur = std::getenv("DSVIO_START_KINDS_DURATION_S");
  const char* seed = std::getenv("DSVIO_START_KINDS_SEED");
  StartCase c_run = c;
  if (seed != nullptr) c_run.seed = std::strtoull(seed, nullptr, 10);
  const auto seq = render(c_run, dur != nullptr ? std::atof(dur) : 1.6);
  ASSERT_TRUE(seq.isOk()) << seq.message();
  OdometryConfig config;
  config.init = InitMode::kAuto;
  const auto run = test::runOnDataset(*seq, config);
  ASSERT_TRUE(run.isOk()) << run.message();
  const auto f = firstState(*seq, *run);
  if (!f.isOk()) {
    for (const OdometryOutput& o : run->outputs) std::printf("%d ", o.features_tracked);
    std::printf("features tracked per frame\n");
  }
  ASSERT_TRUE(f.isOk()) << f.message();
  eval::EvalOptions options;
  options.alignment.mode = eval::AlignMode::kSe3;
  const auto ev = eval::evaluate(run->poses, run->ground_truth, options);
  ASSERT_TRUE(ev.isOk()) << ev.message();
  std::printf(
      "%s seed %llu: auto -> %s after %.2f s; tilt error %.3f deg (σ %.3f), velocity error %.4f "
      "m/s (true speed %.3f m/s); %zu poses of %zu frames, ATE se3 %.4f m, resets %llu; %s\n",
      c.profile, static_cast<unsigned long long>(c_run.seed), toString(f->init).c_str(),
      f->t_init_s, f->tilt_deg, f->tilt_sigma_deg, f->velocity_mps, f->speed_true_mps,
      run->poses.size(), run->outputs.size(), ev->report.ate_rmse_m,
      static_cast<unsigned long long>(run->stats.resets), f->message.c_str());
  EXPECT_LE(f->t_init_s, 1.0 + 1e-6);
  if (c.expected != InitMode::kAuto) {
    EXPECT_EQ(f->init, c.expected) << f->message;
  }
  EXPECT_LT(f->tilt_deg, 1.0);
  // The claimed tilt σ covers the error (4σ: a single draw).
  EXPECT_LT(f->tilt_deg, 4.0 * f->tilt_sigma_deg);
  EXPECT_LT(f->velocity_mps, 0.05);
  // It keeps going: every frame after the start has a state, without a reset.
  EXPECT_EQ(run->stats.resets, 0u);
  EXPECT_GE(run->poses.size() + 1, run->outputs.size() - static_cast<size_t>(f->t_init_s * 20.0));
}

INSTANTIATE_TEST_SUITE_P(Profiles, StartKinds,
                         testing::Values(StartCase{"static-start", 1, InitMode::kStatic},
                                         StartCase{"handheld-still", 1, InitMode::kAuto},
                                         StartCase{"hover", 1, InitMode::kAuto},
                                         StartCase{"mav", 1, InitMode::kDynamic},
                                         StartCase{"rotate", 1, InitMode::kDynamic}),
                         [](const testing::TestParamInfo<StartCase>& param_info) {
                           std::string name = param_info.param.profile;
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace dsvio::pipeline
