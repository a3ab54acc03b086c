#include "eval/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.hpp"
#include "eval/evaluate.hpp"
#include "trajectory_fixtures.hpp"

namespace dsvio::eval {
namespace {

using test::rotVec;
using test::rotZ;

constexpr double kPi = 3.14159265358979323846;

// Straight line along x at 0.125 m per pose (exact in binary, so path lengths are exact) while the
// body turns: relative translations are expressed in a rotating start frame.
std::vector<PosePair> straightLine(size_t n, double est_scale, double yaw_drift_per_pose = 0.0) {
  std::vector<PosePair> pairs;
  for (size_t k = 0; k < n; ++k) {
    Pose g;
    g.p_IinG = Eigen::Vector3d(0.125 * static_cast<double>(k), 1.0, 2.0);
    g.q_ItoG = Eigen::Quaterniond(rotZ(0.05 * static_cast<double>(k)));
    Pose e = g;
    e.p_IinG *= est_scale;
    e.q_ItoG = g.q_ItoG * Eigen::Quaterniond(rotZ(yaw_drift_per_pose * static_cast<double>(k)));
    pairs.push_back({static_cast<TimeNs>(k) * 100'000'000, e, g});
  }
  return pairs;
}

TEST(Metrics, StatsOfKnownErrors) {
  const ErrorStats odd = computeStats({0.3, 0.1, 0.2});
  EXPECT_EQ(odd.count, 3u);
  EXPECT_DOUBLE_EQ(odd.median, 0.2);
  EXPECT_DOUBLE_EQ(odd.mean, 0.2);
  EXPECT_DOUBLE_EQ(odd.max, 0.3);
  EXPECT_DOUBLE_EQ(odd.rmse, std::sqrt((0.09 + 0.01 + 0.04) / 3.0));
  EXPECT_DOUBLE_EQ(computeStats({0.4, 0.1, 0.3, 0.2}).median, 0.25);
  EXPECT_EQ(computeStats({}).count, 0u);
}

TEST(Metrics, AteOfKnownOffsets) {
  std::vector<PosePair> pairs(4);
  for (size_t k = 0; k < 4; ++k) {
    pairs[k].estimate.p_IinG = Eigen::Vector3d(0.1 * (k + 1), 0, 0);
    pairs[k].estimate.q_ItoG = rotVec(Eigen::Vector3d(0, 0, k * kPi / 180.0));  // k degrees
  }
  const AteResult ate = computeAte(pairs);
  EXPECT_NEAR(ate.position_m.rmse, std::sqrt((0.01 + 0.04 + 0.09 + 0.16) / 4), 1e-15);
  EXPECT_NEAR(ate.position_m.mean, 0.25, 1e-15);
  EXPECT_NEAR(ate.position_m.median, 0.25, 1e-15);
  EXPECT_NEAR(ate.position_m.max, 0.4, 1e-15);
  EXPECT_NEAR(ate.rot_rmse_deg, std::sqrt((0.0 + 1 + 4 + 9) / 4.0), 1e-9);
}

TEST(Metrics, TiltIgnoresYawAndTranslationAndMeasuresRollAndPitch) {
  const auto traj = test::sample(test::wavyPose, 400, 50'000'000);
  const Eigen::Vector3d t(1.0, -2.0, 0.5);
  std::vector<PosePair> yawed, world_tilted;
  for (const StampedPose& s : traj) {
    // The same trajectory in a world turned 40° about the vertical and moved: no tilt error.
    yawed.push_back({s.t_ns, test::transformPose(s.pose, test::rotZ(0.7), t), s.pose});
    // In a world tilted 0.5° about x: every pose's up axis is 0.5° off.
    world_tilted.push_back(
        {s.t_ns, test::transformPose(s.pose, test::rotX(0.5 * kDegToRad), t), s.pose});
  }
  EXPECT_LT(tiltRmseDeg(yawed), 1e-9);
  EXPECT_GT(computeAte(yawed).rot_rmse_deg, 30.0);  // unaligned, the rotation error is the yaw
  EXPECT_NEAR(tiltRmseDeg(world_tilted), 0.5, 1e-9);

  // A body frame rolled by k·0.1° about its own x axis while the body only yaws (so x is level):
  // the tilt error of pose k is k·0.1°.
  std::vector<PosePair> rolled;
  double sum_sq = 0.0;
  for (int k = 0; k < 10; ++k) {
    Pose g;
    g.q_ItoG = Eigen::Quaterniond(test::rotZ(0.3 * k));
    Pose e = g;
    e.q_ItoG = g.q_ItoG * Eigen::Quaterniond(test::rotX(0.1 * k * kDegToRad));
    rolled.push_back({static_cast<TimeNs>(k), e, g});
    sum_sq += 0.01 * k * k;
  }
  EXPECT_NEAR(tiltRmseDeg(rolled), std::sqrt(sum_sq / 10.0), 1e-9);
}

TEST(Metrics, EvaluateReportsTheTiltBeforeAlignment) {
  // An estimate in a world tilted 1° about y: se3 aligns the tilt away, the tilt error keeps it
  // (it is the estimate's roll and pitch against gravity, which no alignment may fix).
  const auto gt = test::sample(test::wavyPose, 600, 50'000'000);
  std::vector<StampedPose> est = gt;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(kDegToRad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (StampedPose& s : est) s.pose = test::transformPose(s.pose, R, Eigen::Vector3d::Zero());
  const auto r = evaluate(est, gt);
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_LT(r->report.rot_rmse_deg, 1e-6);
  EXPECT_NEAR(r->report.tilt_rmse_deg, 1.0, 1e-9);
}

TEST(Metrics, TrajectoryAgainstItselfIsZeroForEveryAlignment) {
  const auto traj = test::sample(test::wavyPose, 600, 50'000'000);
  for (AlignMode m : {AlignMode::kNone, AlignMode::kSe3, AlignMode::kPosYaw, AlignMode::kSim3}) {
    EvalOptions opt;
    opt.alignment.mode = m;
    const auto r = evaluate(traj, traj, opt);
    ASSERT_TRUE(r.isOk()) << r.message();
    const EvalReport& rep = r->report;
    EXPECT_EQ(rep.matched, traj.size());
    EXPECT_LT(rep.ate_max_m, 1e-9) << alignModeName(m);
    EXPECT_LT(rep.rot_rmse_deg, 1e-6) << alignModeName(m);
    EXPECT_NEAR(rep.scale, 1.0, 1e-12);
    ASSERT_EQ(rep.rpe.size(), 4u);  // the path (> 10 m) holds every default segment
    for (const RpeSegment& s : rep.rpe) {
      EXPECT_GT(s.count, 0u);
      EXPECT_LT(s.trans_rmse_m, 1e-9);
      EXPECT_LT(s.rot_rmse_deg, 1e-6);
    }
  }
}

TEST(Metrics, RpeOfOnePercentScaleDriftIsOnePercentPerSegment) {
  const size_t n = 201;  // 25 m
  const auto pairs = straightLine(n, 1.01);
  const auto segments = defaultRpeSegments(groundTruthPathLength(pairs));
  ASSERT_EQ(segments, (std::vector<double>{1.0, 2.0, 5.0, 10.0}));
  const auto rpe = computeRpe(pairs, segments);
  ASSERT_EQ(rpe.size(), segments.size());
  for (const RpeSegment& s : rpe) {
    const size_t steps = static_cast<size_t>(s.segment_m / 0.125);
    EXPECT_EQ(s.count, n - steps) << s.segment_m;
    EXPECT_NEAR(s.trans_rmse_m, 0.01 * s.segment_m, 1e-12);
    EXPECT_NEAR(s.trans_mean_m, 0.01 * s.segment_m, 1e-12);
    EXPECT_NEAR(s.trans_median_m, 0.01 * s.segment_m, 1e-12);
    EXPECT_NEAR(s.trans_pct, 1.0, 1e-9);
    EXPECT_LT(s.rot_rmse_deg, 1e-6);
  }
  // Sim(3) alignment removes a pure scale error; SE(3) does not change relative errors.
  std::vector<StampedPose> gt, est;
  for (const PosePair& p : pairs) {
    gt.push_back({p.t_ns, p.groundtruth});
    est.push_back({p.t_ns, p.estimate});
  }
  EvalOptions opt;
  opt.alignment.mode = AlignMode::kSim3;
  const auto sim3 = evaluate(est, gt, opt);
  ASSERT_TRUE(sim3.isOk()) << sim3.message();
  EXPECT_NEAR(sim3->report.scale, 1.0 / 1.01, 1e-12);
  EXPECT_LT(sim3->report.rpe[0].trans_rmse_m, 1e-9);
  opt.alignment.mode = AlignMode::kSe3;
  const auto se3 = evaluate(est, gt, opt);
  ASSERT_TRUE(se3.isOk()) << se3.message();
  EXPECT_NEAR(se3->report.rpe[3].trans_pct, 1.0, 1e-9);
}

TEST(Metrics, RpeRotationOfConstantYawDrift) {
  // Yaw-only orientations commute, so the relative rotation error over j − i poses is the drift
  // rate times j − i.
  const double drift = 0.002;  // rad per pose
  const auto pairs = straightLine(161, 1.0, drift);
  const auto rpe = computeRpe(pairs, {1.0, 5.0});
  for (const RpeSegment& s : rpe) {
    const double steps = s.segment_m / 0.125;
    EXPECT_NEAR(s.rot_rmse_deg, drift * steps * 180.0 / kPi, 1e-9) << s.segment_m;
  }
}

TEST(Metrics, RpeSegmentsLongerThanThePathAreEmpty) {
  const auto pairs = straightLine(9, 1.01);  // 1 m path
  const auto rpe = computeRpe(pairs, {1.0, 2.0});
  EXPECT_EQ(rpe[0].count, 1u);
  EXPECT_EQ(rpe[1].count, 0u);
  EXPECT_EQ(rpe[1].trans_rmse_m, 0.0);
}

TEST(Metrics, DefaultSegmentsFallBackToFractionsOfShortPaths) {
  EXPECT_EQ(defaultRpeSegments(3.0), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(defaultRpeSegments(12.0), (std::vector<double>{1.0, 2.0, 5.0, 10.0}));
  const auto short_path = defaultRpeSegments(0.5);
  ASSERT_EQ(short_path.size(), 4u);
  EXPECT_DOUBLE_EQ(short_path[0], 0.05);
  EXPECT_DOUBLE_EQ(short_path[3], 0.2);
  EXPECT_TRUE(defaultRpeSegments(0.0).empty());
}

}  // namespace
}  // namespace dsvio::eval
