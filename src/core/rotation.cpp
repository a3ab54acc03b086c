#include "core/rotation.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace dsvio {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Matrix3d expSO3(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  const Eigen::Matrix3d K = skew(theta);
  if (angle < 1e-8) return Eigen::Matrix3d::Identity() + K + 0.5 * K * K;
  return Eigen::Matrix3d::Identity() + std::sin(angle) / angle * K +
         (1.0 - std::cos(angle)) / (angle * angle) * K * K;
}

Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  // Via the quaternion: well conditioned near 0 and near pi, unlike acos of the trace.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(s, q.w());
  return angle / s * q.vec();
}

Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Eigen::Matrix3d jplToRot(const QuatJpl& q_in) {
  const QuatJpl q = q_in.normalized();
  const Eigen::Vector3d v = q.head<3>();
  const double w = q(3);
  return (2 * w * w - 1) * Eigen::Matrix3d::Identity() - 2 * w * skew(v) + 2 * v * v.transpose();
}

QuatJpl rotToJpl(const Eigen::Matrix3d& R) {
  // jplToRot(q) == hamilton(q).toRotationMatrix().transpose() for the same coefficients.
  return hamiltonToJpl(Eigen::Quaterniond(Eigen::Matrix3d(R.transpose())));
}

QuatJpl jplMultiply(const QuatJpl& q, const QuatJpl& p) {
  const Eigen::Vector3d qv = q.head<3>();
  Eigen::Matrix4d L;
  L.topLeftCorner<3, 3>() = q(3) * Eigen::Matrix3d::Identity() - skew(qv);
  L.topRightCorner<3, 1>() = qv;
  L.bottomLeftCorner<1, 3>() = -qv.transpose();
  L(3, 3) = q(3);
  return jplNormalize(L * p);
}

QuatJpl jplInverse(const QuatJpl& q) {
  QuatJpl inv = q;
  inv.head<3>() *= -1.0;
  return inv;
}

QuatJpl jplNormalize(const QuatJpl& q) {
  QuatJpl n = q.normalized();
  if (n(3) < 0) n *= -1.0;
  return n;
}

QuatJpl jplFromSmallAngle(const Eigen::Vector3d& dtheta) {
  QuatJpl dq;
  dq.head<3>() = 0.5 * dtheta;
  const double sq = dq.head<3>().squaredNorm();
  if (sq <= 1.0) {
    dq(3) = std::sqrt(1.0 - sq);
  } else {
    dq(3) = 1.0;
    dq.normalize();
  }
  return dq;
}

QuatJpl jplIdentity() { return QuatJpl(0, 0, 0, 1); }

Eigen::Matrix4d jplOmega(const Eigen::Vector3d& omega) {
  Eigen::Matrix4d O;
  O.topLeftCorner<3, 3>() = -skew(omega);
  O.topRightCorner<3, 1>() = omega;
  O.bottomLeftCorner<1, 3>() = -omega.transpose();
  O(3, 3) = 0;
  return O;
}

Eigen::Quaterniond jplToHamilton(const QuatJpl& q_GtoI) {
  Eigen::Quaterniond q(q_GtoI(3), q_GtoI(0), q_GtoI(1), q_GtoI(2));
  return q.normalized();
}

QuatJpl hamiltonToJpl(const Eigen::Quaterniond& q_ItoG) {
  return jplNormalize(QuatJpl(q_ItoG.x(), q_ItoG.y(), q_ItoG.z(), q_ItoG.w()));
}

}  // namespace dsvio
