// Rotation helpers and the one quaternion convention scheme of dsvio.
//
// Frames: G global (gravity-aligned, z up), I IMU/body, C0/C1 cameras. R_AtoB maps a vector's
// coordinates in A to coordinates in B (v_B = R_AtoB * v_A); p_XinY is X's origin in Y; T_AtoB is
// the rigid transform with p_B = T_AtoB * p_A.
//
// Inside the estimator quaternions are JPL (Trawny & Roumeliotis 2005), stored as Vector4d
// [x, y, z, w], named q_GtoI with jplToRot(q_GtoI) == R_GtoI; the error state is
// q = δq ⊗ q̂, δq ≈ [δθ/2, 1], so R ≈ (I - [δθ]×) R̂.
// At API boundaries (outputs, files) orientations are Hamilton Eigen::Quaterniond of I in G
// (q_ItoG, rotating I vectors into G). The JPL q_GtoI and the Hamilton q_ItoG have the same four
// numbers, so the boundary conversion is a relabelling (see jplToHamilton / hamiltonToJpl).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dsvio {

using QuatJpl = Eigen::Vector4d;  // [x, y, z, w]

inline constexpr double kRadToDeg = 57.29577951308232;  // 180 / pi
inline constexpr double kDegToRad = 0.017453292519943295;

// [v]× with skew(a) * b == a.cross(b).
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// SO(3) exponential (Rodrigues) and logarithm; logSO3 returns the angle-axis vector, |.| <= pi.
Eigen::Matrix3d expSO3(const Eigen::Vector3d& theta);
Eigen::Vector3d logSO3(const Eigen::Matrix3d& R);

// Nearest rotation matrix (SVD projection with det +1).
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& M);

// ---- JPL quaternions --------------------------------------------------------------------------
Eigen::Matrix3d jplToRot(const QuatJpl& q);
QuatJpl rotToJpl(const Eigen::Matrix3d& R);
// q ⊗ p in JPL's product (jplToRot(q ⊗ p) == jplToRot(q) * jplToRot(p)).
QuatJpl jplMultiply(const QuatJpl& q, const QuatJpl& p);
QuatJpl jplInverse(const QuatJpl& q);
// Unit norm and w >= 0.
QuatJpl jplNormalize(const QuatJpl& q);
// δq for a small rotation error δθ (exact for any angle, normalized): jplToRot(δq) ≈ I - [δθ]×.
QuatJpl jplFromSmallAngle(const Eigen::Vector3d& dtheta);
QuatJpl jplIdentity();
// Ω(ω) with q̇ = ½ Ω(ω) q for the JPL q_GtoI and body rate ω.
Eigen::Matrix4d jplOmega(const Eigen::Vector3d& omega);

// ---- API boundary -----------------------------------------------------------------------------
// JPL q_GtoI -> Hamilton q_ItoG (orientation of I in G), and back.
Eigen::Quaterniond jplToHamilton(const QuatJpl& q_GtoI);
QuatJpl hamiltonToJpl(const Eigen::Quaterniond& q_ItoG);

}  // namespace dsvio
