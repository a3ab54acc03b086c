// A small MSCKF state for the feature-update tests: an IMU state whose covariance is joint with
// the cameras' calibration states (optionally), five clones along a turning path, and stereo or
// monocular tracks of points seen from some of them, with image noise.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "error_state.hpp"
#include "estimator/calib/camera_calib_variables.hpp"
#include "estimator/filter/calib_measurement.hpp"
#include "estimator/filter/feature_map.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/state/msckf_state.hpp"
#include "euroc_rig.hpp"

namespace dsvio::estimator {

inline constexpr int kCalibDim = 2 * kIntrinsicLinearDim + kStereoExtrinsicDim;

// An IMU state with a random well-conditioned covariance joint with the calibration (when
// `calib`), then five clones along a turning path (propagation noise between them).
inline MsckfState sampleState(bool calib, VariableList* calib_vars) {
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

// A point at p_inC0 in the first of `clones`' left camera, seen by each of them: stereo, or cam0
// only in `mono`; image noise drawn from `seed`.
inline FeatureTrack sampleTrack(const MsckfState& s, FeatureId id,
                                const std::vector<CloneId>& clones, const std::set<CloneId>& mono,
                                const Eigen::Vector3d& p_inC0, unsigned seed,
                                Eigen::Vector3d* p_FinG) {
  const CloneState& c1 = *s.findClone(clones.front());
  *p_FinG = c1.p_C0inG + jplToRot(c1.q_GtoC0).transpose() * p_inC0;
  FeatureTrack track;
  track.id = id;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (CloneId clone_id : clones) {
    const CloneState& c = *s.findClone(clone_id);
    const Eigen::Vector4d z = *predictStereo(c.q_GtoC0, c.p_C0inG, *p_FinG, test::eurocT_C0toC1());
    StereoObservation o;
    o.ray0 = (z.head<2>() + Eigen::Vector2d(n(rng), n(rng))).homogeneous();
    o.has_ray1 = mono.count(c.id) == 0;
    if (o.has_ray1) o.ray1 = (z.tail<2>() + Eigen::Vector2d(n(rng), n(rng))).homogeneous();
    track.observations[c.id] = o;
  }
  return track;
}

// The calibration the measurements see with the states of sampleState: both cameras EuRoC's cam0
// model, stereo, no correction yet.
inline MeasurementCalib sampleCalib(const VariableList& calib_vars) {
  MeasurementCalib calib;
  calib.cam0.emplace(test::eurocCam0());
  calib.cam1.emplace(test::eurocCam0());
  calib.dim0 = calib.dim1 = kIntrinsicLinearDim;
  calib.dk0 = calib.dk1 = Eigen::VectorXd::Zero(kIntrinsicLinearDim);
  calib.stereo = true;
  calib.T_C0toC1 = test::eurocT_C0toC1();
  calib.vars = calib_vars;
  return calib;
}

}  // namespace dsvio::estimator
