#include "eval/associate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/numeric_jacobian.hpp"
#include "trajectory_fixtures.hpp"

namespace dsvio::eval {
namespace {

using test::kEpoch_ns;
using test::sample;

constexpr TimeNs kMs = 1'000'000;

// Linear position and rotation at a constant rate about a fixed axis: exactly what linear
// interpolation + slerp reproduce, so interpolated ground truth must equal the analytic pose.
Pose linearPose(double t) {
  Pose p;
  p.p_IinG = Eigen::Vector3d(1.0 + 0.8 * t, -0.5 + 0.3 * t, 2.0 - 0.1 * t);
  p.q_ItoG =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3 + 0.9 * t, Eigen::Vector3d(1, 2, 3).normalized()));
  return p;
}

TEST(Associate, InterpolatesGroundTruthExactlyOnLinearMotion) {
  const auto gt = sample(linearPose, 2001, 5 * kMs);                         // 200 Hz, 10 s
  const auto est = sample(linearPose, 200, 50 * kMs, kEpoch_ns, 2'500'000);  // 20 Hz, +2.5 ms
  const auto pairs = associate(est, gt);
  ASSERT_TRUE(pairs.isOk()) << pairs.message();
  ASSERT_EQ(pairs->size(), est.size());
  for (size_t k = 0; k < est.size(); ++k) {
    const PosePair& p = (*pairs)[k];
    EXPECT_EQ(p.t_ns, est[k].t_ns);
    EXPECT_MATRIX_NEAR(p.groundtruth.p_IinG, est[k].pose.p_IinG, 1e-12);
    EXPECT_NEAR(p.groundtruth.q_ItoG.angularDistance(est[k].pose.q_ItoG), 0.0, 1e-12);
  }
}

TEST(Associate, InterpolationErrorOnACircleIsTheChordSagitta) {
  // On a circle of radius r at rate w, the midpoint of the chord between samples h apart lies
  // r·(1 − cos(w·h/2)) inside the circle: the only error linear interpolation makes.
  const double r = 2.0, w = 1.5, h = 0.005;
  auto circle = [&](double t) {
    Pose p;
    p.p_IinG = Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 0.0);
    return p;
  };
  const auto gt = sample(circle, 401, 5 * kMs);
  const auto est = sample(circle, 20, 100 * kMs, kEpoch_ns, 2'500'000);
  const auto pairs = associate(est, gt);
  ASSERT_TRUE(pairs.isOk()) << pairs.message();
  ASSERT_EQ(pairs->size(), est.size());
  for (size_t k = 0; k < est.size(); ++k) {
    const double err = ((*pairs)[k].groundtruth.p_IinG - est[k].pose.p_IinG).norm();
    EXPECT_NEAR(err, r * (1.0 - std::cos(w * h / 2.0)), 1e-12);
  }
}

TEST(Associate, NeighboursBeyondToleranceAreNotUsed) {
  const auto gt = sample(linearPose, 201, 5 * kMs);
  // 2.5 ms from both neighbours: a 2 ms tolerance leaves nothing to match.
  const auto est = sample(linearPose, 10, 50 * kMs, kEpoch_ns, 2'500'000);
  const auto none = associate(est, gt, AssociationOptions{2 * kMs});
  ASSERT_FALSE(none.isOk());
  EXPECT_NE(none.message().find("no timestamp overlap"), std::string::npos) << none.message();
  EXPECT_NE(none.message().find("2 ms tolerance"), std::string::npos) << none.message();

  // 1 ms after one sample, 4 ms before the next: with a 3 ms tolerance only the nearer one counts,
  // so ground truth is that sample unchanged (not interpolated).
  const auto est1 = sample(linearPose, 10, 50 * kMs, kEpoch_ns, 1 * kMs);
  const auto nearest = associate(est1, gt, AssociationOptions{3 * kMs});
  ASSERT_TRUE(nearest.isOk()) << nearest.message();
  ASSERT_EQ(nearest->size(), est1.size());
  for (size_t k = 0; k < est1.size(); ++k) {
    const StampedPose& before = gt[10 * k];
    ASSERT_EQ(before.t_ns, est1[k].t_ns - kMs);
    EXPECT_EQ((*nearest)[k].groundtruth.p_IinG, before.pose.p_IinG);
  }
  // 4 ms after one sample and 1 ms before the next, 2 ms tolerance: the later sample is used.
  const auto est4 = sample(linearPose, 10, 50 * kMs, kEpoch_ns, 4 * kMs);
  const auto later = associate(est4, gt, AssociationOptions{2 * kMs});
  ASSERT_TRUE(later.isOk()) << later.message();
  EXPECT_EQ((*later)[0].groundtruth.p_IinG, gt[1].pose.p_IinG);
}

TEST(Associate, EstimatesOutsideGroundTruthSpanAreDropped) {
  const auto gt = sample(linearPose, 201, 5 * kMs, kEpoch_ns + 100 * kMs);  // 0.1 .. 1.1 s
  const auto est = sample(linearPose, 13, 100 * kMs);                       // 0.0 .. 1.2 s
  const auto pairs = associate(est, gt, AssociationOptions{200 * kMs});
  ASSERT_TRUE(pairs.isOk()) << pairs.message();
  ASSERT_EQ(pairs->size(), 11u);  // 0.1 .. 1.1 s
  EXPECT_EQ(pairs->front().t_ns, kEpoch_ns + 100 * kMs);
  EXPECT_EQ(pairs->back().t_ns, kEpoch_ns + 1100 * kMs);
}

TEST(Associate, NoOverlapNamesBothSpans) {
  const auto est = sample(linearPose, 11, 100 * kMs, 0);
  const auto gt = sample(linearPose, 11, 100 * kMs, 5 * kNsPerSec);
  const auto r = associate(est, gt);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(
      r.message(),
      "no timestamp overlap between estimate and ground truth (estimate spans 0.000..1.000 s, "
      "ground truth 5.000..6.000 s)");
}

TEST(Associate, RejectsEmptyAndUnorderedInput) {
  const auto traj = sample(linearPose, 5, 10 * kMs);
  const std::vector<StampedPose> empty;
  EXPECT_EQ(associate(empty, traj).message(), "estimate trajectory is empty");
  EXPECT_EQ(associate(traj, empty).message(), "ground truth trajectory is empty");
  auto unordered = traj;
  unordered[3].t_ns = unordered[2].t_ns;
  const auto r = associate(traj, unordered);
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("ground truth timestamps are not increasing at pose 4"),
            std::string::npos)
      << r.message();
}

}  // namespace
}  // namespace dsvio::eval
