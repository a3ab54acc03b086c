// The delayed initialization of a SLAM landmark (slam_landmarks.hpp): the landmark enters the
// state from the invertible 3 rows of its track's system, after the update that used the others.
#include <Eigen/LU>
#include <memory>

#include "estimator/slam/slam_landmarks.hpp"

namespace dsvio::estimator {

Expected<LandmarkVariable*> initializeLandmark(MsckfState* state, const LandmarkState& landmark,
                                               const VariableList& from, const Eigen::MatrixXd& H_x,
                                               const Eigen::Matrix3d& H_f, const Eigen::Vector3d& r,
                                               double sigma2) {
  constexpr const char* kWhere = "estimator/slam_landmarks";
  const Eigen::MatrixXd P_xB = state->covarianceColumns(from);  // P[:, from]
  if (P_xB.cols() == 0 || H_x.rows() != kLandmarkErrorDim || H_x.cols() != P_xB.cols()) {
    return makeError(kWhere, "initializeLandmark: H_x does not match its variables");
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(H_f);
  if (!lu.isInvertible() || !H_x.allFinite() || !r.allFinite() || !landmark.p_FinG.allFinite()) {
    return makeError(kWhere, "initializeLandmark: singular H_f or non-finite input");
  }
  const Eigen::Matrix3d Hf_inv = lu.inverse();
  const Eigen::MatrixXd P_BB = state->marginalCovariance(from);
  const Eigen::MatrixXd A = Hf_inv * H_x;              // 3 × m
  const Eigen::MatrixXd P_Fx = -A * P_xB.transpose();  // 3 × n
  Eigen::Matrix3d P_FF = A * P_BB * A.transpose() + sigma2 * Hf_inv * Hf_inv.transpose();
  P_FF = 0.5 * (P_FF + P_FF.transpose());
  if (!P_Fx.allFinite() || !P_FF.allFinite()) {
    return makeError(kWhere, "initializeLandmark: non-finite covariance");
  }
  LandmarkState l = landmark;
  l.p_FinG += Hf_inv * r;
  return state->add(std::make_unique<LandmarkVariable>(l), P_Fx, P_FF);
}

}  // namespace dsvio::estimator
