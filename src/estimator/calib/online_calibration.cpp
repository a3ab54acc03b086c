#include "estimator/calib/online_calibration.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>

#include "estimator/calib/calib_jacobians.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/online_calibration";

}  // namespace

Status OnlineCalibration::attach(MsckfState* state, const CalibState& mean, bool estimate_time,
                                 bool estimate_extrinsics, const Eigen::MatrixXd& P_calib,
                                 bool rebase_clone_nulls) {
  if (!state->initialized()) return makeError(kWhere, "attach: state not initialized");
  if (!state->clones().empty() || state->addedCount() != 0) {
    return makeError(kWhere, "attach: only right after initialize");
  }
  const int d =
      (estimate_time ? kCalibTimeDim : 0) + (estimate_extrinsics ? kCalibExtrinsicDim : 0);
  if (P_calib.rows() != d || P_calib.cols() != d || !P_calib.allFinite() ||
      !mean.q_ItoC0.allFinite() || !mean.p_C0inI.allFinite() || !std::isfinite(mean.dt_s)) {
    return makeError(kWhere, "attach: non-finite mean or covariance of the wrong size");
  }
  if (d > 0 && Eigen::LLT<Eigen::MatrixXd>(P_calib).info() != Eigen::Success) {
    return makeError(kWhere, "attach: prior covariance is not positive definite");
  }
  detach();
  fixed_ = mean;
  fixed_.q_ItoC0 = jplNormalize(mean.q_ItoC0);
  const Eigen::MatrixXd P = 0.5 * (P_calib + P_calib.transpose());
  int i = 0;
  if (estimate_time) {
    const Expected<TimeShiftVariable*> t =
        state->add(std::make_unique<TimeShiftVariable>(fixed_.dt_s),
                   Eigen::MatrixXd::Zero(kCalibTimeDim, state->dim()), P.topLeftCorner(1, 1));
    if (!t) return t.error();
    time_ = *t;
    i = kCalibTimeDim;
  }
  if (estimate_extrinsics) {
    auto variable = std::make_unique<ExtrinsicVariable>(fixed_.q_ItoC0, fixed_.p_C0inI);
    MsckfState::AfterCorrection rebase;
    if (rebase_clone_nulls) {
      rebase = [ext = variable.get()](MsckfState& s) {
        s.moveCloneNulls([ext](QuatJpl* q_null, Eigen::Vector3d* p_null) {
          rebaseCloneNull(ext->beforeLastCorrection(), ext->now(), q_null, p_null);
        });
      };
    }
    Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(kCalibExtrinsicDim, state->dim());
    if (estimate_time) cross.rightCols(kCalibTimeDim) = P.block(i, 0, kCalibExtrinsicDim, i);
    const Expected<ExtrinsicVariable*> e =
        state->add(std::move(variable), cross,
                   P.bottomRightCorner(kCalibExtrinsicDim, kCalibExtrinsicDim), std::move(rebase));
    if (!e) return e.error();
    extrinsic_ = *e;
  }
  return Status::ok();
}

void OnlineCalibration::detach() {
  time_ = nullptr;
  extrinsic_ = nullptr;
}

CalibState OnlineCalibration::mean() const {
  CalibState x = fixed_;
  if (time_ != nullptr) x.dt_s = time_->dt_s;
  if (extrinsic_ != nullptr) {
    x.q_ItoC0 = extrinsic_->q_ItoC0;
    x.p_C0inI = extrinsic_->p_C0inI;
  }
  return x;
}

Status OnlineCalibration::augmentClone(MsckfState* state, CloneId id,
                                       const Eigen::Vector3d& w_IinI) const {
  const CalibState calib = mean();
  const CloneJacobians Jc = cloneJacobians(state->imu(), calib, w_IinI);
  VariableList from{state->imuVariable()};
  int cols = kImuErrorDim;
  if (time_ != nullptr) {
    from.push_back(time_);
    cols += kCalibTimeDim;
  }
  if (extrinsic_ != nullptr) {
    from.push_back(extrinsic_);
    cols += kCalibExtrinsicDim;
  }
  Eigen::MatrixXd J(kCloneErrorDim, cols);
  J.leftCols<kImuErrorDim>() = Jc.imu;
  int c = kImuErrorDim;
  if (time_ != nullptr) J.col(c++) = Jc.time;
  if (extrinsic_ != nullptr) J.middleCols<kCalibExtrinsicDim>(c) = Jc.extrinsic;
  return state->augmentClone(id, calib.T_C0toI(), from, J);
}

Status OnlineCalibration::dropTimeShift(MsckfState* state) {
  if (time_ == nullptr) return Status::ok();
  DSVIO_RETURN_IF_ERROR(state->remove(time_));
  time_ = nullptr;
  fixed_.dt_s = 0.0;
  return Status::ok();
}

}  // namespace dsvio::estimator
