// The published pose after a vision outage (pipeline/output_continuity.hpp): the offset absorbs
// the corrections after an outage and shrinks at the set rate (closed form), nothing changes
// without an outage; and on a short rendered sequence with a blackout during which the IMU reads
// a wrong acceleration (the filter drifts, its first updates afterwards pull it back), the
// published pose never steps more than 5 cm off the true step, at frame and IMU rate, while the
// filter's own poses (rate 0) do.
#include "pipeline/output_continuity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "common/test_data.hpp"
#include "io/euroc_dataset.hpp"
#include "pipeline/odometry.hpp"
#include "sim/simulate.hpp"

namespace dsvio::pipeline {
namespace {

constexpr TimeNs kFrameStepNs = 50'000'000;

Pose headingPose(const Eigen::Vector3d& p, double yaw_rad) {
  Pose x;
  x.p_IinG = p;
  x.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  return x;
}

double headingOf(const Pose& x) {
  const Eigen::Matrix3d R = x.q_ItoG.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

TEST(OutputContinuity, AbsorbsTheCorrectionAfterAnOutageAndReleasesItAtTheRate) {
  OutputContinuityConfig c;
  c.max_rate_mps = 0.5;
  c.max_yaw_rate_dps = 2.0;
  OutputContinuity oc(c);
  const Eigen::Vector3d p(1, 2, 3);
  TimeNs t = 0;
  oc.onFrame(t, headingPose(p, 0.1), headingPose(p, 0.1), true);
  for (int k = 0; k < 20; ++k) {  // 1 s without an update
    t += kFrameStepNs;
    oc.onFrame(t, headingPose(p, 0.1), headingPose(p, 0.1), false);
  }
  EXPECT_FALSE(oc.active());
  // The first update moves the filter by 0.3 m and 0.01 rad: the published pose moves 2.5 cm
  // (0.5 m/s over 50 ms) and 0.1° toward it.
  t += kFrameStepNs;
  const Eigen::Vector3d jump(0.0, 0.3, 0.0);
  oc.onFrame(t, headingPose(p, 0.1), headingPose(p + jump, 0.11), true);
  const Pose out = oc.published(headingPose(p + jump, 0.11));
  EXPECT_NEAR((out.p_IinG - p).norm(), 0.025, 1e-12);
  EXPECT_NEAR((out.p_IinG - p).normalized().dot(jump.normalized()), 1.0, 1e-12);
  EXPECT_NEAR(headingOf(out), 0.1 + 0.1 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(oc.offsetM(), 0.275, 1e-12);
  // Then 2.5 cm per frame: 11 frames to zero, after which the filter's pose is passed through.
  int frames = 0;
  while (oc.active()) {
    t += kFrameStepNs;
    oc.onFrame(t, headingPose(p + jump, 0.11), headingPose(p + jump, 0.11), true);
    ++frames;
    ASSERT_LT(frames, 100);
  }
  EXPECT_EQ(frames, 11);
  const Pose filter = headingPose(p + jump, 0.11);
  const Pose passed = oc.published(filter);
  EXPECT_EQ(passed.p_IinG, filter.p_IinG);
  EXPECT_EQ(passed.q_ItoG.coeffs(), filter.q_ItoG.coeffs());
}

TEST(OutputContinuity, ShortGapsAndOffAreLeftAlone) {
  for (double rate : {0.0, 0.5}) {
    OutputContinuityConfig c;
    c.max_rate_mps = rate;
    OutputContinuity oc(c);
    TimeNs t = 0;
    Eigen::Vector3d p(0, 0, 0);
    for (int k = 0; k < 100; ++k, t += kFrameStepNs) {
      // Updates every 5th frame (0.25 s apart, below kMinOutageS), each correcting 10 cm; with
      // the rate 0 also a long outage.
      const bool updated = rate == 0.0 ? k == 50 : k % 5 == 0;
      const Pose prior = headingPose(p, 0.0);
      if (updated) p.x() += 0.1;
      oc.onFrame(t, prior, headingPose(p, 0.0), updated);
      EXPECT_FALSE(oc.active()) << rate << " " << k;
    }
  }
}

// 7 s of the mav profile at half resolution; frames in [kBlackStartS, kBlackEndS) are black and
// the IMU reads kAccelError more along x meanwhile (a bias the filter cannot see without images).
constexpr double kBlackStartS = 2.5;
constexpr double kBlackEndS = 5.0;
constexpr double kAccelError = 0.15;  // m/s²: about 0.5 m of drift over the outage

struct OutageRun {
  std::vector<OdometryOutput> outputs;
  std::vector<ImuRatePose> fast;
  std::vector<GroundTruthState> truth;
  OdometryStats stats;
};

Expected<std::filesystem::path> renderSequence() {
  const auto dir = dsvio::test::scratchDir(dsvio::test::perTest("output_continuity"));
  sim::SimConfig sim;
  sim.profile = "mav";
  sim.duration_s = 7.0;
  sim.seed = 3;
  sim.rig = sim::scaledRig(sim::eurocDefaultRig(), 0.5);
  sim.overwrite = true;
  const auto summary = sim::simulate(sim, dir / "seq");
  if (!summary) return summary.error();
  return dir / "seq";
}

Expected<OutageRun> runThroughOutage(const std::filesystem::path& seq, double rate_mps) {
  auto dataset = io::EurocDataset::open(seq);
  if (!dataset) return dataset.error();
  OdometryConfig config;
  config.init = InitMode::kGroundTruth;
  config.output.max_rate_mps = rate_mps;
  auto odo = Odometry::create(dataset->calibration(), config, dataset->groundTruth());
  if (!odo) return odo.error();
  odo->enableImuRatePoses(true);
  OutageRun run;
  run.truth = dataset->groundTruth();
  const TimeNs t_first = dataset->frames().front().t_ns;
  const auto inOutage = [&](TimeNs t) {
    const double s = nsToSec(t - t_first);
    return s >= kBlackStartS && s < kBlackEndS;
  };
  const auto collect = [&] {
    for (const OdometryOutput& o : odo->takeOutputs()) run.outputs.push_back(o);
    for (const ImuRatePose& p : odo->takeImuRatePoses()) run.fast.push_back(p);
  };
  const auto& imu = dataset->imu();
  size_t next = 0;
  const auto pushImu = [&](ImuSample s) {
    if (inOutage(s.t_ns)) s.a_mps2.x() += kAccelError;
    return odo->pushImu(s);
  };
  for (size_t k = 0; k < dataset->size(); ++k) {
    const TimeNs t = dataset->frames()[k].t_ns;
    for (; next < imu.size() && imu[next].t_ns <= t; ++next)
      DSVIO_RETURN_IF_ERROR(pushImu(imu[next]));
    auto images = dataset->loadStereo(k);
    if (!images) return images.error();
    if (inOutage(t)) {
      std::fill(images->left.pixels.begin(), images->left.pixels.end(), 0);
      std::fill(images->right.pixels.begin(), images->right.pixels.end(), 0);
    }
    DSVIO_RETURN_IF_ERROR(odo->pushFrame(std::move(*images)));
    collect();
  }
  for (; next < imu.size(); ++next) DSVIO_RETURN_IF_ERROR(pushImu(imu[next]));
  odo->finish();
  collect();
  run.stats = odo->stats();
  return run;
}

Eigen::Vector3d trueOutagePosition(const std::vector<GroundTruthState>& gt, TimeNs t) {
  const auto it = std::lower_bound(gt.begin(), gt.end(), t,
                                   [](const GroundTruthState& g, TimeNs x) { return g.t_ns < x; });
  if (it == gt.begin()) return it->pose.p_IinG;
  if (it == gt.end()) return gt.back().pose.p_IinG;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double s = nsToSec(t - a.t_ns) / nsToSec(b.t_ns - a.t_ns);
  return (1.0 - s) * a.pose.p_IinG + s * b.pose.p_IinG;
}

// The largest |estimated step - true step| between consecutive poses.
template <class Poses>
double largestStepError(const Poses& poses, const std::vector<GroundTruthState>& gt) {
  double worst = 0.0;
  for (size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Vector3d step = poses[i].pose.p_IinG - poses[i - 1].pose.p_IinG;
    const Eigen::Vector3d truth =
        trueOutagePosition(gt, poses[i].t_ns) - trueOutagePosition(gt, poses[i - 1].t_ns);
    worst = std::max(worst, (step - truth).norm());
  }
  return worst;
}

TEST(OutputContinuity, PublishedPoseHasNoJumpWhenImagesReturnAfterADriftingOutage) {
  const auto seq = renderSequence();
  ASSERT_TRUE(seq.isOk()) << seq.message();
  const auto raw = runThroughOutage(*seq, 0.0);
  const auto smooth = runThroughOutage(*seq, 0.5);
  ASSERT_TRUE(raw.isOk()) << raw.message();
  ASSERT_TRUE(smooth.isOk()) << smooth.message();
  ASSERT_EQ(raw->outputs.size(), smooth->outputs.size());
  for (const auto& o : raw->outputs) ASSERT_TRUE(o.initialized);
  EXPECT_EQ(raw->stats.resets, 0u);
  EXPECT_EQ(smooth->stats.resets, 0u);

  // The filter's own poses jump when the images return: the case this is for.
  EXPECT_GT(largestStepError(raw->outputs, raw->truth), 0.1);
  EXPECT_EQ(raw->stats.frames_smoothed, 0u);
  // Published: no step 5 cm off the true one, at frame rate and at IMU rate.
  EXPECT_LT(largestStepError(smooth->outputs, smooth->truth), 0.05);
  EXPECT_LT(largestStepError(smooth->fast, smooth->truth), 0.05);
  EXPECT_GT(smooth->stats.frames_smoothed, 0u);
  EXPECT_GT(smooth->stats.max_smoothing_offset_m, 0.1);

  // The filter is untouched: before the outage and once the offset has gone, the same poses bit
  // for bit; in between the published pose differs by at most the largest offset.
  size_t same = 0;
  for (size_t i = 0; i < raw->outputs.size(); ++i) {
    const Pose& a = raw->outputs[i].pose;
    const Pose& b = smooth->outputs[i].pose;
    ASSERT_EQ(raw->outputs[i].t_ns, smooth->outputs[i].t_ns);
    if (a.p_IinG == b.p_IinG && a.q_ItoG.coeffs() == b.q_ItoG.coeffs()) ++same;
    EXPECT_LE((a.p_IinG - b.p_IinG).norm(), smooth->stats.max_smoothing_offset_m + 1e-12) << i;
  }
  EXPECT_EQ(same, raw->outputs.size() - smooth->stats.frames_smoothed);
  const Pose& last_raw = raw->outputs.back().pose;
  const Pose& last_smooth = smooth->outputs.back().pose;
  EXPECT_EQ(last_raw.p_IinG, last_smooth.p_IinG);
}

}  // namespace
}  // namespace dsvio::pipeline
