#include "estimator/calib/camera_calibration.hpp"

#include <memory>

#include "core/rotation.hpp"

namespace dsvio::estimator {
namespace {

Eigen::MatrixXd diagonal(const Eigen::VectorXd& sigma) {
  return sigma.cwiseProduct(sigma).asDiagonal();
}

Eigen::VectorXd marginalSigma(const MsckfState& state, const StateVariable* v) {
  return state.marginalCovariance({v}).diagonal().cwiseMax(0.0).cwiseSqrt();
}

}  // namespace

Eigen::VectorXd CameraCalibration::priorSigma(int dim, const CalibConfig& c) {
  Eigen::VectorXd s(dim);
  s.head<4>() << c.sigma_focal_px, c.sigma_focal_px, c.sigma_center_px, c.sigma_center_px;
  if (dim > kIntrinsicLinearDim) {
    s.tail<4>() << c.sigma_radial, c.sigma_radial, c.sigma_tangential, c.sigma_tangential;
  }
  return s;
}

Status CameraCalibration::attach(MsckfState* state, bool intrinsics, bool distortion, bool stereo,
                                 const Eigen::Isometry3d& T_C0toC1, const CalibConfig& config) {
  detach();
  if (intrinsics) {
    const int dim = kIntrinsicLinearDim + (distortion ? kIntrinsicDistortionDim : 0);
    const Eigen::MatrixXd P = diagonal(priorSigma(dim, config));
    for (IntrinsicVariable** slot : {&cam0_, &cam1_}) {
      const Expected<IntrinsicVariable*> v = state->add(
          std::make_unique<IntrinsicVariable>(dim), Eigen::MatrixXd::Zero(dim, state->dim()), P);
      if (!v) return v.error();
      *slot = *v;
    }
  }
  if (stereo) {
    Eigen::VectorXd sigma(kStereoExtrinsicDim);
    sigma << Eigen::Vector3d::Constant(config.sigma_stereo_rotation_deg * kDegToRad),
        Eigen::Vector3d::Constant(config.sigma_stereo_translation_m);
    const Expected<StereoExtrinsicVariable*> v =
        state->add(std::make_unique<StereoExtrinsicVariable>(T_C0toC1),
                   Eigen::MatrixXd::Zero(kStereoExtrinsicDim, state->dim()), diagonal(sigma));
    if (!v) return v.error();
    stereo_ = *v;
  }
  return Status::ok();
}

void CameraCalibration::detach() {
  cam0_ = cam1_ = nullptr;
  stereo_ = nullptr;
}

VariableList CameraCalibration::variables() const {
  VariableList v;
  if (cam0_ != nullptr) v.push_back(cam0_);
  if (cam1_ != nullptr) v.push_back(cam1_);
  if (stereo_ != nullptr) v.push_back(stereo_);
  return v;
}

CameraCalibEstimate CameraCalibration::estimate(const MsckfState& state,
                                                const Eigen::Isometry3d& T_C0toC1_prior,
                                                const CalibConfig& config) const {
  CameraCalibEstimate e;
  const int dim = kIntrinsicLinearDim + (config.intrinsic_distortion ? kIntrinsicDistortionDim : 0);
  e.intrinsic_dim = cam0_ != nullptr ? cam0_->dim() : dim;
  e.prior_sigma_dk = priorSigma(e.intrinsic_dim, config);
  e.dk0 = e.dk1 = Eigen::VectorXd::Zero(e.intrinsic_dim);
  e.sigma_dk0 = e.sigma_dk1 = e.prior_sigma_dk;
  e.T_C0toC1 = T_C0toC1_prior;
  e.prior_sigma_stereo_rotation_rad = config.sigma_stereo_rotation_deg * kDegToRad;
  e.prior_sigma_stereo_translation_m = config.sigma_stereo_translation_m;
  e.sigma_stereo_rotation_rad.setConstant(e.prior_sigma_stereo_rotation_rad);
  e.sigma_stereo_translation_m.setConstant(e.prior_sigma_stereo_translation_m);
  if (!state.initialized()) return e;
  if (cam0_ != nullptr) {
    e.intrinsics_estimated = true;
    e.dk0 = cam0_->dk;
    e.dk1 = cam1_->dk;
    e.sigma_dk0 = marginalSigma(state, cam0_);
    e.sigma_dk1 = marginalSigma(state, cam1_);
  }
  if (stereo_ != nullptr) {
    e.stereo_estimated = true;
    e.T_C0toC1 = stereo_->T_C0toC1();
    const Eigen::VectorXd s = marginalSigma(state, stereo_);
    e.sigma_stereo_rotation_rad = s.head<3>();
    e.sigma_stereo_translation_m = s.tail<3>();
  }
  return e;
}

}  // namespace dsvio::estimator
