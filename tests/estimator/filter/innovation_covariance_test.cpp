// The gate's innovation covariance from the feature's block-sparse system before the nullspace
// projection against the dense H P Hᵀ of the projected H, with stereo and mono observations over
// several clones, without and with the cameras' calibration states (correlated with the clones).
#include "estimator/filter/innovation_covariance.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "error_state.hpp"
#include "estimator/calib/camera_calib_variables.hpp"
#include "estimator/filter/feature_update.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/state/msckf_state.hpp"
#include "euroc_rig.hpp"

namespace dsvio::estimator {
namespace {

constexpr int kCalibDim = 2 * kIntrinsicLinearDim + kStereoExtrinsicDim;

// An IMU state with a random well-conditioned covariance joint with the calibration (when
// `calib`), then five clones along a turning path (propagation noise between them).
MsckfState sampleState(bool calib, VariableList* calib_vars) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const int dim = 15 + (calib ? kCalibDim : 0);
  Eigen::MatrixXd G(dim, dim);
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) G(i, j) = 0.1 * n(rng);
  const Eigen::MatrixXd P = G * G.transpose() + 0.01 * Eigen::MatrixXd::Identity(dim, dim);
  MsckfState s;
  EXPECT_TRUE(s.initialize(test::sampleImuState(), P.topLeftCorner<15, 15>()).isOk());
  if (calib) {
    std::vector<std::unique_ptr<StateVariable>> vars;
    vars.push_back(std::make_unique<IntrinsicVariable>(kIntrinsicLinearDim));
    vars.push_back(std::make_unique<IntrinsicVariable>(kIntrinsicLinearDim));
    vars.push_back(std::make_unique<StereoExtrinsicVariable>(test::eurocT_C0toC1()));
    int at = 15;
    for (auto& v : vars) {
      const int d = v->dim();
      auto added = s.add(std::move(v), P.block(at, 0, d, at), P.block(at, at, d, d));
      EXPECT_TRUE(added.isOk());
      calib_vars->push_back(*added);
      at += d;
    }
  }
  for (CloneId id = 1; id <= 5; ++id) {
    EXPECT_TRUE(s.augmentClone(id, test::eurocT_C0toI()).isOk());
    ImuState next = s.imu();
    next.p_IinG += 0.1 * next.v_IinG;
    next.q_GtoI = jplMultiply(jplFromSmallAngle(Eigen::Vector3d(0.02, -0.03, 0.05)), next.q_GtoI);
    s.propagate(next, Mat15::Identity(), 1e-3 * Mat15::Identity());
  }
  return s;
}

// A point seen by every clone: stereo in all but clones 2 and 4 (cam0 only), with image noise.
FeatureTrack sampleTrack(const MsckfState& s, Eigen::Vector3d* p_FinG) {
  const CloneState& c1 = *s.findClone(1);
  *p_FinG = c1.p_C0inG + jplToRot(c1.q_GtoC0).transpose() * Eigen::Vector3d(0.3, -0.2, 3.0);
  FeatureTrack track;
  track.id = 3;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (const CloneState& c : s.clones()) {
    const Eigen::Vector4d z = *predictStereo(c.q_GtoC0, c.p_C0inG, *p_FinG, test::eurocT_C0toC1());
    StereoObservation o;
    o.ray0 = (z.head<2>() + Eigen::Vector2d(n(rng), n(rng))).homogeneous();
    o.has_ray1 = c.id != 2 && c.id != 4;
    if (o.has_ray1) o.ray1 = (z.tail<2>() + Eigen::Vector2d(n(rng), n(rng))).homogeneous();
    track.observations[c.id] = o;
  }
  return track;
}

TEST(InnovationCovariance, EqualsTheDenseProductOfTheProjectedJacobian) {
  for (const bool with_calib : {false, true}) {
    SCOPED_TRACE(with_calib ? "with calibration states" : "without calibration states");
    VariableList calib_vars;
    const MsckfState s = sampleState(with_calib, &calib_vars);
    Eigen::Vector3d p_F;
    const FeatureTrack track = sampleTrack(s, &p_F);
    MeasurementCalib calib;
    calib.cam0.emplace(test::eurocCam0());
    calib.cam1.emplace(test::eurocCam0());
    calib.dim0 = calib.dim1 = kIntrinsicLinearDim;
    calib.dk0 = calib.dk1 = Eigen::VectorXd::Zero(kIntrinsicLinearDim);
    calib.stereo = true;
    calib.T_C0toC1 = test::eurocT_C0toC1();
    calib.vars = calib_vars;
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
