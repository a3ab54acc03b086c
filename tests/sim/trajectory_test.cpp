// Trajectory spline: fit accuracy on analytic motion, analytic derivatives against finite
// differences, C² continuity across knots, the SO(3) residual Jacobian, held stretches, bad input
// (the smoothing of real mocap trajectories: real_data_test.cpp).
#include "sim/trajectory.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "common/numeric_jacobian.hpp"
#include "core/rotation.hpp"
#include "sim/fit_or_die.hpp"
#include "sim/trajectory_fit.hpp"

namespace dsvio::sim {
namespace {
using dsvio::test::fitOrDie;

constexpr double kPi = 3.14159265358979323846;
constexpr TimeNs kT0 = 1'403'636'580'838'555'392;  // an epoch-ns start, as in EuRoC

// Smooth analytic motion: position and rotation vector as sums of sinusoids.
Eigen::Vector3d analyticP(double t) {
  return {1.5 * std::sin(0.7 * t) + 0.3 * std::sin(2.1 * t + 1.0), 1.2 * std::cos(0.5 * t),
          0.4 * std::sin(1.3 * t) + 1.0};
}
Eigen::Vector3d analyticV(double t) {
  return {1.05 * std::cos(0.7 * t) + 0.63 * std::cos(2.1 * t + 1.0), -0.6 * std::sin(0.5 * t),
          0.52 * std::cos(1.3 * t)};
}
Eigen::Matrix3d analyticR(double t) {
  return expSO3(Eigen::Vector3d(0.5 * std::sin(0.9 * t), 0.3 * std::sin(1.4 * t + 0.5),
                                1.0 * std::sin(0.4 * t) + 0.3 * t));
}

std::vector<StampedPose> analyticPoses(double duration_s, double rate_hz) {
  std::vector<StampedPose> poses;
  const TimeNs step = secToNs(1.0 / rate_hz);
  for (TimeNs off = 0; off <= secToNs(duration_s); off += step) {
    const double t = nsToSec(off);
    StampedPose sp;
    sp.t_ns = kT0 + off;
    sp.pose.p_IinG = analyticP(t);
    sp.pose.q_ItoG = Eigen::Quaterniond(analyticR(t));
    poses.push_back(sp);
  }
  return poses;
}

Eigen::Matrix3d rotOf(const KinematicState& s) { return s.pose.q_ItoG.toRotationMatrix(); }

double angleDeg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return logSO3(A.transpose() * B).norm() * 180.0 / kPi;
}

TEST(Trajectory, FitsSmoothMotionClosely) {
  const Trajectory traj = fitOrDie(analyticPoses(20.0, 200.0));
  EXPECT_EQ(traj.startNs(), kT0);
  EXPECT_LE(traj.endNs(), kT0 + secToNs(20.0));
  EXPECT_GE(traj.endNs(), kT0 + secToNs(20.0) - 1000);
  EXPECT_EQ(traj.numSegments(), 200);
  double max_p = 0, max_deg = 0, max_v = 0;
  for (TimeNs off = 0; off <= traj.endNs() - kT0; off += 1'234'567) {
    const KinematicState s = traj.evaluate(kT0 + off);
    const double t = nsToSec(off);
    max_p = std::max(max_p, (s.pose.p_IinG - analyticP(t)).norm());
    max_deg = std::max(max_deg, angleDeg(rotOf(s), analyticR(t)));
    max_v = std::max(max_v, (s.v_IinG - analyticV(t)).norm());
  }
  EXPECT_LT(max_p, 1e-3);
  EXPECT_LT(max_deg, 0.05);
  EXPECT_LT(max_v, 5e-3);  // against the closed-form velocity
}

TEST(Trajectory, DerivativesMatchFiniteDifferences) {
  const Trajectory traj = fitOrDie(analyticPoses(10.0, 200.0));
  const TimeNs h = 100'000;  // 0.1 ms
  const double h2 = 2.0 * nsToSec(h);
  for (TimeNs off : {TimeNs{1'234'567'891}, TimeNs{3'000'050'000}, TimeNs{7'777'777'777}}) {
    const TimeNs t = traj.startNs() + off;
    const KinematicState s = traj.evaluate(t), sp = traj.evaluate(t + h), sm = traj.evaluate(t - h);
    EXPECT_MATRIX_NEAR(s.v_IinG, (sp.pose.p_IinG - sm.pose.p_IinG) / h2, 1e-6);
    EXPECT_MATRIX_NEAR(s.a_IinG, (sp.v_IinG - sm.v_IinG) / h2, 1e-5);
    EXPECT_MATRIX_NEAR(s.w_IinI, logSO3(rotOf(sm).transpose() * rotOf(sp)) / h2, 1e-6);
    EXPECT_GT(s.a_IinG.norm(), 0.1);  // the check is not vacuous
    EXPECT_GT(s.w_IinI.norm(), 0.1);
  }
}

TEST(Trajectory, AccelerationAndRateAreContinuousAcrossKnots) {
  const Trajectory traj = fitOrDie(analyticPoses(10.0, 200.0));
  const TimeNs h = 1'000'000;  // 1 ms, for one-sided derivatives of ω
  for (int k = 5; k < 95; k += 7) {
    const TimeNs knot = traj.startNs() + k * traj.knotSpacingNs();
    const KinematicState l = traj.evaluate(knot - 1), r = traj.evaluate(knot + 1);
    EXPECT_MATRIX_NEAR(l.v_IinG, r.v_IinG, 1e-7);
    EXPECT_MATRIX_NEAR(l.a_IinG, r.a_IinG, 1e-6);  // C²: no jump in acceleration
    EXPECT_MATRIX_NEAR(l.w_IinI, r.w_IinI, 1e-7);
    // Angular acceleration (one-sided differences) agrees on both sides: ω is C¹.
    const Eigen::Vector3d dw_left =
        (traj.evaluate(knot).w_IinI - traj.evaluate(knot - h).w_IinI) / 1e-3;
    const Eigen::Vector3d dw_right =
        (traj.evaluate(knot + h).w_IinI - traj.evaluate(knot).w_IinI) / 1e-3;
    EXPECT_MATRIX_NEAR(dw_left, dw_right, 2e-3);
    // The acceleration does change over a segment: the continuity check has power.
    const KinematicState mid = traj.evaluate(knot + traj.knotSpacingNs() / 2);
    EXPECT_GT((mid.a_IinG - r.a_IinG).norm(), 1e-3);
  }
}

TEST(Trajectory, RotationResidualJacobianMatchesFiniteDifferences) {
  const std::array<Eigen::Matrix3d, 4> R = {
      expSO3(Eigen::Vector3d(0.1, -0.2, 0.3)), expSO3(Eigen::Vector3d(0.3, -0.1, 0.5)),
      expSO3(Eigen::Vector3d(0.4, 0.2, 0.9)), expSO3(Eigen::Vector3d(0.2, 0.5, 1.2))};
  const Eigen::Matrix3d R_meas = expSO3(Eigen::Vector3d(0.32, 0.05, 0.78));
  for (double u : {0.0, 0.37, 0.93}) {
    std::array<Eigen::Matrix3d, 4> J;
    detail::rotationResidual(R, u, R_meas, &J);
    for (int m = 0; m < 4; ++m) {
      const auto f = [&](const Eigen::Vector3d& delta) -> Eigen::Vector3d {
        std::array<Eigen::Matrix3d, 4> Rp = R;
        Rp[m] = R[m] * expSO3(delta);
        return detail::rotationResidual(Rp, u, R_meas);
      };
      const Eigen::Matrix3d J_num = test::numericJacobian<3, 3>(f, Eigen::Vector3d::Zero().eval());
      EXPECT_MATRIX_NEAR(J[m], J_num, 1e-6);
    }
  }
}

TEST(Trajectory, SegmentRotationHitsCumulativeForm) {
  // At u = 0 the cumulative spline is R0·Exp(5/6 d1)·Exp(1/6 d2): compare with the closed form.
  const std::array<Eigen::Matrix3d, 4> R = {
      expSO3(Eigen::Vector3d(0.1, 0.0, 0.0)), expSO3(Eigen::Vector3d(0.1, 0.6, 0.0)),
      expSO3(Eigen::Vector3d(0.1, 0.6, 0.9)), expSO3(Eigen::Vector3d(0.5, 0.6, 0.9))};
  const Eigen::Vector3d d1 = logSO3(R[0].transpose() * R[1]), d2 = logSO3(R[1].transpose() * R[2]);
  const Eigen::Matrix3d expected = R[0] * expSO3(5.0 / 6.0 * d1) * expSO3(1.0 / 6.0 * d2);
  EXPECT_MATRIX_NEAR(detail::segmentRotation(R, 0.0), expected, 1e-12);
}

TEST(Trajectory, RobustRotationFitIgnoresOutliers) {
  std::vector<StampedPose> poses = analyticPoses(10.0, 200.0);
  for (size_t k = 100; k < poses.size(); k += 150) {  // 20° spikes
    poses[k].pose.q_ItoG = poses[k].pose.q_ItoG * Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitX());
  }
  const Trajectory traj = fitOrDie(poses);
  double max_deg = 0;
  for (TimeNs off = 0; off <= traj.endNs() - kT0; off += 10'000'000) {
    max_deg = std::max(max_deg, angleDeg(rotOf(traj.evaluate(kT0 + off)), analyticR(nsToSec(off))));
  }
  EXPECT_LT(max_deg, 0.3);
}

TEST(Trajectory, IdenticalPosesGiveAnExactlyStillSpline) {
  std::vector<StampedPose> poses = analyticPoses(3.0, 200.0);
  for (StampedPose& p : poses) p.pose = poses.front().pose;
  const Trajectory traj = fitOrDie(poses);
  for (TimeNs off = 0; off <= traj.endNs() - traj.startNs(); off += 7'000'000) {
    const KinematicState s = traj.evaluate(traj.startNs() + off);
    EXPECT_EQ(s.v_IinG.norm(), 0.0);
    EXPECT_EQ(s.a_IinG.norm(), 0.0);
    EXPECT_EQ(s.w_IinI.norm(), 0.0);
    EXPECT_EQ(s.pose.p_IinG, poses.front().pose.p_IinG);
    EXPECT_LT(angleDeg(rotOf(s), poses.front().pose.q_ItoG.toRotationMatrix()), 1e-9);
  }
}

TEST(Trajectory, EvaluateClampsOutsideTheSpan) {
  const Trajectory traj = fitOrDie(analyticPoses(2.0, 200.0));
  EXPECT_EQ(traj.evaluate(traj.startNs() - 5).pose.p_IinG,
            traj.evaluate(traj.startNs()).pose.p_IinG);
  EXPECT_EQ(traj.evaluate(traj.endNs() + 5).pose.p_IinG, traj.evaluate(traj.endNs()).pose.p_IinG);
}

void expectFitError(const std::vector<StampedPose>& poses, const std::string& part,
                    double knot_s = 0.1) {
  const Expected<Trajectory> traj = Trajectory::fit(poses, knot_s);
  ASSERT_FALSE(traj.isOk());
  EXPECT_NE(traj.message().find(part), std::string::npos) << traj.message();
  EXPECT_EQ(traj.message().find('\n'), std::string::npos);
}

TEST(Trajectory, BadInputGivesClearErrors) {
  expectFitError({}, "needs at least");
  expectFitError(analyticPoses(0.0, 200.0), "needs at least");                  // one pose
  expectFitError(analyticPoses(0.3, 200.0), "shorter than 4 knot");             // 3 knots only
  expectFitError(analyticPoses(5.0, 5.0), "as many poses as spline controls");  // 26 < 53
  expectFitError(analyticPoses(5.0, 200.0), "knot spacing", 0.0);
  expectFitError(analyticPoses(5.0, 200.0), "knot spacing", std::nan(""));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<StampedPose> poses = analyticPoses(5.0, 200.0);
  poses[17].pose.p_IinG.y() = nan;
  expectFitError(poses, "pose 17");
  poses = analyticPoses(5.0, 200.0);
  poses[30].pose.q_ItoG.coeffs()(3) = nan;
  expectFitError(poses, "non-finite");
  poses = analyticPoses(5.0, 200.0);
  poses[40].pose.q_ItoG.coeffs() *= 2.0;
  expectFitError(poses, "norm");
  poses = analyticPoses(5.0, 200.0);
  poses[50].t_ns = poses[49].t_ns;
  expectFitError(poses, "not after the previous");
  poses = analyticPoses(5.0, 200.0);
  std::swap(poses[60].t_ns, poses[61].t_ns);
  expectFitError(poses, "pose 61");
}

}  // namespace
}  // namespace dsvio::sim
