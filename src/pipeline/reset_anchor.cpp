#include "pipeline/reset_anchor.hpp"

#include <cmath>

namespace dsvio::pipeline {
namespace {

using estimator::kOffP;
using estimator::kOffTheta;
using estimator::kOffV;

Eigen::Matrix3d rotZ(double psi_rad) {
  return Eigen::AngleAxisd(psi_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

double yawOf(const QuatJpl& q_GtoI) {
  const Eigen::Matrix3d R_ItoG = jplToRot(q_GtoI).transpose();
  return std::atan2(R_ItoG(1, 0), R_ItoG(0, 0));
}

double yawVariance(const QuatJpl& q_GtoI, const estimator::Mat6& P_pose) {
  // A heading error ε (R_ItoG = Rz(ε) R̂_ItoG) is δθ = ε u with u = R_GtoI e_z.
  const Eigen::Vector3d u = jplToRot(q_GtoI) * Eigen::Vector3d::UnitZ();
  return u.dot(P_pose.topLeftCorner<3, 3>() * u);
}

FilterStart anchorAtTrustedPose(const FilterStart& fresh, const TrustedPose& trusted) {
  const double dpsi = yawOf(trusted.q_GtoI) - yawOf(fresh.q_GtoI);
  const Eigen::Matrix3d R_GptoG = rotZ(dpsi);  // initializer's frame G' to the trajectory's G
  FilterStart a = fresh;
  const Eigen::Matrix3d R_GtoI = jplToRot(fresh.q_GtoI) * R_GptoG.transpose();
  a.q_GtoI = jplNormalize(rotToJpl(R_GtoI));
  a.v_IinG = R_GptoG * fresh.v_IinG;
  a.p_IinG = trusted.p_IinG + R_GptoG * fresh.p_IinG;

  // ṽ and p̃ are in the world frame: rotate their rows and columns; δθ (in I) and the biases are
  // unchanged by a change of world frame.
  estimator::Mat15 T = estimator::Mat15::Identity();
  T.block<3, 3>(kOffV, kOffV) = R_GptoG;
  T.block<3, 3>(kOffP, kOffP) = R_GptoG;
  estimator::Mat15 P = T * fresh.P0 * T.transpose();
  P.block<3, 3>(kOffP, kOffP) += trusted.P_pose.bottomRightCorner<3, 3>();
  const Eigen::Vector3d u = R_GtoI * Eigen::Vector3d::UnitZ();
  P.block<3, 3>(kOffTheta, kOffTheta) +=
      yawVariance(trusted.q_GtoI, trusted.P_pose) * u * u.transpose();
  a.P0 = 0.5 * (P + P.transpose());
  return a;
}

}  // namespace dsvio::pipeline
