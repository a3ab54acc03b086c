// The stacked features' compression (stackAndCompress) against the dense stack of their projected
// rows: the same normal equations, an upper-triangular factor, and no information in the stack's
// nullspace, over tracks spanning different clones (stereo and monocular), without and with the
// cameras' calibration states.
#include <gtest/gtest.h>

#include <vector>

#include "estimator/filter/feature_update.hpp"
#include "filter/sample_system.hpp"

namespace dsvio::estimator {
namespace {

struct SampleStack {
  MsckfState state;
  std::vector<ProjectedFeature> features;
  Eigen::MatrixXd H;  // the projected rows stacked densely: clones by id, then the calibration
  Eigen::VectorXd r;
};

// Tracks over different spans of sampleState's five clones, projected (with the observability
// constraint); more rows than columns, so the stack is compressed.
SampleStack sampleStack(bool with_calib) {
  SampleStack out;
  VariableList calib_vars;
  out.state = sampleState(with_calib, &calib_vars);
  const MeasurementCalib calib = sampleCalib(calib_vars);
  FeatureJacobianOptions opt;
  opt.T_C0toC1 = test::eurocT_C0toC1();
  if (with_calib) opt.calib = &calib;
  const std::vector<std::vector<CloneId>> spans = {{1, 2, 3, 4, 5}, {2, 3}, {3, 4, 5}, {1, 2},
                                                   {2, 3, 4, 5},    {4, 5}, {1, 3, 5}, {1, 2, 3}};
  FeatureId id = 1;
  for (const std::vector<CloneId>& span : spans) {
    for (const Eigen::Vector3d& p_inC0 :
         {Eigen::Vector3d(0.3, -0.2, 3.0), Eigen::Vector3d(-0.8, 0.4, 7.0)}) {
      Eigen::Vector3d p_FinG;
      const std::set<CloneId> mono =
          id % 3 == 0 ? std::set<CloneId>{span.back()} : std::set<CloneId>{};
      const FeatureTrack track = sampleTrack(out.state, id, span, mono, p_inC0, id, &p_FinG);
      ProjectedFeature f;
      EXPECT_TRUE(projectFeature(out.state, track, span, p_FinG, opt, &f));
      out.features.push_back(f);
      ++id;
    }
  }
  const int calib_cols = with_calib ? kCalibDim : 0;
  int rows = 0;
  for (const ProjectedFeature& f : out.features) rows += static_cast<int>(f.r.size());
  out.H = Eigen::MatrixXd::Zero(rows, 30 + calib_cols);
  out.r.resize(rows);
  int row = 0;
  for (const ProjectedFeature& f : out.features) {
    const int fr = static_cast<int>(f.r.size());
    for (size_t i = 0; i < f.clones.size(); ++i) {
      out.H.block(row, 6 * static_cast<int>(f.clones[i] - 1), fr, 6) =
          f.H_x.middleCols(6 * static_cast<int>(i), 6);
    }
    if (with_calib) out.H.block(row, 30, fr, calib_cols) = f.H_c;
    out.r.segment(row, fr) = f.r;
    row += fr;
  }
  return out;
}

TEST(StackAndCompress, KeepsTheNormalEquations) {
  for (const bool with_calib : {false, true}) {
    SCOPED_TRACE(with_calib ? "with calibration states" : "without calibration states");
    const SampleStack s = sampleStack(with_calib);
    ASSERT_GT(s.H.rows(), s.H.cols());
    const StackedMeasurement m = stackAndCompress(s.features);
    ASSERT_EQ(m.clones, (std::vector<CloneId>{1, 2, 3, 4, 5}));
    EXPECT_EQ(m.calib_vars.size(), with_calib ? 3u : 0u);
    ASSERT_EQ(m.H.cols(), s.H.cols());
    ASSERT_EQ(m.H.rows(), s.H.cols());
    const Eigen::MatrixXd HtH = s.H.transpose() * s.H;
    const Eigen::VectorXd Htr = s.H.transpose() * s.r;
    EXPECT_LT((m.H.transpose() * m.H - HtH).norm(), 1e-12 * HtH.norm());
    // Hᵀ r to rounding of the normal equations: directions the stack sees only at about the
    // square root of rounding (with the calibration states, singular values of 1e-7 against 5)
    // carry rounding of Hᵀ H into z, far below any information the filter could use.
    EXPECT_LT((m.H.transpose() * m.r - Htr).norm(), 1e-9 * s.H.norm() * s.r.norm());
    EXPECT_TRUE(m.H.isUpperTriangular(0.0));  // a square-root factor of the information
  }
}

// The stack's exact nullspace (with the observability constraint: a common translation of all
// clones and the yaw about gravity at their first estimates) gets no information from rounding:
// the compressed rows see it as a QR of the stack does, at the rounding of H, not at the square
// root of the rounding of Hᵀ H.
TEST(StackAndCompress, AddsNoInformationInTheNullspace) {
  const Eigen::Vector3d g(0, 0, -9.81);
  for (const bool with_calib : {false, true}) {
    SCOPED_TRACE(with_calib ? "with calibration states" : "without calibration states");
    const SampleStack s = sampleStack(with_calib);
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(s.H.cols(), 4);
    for (int i = 0; i < 5; ++i) {
      const CloneState& c = s.state.clones()[i];
      N.block<3, 3>(6 * i + 3, 0).setIdentity();
      N.block<3, 1>(6 * i, 3) = jplToRot(c.q_GtoC0_null) * g;
      N.block<3, 1>(6 * i + 3, 3) = -skew(c.p_C0inG_null) * g;
    }
    ASSERT_LT((s.H * N).norm(), 1e-12 * s.H.norm() * N.norm());  // the stack's own nullspace
    const StackedMeasurement m = stackAndCompress(s.features);
    ASSERT_TRUE(m.H.allFinite() && m.r.allFinite());
    EXPECT_LT((m.H * N).norm(), 1e-12 * m.H.norm() * N.norm());
  }
}

}  // namespace
}  // namespace dsvio::estimator
