// A filter start: the state and covariance an initializer hands to the MSCKF (error-state order
// [δθ, b̃_g, ṽ, b̃_a, p̃], as MsckfEstimator::initialize takes them).
#pragma once

#include <Eigen/Core>

#include "core/rotation.hpp"
#include "core/time.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::pipeline {

struct FilterStart {
  TimeNs t_ns = 0;
  QuatJpl q_GtoI = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  estimator::Mat15 P0 = estimator::Mat15::Identity();
};

}  // namespace dsvio::pipeline
