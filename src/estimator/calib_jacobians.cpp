#include "estimator/calib_jacobians.hpp"

#include "estimator/msckf_state.hpp"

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

void rebaseCloneNulls(const CalibState& before, const CalibState& after,
                      std::vector<CloneState>* clones) {
  const Eigen::Matrix3d R_ItoC0_before = jplToRot(before.q_ItoC0);
  const Eigen::Matrix3d R_ItoC0_after = jplToRot(after.q_ItoC0);
  const Eigen::Vector3d dp_C0inI = after.p_C0inI - before.p_C0inI;
  for (CloneState& c : *clones) {
    const Eigen::Matrix3d R_GtoI_null = R_ItoC0_before.transpose() * jplToRot(c.q_GtoC0_null);
    c.q_GtoC0_null = rotToJpl(R_ItoC0_after * R_GtoI_null);
    c.p_C0inG_null += R_GtoI_null.transpose() * dp_C0inI;
  }
}

}  // namespace dsvio::estimator
