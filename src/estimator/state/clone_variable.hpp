// A left-camera clone of the sliding window, [δθ_C0, p̃_C0inG] (msckf_types.hpp), as a state
// variable.
#pragma once

#include "core/rotation.hpp"
#include "estimator/state/msckf_types.hpp"
#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

class CloneVariable final : public StateVariable {
 public:
  explicit CloneVariable(const CloneState& clone) : StateVariable(kCloneErrorDim), value(clone) {}
  CloneState value;

  void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) override {
    value.q_GtoC0 = jplMultiply(jplFromSmallAngle(dx.segment<3>(0)), value.q_GtoC0);
    value.p_C0inG += dx.segment<3>(3);
  }
  bool finite() const override { return value.q_GtoC0.allFinite() && value.p_C0inG.allFinite(); }
};

}  // namespace dsvio::estimator
