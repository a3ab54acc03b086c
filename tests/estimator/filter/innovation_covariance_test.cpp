// The gate's innovation covariance from the feature's block-sparse system before the nullspace
// projection against the dense H P Hᵀ of the projected H, with stereo and mono observations over
// several clones, without and with the cameras' calibration states (correlated with the clones).
#include "estimator/filter/innovation_covariance.hpp"

#include <gtest/gtest.h>

#include "error_state.hpp"
#include "estimator/filter/feature_update.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/state/msckf_state.hpp"
#include "euroc_rig.hpp"
#include "filter/sample_system.hpp"

namespace dsvio::estimator {
namespace {

TEST(InnovationCovariance, EqualsTheDenseProductOfTheProjectedJacobian) {
  for (const bool with_calib : {false, true}) {
    SCOPED_TRACE(with_calib ? "with calibration states" : "without calibration states");
    VariableList calib_vars;
    const MsckfState s = sampleState(with_calib, &calib_vars);
    Eigen::Vector3d p_F;
    const FeatureTrack track =
        sampleTrack(s, 3, {1, 2, 3, 4, 5}, {2, 4}, Eigen::Vector3d(0.3, -0.2, 3.0), 11, &p_F);
    const MeasurementCalib calib = sampleCalib(calib_vars);
    FeatureJacobianOptions opt;
    opt.T_C0toC1 = test::eurocT_C0toC1();
    if (with_calib) opt.calib = &calib;
    // All five clones, and three of them (one mono).
    for (const std::vector<CloneId>& ids : {std::vector<CloneId>{1, 2, 3, 4, 5}, {1, 3, 4}}) {
      ProjectedFeature f;
      ASSERT_TRUE(projectFeature(s, track, ids, p_F, opt, &f));
      VariableList vars = s.cloneVariables(ids);
      vars.insert(vars.end(), f.calib_vars.begin(), f.calib_vars.end());
      Eigen::MatrixXd H(f.H_x.rows(), f.H_x.cols() + f.H_c.cols());
      H.leftCols(f.H_x.cols()) = f.H_x;
      if (with_calib) H.rightCols(f.H_c.cols()) = f.H_c;  // H_c is 0 × 0 without the states
      ASSERT_EQ(H.cols(), 6 * static_cast<int>(ids.size()) + (with_calib ? kCalibDim : 0));
      const Eigen::MatrixXd dense = H * s.marginalCovariance(vars) * H.transpose();
      const Eigen::MatrixXd S =
          innovationCovarianceWithoutNoise(s, f.clones, f.calib_vars, f.unprojected);
      ASSERT_EQ(S.rows(), H.rows());
      ASSERT_EQ(S.cols(), H.rows());
      EXPECT_LT((S - dense).norm(), 1e-12 * dense.norm());
      EXPECT_EQ(S, S.transpose());
    }
  }
}

}  // namespace
}  // namespace dsvio::estimator
