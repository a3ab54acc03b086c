// The online-calibration states as variables of the MSCKF state (calib_state.hpp for their
// conventions): the correction to the camera-IMU time shift (1) and cam0's extrinsics
// [δθ_ext, p̃_C0inI] (6).
#pragma once

#include <cmath>

#include "core/rotation.hpp"
#include "estimator/calib/calib_state.hpp"
#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

inline constexpr int kCalibTimeDim = 1;
inline constexpr int kCalibExtrinsicDim = 6;

class TimeShiftVariable final : public StateVariable {
 public:
  explicit TimeShiftVariable(double dt_s) : StateVariable(kCalibTimeDim), dt_s(dt_s) {}
  double dt_s;  // correction to the prior time shift [s]

  void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) override { dt_s += dx(0); }
  bool finite() const override { return std::isfinite(dt_s); }
};

class ExtrinsicVariable final : public StateVariable {
 public:
  ExtrinsicVariable(const QuatJpl& q_ItoC0, const Eigen::Vector3d& p_C0inI)
      : StateVariable(kCalibExtrinsicDim), q_ItoC0(q_ItoC0), p_C0inI(p_C0inI) {}
  QuatJpl q_ItoC0;
  Eigen::Vector3d p_C0inI;

  void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) override {
    before_.q_ItoC0 = q_ItoC0;
    before_.p_C0inI = p_C0inI;
    q_ItoC0 = jplMultiply(jplFromSmallAngle(dx.segment<3>(0)), q_ItoC0);
    p_C0inI += dx.segment<3>(3);
  }
  bool finite() const override { return q_ItoC0.allFinite() && p_C0inI.allFinite(); }
  // The extrinsics before the last correction and now (dt_s unused).
  const CalibState& beforeLastCorrection() const { return before_; }
  CalibState now() const {
    CalibState c;
    c.q_ItoC0 = q_ItoC0;
    c.p_C0inI = p_C0inI;
    return c;
  }

 private:
  CalibState before_;
};

}  // namespace dsvio::estimator
