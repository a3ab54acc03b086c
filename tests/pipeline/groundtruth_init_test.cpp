// Ground-truth initialization against closed forms: interpolation between rows, velocity from a
// quadratic position (the central difference is exact for it), biases and their uncertainty.
#include "pipeline/groundtruth_init.hpp"

#include <gtest/gtest.h>

#include "core/rotation.hpp"

namespace dsvio::pipeline {
namespace {

constexpr TimeNs kDt = 5'000'000;

// p(t) = c + a·t² (t in s from 0), rotation about z at a constant rate.
std::vector<GroundTruthState> quadraticPath(bool full, int rows = 200) {
  std::vector<GroundTruthState> gt;
  for (int k = 0; k < rows; ++k) {
    const double t = k * nsToSec(kDt);
    GroundTruthState g;
    g.t_ns = k * kDt;
    g.pose.p_IinG = Eigen::Vector3d(1, 2, 3) + Eigen::Vector3d(0.5, -0.2, 0.1) * t * t;
    g.pose.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d::UnitZ()));
    if (full) {
      g.v_IinG = Eigen::Vector3d(1.0, -0.4, 0.2) * t;
      g.b_g = Eigen::Vector3d(0.01, 0.02, 0.03) * (1 + t);
      g.b_a = Eigen::Vector3d(-0.1, 0.1, 0.2);
    }
    gt.push_back(g);
  }
  return gt;
}

TEST(GroundTruthInit, InterpolatesPoseBetweenRows) {
  const auto gt = quadraticPath(true);
  const TimeNs t = 10 * kDt + kDt / 4;
  const auto g = interpolateGroundTruth(gt, t);
  ASSERT_TRUE(g.isOk()) << g.message();
  EXPECT_TRUE(g->pose.p_IinG.isApprox(0.75 * gt[10].pose.p_IinG + 0.25 * gt[11].pose.p_IinG));
  const double angle = 0.4 * nsToSec(t);  // slerp of a constant-rate rotation is exact
  EXPECT_NEAR(g->pose.q_ItoG.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-12);
  EXPECT_TRUE(g->v_IinG->isApprox(0.75 * *gt[10].v_IinG + 0.25 * *gt[11].v_IinG));
  EXPECT_EQ(interpolateGroundTruth(gt, 20 * kDt)->pose.p_IinG, gt[20].pose.p_IinG);
  EXPECT_FALSE(interpolateGroundTruth(gt, -1).isOk());
  EXPECT_FALSE(interpolateGroundTruth(gt, 200 * kDt).isOk());
  EXPECT_FALSE(interpolateGroundTruth({gt[0]}, 0).isOk());
}

TEST(GroundTruthInit, FullGroundTruthGivesItsVelocityAndBiases) {
  const auto gt = quadraticPath(true);
  const GroundTruthInitConfig cfg;
  const auto x = groundTruthInitialState(gt, 50 * kDt, cfg);
  ASSERT_TRUE(x.isOk()) << x.message();
  EXPECT_FALSE(x->velocity_from_positions);
  EXPECT_TRUE(x->biases_known);
  EXPECT_EQ(x->v_IinG, *gt[50].v_IinG);
  EXPECT_EQ(x->b_g, *gt[50].b_g);
  EXPECT_EQ(x->b_a, *gt[50].b_a);
  EXPECT_EQ(x->p_IinG, gt[50].pose.p_IinG);
  EXPECT_TRUE(jplToRot(x->q_GtoI).isApprox(gt[50].pose.q_ItoG.toRotationMatrix().transpose()));
  EXPECT_DOUBLE_EQ(x->P0(3, 3), cfg.sigma_gyro_bias_radps * cfg.sigma_gyro_bias_radps);
  EXPECT_DOUBLE_EQ(x->P0(9, 9), cfg.sigma_accel_bias_mps2 * cfg.sigma_accel_bias_mps2);
  EXPECT_DOUBLE_EQ(x->P0(12, 12), cfg.sigma_position_m * cfg.sigma_position_m);
}

TEST(GroundTruthInit, PoseOnlyGroundTruthDifferentiatesPositionsAndZeroesBiases) {
  const auto gt = quadraticPath(false);
  const GroundTruthInitConfig cfg;
  const TimeNs t = 50 * kDt + 1'000'000;  // between rows
  const auto x = groundTruthInitialState(gt, t, cfg);
  ASSERT_TRUE(x.isOk()) << x.message();
  EXPECT_TRUE(x->velocity_from_positions);
  EXPECT_FALSE(x->biases_known);
  // Linear interpolation of a quadratic is off by a·Δ²/4 at most, the same at t ± h, so the
  // central difference is exact up to that: 2·a·t.
  const Eigen::Vector3d v_true = Eigen::Vector3d(1.0, -0.4, 0.2) * nsToSec(t);
  EXPECT_LT((x->v_IinG - v_true).norm(), 1e-9);
  EXPECT_EQ(x->b_g, Eigen::Vector3d::Zero());
  EXPECT_EQ(x->b_a, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(x->P0(3, 3),
                   cfg.sigma_unknown_gyro_bias_radps * cfg.sigma_unknown_gyro_bias_radps);
  // At the first row the difference is one-sided: (p(h) - p(0)) / h = a·h.
  const auto first = groundTruthInitialState(gt, 0, cfg);
  ASSERT_TRUE(first.isOk());
  EXPECT_LT((first->v_IinG - Eigen::Vector3d(0.5, -0.2, 0.1) * cfg.velocity_half_window_s).norm(),
            1e-9);
  EXPECT_FALSE(groundTruthInitialState(gt, 200 * kDt, cfg).isOk());
}

}  // namespace
}  // namespace dsvio::pipeline
