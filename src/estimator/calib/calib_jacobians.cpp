#include "estimator/calib/calib_jacobians.hpp"

#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {

CloneJacobians cloneJacobians(const ImuState& imu, const CalibState& calib,
                              const Eigen::Vector3d& w_IinI) {
  CloneJacobians J;
  const Eigen::Matrix3d R_ItoG = jplToRot(imu.q_GtoI).transpose();
  const Eigen::Matrix3d R_ItoC0 = jplToRot(calib.q_ItoC0);
  J.imu = cloneJacobian(imu, calib.T_C0toI());
  // Ṙ_GtoI = -[ω]× R_GtoI: a later instant is δθ_I = ω δt; d/dt R_GtoIᵀ p = R_GtoIᵀ [ω]× p.
  J.time.head<3>() = R_ItoC0 * w_IinI;
  J.time.tail<3>() = imu.v_IinG + R_ItoG * w_IinI.cross(calib.p_C0inI);

  // R_GtoC0 = (I - [δθ_ext]×) R̂_ItoC0 R_GtoI: the extrinsic error adds directly to δθ_C0.
  J.extrinsic.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity();
  J.extrinsic.bottomRightCorner<3, 3>() = R_ItoG;
  return J;
}

Eigen::Vector3d fitBodyRate(const std::deque<ImuSample>& recent, TimeNs t_ns, double window_s,
                            double* var_factor) {
  if (var_factor) *var_factor = 1.0;
  if (recent.empty()) return Eigen::Vector3d::Zero();
  const TimeNs t_newest = recent.back().t_ns;
  // Normal equations of w(t) = a + b (t - t_ns) over the window; a is the rate at t_ns.
  double n = 0, sx = 0, sxx = 0;
  Eigen::Vector3d sy = Eigen::Vector3d::Zero(), sxy = Eigen::Vector3d::Zero();
  for (auto it = recent.rbegin(); it != recent.rend(); ++it) {
    if (nsToSec(t_newest - it->t_ns) > window_s) break;
    const double x = nsToSec(it->t_ns - t_ns);
    n += 1;
    sx += x;
    sxx += x * x;
    sy += it->w_radps;
    sxy += x * it->w_radps;
  }
  const double det = n * sxx - sx * sx;
  if (n < 3 || !(det > 1e-9 * n * sxx)) return recent.back().w_radps;
  if (var_factor) *var_factor = sxx / det;
  return (sxx * sy - sx * sxy) / det;
}

void rebaseCloneNull(const CalibState& before, const CalibState& after, QuatJpl* q_GtoC0_null,
                     Eigen::Vector3d* p_C0inG_null) {
  const Eigen::Matrix3d R_ItoC0_before = jplToRot(before.q_ItoC0);
  const Eigen::Matrix3d R_ItoC0_after = jplToRot(after.q_ItoC0);
  const Eigen::Vector3d dp_C0inI = after.p_C0inI - before.p_C0inI;
  const Eigen::Matrix3d R_GtoI_null = R_ItoC0_before.transpose() * jplToRot(*q_GtoC0_null);
  *q_GtoC0_null = rotToJpl(R_ItoC0_after * R_GtoI_null);
  *p_C0inG_null += R_GtoI_null.transpose() * dp_C0inI;
}

}  // namespace dsvio::estimator
