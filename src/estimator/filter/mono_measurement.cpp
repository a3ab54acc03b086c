#include "estimator/filter/mono_measurement.hpp"

#include "core/feature_ray.hpp"
#include "core/rotation.hpp"

namespace dsvio::estimator {

bool monoJacobians(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                   const Eigen::Vector3d& ray0, MonoJacobians* out, double min_depth_m) {
  const Eigen::Matrix3d R_GtoC0 = jplToRot(clone.q_GtoC0);
  const Eigen::Vector3d p0 = R_GtoC0 * (p_FinG - clone.p_C0inG);
  Eigen::Matrix<double, 2, 3> J0;
  const auto r0 = rayResidual(ray0, p0, &J0, min_depth_m);
  if (!r0) return false;
  Eigen::Matrix<double, 3, 6> dp0_dx;
  dp0_dx.leftCols<3>() = skew(p0);
  dp0_dx.rightCols<3>() = -R_GtoC0;
  out->H_x = J0 * dp0_dx;
  out->H_f = J0 * R_GtoC0;
  out->residual = *r0;
  return true;
}

void constrainMonoJacobian(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                           const Eigen::Vector3d& g_G, MonoJacobians* J) {
  Eigen::Matrix<double, 6, 1> u;
  u.head<3>() = jplToRot(clone.q_GtoC0_null) * g_G;
  u.tail<3>() = skew(p_FinG - clone.p_C0inG_null) * g_G;
  const Eigen::Matrix<double, 2, 6> A = J->H_x;
  J->H_x = A - (A * u) * (u.transpose() / u.squaredNorm());
  J->H_f = -J->H_x.rightCols<3>();
}

}  // namespace dsvio::estimator
