#include "estimator/filter/stereo_measurement.hpp"

namespace dsvio::estimator {

std::optional<Eigen::Vector4d> predictStereo(const QuatJpl& q_GtoC0, const Eigen::Vector3d& p_C0inG,
                                             const Eigen::Vector3d& p_FinG,
                                             const Eigen::Isometry3d& T_C0toC1) {
  const Eigen::Vector3d p0 = jplToRot(q_GtoC0) * (p_FinG - p_C0inG);
  const Eigen::Vector3d p1 = T_C0toC1 * p0;
  if (!(p0.z() > 0) || !(p1.z() > 0)) return std::nullopt;
  return Eigen::Vector4d(p0.x() / p0.z(), p0.y() / p0.z(), p1.x() / p1.z(), p1.y() / p1.z());
}

bool stereoJacobians(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                     const Eigen::Vector3d& ray0, const Eigen::Vector3d& ray1,
                     const Eigen::Isometry3d& T_C0toC1, StereoJacobians* out, double min_depth_m) {
  const Eigen::Matrix3d R_GtoC0 = jplToRot(clone.q_GtoC0);
  const Eigen::Matrix3d R_C0toC1 = T_C0toC1.linear();
  const Eigen::Vector3d p0 = R_GtoC0 * (p_FinG - clone.p_C0inG);
  const Eigen::Vector3d p1 = R_C0toC1 * p0 + T_C0toC1.translation();
  Eigen::Matrix<double, 2, 3> J0, J1;
  const auto r0 = rayResidual(ray0, p0, &J0, min_depth_m);
  const auto r1 = rayResidual(ray1, p1, &J1, min_depth_m);
  if (!r0 || !r1) return false;
  J1 = J1 * R_C0toC1;

  Eigen::Matrix<double, 3, 6> dp0_dx;
  dp0_dx.leftCols<3>() = skew(p0);
  dp0_dx.rightCols<3>() = -R_GtoC0;
  out->H_x.topRows<2>() = J0 * dp0_dx;
  out->H_x.bottomRows<2>() = J1 * dp0_dx;
  out->H_f.topRows<2>() = J0 * R_GtoC0;
  out->H_f.bottomRows<2>() = J1 * R_GtoC0;
  out->residual << *r0, *r1;
  return true;
}

void constrainMeasurementJacobian(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                                  const Eigen::Vector3d& g_G, StereoJacobians* J) {
  Eigen::Matrix<double, 6, 1> u;
  u.head<3>() = jplToRot(clone.q_GtoC0_null) * g_G;
  u.tail<3>() = skew(p_FinG - clone.p_C0inG_null) * g_G;
  const Eigen::Matrix<double, 4, 6> A = J->H_x;
  J->H_x = A - (A * u) * (u.transpose() / u.squaredNorm());
  J->H_f = -J->H_x.rightCols<3>();
}

}  // namespace dsvio::estimator
