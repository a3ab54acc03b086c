// A SLAM landmark kept in the stage-2 state (slam_landmarks.hpp): a long-lived feature whose
// position is estimated by the filter instead of being projected out as in the MSCKF.
//
// Parameterization: global position p_FinG (3 states, additive error p = p̂ + p̃). Chosen over
// anchored inverse depth because (1) it depends on no clone, so the keyframe policy can remove any
// clone (an anchored landmark would need re-anchoring whenever its anchor leaves the window);
// (2) its unobservable directions are the MSCKF feature's, [I | -[p_F]× g], so the OC-EKF
// treatment of the feature Jacobians carries over unchanged; (3) promoted tracks are long and
// stereo, so their depth is well known at initialization and the Gaussian in XYZ is adequate
// (inverse depth's advantage is for far, monocular, freshly seen points).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

using LandmarkId = std::uint64_t;  // the frontend's feature id (not a clone id)

struct LandmarkState {
  LandmarkId id = 0;
  Eigen::Vector3d p_FinG = Eigen::Vector3d::Zero();
  // The first estimate (the triangulated point its initialization was linearized at): the
  // unobservable yaw direction of the landmark, -[p_F]× g, is evaluated here in every update
  // (OC-EKF), as the clones use their augmentation-time poses.
  Eigen::Vector3d p_FinG_first = Eigen::Vector3d::Zero();
};

inline constexpr int kLandmarkErrorDim = 3;

class LandmarkVariable final : public StateVariable {
 public:
  explicit LandmarkVariable(const LandmarkState& landmark)
      : StateVariable(kLandmarkErrorDim), value(landmark) {}
  LandmarkState value;

  void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) override {
    value.p_FinG += dx.segment<3>(0);
  }
  bool finite() const override { return value.p_FinG.allFinite(); }
};

}  // namespace dsvio::estimator
