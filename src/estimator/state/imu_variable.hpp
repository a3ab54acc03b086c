// The IMU's part of the error state, [δθ, b̃_g, ṽ_IinG, b̃_a, p̃_IinG] (msckf_types.hpp), as a
// state variable: the first of every MSCKF state.
#pragma once

#include "core/rotation.hpp"
#include "estimator/state/msckf_types.hpp"
#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

class ImuVariable final : public StateVariable {
 public:
  ImuVariable() : StateVariable(kImuErrorDim) {}
  ImuState value;

  void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) override {
    value.q_GtoI =
        jplMultiply(jplFromSmallAngle(dx.segment<3>(kOffTheta)), value.q_GtoI);  // δq ⊗ q̂
    value.b_g += dx.segment<3>(kOffBg);
    value.v_IinG += dx.segment<3>(kOffV);
    value.b_a += dx.segment<3>(kOffBa);
    value.p_IinG += dx.segment<3>(kOffP);
  }
  bool finite() const override {
    return value.q_GtoI.allFinite() && value.b_g.allFinite() && value.v_IinG.allFinite() &&
           value.b_a.allFinite() && value.p_IinG.allFinite();
  }
};

}  // namespace dsvio::estimator
