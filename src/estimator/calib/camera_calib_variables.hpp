// The cameras' own calibration as variables of the MSCKF state: each camera's intrinsics as a
// correction to the written calibration the frontend undistorted with, and the stereo extrinsic.
// They enter the measurement model (filter/calib_measurement.hpp), not the clones.
//
//   intrinsics: δk = [δfx, δfy, δcx, δcy (pixels) | δk1, δk2, δp1, δp2 (radtan, optional)], the
//     true lens being the written one plus δk; the error state is δk itself (vector space).
//   stereo: q_C0toC1 (JPL) and p_C0inC1 (T_C0toC1 = [R_C0toC1, p_C0inC1], p_C1 = R p_C0 + p), with
//     errors R_C0toC1 = (I - [δθ_s]×) R̂_C0toC1 and p_C0inC1 = p̂ + p̃.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/rotation.hpp"
#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

inline constexpr int kIntrinsicLinearDim = 4;      // fx fy cx cy
inline constexpr int kIntrinsicDistortionDim = 4;  // radtan k1 k2 p1 p2
inline constexpr int kStereoExtrinsicDim = 6;

class IntrinsicVariable final : public StateVariable {
 public:
  // dim: 4 (focal lengths and centre) or 8 (and radtan distortion); the correction starts at 0.
  explicit IntrinsicVariable(int dim) : StateVariable(dim), dk(Eigen::VectorXd::Zero(dim)) {}
  Eigen::VectorXd dk;  // correction to the written intrinsics

  void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) override { dk += dx; }
  bool finite() const override { return dk.allFinite(); }
};

class StereoExtrinsicVariable final : public StateVariable {
 public:
  explicit StereoExtrinsicVariable(const Eigen::Isometry3d& T_C0toC1)
      : StateVariable(kStereoExtrinsicDim),
        q_C0toC1(rotToJpl(T_C0toC1.linear())),
        p_C0inC1(T_C0toC1.translation()) {}
  QuatJpl q_C0toC1;
  Eigen::Vector3d p_C0inC1;

  void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) override {
    q_C0toC1 = jplMultiply(jplFromSmallAngle(dx.segment<3>(0)), q_C0toC1);
    p_C0inC1 += dx.segment<3>(3);
  }
  bool finite() const override { return q_C0toC1.allFinite() && p_C0inC1.allFinite(); }
  Eigen::Isometry3d T_C0toC1() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = jplToRot(q_C0toC1);
    T.translation() = p_C0inC1;
    return T;
  }
};

}  // namespace dsvio::estimator
