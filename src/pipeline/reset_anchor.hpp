// Re-initializing after a reset without leaving the trajectory's frame. The initializers start a
// filter in a frame of their own (position at the window's start, any yaw); after a reset that
// would begin a new trajectory in a new frame. Anchoring moves the fresh state into the frame of
// the last pose the health check trusted: position and yaw continue from it, while tilt, velocity
// and biases are the initializer's (re-estimated from the data since the reset). The covariance
// handed over is the initializer's (rotated into the anchored frame) plus the trusted pose's
// position and yaw uncertainty, since those are now inherited.
//
// Frames: G the trajectory's world, G' the initializer's; both gravity-aligned (z up), so they
// differ by a yaw R_G'toG = Rz(ψ) and a translation. Yaw: the ZYX heading of the body, ψ(R_ItoG)
// = atan2(R(1,0), R(0,0)).
#pragma once

#include <Eigen/Core>

#include "core/rotation.hpp"
#include "core/time.hpp"
#include "estimator/state/msckf_types.hpp"
#include "pipeline/filter_start.hpp"

namespace dsvio::pipeline {

// The last frame that passed the health check.
struct TrustedPose {
  TimeNs t_ns = 0;
  QuatJpl q_GtoI = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  estimator::Mat6 P_pose = estimator::Mat6::Zero();  // [δθ (in I), p̃] as MsckfEstimator
};

// Heading ψ of a body orientation about the world z axis (rad).
double yawOf(const QuatJpl& q_GtoI);

// `fresh` (in the initializer's frame, origin where its window began) moved into the trusted
// pose's frame: yaw ψ_trusted, position p_trusted + Rz(Δψ) p_fresh, velocity Rz(Δψ) v_fresh; tilt
// and biases as fresh. Covariance: fresh's with ṽ, p̃ rotated by Rz(Δψ), plus the trusted position
// covariance on p̃ and the trusted yaw variance along gravity's direction in I on δθ.
FilterStart anchorAtTrustedPose(const FilterStart& fresh, const TrustedPose& trusted);

// Variance of the heading in a [δθ (in I), p̃] covariance at orientation q_GtoI (rad²).
double yawVariance(const QuatJpl& q_GtoI, const estimator::Mat6& P_pose);

}  // namespace dsvio::pipeline
